"""The annotated program listing that `apacc compile --asm` writes (docs/scheduling.md,
"Listing").

The listing is the program in the assembler's syntax (docs/isa.md, "Assembly syntax"),
printed by the disassembler's `program_text`, so it re-assembles to the same PM words and
init stream: a header with the I/O map as comments, the init stream as `.data` lines,
then one instruction a line, each followed by its annotation as a comment.
"""

from __future__ import annotations

from apacc.backend.disasm import program_text
from apacc.backend.image import Image

COMMENT_COLUMN = 44


def format_listing(image: Image, annotations: list[str]) -> str:
    """The listing of `image`, word i annotated with `annotations[i]`; ends in a newline."""

    def note(address: int, word: int) -> str:
        text = annotations[address] if address < len(annotations) else ""
        return f"{address:4d}: {text}" if text else ""

    return program_text(image, "listing", ("inputs (IB order)", "outputs (OB order)"), note,
                        COMMENT_COLUMN)
