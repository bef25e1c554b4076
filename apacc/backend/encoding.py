"""Encode and decode the APAC's 50-bit program words (docs/isa.md, "Word formats").

Two instruction types, told apart by bits 49..48 (AU enable, MU enable); 00 is type 2.

Type 1 (AU and/or MU issue):   49 AUE | 48 MUE | 47-40 SA1 | 39-32 SA2 | 31-24 DA
                                        | 23-16 SM1 | 15-8 SM2 | 7-0 DM
Type 2 (transfers, sequencing): 47 IBV | 46-39 IB | 38 OBV | 37-30 OB | 29-27 SEQ | 26 INV
                                        | 25-23 CC | 22-13 NA | 12-0 zero
                                (load LC: bits 22-7 hold the count, 6-0 zero)

Every bit a format leaves unused must be zero; `decode` rejects anything else, so
`encode(decode(w)) == w` for every word `decode` accepts.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

from apacc.errors import EncodingError
from apacc.machine import APAC

WORD_BITS = APAC.pm_word_bits
WORD_MASK = (1 << WORD_BITS) - 1
REG_BITS = 8
NA_BITS = APAC.pc_bits
COUNT_BITS = APAC.lc_bits

AUE_BIT = 49
MUE_BIT = 48
# (lsb, width) of every field.
SA1, SA2, DA = (40, REG_BITS), (32, REG_BITS), (24, REG_BITS)
SM1, SM2, DM = (16, REG_BITS), (8, REG_BITS), (0, REG_BITS)
IBV, IB, OBV, OB = (47, 1), (39, REG_BITS), (38, 1), (30, REG_BITS)
SEQ, INV, CC, NA = (27, 3), (26, 1), (23, 3), (13, NA_BITS)
COUNT = (7, COUNT_BITS)


class Seq(IntEnum):
    """Type-2 sequencing action (SEQ field)."""

    NEXT = 0
    JUMP = 1
    CALL = 2
    RETURN = 3
    LOOP = 4
    LOAD_LC = 5
    HALT = 6


SEQ_INVALID = 7


class Cond(IntEnum):
    """Type-2 branch condition (CC field); INV=1 inverts it."""

    ALWAYS = 0
    IB_FULL = 1
    OB_FULL = 2
    ADD_POS = 3
    ADD_NEG = 4
    ADD_ZERO = 5
    IB_EMPTY = 6
    OB_EMPTY = 7


COND_NAMES = {c: c.name.lower() for c in Cond}


@dataclass(frozen=True)
class AluOp:
    """One unit's part of a type-1 word: RF[src1] (+ or *) RF[src2] -> RF[dest]."""

    src1: int
    src2: int
    dest: int


@dataclass(frozen=True)
class Type1:
    """AU and/or MU issue. At least one of `au`, `mu` is present."""

    au: AluOp | None = None
    mu: AluOp | None = None


@dataclass(frozen=True)
class Type2:
    """Transfers and sequencing.

    ib     -- register that receives the IB head, or None
    ob     -- register sent to the OB tail, or None
    seq    -- what the sequencer does
    cond   -- condition for JUMP, CALL, RETURN, HALT (ALWAYS otherwise)
    invert -- INV bit
    target -- NA: branch target for JUMP, CALL, LOOP (0 otherwise)
    count  -- loop count for LOAD_LC (0 otherwise)
    """

    ib: int | None = None
    ob: int | None = None
    seq: Seq = Seq.NEXT
    cond: Cond = Cond.ALWAYS
    invert: bool = False
    target: int = 0
    count: int = 0


Instruction = Type1 | Type2

CONDITIONAL = frozenset({Seq.JUMP, Seq.CALL, Seq.RETURN, Seq.HALT})
TARGETED = frozenset({Seq.JUMP, Seq.CALL, Seq.LOOP})


def _put(word: int, field: tuple[int, int], value: int, what: str) -> int:
    lsb, width = field
    if not 0 <= value < (1 << width):
        raise EncodingError(f"{what} {value} does not fit in {width} bits")
    return word | (value << lsb)


def _get(word: int, field: tuple[int, int]) -> int:
    lsb, width = field
    return (word >> lsb) & ((1 << width) - 1)


