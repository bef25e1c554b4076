"""`apacc sim`: run a `.bin` on the cycle-level simulator (docs/simulator.md).

The run's end is always said on stderr ("program halted after N cycles", "host stream
exhausted: program waits on IB at cycle N"); a fault is one line on stderr and exit code 3.
"""

from __future__ import annotations

import json
import sys

from apacc.cliargs import MAX_SEED, MAX_SETPOINTS, finite_number, output_path, whole_number
from apacc.errors import ApaccError
from apacc.fileio import write_atomic

DEFAULT_MAX_CYCLES = 5_000_000
MIN_HOST_RATE = 1 / 1024  # a word every 1,024 M-cycles


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "sim", help="run a .bin on the cycle-level simulator",
        description="Run a program on the cycle-level APAC simulator: the host feeds the "
                    "init stream and the set-point inputs into IB and drains OB; the run "
                    "ends when the program halts or waits on IB after the host has sent "
                    "everything.  Exit code 3 on a machine fault.")
    p.add_argument("bin", metavar="BIN", help="program container (.bin)")
    p.add_argument("--report", action="store_true",
                   help="print the performance report (cycles, utilization, MFLOPS, time per "
                        "set point, the paper's figures beside them)")
    p.add_argument("--json", type=output_path, metavar="FILE", help="write the report as JSON")
    src = p.add_mutually_exclusive_group()
    src.add_argument("--inputs", metavar="FILE.csv",
                     help="set-point inputs: a header naming every input of the I/O map, one "
                          "row per set point")
    src.add_argument("--ib-words", metavar="FILE",
                     help="raw IB words for a program without an I/O map: one number a line "
                          "(a value, or a 0x word)")
    p.add_argument("--setpoints", type=whole_number(0, MAX_SETPOINTS), metavar="N",
                   help="set points of seeded random inputs when neither --inputs nor "
                        "--ib-words is given (default 100)")
    p.add_argument("--seed", type=whole_number(0, MAX_SEED), default=0, metavar="S",
                   help="seed of the random inputs (default 0)")
    p.add_argument("--outputs", type=output_path, metavar="FILE.csv",
                   help="write the outputs, one row per set point, named as in the I/O map")
    p.add_argument("--ob-words", type=output_path, metavar="FILE",
                   help="write every OB word: its value (9 significant digits), then the hex "
                        "word")
    p.add_argument("--no-refresh", action="store_true",
                   help="do not steal every 16th M-cycle for PM refresh (the paper's figures "
                        "leave refresh out)")
    p.add_argument("--arith", choices=("apac", "ieee"), default="apac",
                   help="apac: the machine's truncating arithmetic (default); ieee: float32 "
                        "round-to-nearest, for comparison")
    p.add_argument("--max-cycles", type=whole_number(1), default=DEFAULT_MAX_CYCLES,
                   metavar="N", help="fault when the run reaches N M-cycles (default "
                                     f"{DEFAULT_MAX_CYCLES}: a program that never halts "
                                     "nor waits stops with a fault naming this option)")
    p.add_argument("--host-rate", metavar="R",
                   type=finite_number("a rate", positive=True, minimum=MIN_HOST_RATE),
                   help="words per M-cycle the host moves into IB and out of OB (e.g. 0.25; at "
                        f"least {MIN_HOST_RATE:g}); "
                        "default: IB topped up whenever it has room, OB drained at once")
    p.add_argument("--trace", action="store_true",
                   help="print one line per M-cycle: PC, instruction, pipeline stages, writes")
    p.add_argument("--vcd", type=output_path, metavar="FILE",
                   help="write a Value Change Dump (PC, pipeline occupancy, FIFO depths, LC, "
                        "flags) for GTKWave")
    p.set_defaults(run=run)


def run(args) -> int:
    from apacc.backend.container import load
    from apacc.iocolumns import declared_inputs
    from apacc.machine_file import encoding_problems, machine_of
    from apacc.sim import simulate
    from apacc.sim.hostio import (
        DEFAULT_SETPOINTS,
        format_ob_words,
        format_outputs_csv,
        read_ib_words,
        read_inputs_csv,
    )
    from apacc.sim.report import format_report, make_report

    image = load(args.bin)
    machine = machine_of(image.metadata, args.bin)
    problems = encoding_problems(machine)
    if problems:
        raise ApaccError(f"{args.bin}: error: compiled for a machine that is not encodable in "
                         f"the Fig. 3 word format ({'; '.join(problems)})")
    if args.outputs and not image.outputs:
        raise ApaccError(f"{args.bin}: the program has no I/O map, so there are no named "
                         "outputs; use --ob-words")
    if args.setpoints is not None and (args.inputs or args.ib_words):
        raise ApaccError("--setpoints sets the number of random set points; it does not go "
                         "with --inputs or --ib-words")
    inputs = ib_words = None
    if args.inputs:
        if not image.inputs:
            raise ApaccError(f"{args.bin}: the program has no I/O map; give its IB words "
                             "with --ib-words")
        declared = declared_inputs(image.metadata, image.inputs)
        inputs = read_inputs_csv(args.inputs, image.inputs, declared,
                                 note=lambda text: print(text, file=sys.stderr))
    elif args.ib_words:
        ib_words = read_ib_words(args.ib_words)
    result = simulate(image, inputs=inputs, ib_words=ib_words, machine=machine,
                      refresh=not args.no_refresh,
                      ieee=args.arith == "ieee", max_cycles=args.max_cycles,
                      host=args.host_rate, trace=sys.stdout if args.trace else None,
                      vcd=args.vcd, setpoints=args.setpoints or DEFAULT_SETPOINTS,
                      seed=args.seed)
    print(result.message, file=sys.stderr)
    report = make_report(result, machine)
    if args.report:
        sys.stdout.write(format_report(report))
    if args.json:
        write_atomic(args.json, json.dumps(report, indent=2, sort_keys=True) + "\n")
    if args.outputs:
        assert result.output_values is not None  # the image has an I/O map (checked above)
        write_atomic(args.outputs, format_outputs_csv(image.outputs, result.output_values))
    if args.ob_words:
        write_atomic(args.ob_words, format_ob_words(result.ob_words))
    return 0
