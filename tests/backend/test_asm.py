"""The assembler (apacc/backend/asm.py; docs/isa.md, "Assembly syntax"): what it accepts,
and every rejection with its golden diagnostic (file:line:col, message, caret, hint)."""

import textwrap

import pytest

from apacc.arith import words
from apacc.backend.asm import assemble
from apacc.backend.encoding import AluOp, Cond, Seq, Type1, Type2, decode, encode
from apacc.errors import SourceError
from apacc.machine import Machine


def program(text: str) -> list:
    return [decode(w) for w in assemble(text).pm]


def diagnostics(text: str) -> str:
    with pytest.raises(SourceError) as info:
        assemble(text, "t.s")
    return info.value.message


def test_type1_forms_in_either_order():
    add, mul = AluOp(1, 2, 3), AluOp(4, 5, 6)
    assert program("r3 = r1 + r2\nr6 = r4 * r5\nr3 = r1 + r2 | r6 = r4 * r5\n"
                   "r6=r4*r5|r3=r1+r2\n") == [
        Type1(au=add), Type1(mu=mul), Type1(add, mul), Type1(add, mul)]


def test_type2_forms():
    text = """
        start: r7 = ib
               ob = r8
               r7 = ib | ob = r8 | goto start
               goto 0x10 if !add_zero
               call sub if ib_full
               ret if !ob_empty
               halt if add_neg
               lc = 28
               loop start
               nop
        sub:   ret
    """
    assert program(textwrap.dedent(text)) == [
        Type2(ib=7), Type2(ob=8), Type2(ib=7, ob=8, seq=Seq.JUMP, target=0),
        Type2(seq=Seq.JUMP, cond=Cond.ADD_ZERO, invert=True, target=16),
        Type2(seq=Seq.CALL, cond=Cond.IB_FULL, target=10),
        Type2(seq=Seq.RETURN, cond=Cond.OB_EMPTY, invert=True),
        Type2(seq=Seq.HALT, cond=Cond.ADD_NEG),
        Type2(seq=Seq.LOAD_LC, count=28),
        Type2(seq=Seq.LOOP, target=0),
        Type2(), Type2(seq=Seq.RETURN)]


def test_every_condition_name():
    names = "always ib_full ob_full add_pos add_neg add_zero ib_empty ob_empty".split()
    got = program("".join(f"goto 0 if {n}\n" for n in names))
    assert [ins.cond for ins in got] == list(Cond)


def test_labels_comments_and_blank_lines():
    text = "# header\n\na: b:  ; two labels\n  r1 = ib  # comment\nc: goto b ; same line\n" \
           "goto c\nend:\ngoto end\n"
    pm = program(text)
    assert pm == [Type2(ib=1), Type2(seq=Seq.JUMP, target=0), Type2(seq=Seq.JUMP, target=1),
                  Type2(seq=Seq.JUMP, target=3)]


def test_labels_are_case_sensitive():
    assert program("Top: nop\ntop: nop\ngoto Top\ngoto top\n")[2:] == [
        Type2(seq=Seq.JUMP, target=0), Type2(seq=Seq.JUMP, target=1)]


def test_data_and_word_fill_the_init_stream_in_order():
    image = assemble(".data 1.5, -2.0\nnop\n.word 0x7f800000, 12\n.data 0.1, 1e-45, -0.0\n")
    assert image.init == (0x3FC00000, 0xC0000000, 0x7F800000, 12,
                          int(words(0.1)[0]), 0, 0)
    assert image.pm == (0,)


def test_metadata_and_empty_io_map():
    image = assemble("nop\nr1 = r1 + r1\n.data 2\n")
    assert image.inputs == image.outputs == ()
    assert image.metadata["producer"] == "apacc asm"
    assert image.metadata["stats"] == {"words": 2, "type1": 1, "type2": 1, "init_words": 1}
    assert len(image.metadata["source_sha256"]) == 64


def test_hex_and_largest_fields():
    image = assemble("r255 = r255 * r255\nlc = 0xffff\ngoto 1023\n")
    assert image.pm == (encode(Type1(mu=AluOp(255, 255, 255))),
                        encode(Type2(seq=Seq.LOAD_LC, count=65535)),
                        encode(Type2(seq=Seq.JUMP, target=1023)))


