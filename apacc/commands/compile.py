"""`apacc compile`: DSL source -> verified `.bin` (docs/compiler.md)."""

from __future__ import annotations

import argparse
import json
import sys

from apacc.cliargs import define, finite_number, output_path, whole_number
from apacc.errors import ApaccError
from apacc.fileio import read_text, write_atomic
from apacc.sched.schedule import DEFAULT_SCHEDULER, SCHEDULERS


def pipeline_specs(text: str) -> tuple[str, ...]:
    """Parse `--pipeline` (apacc.ir.passes.split_pipeline); a bad spec is a usage error."""
    from apacc.ir.passes import split_pipeline  # the passes load only when the option is given

    try:
        return split_pipeline(text)
    except ApaccError as e:
        raise argparse.ArgumentTypeError(e.message) from None


def add_compile_options(p: argparse.ArgumentParser) -> None:
    """The options every command that compiles shares (compile, verify)."""
    p.add_argument("--scheduler", choices=SCHEDULERS, default=DEFAULT_SCHEDULER,
                   help=f"list: critical-path list scheduling, well under a second (default "
                        f"{DEFAULT_SCHEDULER}); cpsat: OR-Tools CP-SAT, hinted by the list "
                        "schedule, up to --time-limit")
    p.add_argument("--time-limit", type=finite_number("seconds", positive=True), default=60.0,
                   metavar="SEC",
                   help="CP-SAT time limit in seconds (default 60)")
    p.add_argument("--machine", metavar="FILE.toml",
                   help="compile for the machine this file describes (docs/explore.md, "
                        "'Machine files'; default: the APAC)")
    p.add_argument("--registers", type=whole_number(1, 1 << 16), metavar="N",
                   help="register budget (default: all 256 of the RF)")
    p.add_argument("--no-fold", action="store_true",
                   help="keep every robot parameter an opaque constant register")
    p.add_argument("--pipeline", metavar="SPECS", type=pipeline_specs,
                   help="IR passes in order, each NAME or NAME{option=value,...}, e.g. "
                        "'simplify{rounds=2},signs{time_limit=0},double,balance,dce,"
                        "lower-neg' (default: apacc compile --passes shows it)")
    p.add_argument("-D", dest="defines", action="append", type=define, default=[],
                   metavar="NAME=VALUE", help="override a const declaration, e.g. -D Kp=50")


def options_from(args: argparse.Namespace):
    from apacc.compiler import Options  # the compiler loads only for a command that compiles
    from apacc.ir.passes import DEFAULT_PIPELINE
    from apacc.machine import APAC
    from apacc.machine_file import load_machine

    pipeline = DEFAULT_PIPELINE if args.pipeline is None else args.pipeline
    return Options(scheduler=args.scheduler, registers=args.registers,
                   time_limit=args.time_limit, fold=not args.no_fold,
                   defines=tuple(args.defines), pipeline=pipeline,
                   machine=load_machine(args.machine)[0] if args.machine else APAC)


def register(sub) -> None:
    p = sub.add_parser("compile", help="compile a DSL source to a .bin program",
                       description="Compile an apacc DSL source (e.g. examples/ne_dynamics.apl) "
                                   "into a verified APAC program.")
    p.add_argument("source", nargs="?", help="DSL source file")
    p.add_argument("-o", "--output", type=output_path, metavar="OUT.bin",
                   help="write the program container")
    add_compile_options(p)
    p.add_argument("--emit", choices=("ir", "dot", "lowered-ir", "asm"),
                   help="print the optimised IR, its Graphviz DOT, the IR before the passes, "
                        "or the annotated program listing on stdout")
    p.add_argument("--asm", type=output_path, metavar="FILE",
                   help="write the annotated program listing")
    p.add_argument("--stats", action="store_true",
                   help="print op counts after each pass and the schedule's figures")
    p.add_argument("--stats-json", type=output_path, metavar="FILE",
                   help="write the same figures as JSON")
    p.add_argument("--passes", action="store_true", help="list the IR passes and exit")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    # the pipeline loads only when a command runs, not for `apacc --help`
    from apacc.backend.container import pack
    from apacc.backend.listing import format_listing
    from apacc.compiler import compile_text
    from apacc.frontend.lower import lower_source
    from apacc.ir.blocks import optimise
    from apacc.ir.passes import describe_passes

    if args.passes:
        print(describe_passes())
        return 0
    if not args.source:
        raise ApaccError("error: no source file given (apacc compile SRC -o OUT.bin)")
    text = read_text(args.source)
    options = options_from(args)
    if args.emit in IR_VIEWS and not (args.output or args.asm or args.stats or args.stats_json):
        lowered = lower_source(text, args.source, defines=dict(options.defines),
                               fold=options.fold, machine=options.machine)
        optimised, _ = optimise(lowered.program, options.machine, options.pipeline)
        print_warnings(lowered.diagnostics)
        print(ir_view(args.emit, lowered.program, optimised), end="")
        return 0
    compiled = compile_text(text, args.source, options, log=sys.stderr)
    print_warnings(compiled.diagnostics)
    listing = format_listing(compiled.image, compiled.annotations)
    outputs: dict[str, bytes | str] = {}
    if args.output:
        refuse_unencodable(compiled, args.machine)
        outputs[args.output] = pack(compiled.image)
    if args.asm:
        outputs[args.asm] = listing
    if args.stats_json:
        outputs[args.stats_json] = json.dumps(stats_json(compiled), indent=2, sort_keys=True)
    for path, data in outputs.items():
        write_atomic(path, data)
    if args.emit == "asm":
        print(listing, end="")
    elif args.emit:
        print(ir_view(args.emit, compiled.lowered_program, compiled.optimised), end="")
    if args.stats:
        print(format_stats(compiled))
    return 0


