"""Double justification (apacc/sched/justify.py, docs/scheduling.md, "Justification"):
whatever the graph and the machine, a justified list run is a valid body that is never
longer; on the N-E example it closes the list scheduler's last two cycles."""

from dataclasses import replace
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st
from schedkit import allocate, chain, check, graphs, random_graph

from apacc.compiler import Options, compile_text
from apacc.ir import graph as ir
from apacc.machine import APAC, Machine
from apacc.sched.bounds import lower_bounds
from apacc.sched.justify import justify
from apacc.sched.list_sched import _best_run, _Shape, list_schedule, tie_breaks

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def first_run(g, machine=APAC):
    """(shape, cycles, length) of the list scheduler's first run at the machine's budget."""
    bounds = lower_bounds(g, machine)
    shape = _Shape.of(g, machine, max(bounds.resource, bounds.critical_path))
    top = machine.registers - len(ir.constants(g))
    (cycle, length), _ = _best_run(shape, top, bounds.value, tie_breaks(g)[0])
    return shape, cycle, length


def as_schedule(g, cycle, length, machine=APAC):
    """A registerless `Schedule` of g with these cycles, to allocate and check."""
    return replace(list_schedule(g, machine), length=length, cycle=cycle, register={})


@settings(max_examples=60, deadline=None)
@given(graphs(max_ops=200),
       st.sampled_from([APAC, Machine(rf_writes_per_cycle=1), Machine(au_stages=5),
                        Machine(mu_stages=1, au_stages=2)]))
def test_a_justified_run_is_valid_and_never_longer(g, machine):
    shape, cycle, length = first_run(g, machine)
    justified, shorter = justify(shape, cycle, length)
    assert shorter <= length
    assert shorter >= lower_bounds(g, machine).value
    assert set(justified) == set(cycle)
    assert shape.registers(justified) <= shape.registers(cycle)  # no register traded
    s = as_schedule(g, justified, shorter, machine)
    check(g, allocate(g, s, machine), machine)


@settings(max_examples=40, deadline=None)
@given(graphs(max_ops=150), st.integers(0, 12))
def test_a_justified_run_holds_no_more_values_than_it_is_allowed(g, extra):
    shape, cycle, length = first_run(g)
    registers = shape.registers(cycle) + extra
    justified, shorter = justify(shape, cycle, length, registers)
    assert shorter <= length and shape.registers(justified) <= registers


def test_justification_shortens_a_list_run():
    g = random_graph(36, ops=60, inputs=5, outputs=3)
    shape, cycle, length = first_run(g)
    justified, shorter = justify(shape, cycle, length)
    assert (length, shorter) == (45, 43)
    check(g, allocate(g, as_schedule(g, justified, shorter)))


def test_a_body_with_nothing_to_move_is_kept():
    g = chain(4)
    shape, cycle, length = first_run(g)
    assert justify(shape, cycle, length) == (cycle, length)


def test_the_input_is_not_changed():
    g = random_graph(36, ops=60, inputs=5, outputs=3)
    shape, cycle, length = first_run(g)
    before = dict(cycle)
    justify(shape, cycle, length)
    assert cycle == before


def test_the_ne_example_meets_its_bound_with_the_list_scheduler():
    # 294 before the justification (bound 292; CP-SAT proved 292 optimal)
    source = (EXAMPLES / "ne_dynamics.apl").read_text()
    stats = compile_text(source, "examples/ne_dynamics.apl", Options()).stats
    assert (stats["schedule_cycles"], stats["lower_bound"]) == (292, 292)