def test_a_smaller_machine_limits_registers_and_program():
    small = Machine(registers=16, pm_words=4)
    assert assemble("r15 = r0 + r1\n", machine=small).pm
    with pytest.raises(SourceError, match="unknown register r16"):
        assemble("r16 = r0 + r1\n", machine=small)
    with pytest.raises(SourceError, match="program has 5 words; the PM holds 4"):
        assemble("nop\n" * 5, machine=small)


GOLDEN = {
    "mixed type-1 and type-2": ("r3 = r1 + r2 | r7 = ib\n", """\
t.s:1:16: error: type-1 part 'r3 = r1 + r2' and type-2 part 'r7 = ib' on one line
    r3 = r1 + r2 | r7 = ib
                   ^^^^^^^
    hint: a word either issues AU/MU operations (type 1) or moves data and branches (type 2); \
put them on separate lines"""),
    "two adds": ("r3 = r1 + r2 | r4 = r1 + r2\n", """\
t.s:1:16: error: two adds on one line
    r3 = r1 + r2 | r4 = r1 + r2
                   ^^^^^^^^^^^^
    hint: the AU issues one add per word"""),
    "two muls": ("r3 = r1 * r2 | r4 = r1 * r2\n", """\
t.s:1:16: error: two multiplies on one line
    r3 = r1 * r2 | r4 = r1 * r2
                   ^^^^^^^^^^^^
    hint: the MU issues one multiply per word"""),
    "two IB reads": ("r1 = ib | r2 = ib\n", """\
t.s:1:11: error: two IB reads on one line
    r1 = ib | r2 = ib
              ^^^^^^^
    hint: a word moves one IB word into the RF"""),
    "two branches": ("goto 0 | call 1\n", """\
t.s:1:10: error: two sequencing parts on one line
    goto 0 | call 1
             ^^^^^^
    hint: a word does one of goto, call, ret, halt, loop, lc ="""),
    "undefined label": ("top: nop\n    goto tpo\n", """\
t.s:2:10: error: undefined label 'tpo'
        goto tpo
             ^^^
    hint: did you mean 'top'?"""),
    "undefined label, wrong case": ("Top: nop\ngoto top\n", """\
t.s:2:6: error: undefined label 'top'
    goto top
         ^^^
    hint: did you mean 'Top'?"""),
    "duplicate label": ("a: nop\na: nop\n", """\
t.s:2:1: error: duplicate label 'a'
    a: nop
    ^
    hint: first defined on line 1"""),
    "register r256": ("r1 = r256 * r2\n", """\
t.s:1:6: error: unknown register r256
    r1 = r256 * r2
         ^^^^
    hint: registers are r0..r255"""),
    "bad condition": ("ret if add_postive\n", """\
t.s:1:8: error: unknown condition 'add_postive'
    ret if add_postive
           ^^^^^^^^^^^
    hint: did you mean 'add_pos'? conditions: always ib_full ob_full add_pos add_neg add_zero \
ib_empty ob_empty"""),
    "lc count out of range": ("lc = 70000\n", """\
t.s:1:6: error: loop count 70000 out of range
    lc = 70000
         ^^^^^
    hint: the LC holds 0..65535"""),
    "branch target out of range": ("goto 1024\n", """\
t.s:1:6: error: branch target 1024 out of range
    goto 1024
         ^^^^
    hint: addresses are 0..1023"""),
    "program over the PM": ("nop\n" * 1100, """\
t.s:1025:1: error: program has 1100 words; the PM holds 1024
    nop
    ^
    hint: this line would be at address 1024"""),
    "bad .data number": (".data 1.5, 2..0\n", """\
t.s:1:12: error: bad .data number '2..0'
    .data 1.5, 2..0
               ^^^^
    hint: write a decimal number such as -2.5 or 1e-3"""),
    "non-finite .data": (".data 1e39\n", """\
t.s:1:7: error: non-finite .data value '1e39'
    .data 1e39
          ^^^^
    hint: the APAC has no infinities or NaNs; float32 values stay below 3.4028235e+38"""),
    "subtract": ("r3 = r1 - r2\n", """\
t.s:1:9: error: there is no subtract
    r3 = r1 - r2
            ^
    hint: the AU only adds: negate an operand with a multiply by a register holding -1"""),
    "condition on loop": ("x: loop x if add_pos\n", """\
t.s:1:11: error: loop takes no condition
    x: loop x if add_pos
              ^^
    hint: only goto, call, ret and halt are conditional"""),
    "nop combined": ("nop | r1 = ib\n", """\
t.s:1:1: error: nop cannot be combined with other parts
    nop | r1 = ib
    ^^^
    hint: leave the nop out"""),
    "empty part": ("r1 = ib |\n", """\
t.s:1:9: error: empty part
    r1 = ib |
            ^
    hint: remove the extra '|'"""),
    "label on .data": ("x: .data 1.0\n", """\
t.s:1:1: error: a label names a program address, not init-stream data
    x: .data 1.0
    ^
    hint: put the label on the next instruction's line"""),
    "unknown instruction": ("jmp top\n", """\
t.s:1:1: error: cannot parse 'jmp top'
    jmp top
    ^^^
    hint: a part is one of: rD = rA + rB, rD = rA * rB, rX = ib, ob = rY, goto L, call L, ret, \
halt, loop L, lc = N, nop"""),
}