def refuse_unencodable(compiled, machine_file: str) -> None:
    """`ApaccError` when the machine's programs do not fit the Fig. 3 word format."""
    from apacc.machine_file import encoding_problems

    problems = encoding_problems(compiled.options.machine)
    if problems:
        raise ApaccError(f"{machine_file}: error: scheduled and verified "
                         f"({compiled.stats['schedule_cycles']} cycles), but the machine is "
                         f"not encodable in the Fig. 3 word format ({'; '.join(problems)}); "
                         "no .bin written")


IR_VIEWS = ("ir", "dot", "lowered-ir")


def ir_view(which: str, lowered, optimised) -> str:
    """`--emit ir|dot|lowered-ir`: every block's graph (apacc.ir.dump.dump_program),
    optimised (cuts for on-chip sin/cos still in place) or as lowered."""
    from apacc.ir.dump import dump_program

    return dump_program(lowered if which == "lowered-ir" else optimised, dot=which == "dot")


def print_warnings(diagnostics) -> None:
    if diagnostics.items:
        print(diagnostics.render(), file=sys.stderr)


def stats_json(compiled) -> dict:
    return {**compiled.stats,
            "passes": [{"pass": n, **c} for n, c in compiled.main_pass_stats]}


def format_stats(compiled) -> str:
    """Op counts after each pass, then the schedule's figures, as a text table."""
    cols = ("mul_ops", "add_ops", "neg_ops", "constants", "inputs", "outputs")
    heads = ("mul", "add", "neg", "const", "in", "out")
    rows = compiled.main_pass_stats
    width = max(len(n) for n, _ in rows)
    lines = [f"{'pass':<{width}} " + " ".join(f"{h:>6}" for h in heads)]
    for name, counts in rows:
        lines.append(f"{name:<{width}} " + " ".join(f"{counts[c]:>6}" for c in cols))
    s = compiled.stats
    m = compiled.options.machine
    status = {"optimal": "optimal", "feasible": "not proven optimal",
              "list": "not proven optimal"}.get(s["solver_status"], s["solver_status"])
    lines += [
        "",
        f"schedule      {s['schedule_cycles']} cycles per set point ({s['scheduler']} "
        f"scheduler, {status}), {s['schedule_cycles'] * m.cycle_us:.1f} us at "
        f"{m.cycle_ns:g} ns",
        f"lower bound   {s['lower_bound']} (resource {s['resource_bound']}, critical path "
        f"{s['critical_path_bound']}); gap {100 * s['gap']:.1f} %",
        f"registers     {s['registers_used']} of {s['register_budget']}",
        f"program       {s['pm_words']} of {m.pm_words} PM words",
    ]
    if s.get("constants_streamed"):
        lines.append(f"constants     {s['constants_pinned']} in registers, "
                     f"{s['constants_streamed']} streamed through IB with every set point "
                     "(the host sends them; docs/scheduling.md, \"Streamed constants\")")
    image = compiled.image
    dropped = [n for n in image.metadata.get("declared_inputs", ()) if n not in image.inputs]
    if dropped:
        lines.append(f"inputs        {len(image.inputs)} read per set point; not read (no output "
                     f"depends on them; a CSV may still carry them): {', '.join(dropped)}")
    return "\n".join(lines)
