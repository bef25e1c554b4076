"""The robot model: standard-DH links with mass, centre of mass and inertia (docs/dynamics.md).

A `Robot` is an all-revolute serial arm in the standard Denavit-Hartenberg convention of the
paper (Lee, Mudge, Turney 1981, "Dynamic Model of a Robot Arm"): frame i sits at the distal
end of link i, joint i turns about z_{i-1}, and every inertial quantity of link i (centre of
mass r-bar_i, inertia I_i about the centre of mass) is expressed in frame i.  Gravity is g
along -z of the base frame.

This module also holds the batch-shape helpers the dynamics functions share: joint vectors
are (n,) or (..., n), and results keep the broadcast leading shape.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from apacc.errors import ApaccError


def _frozen_array(name: str, value, shape: tuple[int, ...]) -> np.ndarray:
    """`value` as a read-only float64 array of `shape`, or an ApaccError naming the field."""
    array = np.array(value, dtype=float)
    if array.shape != shape:
        raise ApaccError(f"robot: {name} has shape {array.shape}, expected {shape}")
    if not np.all(np.isfinite(array)):
        raise ApaccError(f"robot: {name} has a value that is not finite")
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class Robot:
    """An n-link all-revolute arm in standard DH form (docs/dynamics.md, "Robot model").

    a, alpha, d -- DH link length (m), twist (rad) and offset (m) of links 1..n, arrays of n
    m           -- link masses (kg), n
    rbar        -- centre of mass of link i in frame i (m), n x 3
    inertia     -- inertia tensor of link i about its centre of mass, axes of frame i
                   (kg m^2), n x 3 x 3, symmetric
    g           -- magnitude of gravity (m/s^2), acting along -z of the base frame
    name        -- for reports

    Arrays are stored read-only; equality compares values.
    """

    a: np.ndarray
    alpha: np.ndarray
    d: np.ndarray
    m: np.ndarray
    rbar: np.ndarray
    inertia: np.ndarray
    g: float = 9.81
    name: str = field(default="robot")

    def __post_init__(self) -> None:
        n = np.asarray(self.a).size
        if n < 1 or np.ndim(self.a) != 1:
            raise ApaccError("robot: a must be a non-empty vector of link lengths")
        for name, shape in (
            ("a", (n,)),
            ("alpha", (n,)),
            ("d", (n,)),
            ("m", (n,)),
            ("rbar", (n, 3)),
            ("inertia", (n, 3, 3)),
        ):
            object.__setattr__(self, name, _frozen_array(name, getattr(self, name), shape))
        if np.any(self.m < 0):
            raise ApaccError("robot: a link mass is negative")
        asymmetry = np.abs(self.inertia - np.swapaxes(self.inertia, 1, 2))
        if np.any(asymmetry > 1e-12 * max(1.0, float(np.max(np.abs(self.inertia))))):
            raise ApaccError("robot: an inertia tensor is not symmetric")
        if not math.isfinite(float(self.g)):
            raise ApaccError("robot: g is not finite")
        object.__setattr__(self, "g", float(self.g))

    @property
    def n(self) -> int:
        """Number of links (and joints)."""
        return int(self.a.size)

    def _key(self) -> tuple:
        arrays = (self.a, self.alpha, self.d, self.m, self.rbar, self.inertia)
        return tuple(x.tobytes() for x in arrays) + (self.g, self.name)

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
        a=[0.0, 0.4318, 0.0203, 0.0, 0.0, 0.0],
        alpha=[half_pi, 0.0, -half_pi, half_pi, -half_pi, 0.0],
        d=[0.67183, 0.0, 0.15005, 0.4318, 0.0, 0.0],
        m=[0.0, 17.4, 4.8, 0.82, 0.34, 0.09],
        rbar=[
            (0.0, 0.0, 0.0),
            (-0.3638, 0.006, 0.2275),
            (-0.0203, -0.0141, 0.070),
            (0.0, 0.019, 0.0),
            (0.0, 0.0, 0.0),
            (0.0, 0.0, 0.032),
        ],
        inertia=[np.diag(diagonal) for diagonal in inertia_diagonals],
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
        arrays = np.broadcast_arrays(*arrays)
    except ValueError:
        shapes = ", ".join(f"{k} {np.shape(v)}" for k, v in vectors.items())
        raise ApaccError(f"joint vectors do not broadcast: {shapes}") from None
    lead = arrays[0].shape[:-1]
    return lead, [x.reshape(-1, robot.n) for x in arrays]


def base_acceleration(robot: Robot, gravity) -> np.ndarray:
    """The base linear acceleration that stands in for gravity (Luh-Walker-Paul: a_0).

    gravity None -> (0, 0, robot.g); a scalar g -> (0, 0, g); a 3-vector is taken as the base
    acceleration itself (the negative of the gravity vector in base coordinates).
    """
    if gravity is None:
        gravity = robot.g
    value = np.asarray(gravity, dtype=float)
    if value.shape == ():
        value = np.array([0.0, 0.0, float(value)])
    if value.shape != (3,) or not np.all(np.isfinite(value)):
        raise ApaccError(f"gravity must be a finite scalar or 3-vector, got {gravity!r}")
    return value
