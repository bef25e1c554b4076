"""The engines agree bit for bit (docs/simulator.md, "Engines").

Hypothesis writes random programs as assembly text: a prologue that reads a few registers
from IB, a body of random type-1 and type-2 words over a small register set (so conflicts,
double writes and stale reads happen), and either a halt or a loop back to the body.  The
fast engine and the reference engine must give the same outcome (the same words, counters,
set-point boundaries and final registers, or the same fault message); batch mode the same
OB words as the default mode for every sample, or the same fault.
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from simhelpers import asm

from apacc import arith
from apacc.errors import ApaccError, MachineFault
from apacc.sim import simulate, simulate_batch

REGS = 8
reg = st.integers(0, REGS - 1).map(lambda r: f"r{r}")
au = st.tuples(reg, reg, reg).map(lambda t: f"{t[0]} = {t[1]} + {t[2]}")
mu = st.tuples(reg, reg, reg).map(lambda t: f"{t[0]} = {t[1]} * {t[2]}")
type1 = st.one_of(au, mu, st.tuples(au, mu).map(" | ".join))
ib = reg.map(lambda r: f"{r} = ib")
ob = reg.map(lambda r: f"ob = {r}")
type2 = st.one_of(ib, ob, st.just("nop"), st.tuples(ib, ob).map(" | ".join))
straight_word = st.one_of(type1, type1, type2)
CONDS = ["always", "ib_full", "ob_full", "add_pos", "add_neg", "add_zero", "ib_empty",
         "ob_empty"]


@st.composite
def programs(draw, branches: bool):
    """(assembly text, words read per set point)."""
    defined = draw(st.sampled_from([REGS, REGS, REGS, 2, 5]))  # some reads stay undefined
    lines = [f"        r{r} = ib" for r in range(defined)]
    lines.append("top:")
    body = draw(st.lists(straight_word, min_size=1, max_size=30))
    if branches:
        for _ in range(draw(st.integers(0, 3))):
            at = draw(st.integers(0, len(body)))
            cond = draw(st.sampled_from(CONDS))
            inv = draw(st.sampled_from(["", "!"]))
            label = f"skip{at}_{len(body)}"
            body.insert(at, f"goto {label} if {inv}{cond}")
            body.insert(min(len(body), at + 1 + draw(st.integers(0, 3))), f"{label}:")
    lines += [ln if ln.endswith(":") else "        " + ln for ln in body]
    reads = sum(1 for ln in body if "= ib" in ln)
    if reads and draw(st.booleans()):
        lines.append("        goto top")
    else:
        lines.append("        halt")
    return "\n".join(lines) + "\n", reads


@st.composite
def looping_programs(draw):
    """A program with an LC loop around its body, which calls a subroutine (which may call
    another), with forward branches on any condition (assembly text)."""
    text, _ = draw(programs(branches=True))
    lines = text.splitlines()[:-1]  # drop the final goto top / halt
    head = lines.index("top:")
    lines.insert(head, f"        lc = {draw(st.integers(1, 4))}")
    lines.append("        call sub")
    lines.append("        loop top")
    lines.append("        halt")
    lines.append("sub:")
    lines += ["        " + w for w in draw(st.lists(straight_word, max_size=8))]
    if draw(st.booleans()):
        lines.append("        call sub2")
    lines.append("        ret")
    lines.append("sub2:")
    lines += ["        " + w for w in draw(st.lists(straight_word, max_size=5))]
    lines.append("        ret" if draw(st.booleans()) else "        ret if !ib_empty")
    return "\n".join(lines) + "\n"


def outcome(image, **kw):
    try:
        r = simulate(image, **kw)
    except MachineFault as e:
        return ("fault", e.message)
    return ("ok", r.end, r.ob_words, r.counters, r.boundaries, r.registers, r.first_issue,
            r.last_issue)


def stream(seed: int, n: int) -> list[int]:
    rng = np.random.default_rng(seed)
    return arith.words(rng.uniform(-2.0, 2.0, n)).tolist()


SETTINGS = settings(max_examples=60, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


@SETTINGS
@given(program=programs(branches=True), seed=st.integers(0, 2**32 - 1),
       setpoints=st.integers(0, 4), refresh=st.booleans())
def test_fast_and_reference_engines_agree(program, seed, setpoints, refresh):
    text, reads = program
    image = asm(text)
    words = stream(seed, 8 + reads * setpoints)
    kw = dict(ib_words=words, refresh=refresh, max_cycles=2000)
    assert outcome(image, engine="fast", **kw) == outcome(image, engine="reference", **kw)


@SETTINGS
@given(text=looping_programs(), seed=st.integers(0, 2**32 - 1), refresh=st.booleans(),
       limit=st.integers(1, 400))
def test_engines_agree_on_loops_calls_and_any_cycle_limit(text, seed, refresh, limit):
    image = asm(text)
    kw = dict(ib_words=stream(seed, 40), refresh=refresh, max_cycles=limit)
    assert outcome(image, engine="fast", **kw) == outcome(image, engine="reference", **kw)


@SETTINGS
@given(program=programs(branches=False), seed=st.integers(0, 2**32 - 1),
       setpoints=st.integers(0, 4), batch=st.integers(1, 6))
def test_batch_and_default_mode_agree(program, seed, setpoints, batch):
    text, reads = program
    image = asm(text)
    rng = np.random.default_rng(seed)
    values = rng.uniform(-2.0, 2.0, (batch, 8 + reads * setpoints))
    words = arith.words(values.ravel()).reshape(values.shape)
    singles = [outcome(image, ib_words=row.tolist(), max_cycles=2000) for row in words]
    try:
        got = simulate_batch(image, words, max_cycles=2000)
    except MachineFault as e:
        faults = [(i, s[1]) for i, s in enumerate(singles) if s[0] == "fault"]
        assert any(e.message == f"sample {i}: {m}" for i, m in faults)
        return
    assert all(s[0] == "ok" for s in singles)
    for row, single in zip(got, singles, strict=True):
        assert row.tolist() == single[2]


def test_batch_matches_default_on_dot3_with_many_samples():
    image = asm(open("examples/dot3.s").read())
    rng = np.random.default_rng(3)
    words = arith.words(rng.uniform(-10, 10, 300 * 60)).reshape(300, 60)
    got = simulate_batch(image, words)
    for i in (0, 1, 137, 299):
        assert got[i].tolist() == simulate(image, ib_words=words[i].tolist()).ob_words
    np.testing.assert_array_equal(got[:, 0], arith.au_add(arith.au_add(
        arith.mu_mul(words[:, 0], words[:, 1]), arith.mu_mul(words[:, 2], words[:, 3])),
        arith.mu_mul(words[:, 4], words[:, 5])))


def test_batch_ieee_matches_default_ieee():
    image = asm(open("examples/dot3.s").read())
    words = arith.words(np.random.default_rng(4).uniform(-10, 10, 20 * 12)).reshape(20, 12)
    got = simulate_batch(image, words, ieee=True)
    for i in (0, 19):
        assert got[i].tolist() == simulate(image, ib_words=words[i].tolist(), ieee=True).ob_words


def test_batch_rejects_a_branch_on_the_add_flags():
    image = asm("        r1 = ib\n        goto 0 if add_pos\n")
    with pytest.raises(ApaccError, match=r"pc 1 \[goto L0 if add_pos\] branches on the add"):
        simulate_batch(image, np.zeros((2, 3), dtype=np.uint32))


def test_batch_reports_the_fault_of_the_sample_that_overflows():
    image = asm("        r1 = ib\n        r2 = ib\n        r3 = r1 * r2\n        halt\n")
    words = arith.words([1.0, 2.0, 1e30, 1e30, 3.0, 4.0]).reshape(3, 2)
    with pytest.raises(MachineFault, match=r"^sample 1: fault: arithmetic overflow at cycle 2"):
        simulate_batch(image, words)


@pytest.mark.parametrize("limit", [3, 17, 18, 19, 64, 700, 20011])
def test_a_block_that_loops_to_itself_runs_in_place_and_agrees(limit):
    """A block whose exit leads back to its own start with the same ops in flight runs as
    a loop inside its function (no trip through the trampoline); results in flight across
    the back edge, the cycle-limit fault and its cycle, the registers and the OB word
    agree with the reference engine."""
    from apacc.machine import APAC
    from apacc.sim.blockgen import generate
    from apacc.sim.program import DecodedProgram

    text = ("        r1 = ib\n        r2 = ib\n        lc = 50\n"
            "top:    r3 = r1 + r2 | r4 = r1 * r2\n" + "        nop\n" * 4
            + "        r1 = r3 + r2\n        loop top\n        lc = 300\n"
            "again:  r1 = r1 + r2\n        loop again\n        ob = r1\n        halt\n")
    image = asm(text)
    kw = dict(ib_words=stream(7, 2), refresh=True, max_cycles=limit)
    assert outcome(image, engine="fast", **kw) == outcome(image, engine="reference", **kw)
    program = DecodedProgram(image)
    signature = ((None,) * APAC.au_write_offset, (None,) * APAC.mu_write_offset)
    seen = []
    for _ in range(4):  # entered idle, then with one, two adds of earlier trips in flight
        info, code = generate(program, APAC, 11, signature)  # pc 11: again
        seen.append(info.loops)
        signature = info.exits[0].signature
    assert seen == [False, False, True, True]
    assert "while True:" in code and "continue" in code
