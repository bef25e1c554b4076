"""The list scheduler (apacc/sched/list_sched.py): every schedule it makes passes the
independent verifier, whatever the graph and the register budget; it is never below the
lower bound, optimal on shapes whose optimum is worked out by hand, deterministic, and
when the budget binds it delays ops rather than failing."""

from types import SimpleNamespace
from unittest import mock

import networkx as nx
import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st
from schedkit import (
    chain,
    chains,
    graphs,
    independent,
    plain,
    random_graph,
    schedule,
    scheduled,
)

from apacc.errors import ScheduleError
from apacc.ir import graph as ir
from apacc.machine import APAC, Machine
from apacc.sched import list_sched
from apacc.sched.bounds import heights, lower_bounds
from apacc.sched.list_sched import (
    _best_run,
    _Failed,
    _Shape,
    list_schedule,
    reference_order,
    shortest_run,
    tie_breaks,
)
from apacc.sched.program import Pinned, Pool
from apacc.sched.program import _crowded as crowded
from apacc.sched.regalloc import cycle_intervals, most_live


@settings(max_examples=60, deadline=None)
@given(graphs(max_ops=300), st.sampled_from([None, 64, 24, 12, 8]))
def test_every_schedule_passes_the_verifier(g, budget):
    try:
        s = schedule(g, registers=budget)
    except ScheduleError as e:
        assert budget is not None and "register budget" in e.message
        return
    assert s.length >= s.bounds.value == s.best_bound
    assert s.status == ("optimal" if s.length == s.bounds.value else "list")


def test_chains_are_optimal():
    for kind in ("add", "mul"):
        s = list_schedule(chain(6, kind))
        assert s.length == 5 * 6 + 2 == s.bounds.value
        assert s.status == "optimal"


def test_wide_independent_ops_fill_both_units():
    # 6 adds + 6 muls: x at 0, six full type-1 words, then 12 OB writes interleave.
    s = list_schedule(independent(6))
    assert s.length == s.bounds.value == 1 + 12 + 6


def reference_pressure(g) -> int:
    """Values live at once when `reference_order` runs one node at a time; a value nobody
    reads is counted as live to the end."""
    readers_left = {n: len(ir.users(g, n)) for n in g.nodes}
    live = peak = 0
    for n in reference_order(g):
        for a in set(ir.args(g, n)):
            if ir.op(g, a) != "const":
                readers_left[a] -= 1
                live -= readers_left[a] == 0
        live += ir.op(g, n) != "output"
        peak = max(peak, live)
    return peak


@settings(max_examples=40, deadline=None)
@given(graphs(max_ops=200))
def test_a_budget_covering_the_reference_order_is_always_met(g):
    budget = len(ir.constants(g)) + reference_pressure(g)
    s = schedule(g, registers=budget)
    assert max(s.register.values(), default=0) < budget


@pytest.mark.parametrize("budget", [4, 6, 10, 16])
def test_a_tight_budget_delays_ops_instead_of_failing(budget):
    g = chains(16, 6)
    loose = schedule(g)
    assert len(set(loose.register.values())) > 16
    tight = schedule(g, registers=budget)
    assert tight.length >= loose.length
    assert len(set(tight.register.values())) <= budget


def test_an_impossible_budget_is_a_clear_error():
    g = random_graph(3, ops=120, inputs=10, outputs=4, locality=1000)
    with pytest.raises(ScheduleError, match=r"register budget cannot be met: at cycle \d+, "
                                            r"\d+ live values fill the \d+ registers left"):
        schedule(g, registers=8)


def test_a_budget_beyond_the_machine_is_refused():
    with pytest.raises(ScheduleError, match="exceeds the machine's 256 registers"):
        schedule(chain(2), registers=300)


def test_too_many_constants_for_the_budget():
    g = chain(2)
    with pytest.raises(ScheduleError, match="1 constants"):
        list_schedule(g, registers=0)


def test_program_memory_overflow_names_the_count():
    with pytest.raises(ScheduleError) as e:
        schedule(chain(6), Machine(pm_words=20))
    assert e.value.message == (
        "the program needs 33 words (1 prologue loads for 1 constants and the states, "
        "setpoint block 32 (lower bound 32)); the PM holds 20; at least 33 words whatever "
        "the schedule; hint: no schedule of these blocks fits: compute less on the APAC "
        "(e.g. sin/cos from the host, apacc gen --sincos host) or move work to the host")


