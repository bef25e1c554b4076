"""The exact sign choice built on OR-Tools' core (apacc/ir/passes/lib/sat.py): the same
model proto and the same solution as through `cp_model`, without importing pandas."""

import random
import subprocess
import sys
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st
from irkit import random_dags

from apacc.frontend.lower import lower_source
from apacc.ir.passes import run_pipeline
from apacc.ir.passes.lib.signs import Polarity
from apacc.machine import APAC

ROOT = Path(__file__).resolve().parents[2]


def local_choice(g):
    p = Polarity(g)
    p.backward()
    p.backward(first=False)
    p.improve()
    return p


def example_graph():
    path = ROOT / "examples" / "ne_dynamics.apl"
    program = lower_source(path.read_text(), str(path), machine=APAC).program
    return run_pipeline(program.setpoint.graph, APAC, ("simplify",))[0]


def test_core_and_cp_model_build_one_proto_and_find_one_choice():
    g = example_graph()
    assert str(local_choice(g).exact_model(True)[0].proto) == \
        str(local_choice(g).exact_model(False)[0].proto)
    lean, full = local_choice(g), local_choice(g)
    assert lean.cost() == 30  # the descent's choice on the example (the brief's figure)
    assert lean.solve_exact(0.1) and full.solve_exact(0.1, lean=False)
    assert lean.cost() == full.cost() == 22
    assert (lean.flip, lean.choice) == (full.flip, full.choice)


@settings(max_examples=20, deadline=None)
@given(random_dags())
def test_core_and_cp_model_agree_on_random_graphs(g):
    lean, full = local_choice(g), local_choice(g)
    assert str(lean.exact_model(True)[0].proto) == str(full.exact_model(False)[0].proto)
    before = lean.cost()
    assert lean.solve_exact(0.2) == full.solve_exact(0.2, lean=False)
    assert (lean.flip, lean.choice) == (full.flip, full.choice)
    assert lean.cost() <= before


def test_the_exact_signs_do_not_import_pandas():
    code = ("import sys; from test_signs_exact import example_graph, local_choice; "
            "p = local_choice(example_graph()); p.solve_exact(0.1); "
            "print(p.cost(), 'pandas' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", code], cwd=Path(__file__).parent,
                          capture_output=True, text=True, check=True)
    assert done.stdout.split() == ["22", "False"]


def full_cost(p):
    p.recount()
    return p.cost()


def reference_descent(p):
    """`Polarity.improve` written plainly: every move tried, in node order, the cost
    recounted from scratch, until a round changes nothing."""
    def attempt(change):
        before = full_cost(p)
        change()
        if full_cost(p) < before:
            return True
        change()
        return False

    changed = True
    while changed:
        changed = False
        for n in p.nodes:
            if n in p.flippable:
                changed |= (attempt(p._flip_all([n]))
                            or attempt(p._flip_all(p._region(n))))
            if n in p.choice:
                changed |= attempt(p._swap_choice(n))
    full_cost(p)


@settings(max_examples=60, deadline=None)
@given(random_dags(max_ops=60), st.integers(0, 2**32 - 1))
def test_the_descent_is_the_plain_descent(g, seed):
    # the descent counts only what a move touches and skips the moves that failed while
    # nothing they read has moved since: the same moves as recounting everything.  From
    # the backward choice, and from a random one (which takes several rounds)
    rng = random.Random(seed)
    fast, plain = Polarity(g), Polarity(g)
    for p in (fast, plain):
        p.backward()
        p.backward(first=False)
    for start in ("backward", "random"):
        if start == "random":
            flips = {n: rng.randint(0, 1) for n in fast.flippable}
            for p in (fast, plain):
                p.flip.update(flips)
                p.recount()
        fast.improve()
        reference_descent(plain)
        assert (fast.flip, fast.choice, fast.cost()) == (plain.flip, plain.choice, plain.cost())
