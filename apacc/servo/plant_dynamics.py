"""The plant's forward dynamics in spatial vectors, vectorised over links and states: what
`Plant.hold` integrates (docs/servo.md, "Plant").

`apacc.dynamics.forward_dynamics` gets D(q) and b(q, qd) from n + 1 calls of the link-frame
Newton-Euler recursion (Eqs. 3-9), a Python loop over the links each time; the closed loop
evaluates the dynamics four times per RK4 step, so their per-call cost is most of `apacc
loop`'s time (issue 15).  Here every quantity is a 6-vector or 6x6 matrix in the base frame
(Featherstone, "Rigid Body Dynamics Algorithms", Ch. 2 and 6: motion vectors (w, v_O), v_O
the velocity of the body point at the base origin), in which each recursion over the links
is a cumulative sum, so one evaluation is a fixed number of numpy calls, whatever the number
of links and of states (rows) evaluated together.  With R_i = A_1 ... A_i
(A_i = Rz(q_i + theta_i) Rx(alpha_i)), o_i = o_{i-1} + R_i p_i the link origins, c_i =
o_i + R_i rbar_i the centres of mass, all in the base frame:

  s_i   = (z_{i-1}, o_{i-1} x z_{i-1})           the joint's motion axis, z_{i-1} = R_{i-1} e_z
  I_i   = [[Ic_i - m_i [c_i]x^2, m_i [c_i]x],    the link's spatial inertia about the origin,
           [-m_i [c_i]x,         m_i 1    ]]     Ic_i = R_i I_i^c R_i^T
  D_ij  = s_i . (sum_{k >= max(i,j)} I_k) s_j  (+ armature_i on the diagonal)   (CRBA)
  V_i   = sum_{j <= i} s_j qd_j,   A_i = A_0 + sum_{j <= i} V_j x (s_j qd_j),   A_0 = (0, a_0)
  f_i   = I_i A_i + V_i x* I_i V_i,   b_i = s_i . sum_{k >= i} f_k  (+ viscous qd + coulomb sgn qd)
  qdd   = D(q)^{-1} (tau - b(q, qd))

(RNE with qdd = 0 and gravity as the base acceleration a_0, as in Eqs. 3-9.)  x and x* are
the spatial cross products of motion and force vectors.  Arrays are laid out link-first
(links, rows, ...) so that the one sequential product, the rotation chain, works on
contiguous blocks.  It agrees with `apacc.dynamics.forward_dynamics` to rounding (tests/
servo/test_plant_dynamics.py) and shares no code with it.
"""

from __future__ import annotations

import numpy as np

from apacc.dynamics import Robot
from apacc.dynamics.robot import base_acceleration


def _levi_civita() -> np.ndarray:
    """S (3, 3, 3) with [u]x = sum_c u_c S[c]: S[b, a, c] = epsilon_abc."""
    eps = np.zeros((3, 3, 3))
    for i, j, k in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
        eps[i, j, k], eps[i, k, j] = 1.0, -1.0
    return np.transpose(eps, (1, 0, 2))


_SKEW = _levi_civita().reshape(3, 9)  # (u @ _SKEW).reshape(..., 3, 3) = [u]x


def _spatial_cross() -> np.ndarray:
    """(v @ C).reshape(..., 2, 6, 6) = (v x, v x*) for motion vectors v = (w, u):
    v x = [[w]x, 0], [[u]x, [w]x]] and v x* = [[w]x, [u]x], [0, [w]x]]."""
    s = _levi_civita()
    c = np.zeros((6, 2, 6, 6))
    for k in (0, 1):
        c[:3, k, :3, :3] = s
        c[:3, k, 3:, 3:] = s
    c[3:, 0, 3:, :3] = s
    c[3:, 1, :3, 3:] = s
    return c.reshape(6, 72)


_CROSS = _spatial_cross()


