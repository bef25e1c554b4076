"""Recursive Newton-Euler inverse dynamics, the paper's Eqs. 3-9 (docs/dynamics.md, "N-E").

The Luh-Walker-Paul recursion, every vector of link i in link i's frame, run on the general
chain of apacc/dynamics/chain.py (frame_i = frame_{i-1} (R_i, p_i) J_i(q_i)), so it serves
revolute and prismatic joints, both DH conventions and URDF chains.  With E_i the rotation
from frame i to frame i-1 (R_i Rot(a_i, q_i) for a revolute joint, R_i for a prismatic one),
o_i the origin of frame i seen from frame i-1 in frame-(i-1) coordinates (p_i, or
p_i + R_i a_i q_i for a prismatic joint) and gravity entering as the base acceleration a_0:

  forward, i = 1..n (w_0 = wd_0 = 0, vd_0 = a_0)
    revolute:   w_i  = E_i^T w_{i-1} + qd_i a_i                                     (3)
                wd_i = E_i^T wd_{i-1} + (E_i^T w_{i-1}) x qd_i a_i + qdd_i a_i        (4)
                vd_i = E_i^T (vd_{i-1} + wd_{i-1} x o_i + w_{i-1} x (w_{i-1} x o_i))  (5)
    prismatic:  w_i = E_i^T w_{i-1},  wd_i = E_i^T wd_{i-1},
                vd_i = (5) + 2 w_i x qd_i a_i + qdd_i a_i
    abar_i = w_i x (w_i x rbar_i) + wd_i x rbar_i + vd_i                       (6)
    F_i    = m_i abar_i
  backward, i = n..1 (f_{n+1} = n_{n+1} = 0)
    f_i    = F_i + E_{i+1} f_{i+1}                                             (7)
    n_i    = I_i wd_i + w_i x (I_i w_i) + rbar_i x F_i
             + o_{i+1} x (E_{i+1} f_{i+1}) + E_{i+1} n_{i+1}                   (8)
    tau_i  = a_i . n_i (revolute) or a_i . f_i (prismatic)                     (9)

plus the joint-space terms: tau_i += armature_i qdd_i + viscous_i qd_i
+ coulomb_i sign(qd_i).  Everything is vectorised over a batch of states; only the link
recursion is a Python loop.
"""

from __future__ import annotations

import numpy as np

from apacc.dynamics.robot import base_acceleration, joint_rows


def _levi_civita() -> np.ndarray:
    """E[j, 3 i + k] = epsilon_ijk, so that u @ E is the skew matrix [u]x flattened by rows."""
    e = np.zeros((3, 9))
    for i, j, k in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
        e[j, 3 * i + k] = 1.0
        e[k, 3 * i + j] = -1.0
    return e


_LEVI_CIVITA = _levi_civita()


def skew(u: np.ndarray) -> np.ndarray:
    """[u]x for (..., 3) vectors: (..., 3, 3), [u]x v = u x v."""
    return (u @ _LEVI_CIVITA).reshape(u.shape[:-1] + (3, 3))


def apply(matrix: np.ndarray, vector: np.ndarray) -> np.ndarray:
    """matrix @ vector over (..., 3, 3) and (..., 3) arrays that broadcast."""
    return np.matmul(matrix, vector[..., None])[..., 0]


def _cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Batched cross product u x v = [u]x v of (rows, 3) vectors; either may be one 3-vector.

    Written as a product with the skew matrix because np.cross costs several times more per
    call, and the servo simulation of issue 7 calls this with a handful of rows at a time.
    """
    return apply(skew(u), v)


def _axis_rotations(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Rot(axis, angle) for rows of angles (Rodrigues): shape (rows, 3, 3)."""
    k = skew(axis)
    c, s = np.cos(angle)[:, None, None], np.sin(angle)[:, None, None]
    return np.eye(3) + s * k + (1.0 - c) * (k @ k)


def rne_rows(
    robot, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, base_accel: np.ndarray
) -> np.ndarray:
    """Eqs. 3-9 on rows: q, qd, qdd of shape (rows, n), base_accel (3,) or (rows, 3).

    `robot` is a `Robot` or a `Chain`.  The per-row base acceleration lets one call mix
    states with and without gravity (the mass matrix and the bias torque of forward
    dynamics come from a single call).
    """
    chain = robot.chain
    rows, n = q.shape
    rotations, offsets = [], []
    for i in range(n):
        fixed, p, axis = chain.rotation[i], chain.origin[i], chain.axis[i]
        if chain.joints[i] == "R":
            rotations.append(fixed @ _axis_rotations(axis, q[:, i]))
            offsets.append(np.broadcast_to(p, (rows, 3)))
        else:
            rotations.append(np.broadcast_to(fixed, (rows, 3, 3)))
            offsets.append(p + q[:, i, None] * (fixed @ axis))

    w = np.zeros((rows, 3))
    wd = np.zeros((rows, 3))
    vd = np.broadcast_to(base_accel, (rows, 3))
    omegas, alphas, forces = [], [], []
    for i in range(n):
        et, o, axis, rbar = np.swapaxes(rotations[i], -1, -2), offsets[i], chain.axis[i], \
            chain.rbar[i]
        vd = apply(et, vd + _cross(wd, o) + _cross(w, _cross(w, o)))
        w_in, wd = apply(et, w), apply(et, wd)
        rate = qd[:, i, None] * axis
        if chain.joints[i] == "R":
            w = w_in + rate
            wd = wd + _cross(w_in, rate) + qdd[:, i, None] * axis
        else:
            w = w_in
            vd = vd + 2.0 * _cross(w, rate) + qdd[:, i, None] * axis
        abar = _cross(w, _cross(w, rbar)) + _cross(wd, rbar) + vd
        omegas.append(w)
        alphas.append(wd)
        forces.append(chain.m[i] * abar)

    tau = np.empty((rows, n))
    f_next = np.zeros((rows, 3))
    n_next = np.zeros((rows, 3))
    for i in reversed(range(n)):
        w, wd, force, inertia = omegas[i], alphas[i], forces[i], chain.inertia[i]
        moment = wd @ inertia.T + _cross(w, w @ inertia.T) + _cross(chain.rbar[i], force)
        if i + 1 < n:
            f_out = apply(rotations[i + 1], f_next)
            moment = moment + _cross(offsets[i + 1], f_out) + apply(rotations[i + 1], n_next)
            f_next = force + f_out
        else:
            f_next = force
        n_next = moment
        carried = moment if chain.joints[i] == "R" else f_next
        tau[:, i] = carried @ chain.axis[i]
    return tau + chain.armature * qdd + chain.viscous * qd + chain.coulomb * np.sign(qd)


def rne(robot, q, qd, qdd, gravity=None) -> np.ndarray:
    """Joint torques tau (N m; N for a prismatic joint) that produce qdd at state (q, qd):
    Eqs. 3-9, with the robot's friction and armature terms.

    robot: a `Robot` or a `Chain`.  q, qd, qdd: shape (n,) or (batch, n) (any leading shape;
    they broadcast); the result has the broadcast shape.  gravity: None for the robot's own,
    a scalar g for a_0 = (0, 0, g), or a 3-vector base acceleration.
    """
    lead, (q2, qd2, qdd2) = joint_rows(robot, q=q, qd=qd, qdd=qdd)
    tau = rne_rows(robot, q2, qd2, qdd2, base_acceleration(robot, gravity))
    return tau.reshape(lead + (robot.n,))
