"""The plant: energy conservation unactuated, zero-order hold, saturation (docs/servo.md)."""

from __future__ import annotations

import numpy as np
import pytest

from apacc.dynamics import bias_torque, rk4_step
from apacc.errors import ApaccError
from apacc.servo.plant import Plant
from apacc.servo.trajectory import HOME

MOVING = np.array([0.8, -0.6, 1.2, 1.5, -1.0, 2.0])


def test_unactuated_arm_conserves_energy(robot):
    plant = Plant(robot, HOME, MOVING, step=0.25e-3)
    start = plant.energy()
    energies = []
    for _ in range(25):
        plant.hold(np.zeros(6), 2e-3)
        energies.append(plant.energy())
    assert plant.time == pytest.approx(0.05)
    assert np.max(np.abs(np.array(energies) - start)) < 1e-9 * abs(start)
    assert np.max(np.abs(plant.q - HOME)) > 0.02  # it did move (and fall)


def test_gravity_torque_holds_the_arm_still(robot):
    plant = Plant(robot, HOME, np.zeros(6))
    plant.hold(bias_torque(robot, HOME, np.zeros(6)), 0.05)
    q, qd = plant.sample()
    assert np.max(np.abs(q - HOME)) < 1e-12 and np.max(np.abs(qd)) < 1e-12


def test_hold_is_equal_rk4_steps_of_at_most_step(robot):
    tau = np.array([1.0, -2.0, 0.5, 0.01, 0.0, 0.001])
    plant = Plant(robot, HOME, MOVING, step=0.4e-3)
    plant.hold(tau, 1e-3)  # three steps of 1/3 ms
    q, qd = np.array(HOME), MOVING
    for _ in range(3):
        q, qd = plant.dynamics.rk4_step(q, qd, tau, 1e-3 / 3)
    np.testing.assert_array_equal(plant.q, q)
    np.testing.assert_array_equal(plant.qd, qd)
    q, qd = np.array(HOME), MOVING
    for _ in range(3):  # the reference dynamics' RK4 step, to rounding
        q, qd = rk4_step(robot, q, qd, tau, 1e-3 / 3)
    np.testing.assert_allclose(plant.q, q, rtol=0, atol=1e-13)
    np.testing.assert_allclose(plant.qd, qd, rtol=0, atol=1e-11)


def test_sample_returns_copies(robot):
    plant = Plant(robot, HOME, MOVING)
    q, _ = plant.sample()
    q[0] = 99.0
    assert plant.q[0] == HOME[0]


def test_torque_limit_saturates(robot):
    plant = Plant(robot, HOME, np.zeros(6), torque_limit=[5, 5, 5, 1, 1, 1])
    np.testing.assert_array_equal(plant.applied([10, -10, 2, 0.5, -3, 0]), [5, -5, 2, 0.5, -1, 0])


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"step": 0.0}, "step must be > 0"),
        ({"torque_limit": 0.0}, "torque limits must be > 0"),
        ({"q": [0.0] * 5}, "q must be 6 finite numbers"),
        ({"qd": [np.nan] * 6}, "qd must be 6 finite numbers"),
    ],
)
def test_bad_plant_arguments(robot, kwargs, message):
    args = {"q": HOME, "qd": np.zeros(6)} | kwargs
    with pytest.raises(ApaccError, match=message):
        Plant(robot, **args)


def test_a_batch_of_arms_advances_like_each_arm_alone(robot):
    tau = np.array([[1.0, -2.0, 0.5, 0.01, 0.0, 0.001], [0.0, 30.0, 5.0, 0.0, 0.01, 0.0]])
    start = np.array([HOME, np.array(HOME) + 0.3])
    rates = np.array([MOVING, -MOVING])
    batch = Plant(robot, start, rates, torque_limit=[25, 25, 25, 1, 1, 1])
    batch.hold(tau, 2.5e-3)
    for row in range(2):
        alone = Plant(robot, start[row], rates[row], torque_limit=[25, 25, 25, 1, 1, 1])
        alone.hold(tau[row], 2.5e-3)
        np.testing.assert_allclose(batch.q[row], alone.q, rtol=0, atol=1e-14)
        np.testing.assert_allclose(batch.qd[row], alone.qd, rtol=0, atol=1e-12)
        assert batch.energy()[row] == pytest.approx(alone.energy(), rel=1e-12)
    np.testing.assert_array_equal(batch.applied(tau)[1], [0.0, 25.0, 5.0, 0.0, 0.01, 0.0])
    with pytest.raises(ApaccError, match="tau must be rows of 6 finite numbers"):
        batch.hold(np.zeros(6), 1e-3)