class ArmDynamics:
    """Forward dynamics qdd(q, qd, tau) of one all-revolute standard-DH `robot` under
    `gravity` (None: the robot's; a scalar g; or a 3-vector base acceleration, as in rne),
    joint offsets, friction and armature included (`fits`)."""

    @staticmethod
    def fits(robot: Robot) -> bool:
        """Is `robot` of the form this model computes?  Any other arm (prismatic joints,
        modified DH, URDF chains) takes `apacc.dynamics.rk4_step`."""
        return robot.joints == "R" * robot.n and robot.convention == "standard"

    def __init__(self, robot: Robot, gravity=None):
        n = self.n = robot.n
        ca, sa = np.cos(robot.alpha), np.sin(robot.alpha)
        # A_i = cos q_i C_i + sin q_i S_i + K_i, each flattened by rows, shaped (n, 1, 9)
        parts = np.zeros((3, n, 3, 3))
        parts[0, :, 0, 0], parts[0, :, 1, 1], parts[0, :, 1, 2] = 1.0, ca, -sa
        parts[1, :, 0, 1], parts[1, :, 0, 2], parts[1, :, 1, 0] = -ca, sa, 1.0
        parts[2, :, 2, 1], parts[2, :, 2, 2] = sa, ca
        self._cos, self._sin, self._const = parts.reshape(3, n, 1, 9)
        self._theta = _joint_array(robot.theta, n)
        # columns: the step p_i from o_{i-1} to o_i and rbar_i, in link i's frame
        steps = np.stack((robot.a, robot.d * sa, robot.d * ca), axis=-1)
        self._offsets = np.stack((steps, np.asarray(robot.rbar, float)), axis=-1)[:, None]
        self._inertia = np.asarray(robot.inertia, float)[:, None]
        m = np.asarray(robot.m, float)
        self._m = m[:, None, None, None]
        self._mass_block = (m[:, None, None] * np.eye(3))[:, None]
        self._a0 = np.concatenate((np.zeros(3), base_acceleration(robot, gravity)))
        self._upper = np.triu(np.ones((n, n)))
        self._strict_lower = np.tril(np.ones((n, n)), -1)
        self._armature = np.diag(_joint_array(robot.armature, n))
        self._viscous = _joint_array(robot.viscous, n)
        self._coulomb = _joint_array(robot.coulomb, n)
        self._friction = bool(np.any(self._viscous) or np.any(self._coulomb))

    def accelerations(self, q, qd, tau) -> np.ndarray:
        """qdd solving D(q) qdd = tau - b(q, qd), for (n,) or (rows, n) arrays."""
        q, qd, tau = (np.asarray(x, dtype=float) for x in (q, qd, tau))
        if q.ndim == 1:
            return self._accelerations(q[None], qd[None], tau[None])[0]
        return self._accelerations(q, qd, tau)

    def _accelerations(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """`accelerations` of (rows, n) float arrays."""
        rows, n = q.shape
        angle = (q + self._theta).T[..., None]
        a = (np.cos(angle) * self._cos + np.sin(angle) * self._sin + self._const)
        a = a.reshape(n, rows, 3, 3)
        rotation = np.empty_like(a)
        rotation[0] = r = a[0]
        for i in range(1, n):
            rotation[i] = r = r @ a[i]
        offsets = rotation @ self._offsets  # (n, rows, 3, 2): R_i p_i, R_i rbar_i
        accumulate = np.add.accumulate
        origins = accumulate(offsets[..., 0], axis=0)
        centres = origins + offsets[..., 1]

        axes = np.empty((n, rows, 6))  # s_i
        axes[0] = (0.0, 0.0, 1.0, 0.0, 0.0, 0.0)
        z = rotation[:-1, :, :, 2]
        axes[1:, :, :3] = z
        axes[1:, :, 3:] = (_skews(origins[:-1]) @ z[..., None])[..., 0]

        cx = _skews(centres)
        mcx = self._m * cx
        inertia = np.empty((n, rows, 6, 6))  # I_i
        inertia[..., :3, :3] = (rotation @ self._inertia @ rotation.transpose(0, 1, 3, 2)
                                - mcx @ cx)
        inertia[..., :3, 3:] = mcx
        inertia[..., 3:, :3] = -mcx
        inertia[..., 3:, 3:] = self._mass_block

        # D: [row, i, j] = s_i . Ic_j s_j is D_ij for i <= j (Ic_j the composite of j..n)
        composite = accumulate(inertia[::-1], axis=0)[::-1]
        moved = (composite @ axes[..., None])[..., 0]
        half = axes.transpose(1, 0, 2) @ moved.transpose(1, 2, 0)
        mass = half * self._upper + half.transpose(0, 2, 1) * self._strict_lower
        mass += self._armature

        # b: RNE with qdd = 0
        spin = axes * qd.T[..., None]  # s_j qd_j
        velocity = accumulate(spin, axis=0)
        cross = (velocity @ _CROSS).reshape(n, rows, 2, 6, 6)
        acceleration = self._a0 + accumulate((cross[:, :, 0] @ spin[..., None])[..., 0], axis=0)
        force = (inertia @ acceleration[..., None]
                 + cross[:, :, 1] @ (inertia @ velocity[..., None]))[..., 0]
        outboard = accumulate(force[::-1], axis=0)[::-1]
        bias = np.add.reduce(axes * outboard, axis=-1).T
        if self._friction:
            bias = bias + self._viscous * qd + self._coulomb * np.sign(qd)
        return np.linalg.solve(mass, (tau - bias)[..., None])[..., 0]

    def rk4_step(self, q, qd, tau, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """(q, qd) after one classical RK4 step of length dt with tau held constant (the same
        step as apacc.dynamics.rk4_step), for (n,) or (rows, n) arrays."""
        q, qd, tau = (np.asarray(x, dtype=float) for x in (q, qd, tau))
        single = q.ndim == 1
        if single:
            q, qd, tau = q[None], qd[None], tau[None]
        accel = self._accelerations
        half = 0.5 * dt
        a1 = accel(q, qd, tau)
        v2 = qd + half * a1
        a2 = accel(q + half * qd, v2, tau)
        v3 = qd + half * a2
        a3 = accel(q + half * v2, v3, tau)
        v4 = qd + dt * a3
        a4 = accel(q + dt * v3, v4, tau)
        q_next = q + dt / 6.0 * (qd + 2.0 * v2 + 2.0 * v3 + v4)
        qd_next = qd + dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
        return (q_next[0], qd_next[0]) if single else (q_next, qd_next)


def _skews(u: np.ndarray) -> np.ndarray:
    """[u]x of (..., 3) vectors: (..., 3, 3)."""
    return (u @ _SKEW).reshape(u.shape[:-1] + (3, 3))


def _joint_array(values, n: int) -> np.ndarray:
    """A per-joint array of the robot (empty: zeros)."""
    values = np.asarray(values, dtype=float)
    return np.zeros(n) if values.size == 0 else np.broadcast_to(values, (n,)).copy()
