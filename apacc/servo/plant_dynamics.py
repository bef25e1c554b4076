"""The plant's forward dynamics as straight-line float code: what `Plant.hold` integrates
(docs/servo.md, "Plant").

`apacc.dynamics.forward_dynamics` gets D(q) and b(q, qd) from n + 1 calls of the link-frame
Newton-Euler recursion (Eqs. 3-9), numpy on tiny arrays; the closed loop evaluates the
dynamics four times per RK4 step, so the per-call cost of numpy was most of `apacc loop`'s
time (issue 15).  Here one evaluation is a generated Python function of the joint values,
traced once per robot from `_forward_dynamics` (apacc/servo/straightline.py): the robot's
constants folded in, its zero DH lengths, offsets and inertia products gone.  The algorithm,
all-revolute standard DH, link i's quantities in frame i (R_i = Rz(q_i + theta_i)
Rx(alpha_i) turns frame i into frame i-1; p*_i = (a_i, d_i sin alpha_i, d_i cos alpha_i) is
O_i seen from O_{i-1} in frame i; u_i = (0, sin alpha_i, cos alpha_i) is joint i's axis
z_{i-1} in frame i; rbar_i, I_i the centre of mass and the inertia about it):

  b(q, qd): the recursion of Luh, Walker and Paul (Eqs. 3-9) with qdd = 0 and gravity as the
    base acceleration a_0:
      w_i = R_i^T (w_{i-1} + qd_i e_z),  wd_i = R_i^T (wd_{i-1} + w_{i-1} x qd_i e_z)
      vd_i = R_i^T vd_{i-1} + wd_i x p*_i + w_i x (w_i x p*_i)
      F_i = m_i (vd_i + wd_i x rbar_i + w_i x (w_i x rbar_i)),  N_i = I_i wd_i + w_i x I_i w_i
      f_i = R_{i+1} f_{i+1} + F_i,  n_i = R_{i+1} n_{i+1} + p*_i x f_i + rbar_i x F_i + N_i
      b_i = u_i . n_i  (+ viscous_i qd_i + coulomb_i sign qd_i)
  D(q): the composite-rigid-body algorithm (Featherstone, "Rigid Body Dynamics Algorithms",
    Sec. 6.2): links i..n as one body, its mass M, first moment h and inertia J about O_i
    in frame i, built from the tip inward (the child's body rotated by R_{i+1} and moved
    to O_i by the parallel-axis rule); joint j's axis in frame j about O_j is the motion
    s_j = (u_j, u_j x p*_j), the composite's momentum under it F = (J u + h x v, M v + u x h),
    D_jj = s_j . F, and F carried inward (n' = R_k (n + p*_k x f), f' = R_k f) gives
    D_ij = s_i . F at each joint i < j  (+ armature_j on the diagonal);
  qdd = D^{-1} (tau - b) by the LDL^T factorisation of D.

Exactly-zero alpha terms are taken as zero: cos(pi/2) is 6e-17 in float64, and the
description means 0.  It agrees with `apacc.dynamics.forward_dynamics` to rounding (tests/
servo/test_plant_dynamics.py) and shares no code with it.
"""

from __future__ import annotations

import math

import numpy as np

from apacc.dynamics import Robot
from apacc.dynamics.robot import base_acceleration
from apacc.servo.straightline import Trace

