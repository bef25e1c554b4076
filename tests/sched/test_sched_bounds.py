"""Lower bounds (apacc/sched/bounds.py; docs/scheduling.md, "Lower bounds") on shapes
whose bounds are worked out by hand."""

import pytest
from hypothesis import given, settings
from schedkit import chain, graphs, independent, tree

from apacc.errors import ScheduleError
from apacc.ir import graph as ir
from apacc.machine import APAC, Machine
from apacc.sched.bounds import earliest_cycles, heights, lower_bounds, sharable_pairs


def test_chain_bounds():
    # x read at 0, op i at 1 + 5 (i - 1), output at 5k + 1, branch in the same word.
    b = lower_bounds(chain(4, "mul"))
    assert b.critical_path == 5 * 4 + 2
    assert b.resource == 2 + 4  # one IB read + one OB write (it needs x: no pair) + 4 muls
    assert b.value == 22


def test_independent_ops_bounds():
    # 3 adds + 3 muls on one input: 1 IB read + 6 OB writes + 3 full type-1 words.
    b = lower_bounds(independent(3))
    assert b.resource == 1 + 6 + 3
    assert b.critical_path == 1 + APAC.au_latency + 1


def test_tree_bounds():
    b = lower_bounds(tree(4))
    assert b.resource == 4 + 1 + 3
    assert b.critical_path == 1 + 5 + 5 + 1


def test_bounds_follow_the_machine():
    slow = Machine(au_stages=5, mu_stages=5)
    assert lower_bounds(chain(3), slow).critical_path == 1 + 2 * slow.mu_latency + \
        slow.mu_latency + 1


def test_outputs_share_words_only_with_inputs_they_do_not_read():
    g = ir.new_graph()
    x, y, z = (ir.add_node(g, "input", name=n) for n in "xyz")
    c = ir.add_node(g, "const", value=2.0)
    ir.add_node(g, "output", (ir.add_node(g, "mul", (x, c)),), name="a")  # can pair: y, z
    ir.add_node(g, "output", (ir.add_node(g, "add", (x, y)),), name="b")  # can pair: z
    ir.add_node(g, "output", (ir.add_node(g, "add", (z, x)),), name="c")  # can pair: y
    assert sharable_pairs(g) == 2  # b-z and c-y leave a only x, which it reads
    assert lower_bounds(g).resource == (3 + 3 - 2) + 2


def test_an_output_reading_every_input_pairs_with_none():
    assert sharable_pairs(tree(6)) == 0


def test_a_body_without_transfers_still_needs_its_branch_word():
    g = ir.new_graph()
    c = ir.add_node(g, "const", value=1.0)
    ir.add_node(g, "mul", (c, c))
    b = lower_bounds(g)
    assert (b.resource, b.critical_path) == (2, 2)


def test_heights_count_the_write_of_an_unread_op():
    g = chain(1)
    dead = ir.add_node(g, "add", (ir.inputs(g)[0], ir.constants(g)[0]))
    h = heights(g)
    assert h[dead] == APAC.au_write_offset + 1
    assert h[ir.inputs(g)[0]] == 1 + APAC.mu_latency + 1


def test_neg_nodes_are_refused():
    g = ir.new_graph()
    ir.add_node(g, "output", (ir.add_node(g, "neg", (ir.add_node(g, "input", name="x"),)),),
                name="y")
    with pytest.raises(ScheduleError, match="lower-neg"):
        lower_bounds(g)


def test_head_tail_bound_of_shapes_worked_out_by_hand():
    # tree(4): heights are input 12, level-one add 11, root add 6, output 1.  With a = 0,
    # b = 10, S = the four inputs and the two level-one adds: 0 + 10 + 4 + 2 = 16, the
    # optimum (test_sched_cpsat).
    assert lower_bounds(tree(4)).head_tail == 16
    # independent(n): a = 6 (the OB writes cannot start before the first result), b = 0:
    # 6 + 2n OB writes.
    assert lower_bounds(independent(2)).head_tail == 6 + 4
    assert lower_bounds(independent(4)).head_tail == 6 + 8


def naive_head_tail(g) -> int:
    """Every (a, b) tried, straight from the definition."""
    est = earliest_cycles(g)
    h = heights(g, in_body=False)
    best = 0
    for a in range(max(est.values(), default=0) + 1):
        for b in range(max(h.values(), default=0) + 1):
            s = [n for n in est if est[n] >= a and h[n] > b]
            if not s or (a, b) == (0, 0):
                continue
            kinds = [ir.op(g, n) for n in s]
            words = max(kinds.count("add"), kinds.count("mul")) + kinds.count("input") + \
                kinds.count("output")
            best = max(best, a + b + words)
    return best


@settings(max_examples=40, deadline=None)
@given(graphs(max_ops=60))
def test_head_tail_sweep_matches_the_definition(g):
    assert lower_bounds(g).head_tail == naive_head_tail(g)
