"""`apacc explore`: compile, verify and simulate sources on many machine variants, one row
per variant (docs/explore.md).

Exit 0 when every row is made; 1 on bad input, when a simulated variant disagrees with
its schedule ("mismatch") or when a source compiles for no variant (a source error); 2 on
a usage error; 130 when interrupted by Ctrl-C or SIGTERM (the rows made so far stay in the
results file; run the same command with --resume to go on).
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import signal
import sys
import time
from pathlib import Path

from apacc.cliargs import finite_number, whole_number
from apacc.errors import ApaccError
from apacc.fileio import read_text
from apacc.sched.schedule import DEFAULT_SCHEDULER, SCHEDULERS


def sweep_parameter(text: str):
    """argparse type for `--sweep PARAM=VALUES` (apacc.explore.sweep)."""
    from apacc.explore.sweep import SweepError, parse_parameter

    try:
        return parse_parameter(text)
    except SweepError as e:
        raise argparse.ArgumentTypeError(e.message.removeprefix("error: ")) from None


def register(sub) -> None:
    p = sub.add_parser(
        "explore", help="sweep machine parameters: cycles, registers, words per variant",
        description="Compile, verify and (where the words fit the Fig. 3 format) simulate "
                    "every SOURCE on every machine variant: the cartesian product of the "
                    "--sweep values over each --machine file (default: the APAC).  One row "
                    "per source and variant; rows sorted by variant, so the table is the "
                    "same whoever runs it (docs/explore.md).")
    p.add_argument("sources", nargs="+", metavar="SOURCE", help="DSL source file(s)")
    p.add_argument("--sweep", action="append", type=sweep_parameter, default=[],
                   metavar="PARAM=VALUES",
                   help="a Machine field and its values: 1,2,3 or a range LO..HI[:STEP], "
                        "e.g. --sweep mu_stages=1..5 --sweep registers=128,192,256")
    p.add_argument("--machine", action="append", default=[], metavar="FILE.toml",
                   help="a base machine file (docs/explore.md, 'Machine files'); several "
                        "give a listed set of bases, each swept")
    p.add_argument("--scheduler", choices=SCHEDULERS, default=DEFAULT_SCHEDULER,
                   help=f"scheduler of every variant (default {DEFAULT_SCHEDULER})")
    p.add_argument("--time-limit", type=finite_number("seconds", positive=True), default=60.0,
                   metavar="SEC", help="CP-SAT time limit per variant (default 60)")
    p.add_argument("-o", "--output", metavar="RESULTS.csv",
                   help="the results table as CSV, each row written as soon as it is made")
    p.add_argument("--resume", action="store_true",
                   help="keep the rows RESULTS.csv already holds and run only the others")
    p.add_argument("--json", metavar="FILE", help="write the table as JSON too")
    p.add_argument("--plot", metavar="FILE.png",
                   help="cycles against each swept parameter and the Pareto front of cycles "
                        "against --cost (needs matplotlib)")
    p.add_argument("--cost", default=None, metavar="COLUMNS",
                   help="the Pareto front's cost: a product of numeric columns, e.g. "
                        "registers*mu_stages (default registers)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("-j", "--workers", type=whole_number(1), metavar="N",
                       help="local worker processes (default: the CPUs this process may use)")
    where.add_argument("--cluster", metavar="tcp://HOST:PORT",
                       help="run on the Dask cluster whose scheduler is there (needs the "
                            "'explore' extra)")
    p.add_argument("--setpoints", type=whole_number(2), default=8, metavar="N",
                   help="simulated set points per variant (default 8)")
    p.add_argument("--samples", type=whole_number(1), default=64, metavar="N",
                   help="random set points of the apacc verify check per variant (default 64)")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress lines on stderr")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from apacc.explore.engine import executor
    from apacc.explore.pareto import DEFAULT_COST, cost_function
    from apacc.explore.run import Sweep, format_table, mismatches, rejected_sources, run_sweep
    from apacc.explore.table import table_json
    from apacc.fileio import write_atomic
    from apacc.machine_file import load_machine

    if args.resume and not args.output:
        raise ApaccError("error: --resume needs -o RESULTS.csv, the file to resume from")
    cost = args.cost or DEFAULT_COST
    cost_function(cost)
    if args.plot and importlib.util.find_spec("matplotlib") is None:
        raise ApaccError("error: --plot needs matplotlib: pip install 'apacc[plot]'")
    sources = tuple((name, read_text(name)) for name in dict.fromkeys(args.sources))
    bases = tuple(load_machine(f)[0] for f in args.machine) or Sweep.bases
    sweep = Sweep(sources, tuple(args.sweep), bases, args.scheduler, args.time_limit,
                  args.setpoints, args.samples)
    workers = args.workers or _cpus()
    where = f"the Dask cluster at {args.cluster}" if args.cluster else \
        f"{workers} local worker{'s' * (workers != 1)}"
    total = len(sweep.tasks())
    start = time.perf_counter()
    new = []

    def progress(row: dict, done: int, of: int) -> None:
        new.append(row)
        if not args.quiet:
            print(f"[{done}/{of}] {_describe(row, args.sweep)}: {row['status']}"
                  + (f", {row['cycles']} cycles" if row["cycles"] is not None else ""),
                  file=sys.stderr)

    previous = signal.signal(signal.SIGTERM, _interrupt)
    try:
        with executor(workers, args.cluster) as pool:
            rows = run_sweep(sweep, pool, args.output, args.resume, progress)
    except KeyboardInterrupt:
        kept = f"; {args.output} holds the rows made so far: run again with --resume" \
            if args.output else ""
        print(f"interrupted after {len(new)} of {total} rows{kept}", file=sys.stderr)
        return 130
    finally:
        signal.signal(signal.SIGTERM, previous)
    seconds = time.perf_counter() - start
    names = [p.name for p in args.sweep]
    sys.stdout.write(format_table(rows, names))
    if args.json:
        write_atomic(args.json, table_json(rows, sweep.describe()))
    if args.plot:
        from apacc.explore.plots import figure_png

        write_atomic(args.plot, figure_png(rows, names, cost))
    print(f"{len(rows)} rows ({len(new)} run, {len(rows) - len(new)} from {args.output}) in "
          f"{seconds:.1f} s on {where}", file=sys.stderr)
    bad = mismatches(rows)
    for r in bad:
        print(f"{r['source']}: error: {_describe(r, args.sweep)}: {r['message']}",
              file=sys.stderr)
    broken = rejected_sources(rows)
    for r in broken:
        print(f"{r['message']} (on every variant)", file=sys.stderr)
    return 1 if bad or broken else 0


def _interrupt(signum, frame) -> None:
    """SIGTERM stops a sweep as Ctrl-C does: the workers end, the rows made so far stay."""
    raise KeyboardInterrupt


def _cpus() -> int:
    """The CPUs this process may run on."""
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1


def _describe(row: dict, parameters) -> str:
    swept = " ".join(f"{p.name}={row[p.name]}" for p in parameters)
    return f"{Path(row['source']).name}" + (f" {swept}" if swept else "")
