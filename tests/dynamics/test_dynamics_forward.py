"""The simulated plant of issue 7: mass matrix, bias torque, forward dynamics and RK4."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from apacc.dynamics import (
    Robot,
    bias_torque,
    coriolis_le,
    forward_dynamics,
    kinetic_energy,
    mass_matrix,
    potential_energy,
    rk4_step,
    rne,
)
from apacc.errors import ApaccError


def test_forward_dynamics_inverts_rne_on_the_puma(puma, make_states):
    q, qd, qdd = make_states(20, 6, 1000)
    tau = rne(puma, q, qd, qdd)
    solved = forward_dynamics(puma, q, qd, tau)
    np.testing.assert_allclose(solved, qdd, rtol=0, atol=1e-8)
    residual = rne(puma, q, qd, solved) - tau
    scale = np.max(np.abs(tau), axis=1, keepdims=True)
    assert np.all(np.abs(residual) <= 1e-10 * scale)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_forward_dynamics_inverts_rne_on_random_arms(make_robot, make_states, seed):
    robot = make_robot(seed)
    q, qd, tau = make_states(seed, robot.n, 10)
    qdd = forward_dynamics(robot, q, qd, tau)
    scale = np.max(np.abs(tau), axis=1, keepdims=True)
    assert np.all(np.abs(rne(robot, q, qd, qdd) - tau) <= 1e-10 * scale)


def test_bias_torque_is_rne_without_acceleration(puma, make_states):
    q, qd, _ = make_states(21, 6, 100)
    np.testing.assert_array_equal(bias_torque(puma, q, qd), rne(puma, q, qd, np.zeros(6)))
    np.testing.assert_allclose(
        bias_torque(puma, q, qd, gravity=0.0), coriolis_le(puma, q, qd), rtol=0, atol=1e-12
    )


def test_shapes_of_single_and_batched_calls(puma, make_states):
    q, qd, tau = make_states(22, 6, 3)
    assert mass_matrix(puma, q[0]).shape == (6, 6)
    assert mass_matrix(puma, q).shape == (3, 6, 6)
    assert bias_torque(puma, q[0], qd[0]).shape == (6,)
    assert forward_dynamics(puma, q, qd, tau).shape == (3, 6)
    assert forward_dynamics(puma, q[1], qd[1], tau[1]).shape == (6,)
    np.testing.assert_allclose(
        forward_dynamics(puma, q[1], qd[1], tau[1]), forward_dynamics(puma, q, qd, tau)[1]
    )
    single = rk4_step(puma, q[0], qd[0], tau[0], 1e-3)
    batch = rk4_step(puma, q, qd, tau, 1e-3)
    assert single[0].shape == single[1].shape == (6,)
    assert batch[0].shape == batch[1].shape == (3, 6)
    np.testing.assert_allclose(single[0], batch[0][0], rtol=1e-14)


def test_rk4_is_exact_for_constant_acceleration():
    """One link turning about the vertical: D is constant and gravity does no work, so a
    constant torque gives constant acceleration, which RK4 integrates without error."""
    wheel = Robot(
        a=[0.5],
        alpha=[0.3],
        d=[0.2],
        m=[2.0],
        rbar=[(0.1, -0.2, 0.05)],
        inertia=[np.diag([0.1, 0.2, 0.3])],
    )
    q, qd, tau, dt = np.array([0.4]), np.array([-1.5]), np.array([2.5]), 0.05
    accel = tau[0] / mass_matrix(wheel, q)[0, 0]
    q_next, qd_next = rk4_step(wheel, q, qd, tau, dt)
    np.testing.assert_allclose(q_next, q + qd * dt + 0.5 * accel * dt**2, rtol=1e-14)
    np.testing.assert_allclose(qd_next, qd + accel * dt, rtol=1e-14)


def test_rk4_rejects_a_non_finite_step(puma):
    with pytest.raises(ApaccError, match="rk4_step: dt must be a finite number"):
        rk4_step(puma, np.zeros(6), np.zeros(6), np.zeros(6), float("nan"))


def _coast(robot, q, qd, dt, duration, gravity=None):
    """Integrate the unactuated arm; return (q, qd) at the end."""
    for _ in range(int(round(duration / dt))):
        q, qd = rk4_step(robot, q, qd, np.zeros(robot.n), dt, gravity=gravity)
    return q, qd


def _energy(robot, q, qd, gravity=None):
    return kinetic_energy(robot, q, qd) + potential_energy(robot, q, gravity=gravity)


def test_unactuated_puma_conserves_energy_and_base_momentum(puma):
    """tau = 0 with gravity on: K + P is conserved, with an error that falls like dt^4; and
    q_1 is cyclic (gravity is along joint 1's axis), so p_1 = (D qd)_1 is conserved too."""
    rng = np.random.default_rng(23)
    q0, qd0 = rng.uniform(-1.0, 1.0, (4, 6)), rng.uniform(-1.0, 1.0, (4, 6))
    energy0 = _energy(puma, q0, qd0)
    kinetic0 = kinetic_energy(puma, q0, qd0)
    momentum0 = np.einsum("zk,zk->z", mass_matrix(puma, q0)[:, 0], qd0)
    drift = {}
    for dt in (4e-3, 2e-3):
        q, qd = _coast(puma, q0, qd0, dt, 0.4)
        assert np.max(np.abs(q - q0)) > 0.2
        drift[dt] = np.max(np.abs(_energy(puma, q, qd) - energy0) / kinetic0)
        momentum = np.einsum("zk,zk->z", mass_matrix(puma, q)[:, 0], qd)
        np.testing.assert_allclose(momentum, momentum0, rtol=0, atol=1e-6)
    assert drift[2e-3] < 1e-7
    assert drift[4e-3] / drift[2e-3] > 10.0


def test_unactuated_weightless_arm_conserves_kinetic_energy(make_robot):
    robot = make_robot(24, n=4)
    rng = np.random.default_rng(24)
    q0, qd0 = rng.uniform(-1.0, 1.0, (3, 4)), rng.uniform(-3.0, 3.0, (3, 4))
    q, qd = _coast(robot, q0, qd0, 1e-3, 0.2, gravity=0.0)
    assert np.max(np.abs(q - q0)) > 0.2
    np.testing.assert_allclose(
        kinetic_energy(robot, q, qd), kinetic_energy(robot, q0, qd0), rtol=1e-8
    )