def test_program_memory_overflow_that_a_better_schedule_could_fit_says_so():
    g = random_graph(7, ops=30, inputs=5, outputs=3, locality=10)
    program = scheduled(g)
    s = program.blocks[0].schedule
    assert s.length > s.bounds.value
    least = program.words - s.length + s.bounds.value
    with pytest.raises(ScheduleError, match=rf"needs {program.words} words .* at least "
                                            rf"{least} words whatever the schedule; hint: a "
                                            r"schedule at the lower bound would fit .*"
                                            r"--scheduler cpsat"):
        schedule(g, Machine(pm_words=program.words - 1))


def test_same_graph_same_schedule():
    a = schedule(random_graph(11, ops=250, inputs=9, outputs=5))
    b = schedule(random_graph(11, ops=250, inputs=9, outputs=5))
    assert a == b


def test_machine_timing_is_read_from_the_machine():
    slow = Machine(au_stages=6, mu_stages=6)
    s = schedule(chain(4), slow)
    assert s.length == 1 + 4 * slow.mu_latency + 1



@settings(max_examples=40, deadline=None)
@given(graphs(max_ops=120), st.integers(0, 40), st.integers(1, 40))
def test_more_registers_never_give_a_longer_schedule(g, few, more):
    """Issue 11: a larger budget is met whenever a smaller one is, never by a longer
    schedule, and the schedule fits the budget it was made for."""
    few = min(256, len(ir.constants(g)) + few)
    many = min(256, few + more)
    try:
        tight = schedule(g, registers=few)
    except ScheduleError:
        return
    loose = schedule(g, registers=many)
    assert loose.length <= tight.length
    assert len(set(loose.register.values())) <= many


def test_a_small_budget_every_register_of_which_is_taken_is_crowded():
    # 3 constants: with 3 registers all are streamed (22 cycles); with 4 the pinned schedule
    # used all 4, but budget // 8 = 0 unused registers counted as roomy, so nothing was
    # streamed and the larger budget got the longer schedule (23)
    g = random_graph(126, ops=10, inputs=2, outputs=1, consts=3)
    assert schedule(g, registers=4).length <= schedule(g, registers=3).length == 22


@pytest.mark.parametrize(("seed", "few", "more"), [(2, 31, 33), (3, 21, 23), (5, 33, 35)])
def test_budget_anomalies_of_the_greedy_run_are_gone(seed, few, more):
    # the greedy run alone gave these graphs a longer schedule with two more registers
    # (98 -> 99, 107 -> 109, 96 -> 97 cycles)
    g = random_graph(seed, ops=150, inputs=10, outputs=4, locality=30)
    assert list_schedule(g, registers=more).length <= list_schedule(g, registers=few).length


def fan_out_graph() -> tuple[nx.DiGraph, int, int]:
    """Two equally tall multiplies of one input: `narrow` (the lower id) feeds one add,
    `wide` feeds three; each add goes to its own output."""
    g = ir.new_graph()
    x = ir.add_node(g, "input", name="x")
    k = ir.add_node(g, "const", value=3.0, name="k")
    narrow = ir.add_node(g, "mul", (x, k))
    wide = ir.add_node(g, "mul", (x, x))
    for i, m in enumerate((narrow, wide, wide, wide)):
        ir.add_node(g, "output", (ir.add_node(g, "add", (m, x)),), name=f"y{i}")
    return g, narrow, wide


def test_tie_breaks_rank_by_id_by_readers_and_by_the_work_that_depends_on_a_node():
    g, narrow, wide = fan_out_graph()
    by_id, readers, units, reach = tie_breaks(g)
    assert by_id == {}
    assert (readers[narrow], readers[wide]) == (1, 3)
    assert (units[narrow], units[wide]) == (1, 3)  # adds and multiplies only
    assert (reach[narrow], reach[wide]) == (2, 6)  # and the outputs
    assert (units[ir.inputs(g)[0]], reach[ir.inputs(g)[0]]) == (6, 10)
    assert set(reach) == set(units) == set(readers) == {
        n for n in g.nodes if ir.op(g, n) != "const"}


def test_of_equally_tall_ops_the_one_more_work_depends_on_issues_first():
    g, narrow, wide = fan_out_graph()
    tall = heights(g)
    assert tall[narrow] == tall[wide]  # both ready once x is read, equally tall
    shape = _Shape.of(g, APAC, 0)
    for tie, first in zip(tie_breaks(g), (narrow, wide, wide, wide), strict=True):
        (cycle, _), _ = _best_run(shape, APAC.registers - 1, 0, tie)
        assert min((narrow, wide), key=cycle.get) == first


