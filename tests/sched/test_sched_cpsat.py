"""The CP-SAT scheduler (apacc/sched/cpsat.py): optimal on small shapes whose optimum is
worked out by hand, never longer than the list schedule, never below the bound, always
valid, and reproducible.  Time limits stay at a few seconds."""

import io
import subprocess
import sys
import time

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from schedkit import (
    allocate,
    chain,
    chains,
    check,
    graphs,
    independent,
    random_graph,
    schedule,
    tree,
)

from apacc.errors import ScheduleError
from apacc.machine import APAC
from apacc.sched.cpsat import cpsat_schedule
from apacc.sched.list_sched import list_schedule


def test_a_list_schedule_on_the_bound_skips_the_solver():
    s = cpsat_schedule(chain(3), log=io.StringIO())
    assert (s.length, s.status, s.scheduler, s.best_bound) == (17, "optimal", "cpsat", 17)


def test_reduction_tree_of_four_is_optimal():
    # Four IB reads and the two first adds need six words, so the later of those adds is
    # at cycle 5 at the earliest; the root add follows 5 cycles later, its OB write 5
    # after that: cycle 15, which also branches.  So 16, above the resource and
    # critical-path bounds (8 and 12).
    g = tree(4)
    s = cpsat_schedule(g, time_limit=10)
    assert (s.length, s.status, s.best_bound) == (16, "optimal", 16)
    assert (s.bounds.resource, s.bounds.critical_path) == (8, 12)


def test_wide_independent_set_is_optimal():
    # x at 0; two full type-1 words at 1 and 2; four OB writes from cycle 6 (the first
    # result), the last one branching: 10 cycles, above the simple bounds (7 and 7).
    g = independent(2)
    s = cpsat_schedule(g, time_limit=10)
    assert (s.length, s.status, s.best_bound) == (10, "optimal", 10)
    assert (s.bounds.resource, s.bounds.critical_path) == (7, 7)


def test_add_chain_meets_its_critical_path():
    # the list scheduler already meets the critical path here; CP-SAT confirms it.
    s = schedule(chain(5, "add"), scheduler="cpsat", time_limit=5)
    assert s.length == s.bounds.value == 27 and s.status == "optimal"


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(graphs(max_ops=30), st.sampled_from([None, 16, 8]))
def test_never_longer_than_the_list_schedule_and_always_valid(g, budget):
    try:
        listed = schedule(g, scheduler="list", registers=budget)
    except ScheduleError:
        with pytest.raises(ScheduleError):
            schedule(g, scheduler="cpsat", registers=budget, time_limit=0.5)
        return
    s = schedule(g, scheduler="cpsat", registers=budget, time_limit=0.5)
    # its own bound: under a tight budget CP-SAT's wider start may choose to stream other
    # constants than the list schedule does, a graph with other bounds
    assert s.bounds.value <= s.best_bound <= s.length <= listed.length
    assert s.status in ("optimal", "feasible", "list")
    if s.status == "optimal":
        assert s.best_bound == s.length


def test_tight_budget_schedules_stay_valid():
    g = chains(6, 4)
    s = schedule(g, scheduler="cpsat", registers=5, time_limit=2)
    assert len(set(s.register.values())) <= 5
    assert s.length <= list_schedule(g, registers=5).length


SMALL_BUDGET = 9
"""Registers for `small_improvable`: its 3 constants and 6 values."""


def small_improvable():
    """A graph on which the list schedule at `SMALL_BUDGET` registers (49) is above the
    optimum CP-SAT proves (44; bound 43).  At the machine's budget the justified list
    schedule is optimal on every 30-op graph of this kind that was tried."""
    return random_graph(41, ops=30, inputs=5, outputs=3, locality=10)


