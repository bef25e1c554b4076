"""Work the list scheduler leaves out (apacc/sched/list_sched.py): runs stopped early
because they cannot win (`_ListScheduler._beyond`, `_best_run`'s `cap`) and idle cycles
skipped (`_ListScheduler._idle_until`) change no schedule, no error and no register
count, whatever the graph, the budget and the machine; and the lower bound a stopped run
relied on holds for every run made to its end."""

from unittest import mock

from hypothesis import event, given, settings
from hypothesis import strategies as st
from schedkit import graphs, random_graph

from apacc.errors import ScheduleError
from apacc.ir import graph as ir
from apacc.machine import APAC, Machine
from apacc.sched import list_sched
from apacc.sched.bounds import lower_bounds
from apacc.sched.list_sched import _Shape, list_schedule, shortest_run, tie_breaks


def outcome(g, machine, registers):
    """(length, cycles) of `list_schedule`, or its error message."""
    try:
        s = list_schedule(g, machine, registers)
    except ScheduleError as e:
        return e.message
    return s.length, sorted(s.cycle.items())


def counted_cuts():
    """A patch of `_ListScheduler._beyond` counting the runs it stops (in `cuts[0]`)."""
    cuts = [0]
    real = list_sched._ListScheduler._beyond

    def beyond(self, t, end, cap):
        stop = real(self, t, end, cap)
        cuts[0] += stop
        return stop

    return cuts, mock.patch.object(list_sched._ListScheduler, "_beyond", beyond)


def never(self, t, end, cap):
    return False


@settings(max_examples=60, deadline=None)
@given(graphs(max_ops=160), st.integers(0, 60),
       st.sampled_from([APAC, Machine(rf_writes_per_cycle=1), Machine(au_stages=5)]))
def test_stopping_runs_that_cannot_win_changes_no_schedule(g, spare, machine):
    registers = min(machine.registers, len(ir.constants(g)) + spare)
    cuts, counting = counted_cuts()
    with counting:
        cut = outcome(g, machine, registers)
    with mock.patch.object(list_sched._ListScheduler, "_beyond", never):
        full = outcome(g, machine, registers)
    assert cut == full
    event(f"stopped runs: {min(cuts[0], 3)}{'+' if cuts[0] >= 3 else ''}")


def test_runs_are_stopped_on_a_graph_whose_ladder_runs_lose():
    # the protection above is only worth something if runs do stop
    g = random_graph(3, ops=250, inputs=12, outputs=5, locality=40)
    cuts, counting = counted_cuts()
    with counting:
        cut = outcome(g, APAC, 60)
    assert cuts[0] > 0
    with mock.patch.object(list_sched._ListScheduler, "_beyond", never):
        assert outcome(g, APAC, 60) == cut


@settings(max_examples=40, deadline=None)
@given(graphs(max_ops=150), st.integers(2, 60), st.integers(-3, 3))
def test_a_capped_family_answers_whenever_the_answer_is_within_the_cap(g, values, slack):
    bounds = lower_bounds(g)
    shape = _Shape.of(g, APAC, max(bounds.resource, bounds.critical_path))
    top = APAC.registers - len(ir.constants(g))
    tie = tie_breaks(g)[0]
    try:
        full = shortest_run(shape, values, top, bounds.value, tie)
    except ScheduleError:
        return
    cap = full[1] + slack
    try:
        capped = shortest_run(shape, values, top, bounds.value, tie, cap=cap)
    except ScheduleError:
        assert full[1] > cap
        return
    assert capped == full or full[1] > cap < capped[1]


@settings(max_examples=40, deadline=None)
@given(graphs(max_ops=150), st.integers(2, 60),
       st.sampled_from([APAC, Machine(rf_writes_per_cycle=1), Machine(mu_stages=6)]))
def test_the_bound_a_stop_relies_on_holds_at_every_cycle_of_every_finished_run(g, values,
                                                                              machine):
    """A run capped at its own length, its bound checked at every cycle, is never
    stopped: `_beyond` never claims more cycles than a run takes."""
    bounds = lower_bounds(g, machine)
    shape = _Shape.of(g, machine, max(bounds.resource, bounds.critical_path))
    with mock.patch.object(list_sched, "CUT_EVERY", 1):
        for strategy in list_sched.STRATEGIES:
            for height in (shape.height, {n: 0 for n in shape.height}):
                try:
                    _, length = list_sched._ListScheduler(shape, values, strategy, height,
                                                          {}).schedule()
                except ScheduleError:
                    continue
                checked = list_sched._ListScheduler(shape, values, strategy, height, {})
                checked.cap = length
                assert checked.schedule()[1] == length


def one_cycle_at_a_time(self, t):
    return t + 1


@settings(max_examples=60, deadline=None)
@given(graphs(max_ops=160), st.integers(0, 60),
       st.sampled_from([APAC, Machine(rf_writes_per_cycle=1), Machine(mu_stages=7)]))
def test_skipping_idle_cycles_changes_no_schedule(g, spare, machine):
    registers = min(machine.registers, len(ir.constants(g)) + spare)
    skips = [0]
    real = list_sched._ListScheduler._idle_until

    def idle_until(self, t):
        after = real(self, t)
        skips[0] += after > t + 1
        return after

    with mock.patch.object(list_sched._ListScheduler, "_idle_until", idle_until):
        skipped = outcome(g, machine, registers)
    with mock.patch.object(list_sched._ListScheduler, "_idle_until", one_cycle_at_a_time):
        assert outcome(g, machine, registers) == skipped
    event(f"skips: {min(skips[0], 3)}{'+' if skips[0] >= 3 else ''}")
