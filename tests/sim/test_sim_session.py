"""Sessions: a program fed piece by piece gives what one run of the whole stream gives
(apacc/sim/session.py; docs/simulator.md, "Sessions").

Hypothesis writes random programs (IB reads, OB writes, adds and multiplies over a few
registers, loops, calls, branches on the add flags but not on the IB level) and cuts a random
stream into random pieces; every piece is fed and run to its wait.  The OB words, counters,
set-point boundaries, final registers and issue window must equal those of
`simulate(image, ib_words=stream)`, or both must raise the same fault.
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from simhelpers import asm

from apacc.errors import ApaccError, MachineFault
from apacc.sim import simulate
from apacc.sim.session import Session

REGS = 6
reg = st.integers(0, REGS - 1).map(lambda r: f"r{r}")
au = st.tuples(reg, reg, reg).map(lambda t: f"{t[0]} = {t[1]} + {t[2]}")
mu = st.tuples(reg, reg, reg).map(lambda t: f"{t[0]} = {t[1]} * {t[2]}")
type1 = st.one_of(au, mu, st.tuples(au, mu).map(" | ".join))
ib = reg.map(lambda r: f"{r} = ib")
ob = reg.map(lambda r: f"ob = {r}")
type2 = st.one_of(ib, ib, ob, st.just("nop"), st.tuples(ib, ob).map(" | ".join))
word = st.one_of(type1, type1, type2)
LIMIT = 1500  # a program that never reads IB again ends on this fault
FLAG_CONDS = ["always", "add_pos", "add_neg", "add_zero", "ob_empty", "ob_full"]


@st.composite
def programs(draw):
    """Assembly text: read every register once, then a body run in an LC loop (with a
    subroutine call and forward branches on the flags), then `goto top` or a halt."""
    lines = [f"        r{r} = ib" for r in range(REGS)] + ["top:"]
    body = draw(st.lists(word, min_size=1, max_size=25))
    for _ in range(draw(st.integers(0, 2))):
        at = draw(st.integers(0, len(body)))
        label = f"skip{at}_{len(body)}"
        body.insert(at, f"goto {label} if {draw(st.sampled_from(['', '!']))}"
                        f"{draw(st.sampled_from(FLAG_CONDS))}")
        body.insert(min(len(body), at + 1 + draw(st.integers(0, 3))), f"{label}:")
    lines.append(f"        lc = {draw(st.integers(1, 3))}")
    lines.append("inner:")
    lines += [ln if ln.endswith(":") else "        " + ln for ln in body]
    lines += ["        call sub", "        loop inner"]
    lines.append("        goto top" if draw(st.booleans()) else "        halt")
    lines.append("sub:")
    lines += ["        " + w for w in draw(st.lists(word, max_size=6))]
    lines.append("        ret")
    return "\n".join(lines) + "\n"


def outcome_of_simulate(image, stream, refresh):
    try:
        run = simulate(image, ib_words=stream, refresh=refresh, max_cycles=LIMIT)
    except MachineFault as e:
        return ("fault", e.message)
    return ("run", _summary(run))


def outcome_of_session(image, stream, cuts, refresh):
    session = Session(image, refresh=refresh, max_cycles=LIMIT)
    pieces = np.split(np.asarray(stream, dtype=np.int64), sorted(cuts))
    written = []
    try:
        written += session.run_until_input()
        for piece in pieces:
            if session.halted:
                break
            session.feed(piece.tolist())
            written += session.run_until_input()
    except MachineFault as e:
        return ("fault", e.message)
    run = session.result()
    assert written == run.ob_words
    return ("run", _summary(run))


def _summary(run):
    return (run.end, run.counters, run.ob_words, run.boundaries, run.registers,
            run.first_issue, run.last_issue)


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(text=programs(), data=st.data())
def test_pieces_give_the_whole_stream_run(text, data):
    image = asm(text)
    n = data.draw(st.integers(REGS, 120))
    values = data.draw(st.lists(st.sampled_from([0.0, 1.0, -1.5, 2.0**-100, 3.0e5, 0.75,
                                                 2.0**100]), min_size=n, max_size=n))
    stream = [int(w) for w in np.asarray(values, dtype=np.float32).view(np.uint32)]
    cuts = data.draw(st.lists(st.integers(0, n), max_size=12))
    refresh = data.draw(st.booleans())
    assert outcome_of_session(image, stream, cuts, refresh) == \
        outcome_of_simulate(image, stream, refresh)


DOT3 = open("examples/dot3.s").read()


@pytest.mark.parametrize("refresh", [True, False])
def test_dot3_one_set_point_at_a_time(refresh):
    image = asm(DOT3)
    rng = np.random.default_rng(7)
    values = rng.uniform(-1, 1, (50, 6))
    whole = simulate(image, ib_words=values.ravel().tolist(), refresh=refresh)
    session = Session(image, refresh=refresh)
    assert session.run_until_input() == [] and session.waiting and session.cycles == 0
    ends = []
    for row in values:
        session.feed(row.tolist())
        assert len(session.run_until_input()) == 1
        ends.append(session.cycles)
    assert session.result().ob_words == whole.ob_words
    assert session.counters == whole.counters
    # the 21-word loop: 21 M-cycles a set point, plus the refresh cycles it meets
    periods = np.diff(ends)
    if refresh:
        assert set(periods.tolist()) <= {22, 23} and periods.sum() == ends[-1] - ends[0]
    else:
        assert set(periods.tolist()) == {21}


def test_init_stream_is_fed_first_and_waiting_is_free():
    image = asm("""
        r1 = ib
        r2 = ib
    top: r3 = ib
        r4 = r1 * r3
        nop
        nop
        nop
        nop
        ob = r4 | goto top
        .data 2.0, 3.0
    """)
    session = Session(image)
    assert session.run_until_input() == [] and session.cycles == 2
    assert session.run_until_input() == [] and session.cycles == 2  # nothing fed: no time
    session.feed([1.5])
    assert session.run_until_input() == [0x40400000]  # 2 * 1.5 = 3
    assert session.cycles == 2 + 7


def test_halt_ends_the_session():
    image = asm("""
        r1 = ib
        ob = r1
        halt
    """)
    session = Session(image)
    session.feed([4.0, 5.0])
    assert session.run_until_input() == [0x40800000]
    assert session.halted and not session.waiting
    with pytest.raises(ApaccError, match="halted"):
        session.feed([1.0])
    with pytest.raises(ApaccError, match="halted"):
        session.run_until_input()
    assert session.result().end == "halt"


def test_fault_is_raised_when_reached():
    image = asm("""
    top: r1 = ib
        ob = r2 | goto top
    """)
    session = Session(image)
    session.run_until_input()
    session.feed([1.0])
    with pytest.raises(MachineFault, match="undefined register read"):
        session.run_until_input()
    with pytest.raises(ApaccError, match="faulted"):
        session.run_until_input()
    with pytest.raises(ApaccError, match="faulted"):
        session.result()


def test_result_before_running_is_an_error():
    with pytest.raises(ApaccError, match="not run"):
        Session(asm("halt")).result()
