"""Refuting short bodies (apacc/sched/refute.py): the counting releases on a graph worked
out by hand, soundness against the whole CP-SAT model on random graphs, and the capacity
program whose 1-cycle gap only the refutation closes."""

import time
from pathlib import Path

import pytest
from ortools.sat.python import cp_model
from schedkit import random_graph

from apacc.compiler import Options, compile_text
from apacc.ir import graph as ir
from apacc.machine import APAC
from apacc.sched import refute
from apacc.sched.bounds import earliest_cycles, heights
from apacc.sched.cpsat import _Model, refuted_bound
from apacc.sched.list_sched import list_schedule

ROOT = Path(__file__).resolve().parents[2]


def test_a_filled_head_releases_the_short_multiply():
    # x is read by m1 and m2, each written out (height 6), and by m3 nobody reads
    # (height 2): in 8 cycles x, m1 and m2 fill cycles 0-2, so m3 issues at 3 or later.
    g = ir.new_graph()
    x = ir.add_node(g, "input", name="x")
    m1, m2, m3 = (ir.add_node(g, "mul", (x, x)) for _ in range(3))
    ir.add_node(g, "output", (m1,), name="y1")
    ir.add_node(g, "output", (m2,), name="y2")
    kind = {n: ir.op(g, n) for n in earliest_cycles(g, APAC)}
    height = heights(g, APAC, in_body=False)
    assert (height[x], height[m1], height[m3]) == (7, 6, 2)
    assert refute.counting_releases(kind, height, 8) == {m3: 3}
    assert refute.counting_releases(kind, height, 9) == {}


def whole_model_optimum(g, s):
    """The optimum of the whole CP-SAT model, or None when not proven within 3 s."""
    m = _Model(g, APAC, APAC.registers, s)
    solver = cp_model.CpSolver()
    solver.parameters.num_workers = 1
    solver.parameters.max_time_in_seconds = 3
    if solver.solve(m.model) != cp_model.OPTIMAL:
        return None
    return int(solver.value(m.length))


def refuted(g, s, total=1.0):
    return refuted_bound(g, APAC, APAC.registers, s, time.monotonic() + 60, total)


def test_no_refuted_length_has_a_schedule():
    # Every length below the refuted one is infeasible: never above the optimum the whole
    # model proves.  On 13 of these 24 graphs the refuted length is above the lower
    # bound (on 10 it is the proven optimum), so the test sees the refutation work as well as
    # hold back.
    raised = 0
    for seed in range(24):
        g = random_graph(seed, ops=24 + seed, inputs=3 + seed % 4, outputs=2,
                         mul_share=(0.5, 0.7, 1.0)[seed % 3], locality=(4, 12, 40)[seed % 3])
        s = list_schedule(g)
        lower = refuted(g, s)
        assert s.bounds.value <= lower <= s.length
        optimum = whole_model_optimum(g, s)
        if optimum is not None:
            assert lower <= optimum, seed
        raised += lower > s.bounds.value
    assert raised >= 12


def test_no_budget_refutes_nothing():
    g = random_graph(3, ops=40, inputs=4, outputs=2)
    s = list_schedule(g)
    assert refuted(g, s, total=0.0) == s.bounds.value


@pytest.mark.parametrize("name, cycles", [("stanford_none_host", 213)])
def test_cpsat_proves_the_list_schedule_optimal(name, cycles):
    # The list schedule is 1 above the head-tail bound; the neighbourhood search finds
    # nothing shorter and the whole model neither finds nor refutes a shorter one in
    # minutes; the counting releases on the last 40 cycles refute it at once.
    path = ROOT / "examples" / "capacity" / f"{name}.apl"
    compiled = compile_text(path.read_text(), str(path),
                            Options(scheduler="cpsat", time_limit=20))
    stats = compiled.stats
    assert (stats["schedule_cycles"], stats["lower_bound"]) == (cycles, cycles - 1)
    assert (stats["solver_status"], stats["gap"]) == ("optimal", 0.0)
