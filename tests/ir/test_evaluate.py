"""The float64 and APAC-arithmetic evaluators (docs/ir.md, "Evaluators")."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from irkit import Builder, random_dags, sample_inputs

from apacc import arith
from apacc.errors import ApaccError
from apacc.ir import graph as ir
from apacc.ir.evaluate import evaluate_apac, evaluate_float64


def small_graph():
    """y = -(x * 0.1) + x,  z = x * p + 3   (p an opaque constant)."""
    b = Builder()
    x = b.inp("x")
    y = b.add(b.neg(b.mul(x, b.const(0.1))), x)
    z = b.add(b.mul(x, b.const(1.7, opaque=True, name="p")), b.const(3.0))
    b.out("y", y)
    b.out("z", z)
    return b.g


def test_float64_batch_and_scalars():
    got = evaluate_float64(small_graph(), {"x": np.array([1.0, 2.0, -4.0])})
    np.testing.assert_array_equal(got["y"], [1 - 0.1, 2 - 0.2, -4 + 0.4])
    np.testing.assert_array_equal(got["z"], [1.7 + 3, 3.4 + 3, -6.8 + 3])
    assert list(got) == ["y", "z"]
    assert evaluate_float64(small_graph(), {"x": 2.0})["z"].shape == (1,)


def test_scalar_inputs_broadcast_along_the_batch():
    b = Builder()
    b.out("s", b.add(b.inp("a"), b.inp("b")))
    got = evaluate_float64(b.g, {"a": [1.0, 2.0], "b": 10.0})
    np.testing.assert_array_equal(got["s"], [11.0, 12.0])


def test_missing_input_is_a_clear_error():
    with pytest.raises(ApaccError, match="missing input value for 'x'"):
        evaluate_float64(small_graph(), {"q": 1.0})
    with pytest.raises(ApaccError, match="missing input"):
        evaluate_apac(small_graph(), {})


def test_bad_shapes_are_errors():
    b = Builder()
    b.out("s", b.add(b.inp("a"), b.inp("b")))
    with pytest.raises(ApaccError, match="differ in length"):
        evaluate_float64(b.g, {"a": [1.0, 2.0], "b": [1.0, 2.0, 3.0]})
    with pytest.raises(ApaccError, match="1-D"):
        evaluate_apac(b.g, {"a": [[1.0]], "b": 1.0})


def test_extra_inputs_are_ignored():
    assert set(evaluate_float64(small_graph(), {"x": 1.0, "unused": 5.0})) == {"y", "z"}


def test_apac_matches_a_direct_scalar_computation():
    x = np.array([1.0, 2.0, -4.0, 1e-3, 12345.678])
    got = evaluate_apac(small_graph(), {"x": x})
    w = arith.words
    xw = w(x)
    prod = arith.mu_mul(xw, w(0.1))
    y = arith.au_add(arith.mu_mul(prod, w(-1.0)), xw)
    z = arith.au_add(arith.mu_mul(xw, w(1.7)), w(3.0))
    assert got["y"].dtype == np.uint32
    np.testing.assert_array_equal(got["y"], y)
    np.testing.assert_array_equal(got["z"], z)


def test_neg_is_one_multiply_by_minus_one():
    b = Builder()
    b.out("n", b.neg(b.inp("x")))
    x = np.array([1.5, -2.25, 0.0])
    np.testing.assert_array_equal(evaluate_apac(b.g, {"x": x})["n"], arith.words(-x))


def _float32_reference(g, inputs):
    value = {}
    out = {}
    for n in ir.topological(g):
        d = g.nodes[n]
        a = [value[k] for k in d["args"]]
        if d["op"] == "input":
            value[n] = np.asarray(inputs[d["name"]], dtype=np.float32)
        elif d["op"] == "const":
            value[n] = np.float32(d["value"])
        elif d["op"] == "add":
            value[n] = np.float32(a[0] + a[1])
        elif d["op"] == "mul":
            value[n] = np.float32(a[0] * a[1])
        elif d["op"] == "neg":
            value[n] = np.float32(a[0] * np.float32(-1.0))
        else:
            out[d["name"]] = np.atleast_1d(a[0])
    return out


@settings(max_examples=60, deadline=None)
@given(random_dags(max_ops=25))
def test_ieee_mode_equals_numpy_float32(g):
    inputs = sample_inputs(rows=8, seed=3)
    got = evaluate_apac(g, inputs, ieee=True)
    want = _float32_reference(g, inputs)
    for name, words in got.items():
        ref = np.broadcast_to(want[name], words.shape).astype(np.float32)
        np.testing.assert_array_equal(arith.values(words), ref.astype(np.float64))


@settings(max_examples=60, deadline=None)
@given(random_dags(max_ops=25), st.integers(0, 2**16))
def test_apac_is_close_to_float64(g, seed):
    inputs = sample_inputs(rows=8, seed=seed)
    exact = evaluate_float64(g, inputs)
    words = evaluate_apac(g, inputs)
    from irkit import term_magnitudes
    scale = term_magnitudes(g, inputs)
    for name in exact:
        err = np.abs(arith.values(words[name]) - exact[name])
        assert np.all(err <= 1e-4 * (scale[name] + 1e-30))


def test_a_dead_node_is_not_evaluated_so_it_cannot_overflow():
    """Like the machine, which never runs a dead op: a product no output reads may
    overflow float32 without an error (hypothesis found such a graph, where the simulator
    ran and the evaluator raised)."""
    g = ir.new_graph()
    x = ir.add_node(g, "input", name="x")
    big = ir.add_node(g, "const", value=3e38)
    ir.add_node(g, "mul", (big, big))  # read by nothing
    ir.add_node(g, "output", (ir.add_node(g, "add", (x, x)),), name="y")
    assert arith.values(evaluate_apac(g, {"x": [1.5]})["y"]).tolist() == [3.0]
    assert evaluate_float64(g, {"x": [1.5]})["y"].tolist() == [3.0]
