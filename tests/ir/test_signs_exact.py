"""The exact sign choice built on OR-Tools' core (apacc/ir/passes/lib/sat.py): the same
model proto and the same solution as through `cp_model`, without importing pandas."""

import subprocess
import sys
from pathlib import Path

from hypothesis import given, settings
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
