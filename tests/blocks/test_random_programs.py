"""Hypothesis-drawn small block programs: each compiles, its schedule verifies, and on the
simulator it gives exactly the block evaluator's OB words over several set points and
ticks (state threaded through both blocks, holds, copies, direct writes, on-chip sin/cos
of tick inputs)."""

from __future__ import annotations

from blockkit import assert_bit_identical, compile_blocks_text
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from apacc.errors import ArithmeticOverflow, MachineFault

CONSTANTS = ("0.5", "-1.25", "0.75", "2", "-0.375")


def expressions(names: list[str], extra: tuple[str, ...] = ()):
    leaves = st.sampled_from(names + list(CONSTANTS) + list(extra))
    return st.recursive(
        leaves,
        lambda inner: st.tuples(inner, st.sampled_from(["+", "-", "*"]), inner)
        .map(lambda t: f"({t[0]} {t[1]} {t[2]})"),
        max_leaves=5)


@st.composite
def programs(draw):
    states = [f"s{i}" for i in range(draw(st.integers(1, 3)))]
    lines = [f"state {s} = {draw(st.sampled_from(CONSTANTS))}" for s in states]
    sp_inputs = [f"a{i}" for i in range(draw(st.integers(1, 2)))]
    lines += ["every setpoint:", f"    input {', '.join(sp_inputs)}"]
    seen = states + sp_inputs
    local = draw(st.booleans())
    if local:
        lines.append(f"    k = {draw(expressions(seen))}")
        seen = seen + ["k"]
    if draw(st.booleans()):
        lines += ["    output o", f"    o = {draw(expressions(seen))}"]
    for s in draw(st.lists(st.sampled_from(states), unique=True)):
        lines.append(f"    {s} := {draw(expressions(seen))}")
    ticks = draw(st.integers(1, 3))
    tick_inputs = [f"e{i}" for i in range(draw(st.integers(1, 2)))]
    lines += [f"    repeat {ticks}:", f"        input {', '.join(tick_inputs)}",
              "        output t, u", f"        u = {tick_inputs[0]}*0.5  # reads IB every tick"]
    names = seen + tick_inputs
    chip = (f"chip_cos({tick_inputs[-1]})", f"chip_sin({tick_inputs[0]})")
    lines.append(f"        t = {draw(expressions(names, chip))} + {tick_inputs[0]}")
    for s in draw(st.lists(st.sampled_from(states), unique=True)):
        lines.append(f"        {s} := {draw(expressions(names))}")
    return "\n".join(lines) + "\n"


@settings(max_examples=25, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(programs(), st.integers(0, 2**16))
def test_random_block_programs_run_bit_identically(text, seed):
    compiled = compile_blocks_text(text)
    try:
        assert_bit_identical(compiled, setpoints=3, seed=seed)
    except (ArithmeticOverflow, MachineFault) as e:
        assume("overflow" not in str(e).lower())
        raise
