"""The large neighbourhood search of the CP-SAT scheduler (apacc/sched/lns.py): what a
neighbourhood keeps and frees, that windows narrower than the body find shorter valid
schedules, reproducibly, that the whole model proves its optimum, and the budget."""

import time
from dataclasses import replace

import pytest
from ortools.sat.python import cp_model
from schedkit import allocate, check, random_graph

from apacc.ir import graph as ir
from apacc.machine import APAC
from apacc.sched import lns
from apacc.sched.cpsat import _Model
from apacc.sched.list_sched import list_schedule


def builder(g, start, registers=APAC.registers):
    return lambda horizon, cycle: _Model(g, APAC, registers,
                                         replace(start, length=horizon, cycle=cycle))


IMPROVABLE_BUDGET = 23
"""Registers for `improvable`: its 3 constants and 20 values."""


def improvable():
    """80 ops whose list schedule at `IMPROVABLE_BUDGET` registers (61) a search of 20-cycle
    windows shortens to 55.  (At the machine's budget the justified list schedule is one
    no such search shortened, on every graph of this kind that was tried.)"""
    g = random_graph(0, ops=80, inputs=8, outputs=3)
    return g, list_schedule(g, APAC, IMPROVABLE_BUDGET)


def test_a_neighbourhood_keeps_the_prefix_and_the_order_after_its_window():
    g, s = improvable()
    m = builder(g, s, IMPROVABLE_BUDGET)(s.length, s.cycle)
    a, b = 15, 30
    assert not lns._restrict(m, s.cycle, a, b)
    solver = cp_model.CpSolver()
    solver.parameters.num_workers = 1
    assert solver.solve(m.model) == cp_model.OPTIMAL
    new = {n: solver.value(v) for n, v in m.start.items()}
    assert all(new[n] == t for n, t in s.cycle.items() if t < a)
    for kind in lns.UNIT_KINDS:
        after = sorted((t, n) for n, t in s.cycle.items() if t >= b and ir.op(g, n) == kind)
        assert [new[n] for _, n in after] == sorted(new[n] for _, n in after)
        assert len({new[n] for _, n in after}) == len(after)


def test_windows_narrower_than_the_body_find_a_shorter_valid_schedule(monkeypatch):
    monkeypatch.setattr(lns, "WINDOW", 20)
    g, s = improvable()
    runs = [lns.neighbourhood_search(builder(g, s, IMPROVABLE_BUDGET), s.length,
                                     dict(s.cycle), s.bounds.value, 0, 0.2,
                                     time.monotonic() + 60) for _ in range(2)]
    first = runs[0]
    assert (s.length, first.length, first.proven, first.cut) == (61, 55, False, False)
    assert runs[1] == first  # the same path on every run
    shorter = replace(s, length=first.length, cycle=first.cycle)
    check(g, allocate(g, shorter, registers=IMPROVABLE_BUDGET), registers=IMPROVABLE_BUDGET)


def test_the_whole_model_solved_proves_the_optimum():
    g = random_graph(41, ops=30, inputs=5, outputs=3, locality=10)  # list 49, optimum 44
    s = list_schedule(g, APAC, 9)  # 3 constants, 6 values
    found = lns.neighbourhood_search(builder(g, s, 9), s.length, dict(s.cycle),
                                     s.bounds.value, 0, 1.0, time.monotonic() + 60)
    assert (s.length, found.length, found.proven) == (49, 44, True)


@pytest.mark.parametrize("budget", [0.0, -1.0])
def test_no_budget_keeps_the_start(budget):
    g, s = improvable()
    found = lns.neighbourhood_search(builder(g, s, IMPROVABLE_BUDGET), s.length,
                                     dict(s.cycle), s.bounds.value, 0, budget,
                                     time.monotonic() + 60)
    assert (found.length, found.cycle, found.proven, found.cut) == (
        s.length, s.cycle, False, False)


def test_a_passed_deadline_says_the_clock_cut_the_search():
    g, s = improvable()
    found = lns.neighbourhood_search(builder(g, s, IMPROVABLE_BUDGET), s.length,
                                     dict(s.cycle), s.bounds.value, 0, 1.0,
                                     time.monotonic() - 1)
    assert (found.length, found.cut) == (s.length, True)


@pytest.mark.slow
def test_cpsat_takes_the_ne_example_to_its_bound():
    # Issue 13: CP-SAT takes examples/ne_dynamics.apl to its bound of 292, proven optimal,
    # and the program still verifies bit-exactly (the justified list schedule is there
    # too: the solver is skipped).
    from pathlib import Path

    from apacc.compiler import Options, compile_text
    from apacc.verify import verify_program

    path = Path(__file__).resolve().parents[2] / "examples" / "ne_dynamics.apl"
    compiled = compile_text(path.read_text(), str(path),
                            Options(scheduler="cpsat", time_limit=60))
    stats = compiled.stats
    assert (stats["schedule_cycles"], stats["lower_bound"]) == (292, 292)
    assert stats["solver_status"].startswith("optimal")
    assert verify_program(compiled, samples=20).ok