_SNAP = 1e-12  # |cos alpha|, |sin alpha| this close to 0 or 1 are taken as exactly that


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
        self.n = robot.n
        model = _Model(robot, gravity)
        key = model.key()
        if key not in _KERNELS:
            _KERNELS[key] = _trace(model)
            if len(_KERNELS) > _KERNELS_KEPT:
                _KERNELS.pop(next(iter(_KERNELS)))
        self._kernel, self.operations = _KERNELS[key]  # operations: lines of the code

    def accelerations(self, q, qd, tau) -> np.ndarray:
        """qdd solving D(q) qdd = tau - b(q, qd), for (n,) or (rows, n) arrays."""
        q, qd, tau = (np.asarray(x, dtype=float) for x in (q, qd, tau))
        if q.ndim == 1:
            return self._accelerations(q[None], qd[None], tau[None])[0]
        return self._accelerations(q, qd, tau)

    def _accelerations(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """`accelerations` of (rows, n) float arrays."""
        kernel = self._kernel
        return np.array([kernel(*a, *b, *c) for a, b, c in
                         zip(q.tolist(), qd.tolist(), tau.tolist(), strict=True)])

    def rk4_step(self, q, qd, tau, dt: float, steps: int = 1) -> tuple[np.ndarray, np.ndarray]:
        """(q, qd) after `steps` classical RK4 steps of length dt with tau held constant (the
        step of apacc.dynamics.rk4_step, the same operations in the same order), for (n,) or
        (rows, n) arrays.  The steps run on Python floats, row by row."""
        q, qd, tau = (np.asarray(x, dtype=float) for x in (q, qd, tau))
        rows = [_rk4_steps(self._kernel, a, b, c, dt, steps)
                for a, b, c in zip(np.atleast_2d(q).tolist(), np.atleast_2d(qd).tolist(),
                                   np.atleast_2d(tau).tolist(), strict=True)]
        q_next, qd_next = (np.array([row[k] for row in rows]) for k in (0, 1))
        return (q_next[0], qd_next[0]) if q.ndim == 1 else (q_next, qd_next)


def _rk4_steps(kernel, q: list, v: list, tau: list, dt: float, steps: int):
    """`steps` RK4 steps of one state on lists of floats, as numpy would do them."""
    half, sixth = 0.5 * dt, dt / 6.0
    for _ in range(steps):
        a1 = kernel(*q, *v, *tau)
        v2 = [x + half * y for x, y in zip(v, a1, strict=True)]
        a2 = kernel(*[x + half * y for x, y in zip(q, v, strict=True)], *v2, *tau)
        v3 = [x + half * y for x, y in zip(v, a2, strict=True)]
        a3 = kernel(*[x + half * y for x, y in zip(q, v2, strict=True)], *v3, *tau)
        v4 = [x + dt * y for x, y in zip(v, a3, strict=True)]
        a4 = kernel(*[x + dt * y for x, y in zip(q, v3, strict=True)], *v4, *tau)
        q = [x + sixth * (((y + 2.0 * b) + 2.0 * c) + d)
             for x, y, b, c, d in zip(q, v, v2, v3, v4, strict=True)]
        v = [x + sixth * (((y + 2.0 * b) + 2.0 * c) + d)
             for x, y, b, c, d in zip(v, a1, a2, a3, a4, strict=True)]
    return q, v


_KERNELS: dict[tuple, tuple] = {}  # _Model.key(): (kernel, operations), the latest kept
_KERNELS_KEPT = 16


def _trace(model: _Model):
    """(the generated accelerations(q0.., qd0.., tau0..) of `model`, its operation count)."""
    n = model.n
    trace = Trace()
    names = [f"{kind}{i}" for kind in ("q", "qd", "tau") for i in range(n)]
    inputs = [trace.input(name) for name in names]
    angles = [x if theta == 0 else x + theta
              for x, theta in zip(inputs[:n], model.theta, strict=True)]
    c = [trace.call("_cos", x) for x in angles]
    s = [trace.call("_sin", x) for x in angles]
    sign = [trace.call("_sign", x) if k else 0.0
            for x, k in zip(inputs[n:2 * n], model.coulomb, strict=True)]
    qdd = _forward_dynamics(model, c, s, inputs[n:2 * n], inputs[2 * n:], sign)
    namespace = {"_cos": math.cos, "_sin": math.sin, "_sign": _sign}
    return trace.compile("accelerations", names, qdd, namespace), trace.emitted


def _sign(x: float) -> float:
    """sign(x) as numpy's: -1, 0 or 1."""
    return float((x > 0) - (x < 0))


class _Model:
    """The robot's constants as Python floats, per link (0-based)."""

    def __init__(self, robot: Robot, gravity):
        n = robot.n

        def floats(values) -> list[float]:
            values = np.asarray(values, dtype=float)
            return [0.0] * n if values.size == 0 else np.broadcast_to(values, (n,)).tolist()

        self.n = n
        self.ca = [_snapped(math.cos(x)) for x in floats(robot.alpha)]
        self.sa = [_snapped(math.sin(x)) for x in floats(robot.alpha)]
        self.a, self.d, self.m = floats(robot.a), floats(robot.d), floats(robot.m)
        self.theta = floats(robot.theta)
        self.viscous, self.coulomb = floats(robot.viscous), floats(robot.coulomb)
        self.armature = floats(robot.armature)
        self.rbar = np.asarray(robot.rbar, dtype=float).tolist()
        self.inertia = np.asarray(robot.inertia, dtype=float).tolist()
        self.a0 = np.asarray(base_acceleration(robot, gravity), dtype=float).tolist()
        self.step = [(self.a[i], self.d[i] * self.sa[i], self.d[i] * self.ca[i])
                     for i in range(n)]  # p*_i
        self.axis = [(0.0, self.sa[i], self.ca[i]) for i in range(n)]  # u_i
        # link i alone about O_i in frame i: m, h = m rbar, J = I + m (|rbar|^2 1 - rbar rbar^T)
        self.moment = [tuple(self.m[i] * x for x in self.rbar[i]) for i in range(n)]
        self.inertia_at_origin = []
        for i in range(n):
            r = np.asarray(self.rbar[i])
            shift = self.m[i] * (float(r @ r) * np.eye(3) - np.outer(r, r))
            self.inertia_at_origin.append((np.asarray(self.inertia[i]) + shift).tolist())


    def key(self) -> tuple:
        """Every constant the generated code depends on (equal keys: the same code)."""
        return (self.n, tuple(self.ca), tuple(self.sa), tuple(self.a), tuple(self.d),
                tuple(self.m), tuple(self.theta), tuple(self.viscous), tuple(self.coulomb),
                tuple(self.armature), tuple(map(tuple, self.rbar)),
                tuple(tuple(map(tuple, i)) for i in self.inertia), tuple(self.a0))


def _snapped(x: float) -> float:
    for exact in (0.0, 1.0, -1.0):
        if abs(x - exact) < _SNAP:
            return exact
    return x


def _forward_dynamics(model: _Model, c, s, qd, tau, sign) -> list:
    """qdd of the module docstring on numbers (floats or straight-line Terms): c, s the
    cosines and sines of the joint angles, sign the signs of qd (0 where unused)."""
    n = model.n
    rot = [_Rotation(c[i], s[i], model.ca[i], model.sa[i]) for i in range(n)]
    bias = _bias(model, rot, qd)
    mass = _mass_matrix(model, rot)
    rhs = [tau[i] - bias[i] - model.viscous[i] * qd[i] - model.coulomb[i] * sign[i]
           for i in range(n)]
    return _ldl_solve(mass, rhs)


class _Rotation:
    """R = Rz(q) Rx(alpha), applied to 3-vectors as tuples."""

    def __init__(self, c, s, ca, sa):
        self.c, self.s, self.ca, self.sa = c, s, ca, sa

    def apply(self, v):
        """R v: frame i to frame i-1."""
        y = self.ca * v[1] - self.sa * v[2]
        return (self.c * v[0] - self.s * y, self.s * v[0] + self.c * y,
                self.sa * v[1] + self.ca * v[2])

    def inverse(self, v):
        """R^T v: frame i-1 to frame i."""
        y = self.c * v[1] - self.s * v[0]
        return (self.c * v[0] + self.s * v[1], self.ca * y + self.sa * v[2],
                self.ca * v[2] - self.sa * y)

    def matrix(self):
        c, s, ca, sa = self.c, self.s, self.ca, self.sa
        return ((c, -(s * ca), s * sa), (s, c * ca, -(c * sa)), (0.0, sa, ca))


def _add(u, v):
    return (u[0] + v[0], u[1] + v[1], u[2] + v[2])


def _scale(k, v):
    return (k * v[0], k * v[1], k * v[2])


def _dot(u, v):
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]


