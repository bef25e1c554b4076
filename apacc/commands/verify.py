"""`apacc verify`: compile, simulate random set points, check bit-exactness and accuracy."""

from __future__ import annotations

import argparse
import sys

from apacc.cliargs import MAX_SEED, MAX_SETPOINTS, whole_number
from apacc.commands.compile import add_compile_options, options_from
from apacc.fileio import read_text


def register(sub) -> None:
    p = sub.add_parser(
        "verify", help="prove a compiled program right on random set points",
        description="Compile SRC, run it on the simulator in batch mode for N random set "
                    "points, and compare with the IR in APAC arithmetic (must be bit-identical) "
                    "and in float64, and for the N-E example with apacc.dynamics "
                    "(docs/verify.md). Exit 1 on any failure.")
    p.add_argument("source", help="DSL source file")
    p.add_argument("--samples", type=whole_number(1, MAX_SETPOINTS), default=1000, metavar="N",
                   help="random set points (default 1000)")
    p.add_argument("--seed", type=whole_number(0, MAX_SEED), default=0,
                   help="random seed (default 0)")
    p.add_argument("--robot", metavar="ROBOT",
                   help="check the torques against this robot description (built-in name, "
                        ".toml or .urdf; docs/robots.md) instead of the one the program keeps")
    p.add_argument("--quiet", action="store_true",
                   help="no progress bar (there is none when stderr is not a terminal)")
    add_compile_options(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from apacc.compiler import compile_text
    from apacc.progress import progress
    from apacc.robots import load_description
    from apacc.verify import verify_program

    robot = load_description(args.robot) if args.robot else None
    with progress(2, "verify: compiling", "stage", quiet=args.quiet) as bar:
        compiled = compile_text(read_text(args.source), args.source, options_from(args),
                                log=sys.stderr)
        bar.update(1)
        bar.set_description_str(f"verify: {args.samples} samples")
        result = verify_program(compiled, samples=args.samples, seed=args.seed, robot=robot)
        bar.update(1)
    print(result.format())
    return 0 if result.ok else 1
