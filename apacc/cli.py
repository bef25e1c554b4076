"""The `apacc` command line: one subcommand per module in `apacc.commands`.

Each command module defines `register(subparsers)` (which sets `run` as the parser's
default) and `run(args) -> int`.  Exit codes (docs/isa.md, "Exit codes"): 0 success,
1 bad input, 2 usage error, 3 simulated machine fault.  An `ApaccError` is printed as its
message alone; a Python traceback means a bug in apacc, never bad input.
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys

import apacc.commands
from apacc import __version__
from apacc.errors import ApaccError


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="apacc",
        description="Compiler, scheduler and cycle-level simulator for the APAC.",
    )
    parser.add_argument("--version", action="version", version=f"apacc {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for info in sorted(pkgutil.iter_modules(apacc.commands.__path__), key=lambda m: m.name):
        importlib.import_module(f"apacc.commands.{info.name}").register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.run(args)
    except ApaccError as e:
        print(e.message, file=sys.stderr)
        return e.exit_code
    except OSError as e:
        print(f"{e.filename or ''}: error: {e.strerror}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