def _cross(u, v):
    return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])


def _matvec(m, v):
    return tuple(_dot(row, v) for row in m)


def _bias(model: _Model, rot, qd) -> list:
    """b(q, qd) = the N-E torques at qdd = 0 (module docstring)."""
    n = model.n
    w, wd, vd = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), tuple(model.a0)
    forces, moments = [], []
    for i in range(n):
        spin = (0.0, 0.0, qd[i])
        w_new = rot[i].inverse(_add(w, spin))
        wd = rot[i].inverse(_add(wd, _cross(w, spin)))
        w = w_new
        step, rbar = model.step[i], model.rbar[i]
        vd = _add(_add(rot[i].inverse(vd), _cross(wd, step)), _cross(w, _cross(w, step)))
        centre = _add(_add(vd, _cross(wd, rbar)), _cross(w, _cross(w, rbar)))
        forces.append(_scale(model.m[i], centre))
        inertia = model.inertia[i]
        moments.append(_add(_matvec(inertia, wd), _cross(w, _matvec(inertia, w))))
    bias = [0.0] * n
    f, nm = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    for i in reversed(range(n)):
        if i + 1 < n:
            f, nm = rot[i + 1].apply(f), rot[i + 1].apply(nm)
        f = _add(f, forces[i])
        nm = _add(_add(_add(nm, _cross(model.step[i], f)), _cross(model.rbar[i], forces[i])),
                  moments[i])
        bias[i] = _dot(model.axis[i], nm)
    return bias