def encode_type1(ins: Type1) -> int:
    """The 50-bit word for a type-1 instruction (docs/isa.md, "Type 1")."""
    if ins.au is None and ins.mu is None:
        raise EncodingError("a type-1 word needs an AU or an MU operation")
    word = 0
    for op, enable, fields, unit in (
        (ins.au, AUE_BIT, (SA1, SA2, DA), "AU"),
        (ins.mu, MUE_BIT, (SM1, SM2, DM), "MU"),
    ):
        if op is None:
            continue
        word |= 1 << enable
        values = (op.src1, op.src2, op.dest)
        for field, value, name in zip(fields, values, ("src1", "src2", "dest"), strict=True):
            word = _put(word, field, value, f"{unit} {name} register")
    return word


def encode_type2(ins: Type2) -> int:
    """The 50-bit word for a type-2 instruction (docs/isa.md, "Type 2")."""
    word = 0
    if ins.ib is not None:
        word = _put(word, IBV, 1, "IBV")
        word = _put(word, IB, ins.ib, "IB register")
    if ins.ob is not None:
        word = _put(word, OBV, 1, "OBV")
        word = _put(word, OB, ins.ob, "OB register")
    seq = Seq(ins.seq)
    word = _put(word, SEQ, int(seq), "SEQ")
    if seq not in CONDITIONAL and (ins.cond != Cond.ALWAYS or ins.invert):
        raise EncodingError(f"{seq.name.lower()} takes no condition")
    word = _put(word, CC, int(ins.cond), "CC")
    word = _put(word, INV, int(bool(ins.invert)), "INV")
    if seq in TARGETED:
        word = _put(word, NA, ins.target, "branch target")
    elif ins.target:
        raise EncodingError(f"{seq.name.lower()} takes no target")
    if seq == Seq.LOAD_LC:
        word = _put(word, COUNT, ins.count, "loop count")
    elif ins.count:
        raise EncodingError(f"{seq.name.lower()} takes no loop count")
    return word


def encode(ins: Instruction) -> int:
    """The 50-bit word for either instruction type."""
    return encode_type1(ins) if isinstance(ins, Type1) else encode_type2(ins)


def decode_type1(word: int) -> Type1:
    au = mu = None
    if (word >> AUE_BIT) & 1:
        au = AluOp(_get(word, SA1), _get(word, SA2), _get(word, DA))
    elif word & _mask(SA1, SA2, DA):
        raise EncodingError(f"word {word:013x}: AU fields set while the AU is disabled")
    if (word >> MUE_BIT) & 1:
        mu = AluOp(_get(word, SM1), _get(word, SM2), _get(word, DM))
    elif word & _mask(SM1, SM2, DM):
        raise EncodingError(f"word {word:013x}: MU fields set while the MU is disabled")
    return Type1(au, mu)


def decode_type2(word: int) -> Type2:
    def reject(why: str) -> EncodingError:
        return EncodingError(f"word {word:013x}: {why}")

    if word & ((1 << 13) - 1) & ~_mask(COUNT):
        raise reject("reserved bits 6-0 are not zero")
    seq_value = _get(word, SEQ)
    if seq_value == SEQ_INVALID:
        raise reject("SEQ 7 is not an instruction")
    seq = Seq(seq_value)
    ib = _get(word, IB) if _get(word, IBV) else None
    if ib is None and _get(word, IB):
        raise reject("IB field set while IBV is 0")
    ob = _get(word, OB) if _get(word, OBV) else None
    if ob is None and _get(word, OB):
        raise reject("OB field set while OBV is 0")
    cond, invert = Cond(_get(word, CC)), bool(_get(word, INV))
    if seq not in CONDITIONAL and (cond != Cond.ALWAYS or invert):
        raise reject(f"{seq.name.lower()} with a condition")
    count = target = 0
    if seq == Seq.LOAD_LC:
        count = _get(word, COUNT)
    else:
        if word & ((1 << 13) - 1):
            raise reject("reserved bits 12-0 are not zero")
        target = _get(word, NA)
        if seq not in TARGETED and target:
            raise reject(f"{seq.name.lower()} with a branch target")
    return Type2(ib, ob, seq, cond, invert, target, count)


def decode(word: int) -> Instruction:
    """The instruction a 50-bit word holds; `EncodingError` for a word no APAC accepts."""
    if not 0 <= word <= WORD_MASK:
        raise EncodingError(f"word {word:#x} is wider than {WORD_BITS} bits")
    if (word >> MUE_BIT) & 0b11:
        return decode_type1(word)
    return decode_type2(word)


def _mask(*fields: tuple[int, int]) -> int:
    m = 0
    for lsb, width in fields:
        m |= ((1 << width) - 1) << lsb
    return m
