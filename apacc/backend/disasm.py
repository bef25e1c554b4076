"""The APAC disassembler: program words -> canonical assembly (docs/isa.md, "Assembly syntax").

The text it prints re-assembles (`apacc.backend.asm.assemble`) to the identical PM words and
init stream.  Canonical form: type-1 parts add then mul; type-2 parts `rX = ib`, `ob = rY`,
then the sequencing part; `goto L` for an unconditional jump, `if COND` / `if !COND`
otherwise; branch targets inside the program are labelled `L<address>` (decimal), others
printed as addresses; init words as `.data` (the shortest decimal that rounds back to the
same float32) or, for a word that is not a finite float32 the host could send, `.word`.
The I/O map, if any, is printed as comments.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np

from apacc.arith import values
from apacc.arith import words as float_words
from apacc.backend.encoding import (
    COND_NAMES,
    TARGETED,
    Cond,
    Instruction,
    Seq,
    Type1,
    Type2,
    decode,
)
from apacc.backend.image import Image, streamed_constants
from apacc.errors import EncodingError

_INDENT = "    "
_HEX_COLUMN = 40  # instruction text is padded to this width before a --hex comment
_INIT_PER_LINE = 8
_SEQ_MNEMONICS = {Seq.JUMP: "goto", Seq.CALL: "call", Seq.RETURN: "ret", Seq.HALT: "halt",
                  Seq.LOOP: "loop"}


def format_instruction(ins: Instruction, label_of: Mapping[int, str] | None = None) -> str:
    """The canonical assembly text of one instruction.

    `label_of` maps a branch target address to the label to print; a target it does not
    map is printed as its decimal address."""
    if isinstance(ins, Type1):
        parts = []
        if ins.au is not None:
            parts.append(f"r{ins.au.dest} = r{ins.au.src1} + r{ins.au.src2}")
        if ins.mu is not None:
            parts.append(f"r{ins.mu.dest} = r{ins.mu.src1} * r{ins.mu.src2}")
        return " | ".join(parts)
    parts = []
    if ins.ib is not None:
        parts.append(f"r{ins.ib} = ib")
    if ins.ob is not None:
        parts.append(f"ob = r{ins.ob}")
    seq = _format_seq(ins, label_of or {})
    if seq:
        parts.append(seq)
    return " | ".join(parts) or "nop"


def _format_seq(ins: Type2, label_of: Mapping[int, str]) -> str:
    seq = Seq(ins.seq)
    if seq == Seq.NEXT:
        return ""
    if seq == Seq.LOAD_LC:
        return f"lc = {ins.count}"
    text = _SEQ_MNEMONICS[seq]
    if seq in TARGETED:
        text += f" {label_of.get(ins.target, str(ins.target))}"
    if ins.cond != Cond.ALWAYS or ins.invert:
        text += f" if {'!' if ins.invert else ''}{COND_NAMES[Cond(ins.cond)]}"
    return text


def format_init_word(word: int) -> tuple[str, str]:
    """(directive, text) for one init word: (".data", shortest float32 decimal) when that
    text assembles back to `word`, else (".word", 0x hex)."""
    value = np.array([word], dtype=np.uint32).view(np.float32)[0]
    if np.isfinite(value):
        text = str(value)
        if int(float_words(float(text))[0]) == word:
            return ".data", text
    return ".word", f"0x{word:08x}"


def disassemble(image: Image, hex_words: bool = False) -> str:
    """Canonical assembly for `image`, ending in a newline.

    With `hex_words`, each instruction line ends in a comment holding its address (decimal,
    as in `L<address>`) and its word as 13 hex digits.  Raises `EncodingError` naming the
    address of a word that does not decode."""
    hex_comment = (lambda address, word: f"{address:4d}: {word:013x}") if hex_words else None
    return program_text(image, "disassembly", ("inputs", "outputs"), hex_comment, _HEX_COLUMN)


def program_text(image: Image, title: str, io_labels: tuple[str, str],
                 comment: Callable[[int, int], str] | None, column: int) -> str:
    """`image` in the assembler's syntax: a header (`title`, the I/O map under
    `io_labels`), the init stream, then one instruction a line, followed by
    `; comment(address, word)` at `column` where that is not empty.  The text re-assembles
    to the same words (the disassembler and the compiler's listing both print this)."""
    program = []
    for address, word in enumerate(image.pm):
        try:
            program.append(decode(word))
        except EncodingError as e:
            raise EncodingError(f"PM word at address {address}: {e.message}") from None
    targets = sorted({ins.target for ins in program
                      if isinstance(ins, Type2) and ins.seq in TARGETED
                      and ins.target < len(program)})
    label_of = {t: f"L{t}" for t in targets}
    out = [f"; apacc {title}: {len(program)} words, {len(image.init)} init words"]
    for label, names in zip(io_labels, (image.inputs, image.outputs), strict=True):
        if names:
            out.append(f"; {label}: " + ", ".join(names))
    streamed = streamed_constants(image)
    if streamed:  # docs/container.md, "streamed"
        out.append("; streamed constants (IB word position: value): " + ", ".join(
            f"{p}: {float(values(w)):.9g}" for p, w in streamed))
    out.extend(_init_lines(image.init))
    for address, (ins, word) in enumerate(zip(program, image.pm, strict=True)):
        if address in label_of:
            out.append(f"{label_of[address]}:")
        text = _INDENT + format_instruction(ins, label_of)
        note = comment(address, word) if comment else ""
        if note:
            text = f"{text:<{column}} ; {note}"
        out.append(text)
    return "\n".join(out) + "\n"


def _init_lines(init: tuple[int, ...]) -> list[str]:
    """Init words as `.data`/`.word` lines: runs of one directive, at most 8 values a line."""
    lines: list[str] = []
    current = ""
    values: list[str] = []
    for word in init:
        directive, text = format_init_word(word)
        if directive != current or len(values) == _INIT_PER_LINE:
            if values:
                lines.append(f"{_INDENT}{current} {', '.join(values)}")
            current, values = directive, []
        values.append(text)
    if values:
        lines.append(f"{_INDENT}{current} {', '.join(values)}")
    return lines
