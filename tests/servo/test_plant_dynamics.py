"""The plant's base-frame forward dynamics against the reference N-E dynamics (apacc.dynamics),
and the plant's integration error against a finer reference (docs/servo.md, "Plant")."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from apacc.dynamics import Robot, forward_dynamics, mass_matrix, puma560, rk4_step
from apacc.servo import JointPD, run_closed_loop
from apacc.servo.plant import DEFAULT_STEP
from apacc.servo.plant_dynamics import ArmDynamics
from apacc.servo.trajectory import Trajectory

finite = st.floats(-4.0, 4.0, allow_nan=False)
vectors = st.lists(finite, min_size=6, max_size=6).map(np.array)


@settings(max_examples=60, deadline=None)
@given(q=vectors, qd=vectors, tau=st.lists(st.floats(-80, 80), min_size=6, max_size=6))
def test_accelerations_equal_the_reference_dynamics(q, qd, tau):
    robot = puma560()
    expected = forward_dynamics(robot, q, qd, tau)
    got = ArmDynamics(robot).accelerations(q, qd, tau)
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-9 * np.max(np.abs(expected)))


def test_batches_gravity_and_an_asymmetric_robot_agree():
    rng = np.random.default_rng(3)
    n = 4
    inertia = rng.uniform(-0.2, 0.2, (n, 3, 3))
    inertia = inertia @ np.swapaxes(inertia, 1, 2) + 0.05 * np.eye(3)
    robot = Robot(a=rng.uniform(0, 0.5, n), alpha=rng.uniform(-2, 2, n),
                  d=rng.uniform(-0.3, 0.3, n), m=rng.uniform(0.5, 5, n),
                  rbar=rng.uniform(-0.2, 0.2, (n, 3)), inertia=inertia, g=9.81)
    q, qd, tau = (rng.uniform(-2, 2, (5, n)) for _ in range(3))
    for gravity in (None, 0.0, [1.0, -2.0, 3.0]):
        expected = forward_dynamics(robot, q, qd, tau, gravity)
        got = ArmDynamics(robot, gravity).accelerations(q, qd, tau)
        np.testing.assert_allclose(got, expected, rtol=1e-10, atol=1e-10)
    # qd = 0 and gravity off: qdd = D^-1 tau, so D itself agrees
    d = mass_matrix(robot, q[0])
    got = ArmDynamics(robot, 0.0).accelerations(q[0], np.zeros(n), d @ np.eye(n)[1])
    np.testing.assert_allclose(got, np.eye(n)[1], atol=1e-10)


def test_rk4_step_matches_the_reference_step():
    robot = puma560()
    q, qd, tau = np.full(6, 0.4), np.linspace(-1, 1, 6), np.linspace(5, -5, 6)
    ours = ArmDynamics(robot).rk4_step(q, qd, tau, 1e-3)
    theirs = rk4_step(robot, q, qd, tau, 1e-3)
    np.testing.assert_allclose(ours[0], theirs[0], atol=1e-14)
    np.testing.assert_allclose(ours[1], theirs[1], atol=1e-11)


@pytest.mark.slow
def test_default_step_integrates_the_loop_to_1e_11_rad_of_a_fine_reference(robot, default):
    """The loop's motion with the default step (one RK4 step per tick) against 1/16 tick."""
    piece = Trajectory(q=default.q[:3], qd=default.qd[:3], name="first two set points")
    fine = run_closed_loop(piece, JointPD(robot), robot, step=default.tick / 16)
    ours = run_closed_loop(piece, JointPD(robot), robot, step=DEFAULT_STEP)
    assert DEFAULT_STEP == default.tick
    assert np.max(np.abs(ours.q_actual - fine.q_actual)) < 1e-11
    assert np.max(np.abs(ours.qd_actual - fine.qd_actual)) < 1e-8


def test_offsets_friction_and_armature_agree_with_the_reference():
    """Joint offsets, viscous and Coulomb friction and armature take the fast path too."""
    base = puma560()
    robot = replace(base, theta=np.linspace(-0.5, 0.4, 6), viscous=np.linspace(0.5, 0.1, 6),
                    coulomb=np.linspace(0.3, 0.05, 6), armature=np.linspace(1.2, 0.2, 6))
    assert ArmDynamics.fits(robot)
    rng = np.random.default_rng(11)
    q, qd, tau = (rng.uniform(-2, 2, (7, 6)) for _ in range(3))
    expected = forward_dynamics(robot, q, qd, tau)
    np.testing.assert_allclose(ArmDynamics(robot).accelerations(q, qd, tau), expected,
                               rtol=1e-10, atol=1e-10 * np.max(np.abs(expected)))


def test_the_generated_code_is_kept_per_robot_and_gravity():
    """A second model of the same arm reuses its code; any other constant gets new code."""
    robot = puma560()
    heavy_robot = replace(robot, m=np.asarray(robot.m) * 1.1)
    first, again = ArmDynamics(robot), ArmDynamics(puma560())
    assert first._kernel is again._kernel and first.operations == 984
    heavier, no_gravity = ArmDynamics(heavy_robot), ArmDynamics(robot, 0.0)
    assert len({id(d._kernel) for d in (first, heavier, no_gravity)}) == 3
    q, qd, tau = np.full(6, 0.3), np.linspace(-1, 1, 6), np.linspace(5, -5, 6)
    for dynamics, model, gravity in ((heavier, heavy_robot, None), (no_gravity, robot, 0.0)):
        expected = forward_dynamics(model, q, qd, tau, gravity)
        np.testing.assert_allclose(dynamics.accelerations(q, qd, tau), expected, rtol=1e-10,
                                   atol=1e-10)
