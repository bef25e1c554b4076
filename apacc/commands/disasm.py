"""`apacc disasm BIN [--hex]`: a program container as canonical assembly on stdout
(docs/isa.md, "Assembly syntax"); the output re-assembles to identical words."""

from __future__ import annotations

import argparse
import sys


def register(sub) -> None:
    p = sub.add_parser(
        "disasm", help="print a .bin program as assembly",
        description="Print the program of a container as canonical APAC assembly, which "
                    "'apacc asm' turns back into identical words and init stream.")
    p.add_argument("binary", metavar="BIN", help="program container (.bin)")
    p.add_argument("--hex", action="store_true",
                   help="end each instruction line with a comment holding its address and "
                        "its word in 13 hex digits")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from apacc.backend.container import load
    from apacc.backend.disasm import disassemble

    sys.stdout.write(disassemble(load(args.binary), hex_words=args.hex))
    return 0
