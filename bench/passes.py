"""CPU time of each IR pass on a few programs (issue 15: the passes profiled and sped up).

    python bench/passes.py                     # ne_dynamics and two capacity programs
    python bench/passes.py FILE.apl ...        # other sources
    python bench/passes.py --repeat 3          # best of 3 runs per program

Each source is lowered once; then the default pipeline (`apacc.ir.passes.DEFAULT_PIPELINE`)
runs on every block graph, pass by pass, the way `run_pipeline` runs it (`simplify` member
by member, each application checked by `apacc.ir.graph.check`), and the table gives each
pass's CPU time (`time.process_time`: steadier than wall time on a shared machine) summed
over its applications and blocks, the best of `--repeat` runs, then the pipeline's total
and the op counts of the result (all blocks).  Times are in-process: the modules' imports
are not in them, a pass's first import of a library is (in the first run only; bench/
startup.py times whole processes).  The last line states the machine's load average:
compare runs made at the same time.
"""

from __future__ import annotations

import argparse
import os
import time
from collections import defaultdict
from pathlib import Path

from apacc.frontend.lower import lower_source
from apacc.ir import graph as ir
from apacc.ir.passes import DEFAULT_PIPELINE, Simplify, make_pass
from apacc.machine import APAC

ROOT = Path(__file__).resolve().parents[1]
DEFAULT = ["examples/ne_dynamics.apl", "examples/capacity/puma560_full_host.apl",
           "examples/capacity/panda_full_chip.apl"]


def pass_times(graph, pipeline=DEFAULT_PIPELINE) -> tuple[dict[str, float], dict[str, int]]:
    """Seconds per pass name over one run of `pipeline` on a copy of `graph`, and the op
    counts of the result."""
    times: dict[str, float] = defaultdict(float)
    g = graph.copy()
    for spec in pipeline:
        p = make_pass(spec)
        members = ([make_pass(m) for m in p.passes] if isinstance(p, Simplify) else [p])
        for _ in range(p.rounds if isinstance(p, Simplify) else 1):
            before = ir.op_counts(g)
            for q in members:
                start = time.process_time()
                g = q.apply(g, APAC)
                ir.check(g)
                times[q.name] += time.process_time() - start
            if not isinstance(p, Simplify) or ir.op_counts(g) == before:
                break
    return times, ir.op_counts(g)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sources", nargs="*", default=DEFAULT, help="source files")
    parser.add_argument("--repeat", type=int, default=1, help="runs per program (best kept)")
    args = parser.parse_args()
    table: dict[str, dict[str, float]] = {}
    counts: dict[str, dict[str, int]] = {}
    names: list[str] = []
    for source in args.sources:
        path = Path(source) if Path(source).is_absolute() else ROOT / source
        program = lower_source(path.read_text(), str(path), machine=APAC).program
        best: dict[str, float] = {}
        for _ in range(args.repeat):
            run: dict[str, float] = defaultdict(float)
            total: dict[str, int] = defaultdict(int)
            for block in program.blocks:
                times, c = pass_times(block.graph)
                for k, v in times.items():
                    run[k] += v
                for k, n in c.items():
                    total[k] += n
            if not best or sum(run.values()) < sum(best.values()):
                best = dict(run)
        table[path.stem] = best
        counts[path.stem] = dict(total)
        names += [k for k in best if k not in names]
    width = max(len(k) for k in table)
    print(f"{'pass':<12}" + "".join(f"{k:>{width + 2}}" for k in table))
    for name in names:
        print(f"{name:<12}" + "".join(f"{t.get(name, 0.0):>{width + 1}.3f}s"
                                      for t in table.values()))
    print(f"{'total':<12}" + "".join(f"{sum(t.values()):>{width + 1}.3f}s" for t in table.values()))
    print(f"{'mul/add/neg':<12}" + "".join(
        f"{'{mul_ops}/{add_ops}/{neg_ops}'.format(**c):>{width + 2}}" for c in counts.values()))
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores; "
          f"best of {args.repeat} run(s)")


if __name__ == "__main__":
    main()
