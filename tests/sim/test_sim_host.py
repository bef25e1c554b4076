"""The host model and the host's files (docs/simulator.md, "Host model")."""

from collections import deque

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from simhelpers import asm

from apacc import arith
from apacc.errors import ApaccError, MachineFault
from apacc.machine import APAC
from apacc.sim import simulate
from apacc.sim.host import Host
from apacc.sim.hostio import format_ob_words, host_stream, ib_word_list
from apacc.sim.state import MachineState


def test_reading_an_empty_ib_with_the_host_exhausted_ends_cleanly(run):
    r = run("""
        .data 1.0, 2.0
                r1 = ib
                r2 = ib
                r3 = ib             ; nothing left: the run ends here
                halt
    """)
    assert r.end == "host exhausted" and r.total_cycles == 2
    assert r.message == "host stream exhausted: program waits on IB at cycle 2"


def test_default_host_keeps_the_ib_full_and_the_ob_empty():
    st = MachineState.reset(APAC)
    host = Host(list(range(100)))
    host.act(st)
    assert len(st.ib) == APAC.ib_depth and host.sent == 32
    st.ib.popleft()
    st.ob.extend([7, 8])
    host.act(st)
    assert len(st.ib) == 32 and host.received == [7, 8] and not st.ob


def test_host_rate_moves_words_on_average():
    st = MachineState.reset(APAC)
    host = Host(list(range(10)), rate=0.25)
    for _ in range(8):
        host.act(st)
    assert list(st.ib) == [0, 1]
    st.ob = deque([5, 6, 7])
    for _ in range(4):
        host.act(st)
    assert host.received == [5] and list(st.ob) == [6, 7]
    with pytest.raises(ApaccError, match="host rate"):
        Host([], rate=0)


def test_slow_host_stalls_the_whole_machine_and_the_schedule_stays_valid():
    image = asm(open("examples/dot3.s").read())
    words = arith.words(np.random.default_rng(2).uniform(-3, 3, 60)).tolist()
    fast = simulate(image, ib_words=words)
    slow = simulate(image, ib_words=words, host=0.1)
    assert slow.ob_words == fast.ob_words
    assert slow.counters.stall > 0 and slow.counters.active == fast.counters.active


@settings(max_examples=25, deadline=None)
@given(rate=st.one_of(st.floats(1 / 1024, 3.0), st.sampled_from([0.1, 1 / 3, 0.7, 1.0])),
       refresh=st.booleans(), limit=st.one_of(st.none(), st.integers(1, 3000)))
def test_a_stall_run_through_in_one_step_equals_one_cycle_at_a_time(rate, refresh, limit):
    """Without an observer the reference engine runs through the cycles in which a slow
    host moves no word in one step (`Host.quiet_cycles`); with one (a trace) it steps every
    cycle.  Counters, OB words, the end and any cycle-limit fault agree."""
    image = asm(open("examples/dot3.s").read())
    words = arith.words(np.random.default_rng(5).uniform(-3, 3, 30)).tolist()

    def run(trace):
        try:
            r = simulate(image, ib_words=words, host=rate, refresh=refresh, max_cycles=limit,
                         trace=trace)
        except MachineFault as fault:
            return str(fault)
        return r.counters, r.ob_words, r.end, r.total_cycles

    assert run(None) == run(lambda line: None)


def test_host_stream_is_init_then_set_point_words():
    image = asm(".data 1.0, 2.0\n        halt\n")
    assert host_stream(image, ib_words=[0x40400000]) == [0x3F800000, 0x40000000, 0x40400000]
    with pytest.raises(ApaccError, match="no I/O map"):
        host_stream(image, inputs=[[1.0]])
    with pytest.raises(ApaccError, match="not both"):
        host_stream(image, inputs=[[1.0]], ib_words=[1])


def test_ib_word_list_takes_words_or_values():
    assert ib_word_list([1, 0xFFFFFFFF]) == [1, 0xFFFFFFFF]
    assert ib_word_list([1.5, -2.0]) == [0x3FC00000, 0xC0000000]
    assert ib_word_list(np.array([1e-45], dtype=np.float64)) == [0]  # below 2^-126: zero
    with pytest.raises(ApaccError, match="not a 32-bit word"):
        ib_word_list([1 << 32])
    with pytest.raises(ApaccError, match="not a finite float32"):
        ib_word_list([1e39])


def test_inputs_array_is_checked():
    import dataclasses

    image = dataclasses.replace(asm("        halt\n"), inputs=("x", "y"))
    with pytest.raises(ApaccError, match="one column per input"):
        simulate(image, inputs=np.zeros((3, 3)))
    with pytest.raises(ApaccError, match="'y' of set point 1 is not finite"):
        simulate(image, inputs=[[1, 2], [3, np.inf]])


def test_ob_words_format_shows_the_machine_value():
    assert format_ob_words([0x3F800000, 0x80000001, 0x7F800000]) == (
        "1 0x3f800000\n0 0x80000001\ninf 0x7f800000\n")
