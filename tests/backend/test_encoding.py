"""Encode/decode of both word types (apacc/backend/encoding.py; docs/isa.md, "Word formats")."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from apacc.backend import encoding as enc
from apacc.backend.encoding import AluOp, Cond, Seq, Type1, Type2, decode, encode
from apacc.errors import EncodingError
from apacc.machine import APAC

from .strategies import instructions

TYPE1_FIELDS = {"SA1": 40, "SA2": 32, "DA": 24, "SM1": 16, "SM2": 8, "DM": 0}


@pytest.mark.parametrize("field", list(TYPE1_FIELDS))
def test_type1_register_field_whole_range(field):
    lsb = TYPE1_FIELDS[field]
    for value in range(APAC.registers):
        regs = {f: 0 for f in TYPE1_FIELDS} | {field: value}
        ins = Type1(AluOp(regs["SA1"], regs["SA2"], regs["DA"]),
                    AluOp(regs["SM1"], regs["SM2"], regs["DM"]))
        word = encode(ins)
        assert word == (0b11 << 48) | (value << lsb)
        assert decode(word) == ins


def test_type1_enable_bits():
    op = AluOp(1, 2, 3)
    assert encode(Type1(au=op)) >> 48 == 0b10
    assert encode(Type1(mu=op)) >> 48 == 0b01
    assert decode(encode(Type1(mu=op))) == Type1(mu=op)


@pytest.mark.parametrize("which", ["ib", "ob"])
def test_type2_transfer_fields_whole_range(which):
    valid_bit, lsb = (47, 39) if which == "ib" else (38, 30)
    for reg in range(APAC.registers):
        ins = Type2(**{which: reg})
        word = encode(ins)
        assert word == (1 << valid_bit) | (reg << lsb)
        assert decode(word) == ins


@pytest.mark.parametrize("seq", [Seq.JUMP, Seq.CALL, Seq.LOOP])
def test_type2_target_whole_range(seq):
    for target in range(APAC.pm_words):
        ins = Type2(seq=seq, target=target)
        word = encode(ins)
        assert word == (int(seq) << 27) | (target << 13)
        assert decode(word) == ins


def test_load_lc_count_whole_range():
    for count in range(APAC.lc_max + 1):
        word = encode(Type2(seq=Seq.LOAD_LC, count=count))
        assert word == (5 << 27) | (count << 7)
        assert decode(word).count == count


@pytest.mark.parametrize("seq", [Seq.JUMP, Seq.CALL, Seq.RETURN, Seq.HALT])
def test_every_condition_and_inversion(seq):
    for cond in Cond:
        for invert in (False, True):
            ins = Type2(seq=seq, cond=cond, invert=invert, target=7 if seq in enc.TARGETED else 0)
            word = encode(ins)
            assert (word >> 23) & 7 == cond and (word >> 26) & 1 == invert
            assert decode(word) == ins


@settings(max_examples=400, deadline=None)
@given(instructions())
def test_round_trip_any_instruction(ins):
    word = encode(ins)
    assert 0 <= word < 1 << 50
    assert decode(word) == ins


FIELD_MASKS = [((1 << width) - 1) << lsb for lsb, width in (
    enc.SA1, enc.SA2, enc.DA, enc.SM1, enc.SM2, enc.DM, enc.IBV, enc.IB, enc.OBV, enc.OB,
    enc.SEQ, enc.INV, enc.CC, enc.NA, enc.COUNT, (0, 7), (48, 2))]


@settings(max_examples=600, deadline=None)
@given(st.integers(0, 2**50 - 1), st.sets(st.sampled_from(FIELD_MASKS)))
def test_every_accepted_word_re_encodes(word, fields):
    """Random words with random fields cleared: every word decode accepts re-encodes to
    itself, and every word it refuses raises EncodingError (nothing else)."""
    for mask in fields:
        word &= ~mask
    try:
        ins = decode(word)
    except EncodingError:
        return
    assert encode(ins) == word


@pytest.mark.parametrize("ins, message", [
    (Type1(), "needs an AU or an MU operation"),
    (Type1(au=AluOp(256, 0, 0)), "AU src1 register 256 does not fit in 8 bits"),
    (Type1(mu=AluOp(0, 0, -1)), "MU dest register -1 does not fit in 8 bits"),
    (Type2(ib=256), "IB register 256 does not fit in 8 bits"),
    (Type2(seq=Seq.JUMP, target=1024), "branch target 1024 does not fit in 10 bits"),
    (Type2(seq=Seq.LOAD_LC, count=65536), "loop count 65536 does not fit in 16 bits"),
    (Type2(seq=Seq.LOOP, cond=Cond.ADD_POS), "loop takes no condition"),
    (Type2(seq=Seq.LOAD_LC, invert=True), "load_lc takes no condition"),
    (Type2(seq=Seq.RETURN, target=3), "return takes no target"),
    (Type2(seq=Seq.JUMP, count=3), "jump takes no loop count"),
])
def test_encode_rejects(ins, message):
    with pytest.raises(EncodingError, match=message):
        encode(ins)


@pytest.mark.parametrize("word, message", [
    (1 << 50, "wider than 50 bits"),
    (-1, "wider than 50 bits"),
    (7 << 27, "SEQ 7 is not an instruction"),
    (5 << 39, "IB field set while IBV is 0"),
    (5 << 30, "OB field set while OBV is 0"),
    ((4 << 27) | (3 << 23), "loop with a condition"),
    ((4 << 27) | (1 << 26), "loop with a condition"),
    ((3 << 27) | (9 << 13), "return with a branch target"),
    ((1 << 48) | (1 << 40), "AU fields set while the AU is disabled"),
    ((1 << 49) | (1 << 3), "MU fields set while the MU is disabled"),
])
def test_decode_rejects(word, message):
    with pytest.raises(EncodingError, match=message):
        decode(word)


@pytest.mark.parametrize("bit", range(13))
def test_decode_rejects_reserved_bits(bit):
    with pytest.raises(EncodingError, match="reserved bits"):
        decode((1 << 27) | (1 << bit))
    if bit < 7:
        with pytest.raises(EncodingError, match="reserved bits 6-0"):
            decode((5 << 27) | (1 << bit))
