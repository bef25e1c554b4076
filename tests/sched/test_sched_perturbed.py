"""Perturbed runs of the list scheduler (apacc/sched/list_sched.py, `perturbed_runs`;
docs/scheduling.md, "Perturbed runs"): valid, reproducible, tried only above the bound,
and shorter where the deterministic family is not."""

from dataclasses import replace

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from schedkit import allocate, chain, check, graphs, random_graph

from apacc.ir import graph as ir
from apacc.machine import APAC, Machine
from apacc.sched import list_sched
from apacc.sched.bounds import lower_bounds
from apacc.sched.list_sched import _Shape, list_schedule, perturbed_runs, tie_breaks


def runs(g, machine=APAC, justified=True):
    """Every perturbed run of g at the machine's budget."""
    bounds = lower_bounds(g, machine)
    shape = _Shape.of(g, machine, max(bounds.resource, bounds.critical_path))
    top = machine.registers - len(ir.constants(g))
    return shape, list(perturbed_runs(shape, top, bounds.value, tie_breaks(g)[0], justified))


def test_perturbed_runs_shorten_a_list_schedule(monkeypatch):
    g = random_graph(0, ops=40)
    best = list_schedule(g)
    monkeypatch.setattr(list_sched, "PERTURBED_RUNS", 0)
    deterministic = list_schedule(g)
    assert (deterministic.length, best.length, best.bounds.value) == (35, 33, 32)
    check(g, allocate(g, best, APAC), APAC)


def test_the_perturbed_runs_are_the_same_on_every_call():
    first = list_schedule(random_graph(0, ops=40))
    again = list_schedule(random_graph(0, ops=40))
    assert (first.length, first.cycle) == (again.length, again.cycle)


def test_a_family_on_its_bound_draws_no_perturbed_run(monkeypatch):
    def refuse(*args):
        raise AssertionError("a perturbed run was drawn")

    monkeypatch.setattr(list_sched, "perturbed_runs", refuse)
    s = list_schedule(chain(12))
    assert s.length == s.bounds.value


@pytest.mark.parametrize("justified", [True, False])
def test_unjustified_runs_are_left_as_they_ran(justified):
    shape, found = runs(random_graph(0, ops=40), justified=justified)
    assert len(found) == list_sched.PERTURBED_RUNS
    lengths = [length for _, length in found]
    assert (min(lengths) == 33) == justified  # justification found the 33


@settings(max_examples=25, deadline=None)
@given(graphs(max_ops=100),
       st.sampled_from([APAC, Machine(rf_writes_per_cycle=1), Machine(au_stages=5)]))
def test_every_perturbed_run_is_a_valid_body(g, machine):
    shape, found = runs(g, machine)
    listed = list_schedule(g, machine)
    for cycle, length in found:
        assert length >= listed.bounds.value
        s = replace(listed, length=length, cycle=cycle, register={})
        check(g, allocate(g, s, machine), machine)
