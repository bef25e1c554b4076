"""examples/ne_dynamics.apl: Eqs. 3-9 and 13 for the PUMA 560, against apacc.dynamics."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from apacc.dynamics import puma560, rne
from apacc.frontend import parse
from apacc.frontend.lower import lower_source
from apacc.frontend.pretty import pretty
from apacc.ir.evaluate import evaluate_float64
from apacc.ir.graph import check, op_counts

CHECK_Q = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
CHECK_QD = np.array([0.5, -0.3, 0.2, 0.1, 0.4, -0.6])
CHECK_QDD = np.array([0.2, 0.1, -0.3, 0.5, 0.2, 0.1])
CHECK_TAU = np.array([0.617168908, 32.5002577, -4.01923225, 3.53901577e-3, -2.31539701e-2,
                      1.83646009e-5])
KP, KV = 100.0, 20.0

# The structural cost of the example as written, before any pass (x - y is an add and a
# negation, a*0 a multiply): the numbers the IR passes start from.  They include the
# written-out w x (w x r) of each link, dead once the lowering has made it and the
# w' x r beside it one matrix U r (apacc/frontend/crosses.py); dce removes them.
RAW_COUNTS = {"mul_ops": 1350, "add_ops": 903, "neg_ops": 225, "inputs": 42, "outputs": 6}


def inputs_of(q, qd, q_d, qd_d, qdd_d) -> dict[str, np.ndarray]:
    """The example's input names -> columns, c and s computed as the host would."""
    columns = {"q": q, "qd": qd, "q_d": q_d, "qd_d": qd_d, "qdd_d": qdd_d,
               "c": np.cos(q), "s": np.sin(q)}
    return {f"{name}[{i + 1}]": np.atleast_2d(col)[:, i]
            for name, col in columns.items() for i in range(6)}


def torques(graph, inputs) -> np.ndarray:
    out = evaluate_float64(graph, inputs)
    return np.stack([out[f"tau[{i}]"] for i in range(1, 7)], axis=1)


@pytest.fixture(scope="module", params=[True, False], ids=["fold", "no-fold"])
def graph(request, example_text):
    return lower_source(example_text, "examples/ne_dynamics.apl", fold=request.param).graph


def test_compiles_without_diagnostics(example_text):
    lowered = lower_source(example_text, "examples/ne_dynamics.apl")
    assert lowered.diagnostics.items == []
    check(lowered.graph)


def test_inputs_and_outputs_are_named_as_the_issue_says(graph):
    names = [graph.nodes[n]["name"] for n in sorted(graph) if graph.nodes[n]["op"] == "input"]
    assert names == [f"{x}[{i}]" for x in ("q", "qd", "q_d", "qd_d", "qdd_d", "c", "s")
                     for i in range(1, 7)]
    outs = [graph.nodes[n]["name"] for n in sorted(graph) if graph.nodes[n]["op"] == "output"]
    assert outs == [f"tau[{i}]" for i in range(1, 7)]


def test_reproduces_the_check_value(graph):
    tau = torques(graph, inputs_of(CHECK_Q, CHECK_QD, CHECK_Q, CHECK_QD, CHECK_QDD))
    np.testing.assert_allclose(tau[0], CHECK_TAU, rtol=1e-8)


def test_equals_reference_dynamics_on_random_states(graph):
    rng = np.random.default_rng(1981)
    n = 1000
    q = rng.uniform(-np.pi, np.pi, (n, 6))
    qd = rng.uniform(-2, 2, (n, 6))
    q_d = q + rng.uniform(-0.1, 0.1, (n, 6))
    qd_d = qd + rng.uniform(-0.2, 0.2, (n, 6))
    qdd_d = rng.uniform(-5, 5, (n, 6))
    qdd = qdd_d + KV * (qd_d - qd) + KP * (q_d - q)  # Eq. 13
    tau = torques(graph, inputs_of(q, qd, q_d, qd_d, qdd_d))
    np.testing.assert_allclose(tau, rne(puma560(), q, qd, qdd), rtol=1e-10, atol=0)


def test_lowering_is_structural_and_fold_changes_only_opacity(example_text):
    folded = lower_source(example_text, fold=True).graph
    opaque = lower_source(example_text, fold=False).graph
    counts = op_counts(folded)
    assert counts == op_counts(opaque)
    assert {k: counts[k] for k in RAW_COUNTS} == RAW_COUNTS
    assert not any(d["opaque"] for _, d in folded.nodes(data=True))
    named = [d for _, d in opaque.nodes(data=True) if d["op"] == "const" and d["name"]]
    assert named and all(d["opaque"] for d in named)


def test_pretty_print_round_trip(example_text):
    program = parse(example_text)
    assert parse(pretty(program)) == program
    assert pretty(parse(pretty(program))) == pretty(program)


def test_defines_override_gains_and_parameters(example_text):
    g = lower_source(example_text, defines={"Kp": 50.0, "m[2]": 18.0}).graph
    q_d, qd_d = CHECK_Q + 0.01, CHECK_QD + 0.02
    tau = torques(g, inputs_of(CHECK_Q, CHECK_QD, q_d, qd_d, CHECK_QDD))
    kv = 2 * np.sqrt(50.0)  # const Kv = 2*sqrt(Kp) follows the define
    qdd = CHECK_QDD + kv * (qd_d - CHECK_QD) + 50.0 * (q_d - CHECK_Q)
    robot = puma560()
    heavier = replace(robot, m=np.where(np.arange(6) == 1, 18.0, robot.m))
    np.testing.assert_allclose(tau[0], rne(heavier, CHECK_Q, CHECK_QD, qdd), rtol=1e-10)
