"""The annotated program listing that `apacc compile --asm` writes (docs/scheduling.md,
"Listing").

The listing is the program in the assembler's syntax (docs/isa.md, "Assembly syntax"),
printed with the disassembler's `format_instruction`, so it re-assembles to the same PM
words and init stream: a header with the I/O map as comments, the init stream as `.data`
lines, then one instruction a line, each followed by its annotation as a comment.
"""

from __future__ import annotations

from apacc.backend.disasm import format_init_word, format_instruction
from apacc.backend.encoding import TARGETED, Type2, decode
from apacc.backend.image import Image

INDENT = "    "
COMMENT_COLUMN = 44
INIT_PER_LINE = 8


def format_listing(image: Image, annotations: list[str]) -> str:
    """The listing of `image`, word i annotated with `annotations[i]`; ends in a newline."""
    program = [decode(w) for w in image.pm]
    targets = sorted({ins.target for ins in program
                      if isinstance(ins, Type2) and ins.seq in TARGETED})
    label_of = {t: f"L{t}" for t in targets}
    out = [f"; apacc listing: {len(program)} words, {len(image.init)} init words"]
    if image.inputs:
        out.append("; inputs (IB order): " + ", ".join(image.inputs))
    if image.outputs:
        out.append("; outputs (OB order): " + ", ".join(image.outputs))
    out.extend(_init_lines(image.init))
    for address, ins in enumerate(program):
        if address in label_of:
            out.append(f"{label_of[address]}:")
        text = f"{INDENT}{format_instruction(ins, label_of)}"
        note = annotations[address] if address < len(annotations) else ""
        if note:
            text = f"{text:<{COMMENT_COLUMN}} ; {address:4d}: {note}"
        out.append(text)
    return "\n".join(out) + "\n"


def _init_lines(init: tuple[int, ...]) -> list[str]:
    """The init stream as `.data` (or `.word`) lines of up to INIT_PER_LINE values, in
    runs of one directive."""
    lines: list[str] = []
    run: list[str] = []
    current = ""
    for word in init:
        directive, text = format_init_word(word)
        if run and (directive != current or len(run) == INIT_PER_LINE):
            lines.append(f"{INDENT}{current} {', '.join(run)}")
            run = []
        current = directive
        run.append(text)
    if run:
        lines.append(f"{INDENT}{current} {', '.join(run)}")
    return lines
