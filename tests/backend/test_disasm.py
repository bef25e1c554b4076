"""The disassembler (apacc/backend/disasm.py) and the round trip
asm -> bin -> disasm -> asm, which must give identical words and init stream."""

import dataclasses
import re
import textwrap
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from apacc.backend.asm import assemble
from apacc.backend.container import pack, unpack
from apacc.backend.disasm import disassemble, format_init_word, format_instruction
from apacc.backend.encoding import AluOp, Cond, Seq, Type1, Type2, encode
from apacc.backend.image import Image
from apacc.errors import EncodingError

from .strategies import init_words, instructions

EXAMPLES_DIR = Path(__file__).resolve().parents[2] / "examples"
EXAMPLES = sorted(EXAMPLES_DIR.glob("*.s"))

EVERY_FORM = textwrap.dedent("""\
    ; every form of the syntax once
    .data 1.5, -2.0, 0.1, 3.4028235e38, 1e-38
    .word 0x80000000, 0x7fc00000, 0x00000001
    start:  r1 = ib
            r2 = ib | ob = r1
            r3 = r1 + r2 | r4 = r1 * r2
            r5 = r3 + r3
            r6 = r4 * r4
            ob = r5 | goto start if add_pos
            call sub if !ib_empty
            lc = 0x1c
    body:   r7 = r6 * r5
            loop body
            goto 1000 if !always
            halt if ob_full
            halt
            nop
    sub:    ret if add_zero
            ret
            call sub
            goto start if add_neg
            goto start if ib_full
            goto start if ob_empty
""")
PROGRAMS = {"every_form": EVERY_FORM, **{p.name: p.read_text() for p in EXAMPLES}}


def words_only(image: Image) -> bytes:
    return pack(dataclasses.replace(image, metadata={}))


@pytest.mark.parametrize("ins, text", [
    (Type1(au=AluOp(1, 2, 3)), "r3 = r1 + r2"),
    (Type1(mu=AluOp(4, 5, 6)), "r6 = r4 * r5"),
    (Type1(AluOp(1, 2, 3), AluOp(4, 5, 6)), "r3 = r1 + r2 | r6 = r4 * r5"),
    (Type2(), "nop"),
    (Type2(ib=7, ob=8), "r7 = ib | ob = r8"),
    (Type2(ib=7, ob=8, seq=Seq.JUMP, target=5), "r7 = ib | ob = r8 | goto L5"),
    (Type2(seq=Seq.JUMP, target=900), "goto 900"),
    (Type2(seq=Seq.CALL, cond=Cond.IB_FULL, invert=True, target=5), "call L5 if !ib_full"),
    (Type2(seq=Seq.RETURN, cond=Cond.ADD_ZERO), "ret if add_zero"),
    (Type2(seq=Seq.HALT), "halt"),
    (Type2(seq=Seq.HALT, invert=True), "halt if !always"),
    (Type2(seq=Seq.LOOP, target=5), "loop L5"),
    (Type2(ob=3, seq=Seq.LOAD_LC, count=65535), "ob = r3 | lc = 65535"),
])
def test_format_instruction(ins, text):
    assert format_instruction(ins, {5: "L5"}) == text


def test_disassembly_of_dot3():
    text = disassemble(assemble((EXAMPLES_DIR / "dot3.s").read_text()))
    lines = text.splitlines()
    assert lines[0] == "; apacc disassembly: 21 words, 0 init words"
    assert lines[1:5] == ["L0:", "    r1 = ib", "    r4 = ib", "    r10 = r1 * r4"]
    assert "    r13 = r10 + r11 | r12 = r3 * r6" in lines
    assert lines[-1] == "    ob = r14 | goto L0"


def test_io_map_is_printed_as_comments():
    image = Image(pm=(0,), inputs=("q[1]", "q[2]"), outputs=("tau[1]",))
    text = disassemble(image)
    assert "; inputs: q[1], q[2]\n; outputs: tau[1]\n" in text
    assert assemble(text).pm == (0,)


def test_hex_listing_shows_address_and_word():
    image = assemble(EVERY_FORM)
    text = disassemble(image, hex_words=True)
    found = re.findall(r"; +(\d+): ([0-9a-f]{13})$", text, flags=re.M)
    assert [(int(a), int(w, 16)) for a, w in found] == list(enumerate(image.pm))
    assert words_only(assemble(text)) == words_only(image)


@pytest.mark.parametrize("name", list(PROGRAMS))
def test_asm_bin_disasm_asm_identical(name):
    first = assemble(PROGRAMS[name], name)
    loaded = unpack(pack(first))
    text = disassemble(loaded)
    second = assemble(text, "disasm.s")
    assert words_only(second) == words_only(first)
    assert disassemble(second) == text  # canonical form is a fixed point
    assert words_only(assemble(disassemble(loaded, hex_words=True))) == words_only(first)


def test_every_form_program_round_trips_its_init_stream():
    image = assemble(EVERY_FORM)
    assert len(image.init) == 8
    assert assemble(disassemble(image)).init == image.init


@settings(max_examples=150, deadline=None)
@given(st.lists(instructions(), min_size=1, max_size=40), init_words)
def test_random_programs_round_trip(program, init):
    image = Image(pm=tuple(encode(ins) for ins in program), init=tuple(init))
    text = disassemble(unpack(pack(image)))
    again = assemble(text)
    assert again.pm == image.pm and again.init == image.init
    assert words_only(again) == words_only(image)


@settings(max_examples=300, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_every_init_word_re_assembles(word):
    directive, text = format_init_word(word)
    assert assemble(f"{directive} {text}\n").init == (word,)


@settings(max_examples=300, deadline=None)
@given(st.floats(width=32, allow_nan=False, allow_infinity=False))
def test_finite_floats_print_as_data(value):
    image = assemble(f".data {value!r}\n")
    directive, text = format_init_word(image.init[0])
    assert directive == ".data"
    assert assemble(f".data {text}\n").init == image.init


def test_undecodable_word_names_its_address():
    with pytest.raises(EncodingError, match="PM word at address 1: word 0000038000000: SEQ 7"):
        disassemble(Image(pm=(0, 7 << 27)))
