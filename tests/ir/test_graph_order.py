"""The graph primitives the passes lean on (apacc/ir/graph.py, apacc/ir/passes/lib/rewrite.py):
the topological order is networkx's lexicographical one, `check` finds a cycle, and `find`
gives the lowest-id equal node however many readers its operands have."""

import networkx as nx
import pytest
from hypothesis import assume, given, settings

from apacc.ir import graph as ir
from apacc.ir.passes.lib.rewrite import Rewriter, dead_from, use_count
from tests.ir.irkit import Builder, random_dags


@settings(max_examples=60, deadline=None)
@given(random_dags(max_ops=60))
def test_topological_is_the_lexicographical_order(g):
    assert ir.topological(g) == list(nx.lexicographical_topological_sort(g))


@settings(max_examples=30, deadline=None)
@given(random_dags(max_ops=40))
def test_topological_order_survives_rewired_edges(g):
    """Successor dicts in another order (an edge removed and added back) give one order."""
    for n in ir.topological(g):
        if ir.op(g, n) in ("add", "mul"):
            ir.set_args(g, n, tuple(reversed(ir.args(g, n))))
    assert ir.topological(g) == list(nx.lexicographical_topological_sort(g))


@settings(max_examples=40, deadline=None)
@given(random_dags(max_ops=50))
def test_topological_order_with_operands_newer_than_readers(g):
    """A value rebuilt as a new node (a larger id) and its readers moved to it, as the
    passes do: the order is still networkx's lexicographical one."""
    for n in ir.topological(g):
        if ir.op(g, n) in ("add", "mul"):
            ir.replace_uses(g, n, ir.add_node(g, ir.op(g, n), ir.args(g, n)))
    assume(any(a > n for n in g for a in ir.args(g, n)))
    ir.check(g)
    assert ir.topological(g) == list(nx.lexicographical_topological_sort(g))


def test_check_finds_a_cycle():
    b = Builder()
    x = b.inp("x")
    s = b.add(x, x)
    t = b.mul(s, x)
    b.out("y", t)
    ir.set_args(b.g, s, (x, t))
    with pytest.raises(ValueError, match="cycle"):
        ir.check(b.g)


def test_find_gives_the_lowest_id_match_among_many_readers():
    b = Builder()
    x, y = b.inp("x"), b.inp("y")
    for _ in range(50):
        b.mul(x, y)
    last = b.mul(y, x)  # equal up to commutation, made last
    products = [n for n in b.g if ir.op(b.g, n) == "mul"]
    rw = Rewriter(b.g)
    assert rw.find("mul", (y, x)) == min(products)
    assert rw.find("mul", (x, y)) == min(products) != last
    assert rw.find("add", (x, y)) is None
    assert use_count(b.g, x) == 2


def test_dead_from_follows_operands_read_only_by_the_dead():
    b = Builder()
    x = b.inp("x")
    s = b.add(x, x)
    t = b.mul(s, s)
    kept = b.mul(x, x)
    b.out("y", kept)
    assert sorted(dead_from(b.g, [t])) == [s, t]
