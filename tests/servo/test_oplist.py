"""Straight-line op lists: checks at construction, counts, and the two evaluators."""

from __future__ import annotations

import numpy as np
import pytest

from apacc import arith
from apacc.errors import ApaccError
from apacc.servo.oplist import Op, OpList, OpListBuilder


def _axpy() -> OpList:
    b = OpListBuilder(("x", "y"))
    b.mul("x", 3.0, out="x3")
    b.add("x3", "y", out="out")
    b.add("out", 0.5)
    return b.build(("out", "t3"))


def test_counts_constants_and_listing():
    ops = _axpy()
    assert ops.counts() == {"add": 2, "mul": 1}
    assert ops.constants() == (3.0, 0.5)
    assert ops.listing() == "x3 = x * 3.0\nout = x3 + y\nt3 = out + 0.5"


def test_float64_and_apac_evaluate_the_same_ops():
    x = np.array([[1.0, -2.5], [0.1, 7.0]])
    y = np.array([[0.25, 1.0], [-3.0, 0.0]])
    f = _axpy().run_float64({"x": x, "y": y})
    a = _axpy().run_apac(
        {"x": arith.words(x).reshape(x.shape), "y": arith.words(y).reshape(y.shape)}
    )
    np.testing.assert_array_equal(f["out"], 3.0 * x + y)
    assert a["out"].shape == x.shape and a["out"].dtype == np.uint32
    np.testing.assert_allclose(arith.values(a["t3"]), f["t3"], rtol=1e-6)
    # the APAC result is the arith module's, op by op
    expect = arith.au_add(arith.mu_mul(arith.words(x), arith.words(3.0)), arith.words(y))
    np.testing.assert_array_equal(a["out"].reshape(-1), expect.reshape(-1))


@pytest.mark.parametrize(
    ("inputs", "ops", "outputs", "message"),
    [
        (("x",), (Op("add", "y", "x", "z"),), ("y",), "reads 'z' before it is set"),
        (("x",), (Op("add", "x", "x", 1.0),), ("x",), "assigns 'x' a second time"),
        (("x",), (Op("sub", "y", "x", 1.0),), ("y",), "unknown op kind 'sub'"),
        (("x",), (), ("y",), "outputs never set: y"),
        (("x", "x"), (), ("x",), "repeated input name"),
    ],
)
def test_bad_programs_are_rejected(inputs, ops, outputs, message):
    with pytest.raises(ApaccError, match=message):
        OpList(inputs, ops, outputs)


def test_missing_input_and_apac_only():
    ops = _axpy()
    with pytest.raises(ApaccError, match="missing inputs: y"):
        ops.run_float64({"x": np.ones(2)})
    guarded = OpList(ops.inputs, ops.ops, ops.outputs, apac_only=True)
    with pytest.raises(ApaccError, match="relies on APAC truncation"):
        guarded.run_float64({"x": np.ones(2), "y": np.ones(2)})