@settings(max_examples=30, deadline=None)
@given(graphs(max_ops=150))
def test_the_kept_schedule_is_never_longer_than_the_run_by_id(g):
    bounds = lower_bounds(g)
    aim = max(bounds.resource, bounds.critical_path)
    values = APAC.registers - len(ir.constants(g))
    by_id = shortest_run(_Shape.of(g, APAC, aim), values, values, bounds.value,
                         tie_breaks(g)[0])
    assert list_schedule(g).length <= by_id[1]


@settings(max_examples=30, deadline=None)
@given(graphs(max_ops=150), st.sampled_from([APAC, Machine(au_stages=6, mu_stages=3)]))
def test_the_registers_a_run_uses_are_those_of_its_live_intervals(g, machine):
    # `_Shape.registers` builds the intervals from its own tables (it ranks every run).
    s = list_schedule(g, machine)
    shape = _Shape.of(g, machine, 0)
    assert shape.registers(s.cycle) == most_live(cycle_intervals(g, s.cycle, machine))


def assert_resumed_runs_are_fresh_runs(g, machine, which, budgets) -> int:
    """`_run` resumes a run at a lower budget from a snapshot of the one above it, or
    takes that run whole: every result, least budget and error must be the one a fresh
    run gives (a state the snapshots miss shows here; snapshots every 3 cycles, so that
    most runs resume late).  Returns how many runs resumed past cycle 0."""
    bounds = lower_bounds(g, machine)
    shape = _Shape.of(g, machine, max(bounds.resource, bounds.critical_path))
    tie = tie_breaks(g)[which]
    forks: dict = {}
    resumed = 0
    with mock.patch.object(list_sched, "SNAPSHOT_EVERY", 3):
        for budget in [machine.registers - len(ir.constants(g)),
                       *sorted(set(budgets), reverse=True)]:
            outcomes = []
            for kept in (forks, None):
                try:
                    outcomes.append(_best_run(shape, budget, bounds.value, tie, kept))
                except _Failed as e:
                    outcomes.append((e.error.message, e.least))
            assert outcomes[0] == outcomes[1], budget
            resumed += sum(run.clock[0] > 0 for key, run in forks.items() if key != "rank")
    return resumed


@settings(max_examples=40, deadline=None)
@given(graphs(max_ops=150), st.integers(0, 3),
       st.lists(st.integers(2, 60), min_size=1, max_size=6),
       st.sampled_from([APAC, Machine(rf_writes_per_cycle=1)]))
def test_a_run_resumed_from_the_run_above_it_is_the_run_made_afresh(g, which, budgets,
                                                                     machine):
    resumed = assert_resumed_runs_are_fresh_runs(g, machine, which, budgets)
    event(f"resumed runs: {min(resumed, 5)}{'+' if resumed >= 5 else ''}")


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("writes", [1, 2])
def test_runs_resumed_late_on_a_busy_input_bus_are_the_runs_made_afresh(seed, writes):
    # a budget ladder on which most runs resume late, beside writes still landing
    g = random_graph(seed, ops=120, inputs=8, outputs=4, locality=30)
    machine = Machine(rf_writes_per_cycle=writes)
    assert assert_resumed_runs_are_fresh_runs(g, machine, 0, [40, 30, 25, 20, 15, 12, 10])


def test_a_program_whose_constants_take_half_the_budget_is_crowded():
    # A justified schedule may end with registers unused that its runs lacked
    # (examples/capacity/panda_none_chip.apl: 41 of 256 unused, 623 cycles against a bound
    # of 592; streaming 8 of its 147 constants gives 601), so the share of the budget
    # pinned to constants counts too.
    g = random_graph(1, ops=20, consts=3)
    graphs = [(g, {})]

    def result(length, used, constants):
        body = SimpleNamespace(length=length, bounds=SimpleNamespace(value=40))
        pool = Pool(tuple(Pinned(r, "constant", "", r) for r in range(constants)))
        return SimpleNamespace(blocks=[SimpleNamespace(schedule=body)], registers_used=used,
                               pool=pool)

    assert crowded(plain(g), graphs, result(45, 200, 129), 256)  # 129 of 256 pinned
    assert not crowded(plain(g), graphs, result(45, 200, 128), 256)  # half: not more
    assert crowded(plain(g), graphs, result(45, 250, 10), 256)  # 6 unused < 256 / 8
    assert not crowded(plain(g), graphs, result(40, 250, 200), 256)  # on its bound
