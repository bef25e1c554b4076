"""Recursive Newton-Euler (Eqs. 3-9): the issue's check value, batch shapes, gravity forms."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from apacc.dynamics import rne
from apacc.errors import ApaccError

CHECK_Q = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
CHECK_QD = [0.5, -0.3, 0.2, 0.1, 0.4, -0.6]
CHECK_QDD = [0.2, 0.1, -0.3, 0.5, 0.2, 0.1]
CHECK_TAU = [0.617168908, 32.5002577, -4.01923225, 3.53901577e-3, -2.31539701e-2, 1.83646009e-5]


def test_issue_check_value(puma):
    tau = rne(puma, CHECK_Q, CHECK_QD, CHECK_QDD)
    assert tau.shape == (6,)
    np.testing.assert_allclose(tau, CHECK_TAU, rtol=1e-8, atol=0)


def test_batch_rows_equal_single_calls(puma, make_states):
    q, qd, qdd = make_states(1, 6, 5)
    batch = rne(puma, q, qd, qdd)
    assert batch.shape == (5, 6)
    for row in range(5):
        np.testing.assert_array_equal(batch[row], rne(puma, q[row], qd[row], qdd[row]))


def test_leading_shapes_broadcast(puma, make_states):
    q, qd, qdd = make_states(2, 6, 12)
    grid = rne(puma, q.reshape(3, 4, 6), qd.reshape(3, 4, 6), qdd.reshape(3, 4, 6))
    assert grid.shape == (3, 4, 6)
    np.testing.assert_allclose(grid.reshape(12, 6), rne(puma, q, qd, qdd), rtol=1e-15, atol=0)
    shared = rne(puma, q, CHECK_QD, CHECK_QDD)
    assert shared.shape == (12, 6)
    np.testing.assert_allclose(shared[3], rne(puma, q[3], CHECK_QD, CHECK_QDD), rtol=1e-15)
    assert rne(puma, np.zeros((0, 6)), np.zeros(6), np.zeros(6)).shape == (0, 6)


@pytest.mark.parametrize(
    ("q", "qd", "message"),
    [
        (np.zeros(5), np.zeros(6), r"q has shape \(5,\); expected \(6,\) or \(batch, 6\)"),
        (0.0, np.zeros(6), r"q has shape \(\); expected"),
        (np.zeros((2, 6)), np.zeros((3, 6)), "joint vectors do not broadcast"),
    ],
)
def test_bad_shapes_are_apacc_errors(puma, q, qd, message):
    with pytest.raises(ApaccError, match=message):
        rne(puma, q, qd, np.zeros(6))


def test_gravity_argument_forms(puma):
    default = rne(puma, CHECK_Q, CHECK_QD, CHECK_QDD)
    np.testing.assert_array_equal(default, rne(puma, CHECK_Q, CHECK_QD, CHECK_QDD, gravity=9.81))
    np.testing.assert_array_equal(
        default, rne(puma, CHECK_Q, CHECK_QD, CHECK_QDD, gravity=[0.0, 0.0, 9.81])
    )
    weightless = rne(dataclasses.replace(puma, g=0.0), CHECK_Q, CHECK_QD, CHECK_QDD)
    np.testing.assert_array_equal(weightless, rne(puma, CHECK_Q, CHECK_QD, CHECK_QDD, gravity=0))
    with pytest.raises(ApaccError, match="gravity must be a finite scalar or 3-vector"):
        rne(puma, CHECK_Q, CHECK_QD, CHECK_QDD, gravity=[0.0, 9.81])


def test_torque_is_affine_in_gravity(puma, make_states):
    """Gravity enters only as the base acceleration, so tau(g) = tau(0) + g * (static load/g)."""
    q, qd, qdd = make_states(3, 6, 50)
    dynamic = rne(puma, q, qd, qdd, gravity=0.0)
    static = rne(puma, q, np.zeros(6), np.zeros(6))
    np.testing.assert_allclose(rne(puma, q, qd, qdd), dynamic + static, rtol=0, atol=1e-12)
    np.testing.assert_allclose(
        rne(puma, q, qd, qdd, gravity=2 * 9.81), dynamic + 2 * static, rtol=0, atol=1e-12
    )


def test_rest_without_gravity_needs_no_torque(make_robot):
    robot = make_robot(4, n=5)
    assert np.all(rne(robot, np.ones(5), np.zeros(5), np.zeros(5), gravity=0.0) == 0.0)


def test_shoulder_height_does_not_change_torques(puma, make_states):
    """d_1 only lifts the whole arm along joint 1's axis and gravity: no torque may change."""
    q, qd, qdd = make_states(5, 6, 50)
    lifted = dataclasses.replace(puma, d=np.array(puma.d) + [0.3, 0, 0, 0, 0, 0])
    np.testing.assert_allclose(rne(lifted, q, qd, qdd), rne(puma, q, qd, qdd), rtol=0, atol=1e-12)


def test_massless_links_beyond_the_last_change_nothing(puma, make_states):
    """A seventh link with no mass and no inertia adds a zero torque and leaves the rest alone."""
    q, qd, qdd = make_states(6, 7, 40)
    longer = dataclasses.replace(
        puma,
        a=np.append(puma.a, 0.3),
        alpha=np.append(puma.alpha, 0.7),
        d=np.append(puma.d, 0.2),
        m=np.append(puma.m, 0.0),
        rbar=np.vstack((puma.rbar, [0.1, 0.2, 0.3])),
        inertia=np.concatenate((puma.inertia, np.zeros((1, 3, 3)))),
    )
    tau = rne(longer, q, qd, qdd)
    np.testing.assert_allclose(tau[:, :6], rne(puma, q[:, :6], qd[:, :6], qdd[:, :6]), atol=1e-12)
    np.testing.assert_allclose(tau[:, 6], 0.0, rtol=0, atol=1e-15)
