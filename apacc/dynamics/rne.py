"""Recursive Newton-Euler inverse dynamics, the paper's Eqs. 3-9 (docs/dynamics.md, "N-E").

The Luh-Walker-Paul form used by the paper and by examples/ne_dynamics.apl: every vector of
link i is expressed in frame i, joints are revolute, and gravity enters as the linear
acceleration of the base, a_0 = (0, 0, g).  With A_i = Rz(q_i) Rx(alpha_i) (so R_i^{i-1} =
A_i^T and R_i^{i+1} = A_{i+1}) and p_i = (a_i, d_i sin alpha_i, d_i cos alpha_i), the origin of
frame i seen from frame i-1 in frame-i coordinates:

  forward, i = 1..n (w_0 = wd_0 = 0, vd_0 = a_0)
    w_i    = A_i^T (w_{i-1} + qd_i z)                                          (3)
    wd_i   = A_i^T (wd_{i-1} + w_{i-1} x qd_i z + qdd_i z)                     (4)
    vd_i   = w_i x (w_i x p_i) + wd_i x p_i + A_i^T vd_{i-1}                   (5)
    abar_i = w_i x (w_i x rbar_i) + wd_i x rbar_i + vd_i                       (6)
    F_i    = m_i abar_i
  backward, i = n..1 (f_{n+1} = n_{n+1} = 0)
    f_i    = F_i + A_{i+1} f_{i+1}                                             (7)
    n_i    = I_i wd_i + w_i x (I_i w_i) + (p_i + rbar_i) x F_i
             + p_i x (A_{i+1} f_{i+1}) + A_{i+1} n_{i+1}                       (8)
    tau_i  = (A_i^T z) . n_i                                                   (9)

Everything is vectorised over a batch of states; only the link recursion is a Python loop.
"""

from __future__ import annotations

import numpy as np

from apacc.dynamics.robot import Robot, base_acceleration, joint_rows

_Z = np.array([0.0, 0.0, 1.0])


def _levi_civita() -> np.ndarray:
    """E[j, 3 i + k] = epsilon_ijk, so that u @ E is the skew matrix [u]x flattened by rows."""
    e = np.zeros((3, 9))
    for i, j, k in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
        e[j, 3 * i + k] = 1.0
        e[k, 3 * i + j] = -1.0
    return e


_LEVI_CIVITA = _levi_civita()


def _apply(rotation: np.ndarray, vector: np.ndarray) -> np.ndarray:
    """Batched matrix-vector product: (rows, 3, 3) times (rows, 3)."""
    return np.matmul(rotation, vector[:, :, None])[:, :, 0]


def _cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Batched cross product u x v = [u]x v of (rows, 3) vectors; either may be one 3-vector.

    Written as a product with the skew matrix because np.cross costs several times more per
    call, and the servo simulation of issue 7 calls this with a handful of rows at a time.
    """
    skew = (u @ _LEVI_CIVITA).reshape(u.shape[:-1] + (3, 3))
    return np.matmul(skew, v[..., None])[..., 0]


def dh_rotations(robot: Robot, q: np.ndarray) -> np.ndarray:
    """A_i = Rz(q_i) Rx(alpha_i) for rows of joint angles: shape (rows, n, 3, 3)."""
    c, s = np.cos(q), np.sin(q)
    ca, sa = np.cos(robot.alpha), np.sin(robot.alpha)
    rotation = np.empty(q.shape + (3, 3))
    rotation[..., 0, 0] = c
    rotation[..., 0, 1] = -s * ca
    rotation[..., 0, 2] = s * sa
    rotation[..., 1, 0] = s
    rotation[..., 1, 1] = c * ca
    rotation[..., 1, 2] = -c * sa
    rotation[..., 2, 0] = 0.0
    rotation[..., 2, 1] = sa
    rotation[..., 2, 2] = ca
    return rotation


def link_offsets(robot: Robot) -> np.ndarray:
    """p_i = (a_i, d_i sin alpha_i, d_i cos alpha_i): frame i's origin from frame i-1, in i."""
    return np.stack(
        (robot.a, robot.d * np.sin(robot.alpha), robot.d * np.cos(robot.alpha)), axis=-1
    )


def rne_rows(
    robot: Robot, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, base_accel: np.ndarray
) -> np.ndarray:
    """Eqs. 3-9 on rows: q, qd, qdd of shape (rows, n), base_accel (3,) or (rows, 3).

    The per-row base acceleration lets one call mix states with and without gravity (the
    mass matrix and the bias torque of forward dynamics come from a single call).
    """
    rows, n = q.shape
    rotation = dh_rotations(robot, q)
    transposed = np.swapaxes(rotation, -1, -2)
    offsets = link_offsets(robot)

    w = np.zeros((rows, 3))
    wd = np.zeros((rows, 3))
    vd = np.broadcast_to(base_accel, (rows, 3))
    omegas, alphas, forces = [], [], []
    for i in range(n):
        at, p, rbar = transposed[:, i], offsets[i], robot.rbar[i]
        joint_rate = qd[:, i, None] * _Z
        wd = _apply(at, wd + _cross(w, joint_rate) + qdd[:, i, None] * _Z)
        w = _apply(at, w + joint_rate)
        vd = _cross(w, _cross(w, p)) + _cross(wd, p) + _apply(at, vd)
        abar = _cross(w, _cross(w, rbar)) + _cross(wd, rbar) + vd
        omegas.append(w)
        alphas.append(wd)
        forces.append(robot.m[i] * abar)

    tau = np.empty((rows, n))
    f_next = np.zeros((rows, 3))
    n_next = np.zeros((rows, 3))
    for i in reversed(range(n)):
        w, wd, force, p, inertia = omegas[i], alphas[i], forces[i], offsets[i], robot.inertia[i]
        if i + 1 < n:
            f_out = _apply(rotation[:, i + 1], f_next)
            n_out = _apply(rotation[:, i + 1], n_next)
        else:
            f_out, n_out = f_next, n_next
        moment = (
            wd @ inertia.T
            + _cross(w, w @ inertia.T)
            + _cross(p + robot.rbar[i], force)
            + _cross(p, f_out)
            + n_out
        )
        f_next = force + f_out
        n_next = moment
        joint_axis = transposed[:, i] @ _Z
        tau[:, i] = np.sum(joint_axis * moment, axis=-1)
    return tau


def rne(robot: Robot, q, qd, qdd, gravity=None) -> np.ndarray:
    """Joint torques tau (N m) that produce qdd at state (q, qd): Eqs. 3-9.

    q, qd, qdd: shape (n,) or (batch, n) (any leading shape; they broadcast); the result has
    the broadcast shape.  gravity: None for robot.g, a scalar g for a_0 = (0, 0, g), or a
    3-vector base acceleration.
    """
    lead, (q2, qd2, qdd2) = joint_rows(robot, q=q, qd=qd, qdd=qdd)
    tau = rne_rows(robot, q2, qd2, qdd2, base_acceleration(robot, gravity))
    return tau.reshape(lead + (robot.n,))
