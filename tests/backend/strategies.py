"""Hypothesis strategies for valid APAC instructions and images (docs/isa.md, "Word formats")."""

from __future__ import annotations

from hypothesis import strategies as st

from apacc.backend.encoding import CONDITIONAL, TARGETED, AluOp, Cond, Seq, Type1, Type2
from apacc.machine import APAC

registers = st.integers(0, APAC.registers - 1)
addresses = st.integers(0, APAC.pm_words - 1)
alu_ops = st.builds(AluOp, registers, registers, registers)


@st.composite
def type1(draw) -> Type1:
    au = draw(st.none() | alu_ops)
    mu = draw(alu_ops) if au is None else draw(st.none() | alu_ops)
    return Type1(au, mu)


@st.composite
def type2(draw, max_target: int = APAC.pm_words - 1) -> Type2:
    seq = draw(st.sampled_from(list(Seq)))
    cond, invert = Cond.ALWAYS, False
    if seq in CONDITIONAL:
        cond, invert = draw(st.sampled_from(list(Cond))), draw(st.booleans())
    target = draw(st.integers(0, max_target)) if seq in TARGETED else 0
    count = draw(st.integers(0, APAC.lc_max)) if seq == Seq.LOAD_LC else 0
    return Type2(draw(st.none() | registers), draw(st.none() | registers), seq, cond, invert,
                 target, count)


def instructions(max_target: int = APAC.pm_words - 1):
    return type1() | type2(max_target)


init_words = st.lists(st.integers(0, 2**32 - 1), max_size=20)
