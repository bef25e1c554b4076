"""Double cross products lowered as one matrix (apacc/frontend/crosses.py): the values
are those of the cross products written out, the matrix is built once for every r it
serves, and a pair written for one r only is lowered as written."""

from __future__ import annotations

import numpy as np
from conftest import lowered, run

from apacc.diagnostics import Diagnostics
from apacc.frontend.crosses import shared_pairs
from apacc.frontend.parser import parse_into
from apacc.ir import graph as ir
from apacc.ir.passes import run_pipeline

HEAD = """\
input w[1..3], wd[1..3]
output y[1..6]
const r = vec3(0.25, -0.5, 2)
const rbar = vec3(-1.5, 0.125, 0.75)
def keep(v) = v
W = vec3(w[1], w[2], w[3])
WD = vec3(wd[1], wd[2], wd[3])
"""
TWO = HEAD + """\
A = cross(W, cross(W, r)) + cross(WD, r)
B = cross(WD, rbar) + cross(W, cross(W, rbar))
"""
AS_WRITTEN = HEAD + """\
A = keep(cross(W, cross(W, r))) + cross(WD, r)
B = cross(WD, rbar) + keep(cross(W, cross(W, rbar)))
"""
OUT = """\
y[1] = dot(A, vec3(1, 0, 0))
y[2] = dot(A, vec3(0, 1, 0))
y[3] = dot(A, vec3(0, 0, 1))
y[4] = dot(B, vec3(1, 0, 0))
y[5] = dot(B, vec3(0, 1, 0))
y[6] = dot(B, vec3(0, 0, 1))
"""


def expected(w: np.ndarray, wd: np.ndarray) -> np.ndarray:
    r, rbar = np.array([0.25, -0.5, 2]), np.array([-1.5, 0.125, 0.75])
    return np.concatenate([np.cross(w, np.cross(w, v)) + np.cross(wd, v) for v in (r, rbar)])


def values(g, w, wd) -> np.ndarray:
    out = run(g, **{f"w[{i + 1}]": w[i] for i in range(3)},
              **{f"wd[{i + 1}]": wd[i] for i in range(3)})
    return np.array([out[f"y[{i}]"] for i in range(1, 7)])


def test_the_matrix_form_computes_the_cross_products():
    rng = np.random.default_rng(7)
    g = lowered(TWO + OUT)
    for _ in range(20):
        w, wd = rng.normal(size=3), rng.normal(size=3)
        want = expected(w, wd)
        assert np.allclose(values(g, w, wd), want, rtol=1e-12, atol=1e-12 * np.abs(want).max())


def test_the_matrix_shared_by_two_vectors_saves_operations():
    matrix = run_pipeline(lowered(TWO + OUT))[0]
    written = run_pipeline(lowered(AS_WRITTEN + OUT))[0]
    m, w = ir.op_counts(matrix), ir.op_counts(written)
    assert m["mul_ops"] < w["mul_ops"] and m["add_ops"] <= w["add_ops"], (m, w)


def test_a_pair_written_for_one_vector_is_lowered_as_written():
    one = HEAD + "A = cross(W, cross(W, r)) + cross(WD, r)\nB = cross(WD, rbar)\n"
    kept = HEAD + "A = keep(cross(W, cross(W, r))) + cross(WD, r)\nB = cross(WD, rbar)\n"
    assert ir.op_counts(lowered(one + OUT)) == ir.op_counts(lowered(kept + OUT))


def parse(text: str):
    return parse_into(text, Diagnostics("t.apl", text))


def test_shared_pairs_are_found_in_the_source_either_order():
    assert shared_pairs(parse(TWO + OUT)) == {("W", "WD")}
    assert shared_pairs(parse(AS_WRITTEN + OUT)) == set()


def test_the_example_shares_one_matrix_per_link(example_text):
    assert shared_pairs(parse(example_text)) == {("w[i]", "wd[i]")}
