"""The CP-SAT scheduler's wider start (`list_sched.wider_schedule`, docs/scheduling.md,
"CP-SAT model"): more list runs at the budget itself, the shortest kept, every one valid
and within the budget, stopped at the bound and by the deadline."""

import time

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from schedkit import allocate, chain, check, graphs, random_graph

from apacc.errors import ScheduleError
from apacc.machine import APAC
from apacc.sched.cpsat import cpsat_schedule
from apacc.sched.list_sched import list_schedule, wider_schedule
from apacc.sched.regalloc import cycle_intervals, most_live

LATER = 10 ** 9  # a deadline no test reaches


def improvable():
    """A graph whose list schedule (44 cycles, bound 41) the wider runs shorten to 43."""
    return random_graph(102, ops=60, inputs=5, outputs=3)


def test_the_wider_runs_shorten_a_list_schedule_and_the_result_is_valid():
    g = improvable()
    listed = list_schedule(g)
    wider, cut = wider_schedule(g, APAC, APAC.registers, listed, LATER)
    assert (listed.length, wider.length, listed.bounds.value, cut) == (44, 43, 41, False)
    assert wider.constants == listed.constants and wider.bounds == listed.bounds
    check(g, allocate(g, wider))


def test_cpsat_starts_from_the_wider_start_and_reports_it_as_its_own():
    g = improvable()
    s = cpsat_schedule(g, time_limit=2, workers=1)
    assert s.length <= 43 and s.scheduler == "cpsat" and s.status in ("feasible", "optimal")


def test_a_start_on_the_bound_is_returned_as_it_is():
    g = chain(3)
    listed = list_schedule(g)
    assert listed.length == listed.bounds.value
    assert wider_schedule(g, APAC, APAC.registers, listed, LATER) == (listed, False)


def test_a_passed_deadline_keeps_the_start_and_says_it_was_cut():
    g = improvable()
    listed = list_schedule(g)
    assert wider_schedule(g, APAC, APAC.registers, listed, time.monotonic() - 1) == (
        listed, True)


@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(graphs(max_ops=80), st.sampled_from([None, 16, 10]))
def test_never_longer_than_the_start_and_always_within_the_budget(g, registers):
    budget = APAC.registers if registers is None else registers
    try:
        listed = list_schedule(g, registers=budget)
    except ScheduleError:
        return
    wider, cut = wider_schedule(g, APAC, budget, listed, LATER)
    assert not cut and listed.bounds.value <= wider.length <= listed.length
    values = budget - len(wider.constants)
    assert most_live(cycle_intervals(g, wider.cycle, APAC)) <= values
    check(g, allocate(g, wider, registers=budget), registers=budget)