def test_cpsat_improves_on_the_list_schedule():
    g = small_improvable()
    s = cpsat_schedule(g, APAC, SMALL_BUDGET, time_limit=10)
    assert (list_schedule(g, APAC, SMALL_BUDGET).length, s.length, s.status,
            s.best_bound) == (49, 44, "optimal", 44)
    check(g, allocate(g, s, registers=SMALL_BUDGET), registers=SMALL_BUDGET)


def test_same_input_same_schedule():
    a = cpsat_schedule(small_improvable(), APAC, SMALL_BUDGET, time_limit=10, workers=2)
    b = cpsat_schedule(small_improvable(), APAC, SMALL_BUDGET, time_limit=10, workers=2)
    assert a == b and a.status == "optimal"


def test_the_hint_bounds_the_result():
    g = random_graph(5, ops=40, inputs=6, outputs=3)
    hint = list_schedule(g)
    s = cpsat_schedule(g, time_limit=1.0, hint=hint, workers=1)
    assert s.length <= hint.length


def test_progress_is_logged():
    log = io.StringIO()
    cpsat_schedule(small_improvable(), APAC, SMALL_BUDGET, time_limit=10, log=log)
    line = log.getvalue().splitlines()[0]
    assert "length" in line and "bound" in line and "gap" in line


def test_workers_must_be_positive():
    with pytest.raises(ValueError):
        cpsat_schedule(tree(4), workers=0)


def test_past_its_deadline_the_search_start_makes_no_list_run(monkeypatch):
    # the search it would start cannot run; its list runs only overran the time limit
    from apacc.sched import cpsat

    g = random_graph(24, ops=60, inputs=5, outputs=3)
    start = list_schedule(g)

    def refuse(*args, **kwargs):
        raise AssertionError("a list schedule was made after the deadline")

    monkeypatch.setattr(cpsat, "list_schedule", refuse)
    assert cpsat._search_start(g, APAC, APAC.registers, start, time.monotonic() - 1) is start


def test_the_time_limit_holds_beside_cpu_bound_processes():
    # Issue 11: --time-limit 60 took 244 s on a loaded machine.  Two busy processes take
    # both cores; the whole call (list schedule, model, searches) must end within the
    # limit plus 10 %, and say whether the clock cut the search short.
    g = random_graph(21, ops=200, inputs=12, outputs=5)
    busy = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(2)]
    try:
        began = time.monotonic()
        s = cpsat_schedule(g, time_limit=6.0, workers=2)
        elapsed = time.monotonic() - began
    finally:
        for p in busy:
            p.kill()
            p.wait()
    assert elapsed <= 6.6
    assert s.length <= list_schedule(g).length
    check(g, allocate(g, s))
    # The search ends by its deterministic limit or by the clock, whichever comes first:
    # when the busy processes leave it enough of the cores, the deterministic limit, so
    # whether the clock cut it depends on the machine (it asserted the cut before, and
    # failed on a less loaded machine); the bound on the wall time is what must hold.


def test_the_search_starts_from_the_list_schedule_made_without_justified_runs():
    # a justified body rarely rearranges into a shorter one, window by window
    # (examples/capacity/puma560_full_host.apl: 331 from the justified start for 50 s,
    # 330 from the unjustified 336)
    from apacc.sched.cpsat import _search_start
    from apacc.sched.list_sched import wider_schedule

    g = random_graph(24, ops=60, inputs=5, outputs=3)
    start = list_schedule(g)
    raw = list_schedule(g, justified=False)
    assert (start.length, raw.length) == (42, 43)
    later = time.monotonic() + 60
    seed = _search_start(g, APAC, APAC.registers, start, later)
    assert seed == wider_schedule(g, APAC, APAC.registers, raw, later)[0]
    assert seed.cycle != start.cycle  # another schedule (42 cycles as well, here)
    check(g, allocate(g, seed))
    s = cpsat_schedule(g, time_limit=10, workers=1)
    assert s.length <= start.length
    check(g, allocate(g, s))
    # a start no longer than the unjustified list schedule is searched from itself
    assert _search_start(g, APAC, APAC.registers, raw, later) == raw