def _mass_matrix(model: _Model, rot) -> list:
    """D(q) by the composite-rigid-body algorithm (module docstring), as rows."""
    n = model.n
    mass = [[0.0] * n for _ in range(n)]
    total, moment, inertia = model.m[n - 1], model.moment[n - 1], model.inertia_at_origin[n - 1]
    composites = {n - 1: (total, moment, inertia)}  # link: (M, h, J) of links link..n
    for i in range(n - 1, 0, -1):  # links i.. into frame i-1, about O_{i-1}, plus link i-1
        r = rot[i].matrix()
        origin = rot[i].apply(model.step[i])  # O_i in frame i-1
        h = rot[i].apply(moment)
        turned = [rot[i].apply((inertia[0][k], inertia[1][k], inertia[2][k]))
                  for k in range(3)]  # columns of R J
        j = [[None] * 3 for _ in range(3)]
        both = _dot(h, origin)
        square = _dot(origin, origin)
        for a in range(3):
            for b in range(a, 3):
                value = _dot((turned[0][a], turned[1][a], turned[2][a]), r[b])  # (R J R^T)_ab
                value = value - total * origin[a] * origin[b] - h[a] * origin[b] \
                    - origin[a] * h[b]
                if a == b:
                    value = value + total * square + 2.0 * both
                j[a][b] = j[b][a] = value
        own = model.inertia_at_origin[i - 1]
        inertia = [[own[a][b] + j[a][b] for b in range(3)] for a in range(3)]
        moment = _add(model.moment[i - 1], _add(h, _scale(total, origin)))
        total = model.m[i - 1] + total
        composites[i - 1] = (total, moment, inertia)
    for jn in range(n):
        total, moment, inertia = composites[jn]
        u = model.axis[jn]
        v = _cross(u, model.step[jn])
        torque = _add(_matvec(inertia, u), _cross(moment, v))
        force = _add(_scale(total, v), _cross(u, moment))
        mass[jn][jn] = _dot(u, torque) + _dot(v, force) + model.armature[jn]
        for k in range(jn - 1, -1, -1):  # carry (torque, force) from O_{k+1} to O_k, frame k
            torque = rot[k + 1].apply(_add(torque, _cross(model.step[k + 1], force)))
            force = rot[k + 1].apply(force)
            u = model.axis[k]
            value = _dot(u, torque) + _dot(_cross(u, model.step[k]), force)
            mass[k][jn] = mass[jn][k] = value
    return mass


def _ldl_solve(mass, rhs) -> list:
    """x with mass x = rhs, by mass = L diag(d) L^T (mass symmetric positive definite);
    w[j][k] = L_jk d_k is kept, so each term of a sum is one multiply."""
    n = len(rhs)
    low = [[0.0] * n for _ in range(n)]
    diag = [0.0] * n
    for j in range(n):
        w = [low[j][k] * diag[k] for k in range(j)]
        value = mass[j][j]
        for k in range(j):
            value = value - low[j][k] * w[k]
        diag[j] = value
        for i in range(j + 1, n):
            value = mass[i][j]
            for k in range(j):
                value = value - low[i][k] * w[k]
            low[i][j] = value / diag[j]
    y = list(rhs)
    for i in range(n):
        for k in range(i):
            y[i] = y[i] - low[i][k] * y[k]
    x = [y[i] / diag[i] for i in range(n)]
    for i in reversed(range(n)):
        for k in range(i + 1, n):
            x[i] = x[i] - low[k][i] * x[k]
    return x
