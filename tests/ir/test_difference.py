"""The difference pass: x + neg(y) from neg(x + y) and x + x (docs/ir.md, "difference")."""

from hypothesis import given, settings
from irkit import Builder, assert_same_values, random_dags
from test_gauss import rotation_inputs, rotations

from apacc.ir import graph as ir
from apacc.ir.passes import run_pipeline
from apacc.ir.passes.difference import DifferenceFromSum
from apacc.ir.passes.unitload import load, unit_counts
from apacc.machine import APAC


def difference_and_negated_sum(extra_muls: int = 3, share_neg: bool = False):
    """Outputs x - y and -(x + y), and `extra_muls` products to make the MU the busier
    unit; with `share_neg`, neg(y) is read by a second output too."""
    b = Builder()
    x, y = b.inp("x0"), b.inp("x1")
    minus_y = b.neg(y)
    b.out("y0", b.add(x, minus_y))
    b.out("y1", b.neg(b.add(x, y)))
    if share_neg:
        b.out("y2", b.mul(minus_y, x))
    p = x
    for _ in range(extra_muls):
        p = b.mul(p, y)
    b.out("y3", p)
    return b.g


def test_the_difference_takes_the_negated_sum_and_a_doubling():
    g = difference_and_negated_sum()
    before = g.copy()
    assert unit_counts(g) == (3 + 2, 2)  # neg(y) and neg(x + y) count as multiplies
    out = DifferenceFromSum().apply(g, APAC)
    ir.check(out)
    assert_same_values(before, out)
    assert unit_counts(out) == (3 + 1, 3)  # neg(y) gone, x + x in its place
    assert len(ir.nodes_of(out, "neg")) == 1


def test_a_negated_sum_of_negations_becomes_one_negation():
    # -(c + s) as neg(c) + neg(s) beside s + neg(c), neg(c) read by both: the generated
    # PUMA's per-angle values (apacc gen), where neg(x + y) alone was not in the graph.
    b = Builder()
    x, y = b.inp("x0"), b.inp("x1")
    minus_y = b.neg(y)
    b.out("y0", b.add(x, minus_y))
    b.out("y1", b.add(minus_y, b.neg(x)))
    p = x
    for _ in range(3):
        p = b.mul(p, y)
    b.out("y3", p)
    g = b.g
    before = g.copy()
    assert unit_counts(g) == (3 + 2, 2)
    out = DifferenceFromSum().apply(g, APAC)
    ir.check(out)
    assert_same_values(before, out)
    assert unit_counts(out) == (3 + 1, 3)  # neg(x + y); x + x; the difference
    assert len(ir.nodes_of(out, "neg")) == 1


def test_a_negation_read_elsewhere_stays():
    g = difference_and_negated_sum(share_neg=True)
    out = DifferenceFromSum().apply(g.copy(), APAC)
    assert unit_counts(out) == unit_counts(g)


def test_without_the_negated_sum_nothing_changes():
    b = Builder()
    x, y = b.inp("x0"), b.inp("x1")
    b.out("y0", b.add(x, b.neg(y)))
    b.out("y1", b.mul(b.mul(x, y), y))
    g = b.g
    out = DifferenceFromSum().apply(g.copy(), APAC)
    assert unit_counts(out) == unit_counts(g)


def test_an_adder_bound_graph_is_left_alone():
    g = difference_and_negated_sum(extra_muls=0)  # 2 negations against 2 adds
    out = DifferenceFromSum().apply(g.copy(), APAC)
    assert unit_counts(out) == unit_counts(g)


def test_gauss_angles_need_one_negation_each():
    # Five rotations by one angle (and a chain of products: the MU is the busier unit):
    # gauss makes s - c and -(c + s) once, two negations; this pass leaves one.
    g = rotations([(-1, 1), (1, -1), (-1, 1), (1, -1), (-1, 1)])
    b = Builder()
    b.g = g
    acc = x = next(n for n in ir.inputs(g) if g.nodes[n]["name"] == "x0")
    for _ in range(6):
        acc = b.mul(acc, x)
    b.out("extra", acc)
    before = g.copy()
    without, _ = run_pipeline(g.copy(), APAC, ("gauss", "negation", "double", "dce"))
    out, _ = run_pipeline(g, APAC, ("gauss", "negation", "double", "difference", "dce"))
    ir.check(out)
    assert_same_values(before, out, inputs=rotation_inputs(before))
    (mu0, au0), (mu1, au1) = unit_counts(without), unit_counts(out)
    assert (mu1, au1) == (mu0 - 1, au0 + 1)
    assert len(ir.nodes_of(out, "neg")) == 1


@settings(max_examples=150, deadline=None)
@given(random_dags(max_ops=60))
def test_random_graphs_keep_values_and_the_counts_move_as_claimed(g):
    before = g.copy()
    mu, au = unit_counts(g)
    negs = len(ir.nodes_of(g, "neg"))
    out = DifferenceFromSum().apply(g, APAC)
    ir.check(out)
    assert_same_values(before, out)
    mu1, au1 = unit_counts(out)
    removed = negs - len(ir.nodes_of(out, "neg"))
    assert removed >= 0 and mu1 == mu - removed  # only negations leave the MU
    assert au1 <= au + removed  # at most one x + x per negation removed
    assert load(mu1, au1) <= load(mu, au)
