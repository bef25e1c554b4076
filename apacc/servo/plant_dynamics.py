"""The plant's forward dynamics, vectorised over the links: what `Plant.hold` integrates.

`apacc.dynamics.forward_dynamics` gets D(q) and b(q, qd) from n + 1 calls of the link-frame
Newton-Euler recursion (Eqs. 3-9), a Python loop over the links each time; the closed loop
evaluates it 16 times a tick, and that loop was most of `apacc loop`'s time (issue 15).
Here the same quantities come from the base-frame form, in which every recursion over the
links is a cumulative sum (Spong, Hutchinson, Vidyasagar, "Robot Modeling and Control",
Sec. 7.4 and 7.5; docs/dynamics.md, "Forward dynamics"), so one evaluation is a fixed number
of numpy calls whatever n is.  With R_i = A_1 ... A_i (A_i = Rz(q_i) Rx(alpha_i), R_0 = 1),
the joint axes z_{i-1} = R_{i-1} e_z, the origins o_i = o_{i-1} + R_i p_i and the centres
of mass c_i = o_i + R_i rbar_i, all in the base frame:

  D(q)     = sum_i m_i Jv_i^T Jv_i + Jw_i^T (R_i I_i R_i^T) Jw_i,
             Jv_i[:, j] = z_{j-1} x (c_i - o_{j-1}),  Jw_i[:, j] = z_{j-1}   (j <= i)
  w_i      = sum_{j<=i} qd_j z_{j-1}                 wd_i = sum_{j<=i} w_{j-1} x qd_j z_{j-1}
  vd_i     = a_0 + sum_{j<=i} wd_j x r_j + w_j x (w_j x r_j),   r_j = o_j - o_{j-1}
  F_i      = m_i (vd_i + wd_i x (c_i - o_i) + w_i x (w_i x (c_i - o_i)))
  N_i      = I_i^0 wd_i + w_i x (I_i^0 w_i)
  b_i      = z_{i-1} . sum_{k>=i} (N_k + (c_k - o_{i-1}) x F_k)      (qdd = 0, a_0 = (0, 0, g))
  qdd      = D(q)^{-1} (tau - b(q, qd))

It agrees with `apacc.dynamics.forward_dynamics` to rounding (tests/servo/
test_plant_dynamics.py) and shares with it only the skew-matrix helpers of
apacc/dynamics/rne.py.
"""

from __future__ import annotations

import numpy as np

from apacc.dynamics import Robot
from apacc.dynamics.rne import apply, skew
from apacc.dynamics.robot import base_acceleration


def _shifted(x: np.ndarray) -> np.ndarray:
    """x moved one link outward along axis 1, zero for the first link: x_{i-1}."""
    out = np.zeros_like(x)
    out[:, 1:] = x[:, :-1]
    return out


def _outboard(x: np.ndarray) -> np.ndarray:
    """sum_{k>=i} x_k along axis 1."""
    return np.cumsum(x[:, ::-1], axis=1)[:, ::-1]


