"""The robot model: DH links with mass, centre of mass and inertia (docs/dynamics.md).

A `Robot` is a serial arm in a Denavit-Hartenberg convention: the paper's *standard* one by
default (Lee, Mudge, Turney 1981, "Dynamic Model of a Robot Arm": frame i sits at the distal
end of link i, joint i moves about z_{i-1}) or Craig's *modified* one (frame i sits at joint
i, which moves about z_i).  Each joint is revolute (R) or prismatic (P); every inertial
quantity of link i (centre of mass r-bar_i, inertia I_i about the centre of mass) is
expressed in frame i.  Gravity is g along -z of the base frame unless a gravity vector is
given.  Optional joint terms: viscous and Coulomb friction and the armature (motor rotor
inertia reflected through the gear, J_m G^2), all in joint space.

Every `Robot` also has `chain`, the same arm as a general serial chain
(apacc/dynamics/chain.py), which is what the Newton-Euler recursion runs on.

This module also holds the batch-shape helpers the dynamics functions share: joint vectors
are (n,) or (..., n), and results keep the broadcast leading shape.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from apacc.dynamics.chain import Chain, chain_from_dh, frozen_array
from apacc.errors import ApaccError

CONVENTIONS = ("standard", "modified")
JOINT_ARRAYS = ("theta", "viscous", "coulomb", "armature")


@dataclass(frozen=True, eq=False)
class Robot:
    """An n-link DH arm (docs/dynamics.md, "Robot model").

    a, alpha, d -- DH link length (m), twist (rad) and offset (m) of links 1..n, arrays of n
                   (modified DH: a_{i-1}, alpha_{i-1} of row i, as in Craig)
    m           -- link masses (kg), n
    rbar        -- centre of mass of link i in frame i (m), n x 3
    inertia     -- inertia tensor of link i about its centre of mass, axes of frame i
                   (kg m^2), n x 3 x 3, symmetric
    g           -- magnitude of gravity (m/s^2), acting along -z of the base frame
    name        -- for reports
    theta       -- joint angle offsets (rad): a revolute joint's angle is q_i + theta_i
                   (a prismatic joint's angle is theta_i and its offset d_i + q_i); zeros
    joints      -- one letter per joint, R (revolute) or P (prismatic); all R by default
    convention  -- "standard" (the paper's, default) or "modified" (Craig's)
    viscous, coulomb -- joint friction tau_f = viscous qd + coulomb sign(qd); zeros
    armature    -- motor rotor inertia reflected to the joint, J_m G^2 (kg m^2 or kg),
                   added to D_ii; zeros
    gravity     -- the gravity vector in base coordinates (m/s^2); None: (0, 0, -g)

    Arrays are stored read-only; equality compares values.  The defaults of the joint
    arrays (zeros) and of `joints` (all R) follow the number of links when
    `dataclasses.replace` changes it.
    """

    a: np.ndarray
    alpha: np.ndarray
    d: np.ndarray
    m: np.ndarray
    rbar: np.ndarray
    inertia: np.ndarray
    g: float = 9.81
    name: str = field(default="robot")
    theta: np.ndarray = field(default_factory=lambda: np.zeros(0))
    joints: str = ""
    convention: str = "standard"
    viscous: np.ndarray = field(default_factory=lambda: np.zeros(0))
    coulomb: np.ndarray = field(default_factory=lambda: np.zeros(0))
    armature: np.ndarray = field(default_factory=lambda: np.zeros(0))
    gravity: np.ndarray | None = None

    def __post_init__(self) -> None:
        n = np.asarray(self.a).size
        if n < 1 or np.ndim(self.a) != 1:
            raise ApaccError("robot: a must be a non-empty vector of link lengths")
        for name in JOINT_ARRAYS:  # an all-zero default follows n through replace()
            value = getattr(self, name)
            if value is None or (np.size(value) != n and not np.any(value)):
                object.__setattr__(self, name, np.zeros(n))
        for name, shape in (
            ("a", (n,)),
            ("alpha", (n,)),
            ("d", (n,)),
            ("m", (n,)),
            ("rbar", (n, 3)),
            ("inertia", (n, 3, 3)),
            *((name, (n,)) for name in JOINT_ARRAYS),
        ):
            object.__setattr__(self, name, frozen_array(name, getattr(self, name), shape))
        if np.any(self.m < 0):
            raise ApaccError("robot: a link mass is negative")
        for name in ("viscous", "coulomb", "armature"):
            if np.any(getattr(self, name) < 0):
                raise ApaccError(f"robot: a {name} coefficient is negative")
        asymmetry = np.abs(self.inertia - np.swapaxes(self.inertia, 1, 2))
        if np.any(asymmetry > 1e-12 * max(1.0, float(np.max(np.abs(self.inertia))))):
            raise ApaccError("robot: an inertia tensor is not symmetric")
        if not math.isfinite(float(self.g)):
            raise ApaccError("robot: g is not finite")
        object.__setattr__(self, "g", float(self.g))
        joints = str(self.joints or "").upper()
        if not joints or (len(joints) != n and set(joints) == {"R"}):
            joints = "R" * n  # the all-revolute default follows n through replace()
        if len(joints) != n or set(joints) - {"R", "P"}:
            raise ApaccError(f"robot: joints must be {n} letters R or P, got {self.joints!r}")
        object.__setattr__(self, "joints", joints)
        if self.convention not in CONVENTIONS:
            raise ApaccError(f"robot: convention must be standard or modified, "
                             f"got {self.convention!r}")
        if self.gravity is not None:
            object.__setattr__(self, "gravity", frozen_array("gravity", self.gravity, (3,)))

    @property
    def n(self) -> int:
        """Number of links (and joints)."""
        return int(self.a.size)

    @property
    def base_accel(self) -> np.ndarray:
        """The base acceleration that stands in for gravity: minus the gravity vector."""
        if self.gravity is None:
            return np.array([0.0, 0.0, self.g])
        return -np.asarray(self.gravity)

    @cached_property
    def chain(self) -> Chain:
        """The same arm as a general serial chain (apacc/dynamics/chain.py)."""
        return chain_from_dh(self)

    def _key(self) -> tuple:
        arrays = (self.a, self.alpha, self.d, self.m, self.rbar, self.inertia, self.theta,
                  self.viscous, self.coulomb, self.armature)
        gravity = None if self.gravity is None else self.gravity.tobytes()
        return tuple(x.tobytes() for x in arrays) + (self.g, self.name, self.joints,
                                                      self.convention, gravity)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Robot):
            return NotImplemented
        return self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())


def puma560() -> Robot:
    """The PUMA 560 of issue 4 (standard DH; Corke's Robotics Toolbox model without motor
    inertia or friction; r-bar and I in link frame i, I about the centre of mass, diagonal)."""
    half_pi = math.pi / 2
    inertia_diagonals = [
        (0.0, 0.35, 0.0),
        (0.13, 0.524, 0.539),
        (0.066, 0.086, 0.0125),
        (1.8e-3, 1.3e-3, 1.8e-3),
        (0.3e-3, 0.4e-3, 0.3e-3),
        (0.15e-3, 0.15e-3, 0.04e-3),
    ]
    return Robot(
        a=np.array([0.0, 0.4318, 0.0203, 0.0, 0.0, 0.0]),
        alpha=np.array([half_pi, 0.0, -half_pi, half_pi, -half_pi, 0.0]),
        d=np.array([0.67183, 0.0, 0.15005, 0.4318, 0.0, 0.0]),
        m=np.array([0.0, 17.4, 4.8, 0.82, 0.34, 0.09]),
        rbar=np.array([
            (0.0, 0.0, 0.0),
            (-0.3638, 0.006, 0.2275),
            (-0.0203, -0.0141, 0.070),
            (0.0, 0.019, 0.0),
            (0.0, 0.0, 0.0),
            (0.0, 0.0, 0.032),
        ]),
        inertia=np.array([np.diag(diagonal) for diagonal in inertia_diagonals]),
        g=9.81,
        name="PUMA 560",
    )


def joint_rows(robot: Robot, **vectors) -> tuple[tuple[int, ...], list[np.ndarray]]:
    """Broadcast joint vectors of shape (n,) or (..., n) and flatten them to (rows, n).

    Returns the broadcast leading shape (() for single vectors) and the 2-D float arrays in
    the order given.  A last axis other than n, or shapes that do not broadcast, is an
    ApaccError naming the argument.
    """
    arrays = []
    for name, value in vectors.items():
        array = np.asarray(value, dtype=float)
        if array.ndim == 0 or array.shape[-1] != robot.n:
            raise ApaccError(
                f"{name} has shape {array.shape}; expected ({robot.n},) or (batch, {robot.n})"
            )
        arrays.append(array)
    try:
        arrays = list(np.broadcast_arrays(*arrays))
    except ValueError:
        shapes = ", ".join(f"{k} {np.shape(v)}" for k, v in vectors.items())
        raise ApaccError(f"joint vectors do not broadcast: {shapes}") from None
    lead = arrays[0].shape[:-1]
    return lead, [x.reshape(-1, robot.n) for x in arrays]


def base_acceleration(robot: Robot, gravity) -> np.ndarray:
    """The base linear acceleration that stands in for gravity (Luh-Walker-Paul: a_0).

    gravity None -> the robot's own (`robot.base_accel`: (0, 0, robot.g) unless it has a
    gravity vector); a scalar g -> (0, 0, g); a 3-vector is taken as the base acceleration
    itself (the negative of the gravity vector in base coordinates).
    """
    if gravity is None:
        return np.asarray(robot.base_accel, dtype=float)
    value = np.asarray(gravity, dtype=float)
    if value.shape == ():
        value = np.array([0.0, 0.0, float(value)])
    if value.shape != (3,) or not np.all(np.isfinite(value)):
        raise ApaccError(f"gravity must be a finite scalar or 3-vector, got {gravity!r}")
    return value


def _shift(mass: float, offset: np.ndarray) -> np.ndarray:
    """The parallel-axis term: a point mass at `offset` from the point the inertia is about."""
    return mass * (float(offset @ offset) * np.eye(3) - np.outer(offset, offset))


def with_payload(robot, mass: float, com=(0.0, 0.0, 0.0), inertia=None):
    """`robot` (a Robot or a Chain) carrying a rigid payload on its last link.

    mass (kg) at `com` (m, in the last link's frame), `inertia` about its own centre of
    mass in that frame's axes (default: a point mass).  The last link's mass, centre of
    mass and inertia become those of the link and payload together (parallel-axis theorem).
    """
    com = np.asarray(com, dtype=float)
    payload_inertia = np.zeros((3, 3)) if inertia is None else np.asarray(inertia, dtype=float)
    if not (np.isfinite(mass) and mass >= 0) or com.shape != (3,) or \
            payload_inertia.shape != (3, 3):
        raise ApaccError("payload: needs a mass >= 0, a 3-vector com and a 3x3 inertia")
    if mass == 0:
        return robot
    m_link, c_link = float(robot.m[-1]), np.asarray(robot.rbar[-1])
    total = m_link + mass
    centre = (m_link * c_link + mass * com) / total
    combined = (robot.inertia[-1] + _shift(m_link, c_link - centre)
                + payload_inertia + _shift(mass, com - centre))
    m = np.array(robot.m)
    m[-1] = total
    rbar = np.array(robot.rbar)
    rbar[-1] = centre
    tensors = np.array(robot.inertia)
    tensors[-1] = 0.5 * (combined + combined.T)
    return dataclasses.replace(robot, m=m, rbar=rbar, inertia=tensors)