@pytest.mark.parametrize("name", list(GOLDEN))
def test_golden_diagnostic(name):
    text, expected = GOLDEN[name]
    assert diagnostics(text) == expected


@pytest.mark.parametrize("text, message", [
    ("r1 = r2 + rx\n", "1:11: error: expected a register, found 'rx'"),
    ("r1 = r2 +\n", "1:9: error: expected a register"),
    ("r1 = r2\n", "1:6: error: expected '+' or '*' after 'r2'"),
    ("r1 r2\n", "1:4: error: expected '=' after 'r1'"),
    ("r1 = ob\n", "1:6: error: cannot read OB"),
    ("ib = r1\n", "1:1: error: cannot write to IB"),
    ("ob = r300\n", "1:6: error: unknown register r300"),
    ("r01 = ib\n", "1:1: error: unknown register r01"),
    ("goto\n", "1:1: error: expected a label or an address after 'goto'"),
    ("goto 0 if\n", "1:8: error: expected a condition after 'if'"),
    ("goto 0 if ! \n", "1:11: error: expected a condition after 'if'"),
    ("halt now\n", "1:6: error: unexpected 'now'"),
    ("lc 5\n", "1:4: error: expected '=' after 'lc'"),
    ("lc = five\n", "1:6: error: expected a loop count, found 'five'"),
    ("lc = 5 if always\n", "1:8: error: lc takes no condition"),
    ("r1 = r2 + r3 @\n", "1:14: error: unexpected character '@'"),
    ("r1 = r2 / r3\n", "1:9: error: unexpected character '/'"),
    ("r1 = r2 + r3 | ob = r1\n", "1:16: error: type-1 part 'r1 = r2 + r3' and type-2"),
    ("ob = r1 | ob = r2\n", "1:11: error: two OB writes on one line"),
    ("r5: nop\n", "1:1: error: 'r5' cannot be a label"),
    (".data\n", "1:1: error: .data needs at least one value"),
    (".data 1.0,\n", "1:11: error: missing .data value"),
    (".data inf\n", "1:7: error: non-finite .data value 'inf'"),
    (".word 0x100000000\n", "1:7: error: .word value 0x100000000 does not fit in 32 bits"),
    (".word 1.5\n", "1:7: error: bad .word value '1.5'"),
    (".text\n", "1:1: error: unknown directive '.text'"),
    ("goto last\n" + "nop\n" * 1023 + "last:\n",
     "1:6: error: label 'last' is at address 1024, past the PM"),
])
def test_rejection_message(text, message):
    assert message in diagnostics(text)


def test_all_errors_of_a_file_in_line_order():
    text = "goto nowhere\nr1 = r2 + r999\nok: nop\nhalt if maybe\nok: nop\n.data x\n"
    rendered = diagnostics(text)
    heads = [line for line in rendered.splitlines() if ": error: " in line]
    assert heads == [
        "t.s:1:6: error: undefined label 'nowhere'",
        "t.s:2:11: error: unknown register r999",
        "t.s:4:9: error: unknown condition 'maybe'",
        "t.s:5:1: error: duplicate label 'ok'",
        "t.s:6:7: error: bad .data number 'x'",
    ]


def test_a_bad_line_keeps_its_address():
    """Labels after a broken line still point where the programmer meant."""
    rendered = diagnostics("r1 = bogus\nhere: nop\ngoto here\ngoto ther\n")
    assert "did you mean 'here'?" in rendered
    assert rendered.count("error:") == 2