class ArmDynamics:
    """Forward dynamics qdd(q, qd, tau) of one all-revolute standard-DH `robot` under
    `gravity` (None: robot.g; a scalar g; or a 3-vector base acceleration, as in rne),
    with no joint offsets, friction or armature (`fits`)."""

    @staticmethod
    def fits(robot: Robot) -> bool:
        """Is `robot` of the form this model computes?  Any other arm (prismatic joints,
        modified DH, joint offsets, friction, armature) takes `apacc.dynamics.rk4_step`."""
        return (robot.joints == "R" * robot.n and robot.convention == "standard"
                and not any(np.any(getattr(robot, name))
                            for name in ("theta", "viscous", "coulomb", "armature")))

    def __init__(self, robot: Robot, gravity=None):
        n = robot.n
        self.n = n
        ca, sa = np.cos(robot.alpha), np.sin(robot.alpha)
        # A_i = cos q_i C_i + sin q_i S_i + K_i
        self._cos = np.zeros((n, 3, 3))
        self._sin = np.zeros((n, 3, 3))
        self._const = np.zeros((n, 3, 3))
        self._cos[:, 0, 0], self._cos[:, 1, 1], self._cos[:, 1, 2] = 1.0, ca, -sa
        self._sin[:, 0, 1], self._sin[:, 0, 2], self._sin[:, 1, 0] = -ca, sa, 1.0
        self._const[:, 2, 1], self._const[:, 2, 2] = sa, ca
        self._p = np.stack((robot.a, robot.d * sa, robot.d * ca), axis=-1)
        self._rbar = np.asarray(robot.rbar, dtype=float)
        self._inertia = np.asarray(robot.inertia, dtype=float)
        self._m = np.asarray(robot.m, dtype=float)
        self._a0 = np.asarray(base_acceleration(robot, gravity), dtype=float)
        # I_i = V_i diag(lambda_i) V_i^T, so z^T (R I_i R^T) z' = (V_i^T R^T z) . lambda_i
        # (V_i^T R^T z'): D is one weighted product S^T diag(weights) S of stacked Jacobians.
        eigenvalues, vectors = np.linalg.eigh(self._inertia)
        self._principal = np.swapaxes(vectors, -1, -2)  # V_i^T
        self._weights = np.concatenate((np.repeat(self._m, 3), eigenvalues.ravel()))
        self._lower = np.tril(np.ones((n, n)))  # [i, j]: joint j moves link i

    def _kinematics(self, q: np.ndarray):
        """Rotations R_i (rows, n, 3, 3); joint axes z_{i-1}, o_{i-1}, o_i, c_i, r_i (rows,
        n, 3)."""
        c, s = np.cos(q)[..., None, None], np.sin(q)[..., None, None]
        a = c * self._cos + s * self._sin + self._const
        rotation = np.empty_like(a)
        rotation[:, 0] = a[:, 0]
        for i in range(1, self.n):
            rotation[:, i] = rotation[:, i - 1] @ a[:, i]
        axes = np.empty(q.shape + (3,))
        axes[:, 0] = (0.0, 0.0, 1.0)
        axes[:, 1:] = rotation[:, :-1, :, 2]
        steps = apply(rotation, self._p)
        origins = np.cumsum(steps, axis=1)
        centres = origins + apply(rotation, self._rbar)
        return rotation, axes, _shifted(origins), origins, centres, steps

    def accelerations(self, q, qd, tau) -> np.ndarray:
        """qdd solving D(q) qdd = tau - b(q, qd), for (n,) or (rows, n) arrays."""
        q, qd, tau = (np.asarray(x, dtype=float) for x in (q, qd, tau))
        single = q.ndim == 1
        q, qd, tau = (np.atleast_2d(x) for x in (q, qd, tau))
        rows, n = q.shape
        rotation, axes, previous, origins, centres, steps = self._kinematics(q)
        axis_skew = skew(axes)

        # D(q) = S^T diag(weights) S, S the stacked Jv_i (rows 3i..3i+2) and V_i^T R_i^T Jw_i.
        linear = apply(axis_skew[:, None], centres[:, :, None] - previous[:, None])
        angular = np.matmul(self._principal @ np.swapaxes(rotation, -1, -2),
                            np.swapaxes(axes, 1, 2)[:, None])  # [row, i, xyz, j]
        stacked = np.concatenate(
            (np.swapaxes(linear, 2, 3) * self._lower[:, None, :],
             angular * self._lower[:, None, :]), axis=1).reshape(rows, 6 * n, n)
        mass = np.swapaxes(stacked, 1, 2) @ (stacked * self._weights[:, None])

        # b(q, qd): the base-frame recursion with qdd = 0 and gravity as a base acceleration.
        spin = qd[..., None] * axes
        w = np.cumsum(spin, axis=1)
        w_skew = skew(w)
        wd = np.cumsum(apply(_shifted(w_skew), spin), axis=1)
        turn = skew(wd) + w_skew @ w_skew  # x -> wd x x + w x (w x x)
        vd = self._a0 + np.cumsum(apply(turn, steps), axis=1)
        force = self._m[:, None] * (vd + apply(turn, centres - origins))
        inertia = rotation @ self._inertia @ np.swapaxes(rotation, -1, -2)
        moment = (apply(inertia, wd) + apply(w_skew, apply(inertia, w))
                  + apply(skew(centres), force))
        force_out = _outboard(force)
        moment_out = _outboard(moment) - apply(skew(previous), force_out)
        bias = np.sum(axes * moment_out, axis=-1)

        qdd = np.linalg.solve(mass, (tau - bias)[..., None])[..., 0]
        return qdd[0] if single else qdd

    def rk4_step(self, q, qd, tau, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """(q, qd) after one classical RK4 step of length dt with tau held constant (the same
        step as apacc.dynamics.rk4_step)."""
        accel = self.accelerations
        a1 = accel(q, qd, tau)
        q2, v2 = q + 0.5 * dt * qd, qd + 0.5 * dt * a1
        a2 = accel(q2, v2, tau)
        q3, v3 = q + 0.5 * dt * v2, qd + 0.5 * dt * a2
        a3 = accel(q3, v3, tau)
        q4, v4 = q + dt * v3, qd + dt * a3
        a4 = accel(q4, v4, tau)
        return (q + dt / 6.0 * (qd + 2.0 * v2 + 2.0 * v3 + v4),
                qd + dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4))
