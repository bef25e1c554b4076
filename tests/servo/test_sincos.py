"""On-chip sin/cos: error bound over the joint ranges in APAC arithmetic (docs/servo.md)."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from apacc import arith
from apacc.machine import APAC
from apacc.servo import sincos
from apacc.servo.sincos import Q_RANGE, SINCOS, sincos_apac, sincos_float64

# The stated bound: about 3 float32 ulps of 1 (2^-23 = 1.19e-7); measured 2.9e-7 (cos) and
# 2.3e-7 (sin) on 2,000,001 points of [-2 pi, 2 pi].
APAC_BOUND = 3.5e-7
FLOAT64_BOUND = 6e-8  # the approximation alone: below half an ulp of 1


def _errors(q: np.ndarray) -> tuple[float, float]:
    w = arith.words(q)
    exact = arith.values(w)
    c, s = sincos_apac(w)
    return (
        float(np.max(np.abs(arith.values(c) - np.cos(exact)))),
        float(np.max(np.abs(arith.values(s) - np.sin(exact)))),
    )


def test_dense_grid_over_the_joint_range():
    cos_error, sin_error = _errors(np.linspace(-Q_RANGE, Q_RANGE, 300_001))
    assert cos_error < APAC_BOUND and sin_error < APAC_BOUND


def test_rounding_boundaries_of_the_reduction():
    # q near odd multiples of pi/2, where k = round(q / pi) changes
    edges = np.array([(2 * m + 1) * math.pi / 2 for m in range(-2, 2)])
    q = (edges[:, None] + np.linspace(-1e-5, 1e-5, 2001)[None, :]).reshape(-1)
    cos_error, sin_error = _errors(q)
    assert cos_error < APAC_BOUND and sin_error < APAC_BOUND


@settings(max_examples=60, deadline=None)
@given(arrays(np.float64, 64, elements=st.floats(-Q_RANGE, Q_RANGE)))
def test_hypothesis_points(q):
    cos_error, sin_error = _errors(q)
    assert cos_error < APAC_BOUND and sin_error < APAC_BOUND


def test_float64_method_is_the_approximation_error_alone():
    q = np.linspace(-Q_RANGE, Q_RANGE, 200_001)
    c, s = sincos_float64(q)
    assert np.max(np.abs(c - np.cos(q))) < FLOAT64_BOUND
    assert np.max(np.abs(s - np.sin(q))) < FLOAT64_BOUND


def test_zero_is_exact():
    c, s = sincos_apac(arith.words(0.0))
    assert arith.values(c)[0] == 1.0 and arith.values(s)[0] == 0.0


def test_op_count_and_coefficients():
    assert SINCOS.counts() == {"mul": 16, "add": 18}
    assert SINCOS.apac_only
    for coeffs in (sincos.SIN_COEFFS, sincos.COS_COEFFS):
        assert coeffs[0] == 1.0
        assert all(float(np.float32(x)) == x for x in coeffs)
    assert abs(sincos.C1 + sincos.C2 - math.pi) < 1e-11
    assert (sincos.C1 * 2**14).is_integer()  # 16 significant bits: k C1 and q - k C1 exact


def test_c_and_s_are_readable_86_cycles_after_the_read_of_q():
    # the fill of every program that forms c and s on the chip (docs/servo.md); sigma r
    # is formed while the polynomials are evaluated: (r P(r^2)) sigma took 91 cycles
    readable = {"q": APAC.latency("input")}
    for op in SINCOS.ops:
        operands = [x for x in (op.a, op.b) if isinstance(x, str)]
        readable[op.out] = max(readable[x] for x in operands) + APAC.latency(op.kind)
    assert readable["c"] == readable["s"] == 86


def test_reduction_needs_truncation():
    # Round-to-nearest adds round z instead of flooring it: the wrong k, a wrong result.
    q = arith.words(np.linspace(-Q_RANGE, Q_RANGE, 1001))
    out = SINCOS.run_apac({"q": q}, ieee=True)
    assert np.max(np.abs(arith.values(out["c"]) - np.cos(arith.values(q)))) > 0.5
