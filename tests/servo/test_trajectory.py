"""The host's side: Hermite segments, host words, the default motion (docs/servo.md)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from apacc import arith
from apacc.dynamics import link_poses
from apacc.errors import ApaccError
from apacc.machine import APAC
from apacc.servo.sincos import Q_RANGE
from apacc.servo.trajectory import (
    HOME,
    WORDS_PER_JOINT,
    Trajectory,
    plan_point_to_point,
    ticks_per_period,
)

# PUMA 560 joint limits (deg) of Corke's Robotics Toolbox model
PUMA_LIMITS = np.radians(
    [(-160, 160), (-45, 225), (-225, 45), (-110, 170), (-100, 100), (-266, 266)]
)


def test_segments_match_position_and_velocity_at_both_ends(default):
    a, b, c, d = np.moveaxis(default.coefficients(), -1, 0)
    n = default.ticks_per_segment
    h = default.tick
    np.testing.assert_allclose(a, default.q[:-1], atol=1e-15)
    np.testing.assert_allclose(a + n * (b + n * (c + n * d)), default.q[1:], atol=1e-12)
    np.testing.assert_allclose(b / h, default.qd[:-1], atol=1e-12)
    np.testing.assert_allclose((b + n * (2 * c + 3 * n * d)) / h, default.qd[1:], atol=1e-9)


def test_desired_is_continuous_in_position_and_velocity(default):
    n = default.ticks_per_segment
    q, qd, _ = default.desired(np.arange(default.ticks + 1))
    np.testing.assert_allclose(q[::n], default.q, atol=1e-12)
    np.testing.assert_allclose(qd[::n], default.qd, atol=1e-9)
    # no jumps between ticks beyond what the speed allows
    assert np.max(np.abs(np.diff(q, axis=0))) < 1.01 * np.max(np.abs(qd)) * default.tick


def test_host_words_fit_the_input_buffer(default):
    words = default.host_words(3)
    assert words.dtype == np.uint32 and words.size == WORDS_PER_JOINT * default.joints
    assert words.size <= APAC.ib_depth
    np.testing.assert_array_equal(
        arith.values(words), np.float32(default.coefficients()[3]).reshape(-1)
    )
    with pytest.raises(ApaccError, match="out of range"):
        default.host_words(default.segments)


def test_default_motion_is_a_fast_rest_to_rest_puma_move(default, robot):
    assert default.name == "default" and 3.0 < default.duration < 4.5
    assert np.all(default.qd[0] == 0) and np.all(default.qd[-1] == 0)
    np.testing.assert_allclose(default.q[0], HOME)
    np.testing.assert_allclose(default.q[-1], HOME)
    q, qd, qdd = default.desired(np.arange(default.ticks + 1))
    peak = np.max(np.abs(qd), axis=0)
    assert np.all(peak > 1.0) and np.all(peak < 2.1)
    assert np.max(np.abs(qdd)) > 4.0
    assert np.all(q >= PUMA_LIMITS[:, 0]) and np.all(q <= PUMA_LIMITS[:, 1])
    assert np.max(np.abs(q)) <= Q_RANGE
    # the wrist stays well above the base
    assert np.min(link_poses(robot, default.q)[:, 4, 2, 3]) > 0.3


def test_plan_point_to_point_rests_at_every_pose():
    t = plan_point_to_point([(0.0, 0.0), (1.0, -1.0)], [10], hold_setpoints=2)
    assert t.segments == 2 + 10 + 2
    np.testing.assert_allclose(t.q[2], (0.0, 0.0))
    np.testing.assert_allclose(t.q[12], (1.0, -1.0))
    assert np.all(t.qd[[0, 1, 2, 12, 13, 14]] == 0)
    # quintic: peak speed 1.875 * distance / duration, at mid-move
    np.testing.assert_allclose(np.max(np.abs(t.qd[:, 0])), 1.875 / (10 * 0.028))


def test_ticks_per_period():
    assert ticks_per_period(0.028, 0.001) == 28
    assert ticks_per_period(0.028, 0.0005) == 56
    for period, tick in ((0.028, 0.003), (0.0, 0.001), (0.028, -1.0), (0.0004, 0.001)):
        with pytest.raises(ApaccError):
            ticks_per_period(period, tick)


@pytest.mark.parametrize(
    ("q", "qd", "message"),
    [
        (np.zeros((1, 6)), np.zeros((1, 6)), "need \\(set points >= 2"),
        (np.zeros((3, 6)), np.zeros((3, 5)), "qd has shape"),
        (np.full((3, 6), math.nan), np.zeros((3, 6)), "not finite"),
    ],
)
def test_bad_trajectories(q, qd, message):
    with pytest.raises(ApaccError, match=message):
        Trajectory(q=q, qd=qd)


def test_arrays_are_read_only(default):
    with pytest.raises(ValueError):
        default.q[0, 0] = 1.0
