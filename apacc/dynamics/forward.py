"""The simulated plant: D(q), bias torque, forward dynamics and RK4 from the N-E code.

Issue 7's closed loop integrates the arm with these (docs/dynamics.md, "Forward dynamics").
Everything comes from calls of Eqs. 3-9 (rne.py):

  D(q) e_k       = rne(q, 0, e_k) with gravity off     (column k of the mass matrix)
  b(q, qd)       = rne(q, qd, 0) with gravity on       (Coriolis, centrifugal and gravity)
  qdd            = D(q)^{-1} (tau - b(q, qd))

and one classical fourth-order Runge-Kutta step integrates (q, qd) with tau held constant
(a zero-order hold).  All functions take (n,) or (batch, n) joint vectors.
"""

from __future__ import annotations

import numpy as np

from apacc.dynamics.rne import rne_rows
from apacc.dynamics.robot import Robot, base_acceleration, joint_rows
from apacc.errors import ApaccError


def _mass_and_bias_rows(
    robot: Robot, q: np.ndarray, qd: np.ndarray, gravity
) -> tuple[np.ndarray, np.ndarray]:
    """D (rows, n, n) and b (rows, n) from a single rne call of rows * (n + 1) states."""
    rows, n = q.shape
    states = n + 1
    q_all = np.repeat(q[:, None, :], states, axis=1)
    qd_all = np.zeros((rows, states, n))
    qd_all[:, n] = qd
    qdd_all = np.zeros((rows, states, n))
    qdd_all[:, :n] = np.eye(n)
    accel = np.zeros((rows, states, 3))
    accel[:, n] = base_acceleration(robot, gravity)
    tau = rne_rows(
        robot,
        q_all.reshape(-1, n),
        qd_all.reshape(-1, n),
        qdd_all.reshape(-1, n),
        accel.reshape(-1, 3),
    ).reshape(rows, states, n)
    return np.swapaxes(tau[:, :n], 1, 2), tau[:, n]


def mass_matrix(robot: Robot, q) -> np.ndarray:
    """D(q) from n unit-acceleration rne calls (qd = 0, gravity off): (n, n) or (batch, n, n)."""
    lead, (q2,) = joint_rows(robot, q=q)
    d, _ = _mass_and_bias_rows(robot, q2, np.zeros_like(q2), 0.0)
    return d.reshape(lead + (robot.n, robot.n))


def bias_torque(robot: Robot, q, qd, gravity=None) -> np.ndarray:
    """b(q, qd) = H(q, qd) + G(q) = rne(q, qd, 0): shape (n,) or (batch, n)."""
    lead, (q2, qd2) = joint_rows(robot, q=q, qd=qd)
    tau = rne_rows(robot, q2, qd2, np.zeros_like(q2), base_acceleration(robot, gravity))
    return tau.reshape(lead + (robot.n,))


def forward_dynamics(robot: Robot, q, qd, tau, gravity=None) -> np.ndarray:
    """Joint accelerations qdd solving D(q) qdd = tau - b(q, qd): shape (n,) or (batch, n)."""
    lead, (q2, qd2, tau2) = joint_rows(robot, q=q, qd=qd, tau=tau)
    d, bias = _mass_and_bias_rows(robot, q2, qd2, gravity)
    qdd = np.linalg.solve(d, (tau2 - bias)[:, :, None])[:, :, 0]
    return qdd.reshape(lead + (robot.n,))


def rk4_step(robot: Robot, q, qd, tau, dt: float, gravity=None) -> tuple[np.ndarray, np.ndarray]:
    """(q, qd) after one classical RK4 step of length dt with tau held constant over the step."""
    if not np.isfinite(dt):
        raise ApaccError(f"rk4_step: dt must be a finite number of seconds, got {dt!r}")
    q0 = np.asarray(q, dtype=float)
    v0 = np.asarray(qd, dtype=float)

    def accel(position, velocity):
        return forward_dynamics(robot, position, velocity, tau, gravity)

    a1 = accel(q0, v0)
    q2, v2 = q0 + 0.5 * dt * v0, v0 + 0.5 * dt * a1
    a2 = accel(q2, v2)
    q3, v3 = q0 + 0.5 * dt * v2, v0 + 0.5 * dt * a2
    a3 = accel(q3, v3)
    q4, v4 = q0 + dt * v3, v0 + dt * a3
    a4 = accel(q4, v4)
    q_next = q0 + dt / 6.0 * (v0 + 2.0 * v2 + 2.0 * v3 + v4)
    qd_next = v0 + dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
    return q_next, qd_next
