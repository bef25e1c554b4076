"""The chip's interpolation: forward differencing against the closed form (docs/servo.md)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from apacc import arith
from apacc.servo.interpolation import (
    TICK_UPDATE,
    closed_form_oplist,
    drift_bound,
    interpolate_apac,
    interpolate_float64,
    setup_oplist,
)
from apacc.servo.trajectory import Trajectory

# Stated drift of the APAC recurrence over one 28-tick segment of the default motion
# (measured 3.8e-6 rad, 3.6e-6 rad/s, 1.3e-5 rad/s^2; the bound is drift_bound's maximum).
Q_DRIFT = 1.5e-5
QD_DRIFT = 1.5e-5
QDD_DRIFT = 3e-5


def test_float64_forward_differencing_equals_the_closed_form(default):
    n = default.ticks_per_segment
    fd = interpolate_float64(default.coefficients(), default.tick, n)
    closed = default.desired(np.arange(default.ticks))
    for a, b in zip(fd, closed, strict=True):
        assert np.max(np.abs(a - b)) < 1e-9


def test_apac_drift_over_a_segment_is_bounded(default):
    n = default.ticks_per_segment
    words = default.host_word_table()
    exact = interpolate_float64(arith.values(words), default.tick, n)
    chip = interpolate_apac(words, default.tick, n)
    bounds = drift_bound(words, default.tick, n)
    for a, b, bound, stated in zip(
        chip, exact, bounds, (Q_DRIFT, QD_DRIFT, QDD_DRIFT), strict=True
    ):
        drift = np.abs(arith.values(a) - b).reshape(default.segments, n, -1).max(axis=1)
        assert np.all(drift <= bound)
        assert np.max(bound) < stated
    # each segment restarts from the host's words: no drift carried across set points
    q_chip = arith.values(chip[0]).reshape(default.segments, n, -1)
    np.testing.assert_array_equal(q_chip[:, 0], arith.values(words[..., 0]))


def test_closed_form_oplist_matches_float64(default):
    n = default.ticks_per_segment
    ops = closed_form_oplist(default.tick)
    coeffs = default.coefficients()[:, None, :, :]  # (K, 1, joints, 4)
    ticks = np.arange(n, dtype=np.float64)[None, :, None]
    inputs = {name: coeffs[..., i] for i, name in enumerate("abcd")} | {"n": ticks}
    inputs = {
        k: np.broadcast_to(v, (default.segments, n, default.joints)) for k, v in inputs.items()
    }
    out = ops.run_float64(inputs)
    closed = default.desired(np.arange(default.ticks))
    for name, ref in zip(("q", "v", "acc"), closed, strict=True):
        assert np.max(np.abs(out[name].reshape(ref.shape) - ref)) < 1e-9
    words = {k: arith.words(v).reshape(v.shape) for k, v in inputs.items()}
    chip = ops.run_apac(words)
    assert np.max(np.abs(arith.values(chip["q"]).reshape(closed[0].shape) - closed[0])) < 2e-6


def test_op_counts():
    assert setup_oplist(1e-3).counts() == {"mul": 7, "add": 5}
    assert TICK_UPDATE.counts() == {"mul": 0, "add": 6}
    assert closed_form_oplist(1e-3).counts() == {"mul": 7, "add": 7}


@settings(max_examples=40, deadline=None)
@given(
    arrays(np.float64, (3, 2), elements=st.floats(-3.0, 3.0)),
    arrays(np.float64, (3, 2), elements=st.floats(-2.5, 2.5)),
)
def test_random_segments(q, qd):
    t = Trajectory(q=q, qd=qd)
    n = t.ticks_per_segment
    closed = t.desired(np.arange(t.ticks))
    for a, b in zip(interpolate_float64(t.coefficients(), t.tick, n), closed, strict=True):
        assert np.max(np.abs(a - b)) < 1e-9
    words = t.host_word_table()
    exact = interpolate_float64(arith.values(words), t.tick, n)
    chip = interpolate_apac(words, t.tick, n)
    for a, b, bound in zip(chip, exact, drift_bound(words, t.tick, n), strict=True):
        drift = np.abs(arith.values(a) - b).reshape(t.segments, n, -1).max(axis=1)
        assert np.all(drift <= bound)
