"""Robot descriptions as data: the TOML format of docs/robots.md, parsed and checked.

A `Description` is one serial arm: its kinematics in one of three forms (`standard` or
`modified` DH, or `chain`: a fixed pose xyz/rpy and an axis per joint, the form URDF
imports to), each joint revolute or prismatic, each link's mass, centre of mass and full
inertia tensor, gravity, joint limits, and the optional joint terms (viscous and Coulomb
friction, motor rotor inertia and gear ratio) and payload.  `robot()` turns it into the
model apacc.dynamics computes with (`Robot` or `Chain`), with or without those terms.

`parse_description(text, filename)` reads the TOML; every problem is an `ApaccError` of
one line: `file:line:col: error: ...` for TOML syntax (tomllib's position), else
`file: error: link[3].mass: ...` naming the field.  `to_dict`/`from_dict` give the
JSON-able form the compiler keeps in a program's container metadata.
"""

from __future__ import annotations

import dataclasses
import math
import re
import tomllib
from dataclasses import dataclass, field
from typing import NoReturn, TypedDict

import numpy as np

from apacc.dynamics import Chain, Robot, with_payload
from apacc.dynamics.chain import rot_x, rot_z
from apacc.errors import ApaccError

CONVENTIONS = ("standard", "modified", "chain")
JOINT_TYPES = {"revolute": "R", "prismatic": "P"}
TOP_KEYS = {"name", "title", "source", "convention", "gravity", "link", "payload"}
DH_KEYS = {"a", "alpha", "d", "theta"}
CHAIN_KEYS = {"xyz", "rpy", "axis"}
LINK_KEYS = {"name", "joint", "mass", "com", "inertia", "q_min", "q_max", "qd_max", "tau_max",
             "viscous", "coulomb", "motor_inertia", "gear_ratio"}
PAYLOAD_KEYS = {"mass", "com", "inertia"}
_ANGLE = re.compile(r"\s*(-)?\s*(?:([0-9.]+)\s*\*\s*)?pi\s*(?:/\s*([0-9]+))?\s*\Z")
_TOML_AT = re.compile(r"\s*\(at line (\d+), column (\d+)\)\s*\Z")


@dataclass(frozen=True)
class Angle:
    """An angle in radians and how to write it (`pi/2` stays exact in the DSL)."""

    value: float
    text: str


@dataclass(frozen=True)
class Link:
    """One joint and the link it moves (docs/robots.md, "Links")."""

    joint: str  # "R" or "P"
    mass: float
    com: tuple[float, float, float]
    inertia: tuple[tuple[float, ...], ...]  # 3x3 about the centre of mass, link axes
    a: float = 0.0
    alpha: Angle = Angle(0.0, "0")
    d: float = 0.0
    theta: Angle = Angle(0.0, "0")
    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)
    name: str = ""
    q_min: float | None = None
    q_max: float | None = None
    qd_max: float | None = None
    tau_max: float | None = None
    viscous: float = 0.0
    coulomb: float = 0.0
    motor_inertia: float = 0.0
    gear_ratio: float = 1.0

    @property
    def armature(self) -> float:
        """The rotor inertia reflected to the joint: J_m G^2."""
        return self.motor_inertia * self.gear_ratio**2


@dataclass(frozen=True)
class Payload:
    mass: float
    com: tuple[float, float, float] = (0.0, 0.0, 0.0)
    inertia: tuple[tuple[float, ...], ...] = ((0.0,) * 3,) * 3


@dataclass(frozen=True)
class Description:
    """A serial arm (module docstring); `links` from the base out."""

    name: str
    convention: str
    links: tuple[Link, ...]
    gravity: tuple[float, float, float] = (0.0, 0.0, -9.81)
    title: str = ""
    source: str = ""
    payload: Payload | None = None
    origin: str = field(default="", compare=False)  # the file it came from

    @property
    def n(self) -> int:
        return len(self.links)

    @property
    def joints(self) -> str:
        return "".join(link.joint for link in self.links)

    @property
    def has_friction(self) -> bool:
        return any(link.viscous or link.coulomb for link in self.links)

    @property
    def has_armature(self) -> bool:
        return any(link.armature for link in self.links)

    def column(self, name: str) -> np.ndarray:
        """One per-link number as an array: `column("mass")`, `column("armature")`."""
        return np.array([float(getattr(link, name)) for link in self.links])

    def limits(self, name: str) -> np.ndarray | None:
        """A joint limit per joint (None where not given: +-inf), or None if none is given."""
        values = [getattr(link, name) for link in self.links]
        if all(v is None for v in values):
            return None
        fill = -math.inf if name == "q_min" else math.inf
        return np.array([fill if v is None else v for v in values])

    def robot(self, friction: bool = True, armature: bool = True,
              payload: bool = True) -> Robot | Chain:
        """The arm as apacc.dynamics computes with it: a `Robot` (DH) or a `Chain`."""
        n = self.n
        zeros = np.zeros(n)
        common = _Inertials(
            m=self.column("mass"), rbar=np.array([link.com for link in self.links]),
            inertia=np.array([link.inertia for link in self.links]),
            viscous=self.column("viscous") if friction else zeros,
            coulomb=self.column("coulomb") if friction else zeros,
            armature=self.column("armature") if armature else zeros,
            name=self.title or self.name)
        model: Robot | Chain
        if self.convention == "chain":
            model = Chain(rotation=np.array([rpy_matrix(link.rpy) for link in self.links]),
                          origin=np.array([link.xyz for link in self.links]),
                          axis=np.array([link.axis for link in self.links]),
                          joints=self.joints, base_accel=-np.array(self.gravity), **common)
        else:
            model = Robot(a=self.column("a"),
                          alpha=np.array([link.alpha.value for link in self.links]),
                          d=self.column("d"),
                          theta=np.array([link.theta.value for link in self.links]),
                          joints=self.joints, convention=self.convention,
                          g=float(np.linalg.norm(self.gravity)),
                          gravity=np.array(self.gravity), **common)
        if payload and self.payload is not None:
            model = with_payload(model, self.payload.mass, self.payload.com,
                                 self.payload.inertia)
        return model

    def payload_merged(self) -> Description:
        """The same arm with the payload made part of its last link (mass, centre of mass
        and inertia combined: `apacc.dynamics.with_payload`), and no payload."""
        if self.payload is None:
            return self
        last = self.links[-1]
        merged = with_payload(_OneLink(np.array([last.mass]), np.array([last.com]),
                                       np.array([last.inertia])),
                              self.payload.mass, self.payload.com, self.payload.inertia)
        link = dataclasses.replace(last, mass=float(merged.m[0]),
                                   com=float3(merged.rbar[0]),
                                   inertia=tuple(tuple(float(x) for x in row)
                                                 for row in merged.inertia[0]))
        return dataclasses.replace(self, links=self.links[:-1] + (link,), payload=None)

    def to_dict(self) -> dict:
        """The JSON-able form (container metadata); `from_dict` reads it back."""
        return {"name": self.name, "title": self.title, "source": self.source,
                "convention": self.convention, "gravity": list(self.gravity),
                "link": [_link_dict(link, self.convention) for link in self.links],
                **({"payload": {"mass": self.payload.mass, "com": list(self.payload.com),
                                "inertia": [list(r) for r in self.payload.inertia]}}
                   if self.payload else {})}

    @classmethod
    def from_dict(cls, data: dict, filename: str = "<description>") -> Description:
        return _build(data, filename)


class _Inertials(TypedDict):
    """The keywords `Robot` and `Chain` share in `Description.robot`."""

    m: np.ndarray
    rbar: np.ndarray
    inertia: np.ndarray
    viscous: np.ndarray
    coulomb: np.ndarray
    armature: np.ndarray
    name: str


@dataclass(frozen=True)
class _OneLink:
    """The inertials of one link, for `with_payload`."""

    m: np.ndarray
    rbar: np.ndarray
    inertia: np.ndarray


def _link_dict(link: Link, convention: str) -> dict:
    out = {"name": link.name, "joint": "revolute" if link.joint == "R" else "prismatic",
           "mass": link.mass, "com": list(link.com), "inertia": [list(r) for r in link.inertia],
           "viscous": link.viscous, "coulomb": link.coulomb,
           "motor_inertia": link.motor_inertia, "gear_ratio": link.gear_ratio}
    if convention == "chain":
        out.update(xyz=list(link.xyz), rpy=list(link.rpy), axis=list(link.axis))
    else:
        out.update(a=link.a, alpha=_angle_value(link.alpha), d=link.d,
                   theta=_angle_value(link.theta))
    for key in ("q_min", "q_max", "qd_max", "tau_max"):
        if getattr(link, key) is not None:
            out[key] = getattr(link, key)
    return out


def _angle_value(angle: Angle) -> float | str:
    """An angle as the description writes it: `pi/2` as text, anything else a number."""
    return angle.text if "pi" in angle.text else angle.value


def rpy_matrix(rpy) -> np.ndarray:
    """URDF's fixed-axis roll, pitch, yaw: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    roll, pitch, yaw = rpy
    cp, sp = math.cos(pitch), math.sin(pitch)
    ry = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
    return rot_z(yaw) @ ry @ rot_x(roll)


# ---- parsing -----------------------------------------------------------------------------


def parse_description(text: str, filename: str = "<description>") -> Description:
    """A TOML description (docs/robots.md); ApaccError of one line on any problem."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        message = str(e)
        m = _TOML_AT.search(message)
        if m:
            message = message[: m.start()]
            raise ApaccError(f"{filename}:{m.group(1)}:{m.group(2)}: error: {message}") from None
        raise ApaccError(f"{filename}: error: {message}") from None
    return _build(data, filename)


class _Fields:
    """Reads typed fields of one TOML table, naming the path in every error."""

    def __init__(self, table, path: str, filename: str, allowed: set[str]):
        self.filename, self.path = filename, path
        if not isinstance(table, dict):
            self.fail(path, "must be a table")
        self.table = table
        unknown = sorted(set(table) - allowed)
        if unknown:
            self.fail(self._at(unknown[0]), f"unknown field (known: {', '.join(sorted(allowed))})")

    def _at(self, key: str) -> str:
        return f"{self.path}.{key}" if self.path else key

    def fail(self, where: str, message: str) -> NoReturn:
        raise ApaccError(f"{self.filename}: error: {where}: {message}")

    def number(self, key: str, default=None, minimum=None, positive=False):
        value = self.table.get(key, default)
        if value is None:
            return None
        if isinstance(value, bool) or not isinstance(value, int | float) or \
                not math.isfinite(value):
            self.fail(self._at(key), f"must be a finite number, got {value!r}")
        if minimum is not None and value < minimum:
            self.fail(self._at(key), f"must be >= {minimum}, got {value!r}")
        if positive and not value > 0:
            self.fail(self._at(key), f"must be > 0, got {value!r}")
        return float(value)

    def required(self, key: str, **checks) -> float:
        if key not in self.table:
            self.fail(self._at(key), "is missing")
        return self.number(key, **checks)

    def text(self, key: str, default: str = "") -> str:
        value = self.table.get(key, default)
        if not isinstance(value, str):
            self.fail(self._at(key), f"must be a string, got {value!r}")
        return value

    def angle(self, key: str) -> Angle:
        value = self.table.get(key, 0.0)
        if isinstance(value, str):
            m = _ANGLE.match(value)
            if m is None:
                self.fail(self._at(key), f"an angle is a number (rad) or k*pi/m, got {value!r}")
            sign, factor, divisor = m.groups()
            number = (float(factor) if factor else 1.0) * math.pi / (int(divisor or 1) or 1)
            if divisor is not None and int(divisor) == 0:
                self.fail(self._at(key), "division by zero")
            text = "".join(value.split())
            return Angle(-number if sign else number, text)
        number = self.number(key, 0.0)
        return Angle(number, _number_text(number))

    def vector(self, key: str, default=None, unit=False) -> tuple[float, float, float]:
        value = self.table.get(key, default)
        if value is None:
            self.fail(self._at(key), "is missing")
        if not (isinstance(value, list) and len(value) == 3 and all(
                isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x)
                for x in value)):
            self.fail(self._at(key), f"must be 3 finite numbers [x, y, z], got {value!r}")
        out = tuple(float(x) for x in value)
        if unit:
            length = math.sqrt(sum(x * x for x in out))
            if length == 0:
                self.fail(self._at(key), "a joint axis must not be zero")
            out = tuple(x / length for x in out)
        return float3(out)

    def inertia(self, key: str, default=None) -> tuple[tuple[float, ...], ...]:
        """A full 3x3 tensor, [Ixx, Iyy, Izz] (principal axes along the frame) or
        [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] (the tensor's own entries, as URDF gives them)."""
        value = self.table.get(key, default)
        where = self._at(key)
        if value is None:
            self.fail(where, "is missing")
        flat = value if isinstance(value, list) else None
        ok = flat is not None and (
            (len(flat) in (3, 6) and all(_is_number(x) for x in flat))
            or (len(flat) == 3 and all(isinstance(r, list) and len(r) == 3
                                       and all(_is_number(x) for x in r) for r in flat)))
        if flat is None or not ok:
            self.fail(where, "must be [[..], [..], [..]] (3x3), [Ixx, Iyy, Izz] or "
                             "[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]")
        if isinstance(flat[0], list):
            tensor = np.array(flat, dtype=float)
        elif len(flat) == 3:
            tensor = np.diag(np.array(flat, dtype=float))
        else:
            xx, yy, zz, xy, xz, yz = (float(x) for x in flat)
            tensor = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
        if np.max(np.abs(tensor - tensor.T)) > 1e-12 * max(1.0, float(np.max(np.abs(tensor)))):
            self.fail(where, "the inertia tensor is not symmetric")
        principal = np.linalg.eigvalsh(tensor)
        scale = max(1e-300, float(np.max(np.abs(principal))))
        if principal[0] < -1e-9 * scale:
            self.fail(where, "the inertia tensor has a negative principal moment")
        return tuple(tuple(float(x) for x in row) for row in tensor)


def float3(values) -> tuple[float, float, float]:
    """Three numbers (a point, a direction) as a tuple of floats; not three: ValueError."""
    x, y, z = (float(v) for v in values)
    return x, y, z


def _is_number(x) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x)


def _number_text(value: float) -> str:
    return str(int(value)) if float(value).is_integer() and abs(value) < 1e16 else repr(value)


def _build(data: dict, filename: str) -> Description:
    top = _Fields(data, "", filename, TOP_KEYS)
    convention = top.text("convention", "standard")
    if convention not in CONVENTIONS:
        top.fail("convention", f"must be one of {', '.join(CONVENTIONS)}, got {convention!r}")
    links = data.get("link")
    if not isinstance(links, list) or not links:
        top.fail("link", "an arm needs at least one [[link]] table")
    if len(links) > 32:
        top.fail("link", f"{len(links)} links; apacc handles serial arms of at most 32")
    geometry = CHAIN_KEYS if convention == "chain" else DH_KEYS
    parsed = tuple(_link(table, f"link[{k + 1}]", filename, geometry, convention)
                   for k, table in enumerate(links))
    payload = None
    if "payload" in data:
        p = _Fields(data["payload"], "payload", filename, PAYLOAD_KEYS)
        payload = Payload(p.required("mass", minimum=0.0), p.vector("com", (0.0, 0.0, 0.0)),
                          p.inertia("inertia", [0.0, 0.0, 0.0]))
    gravity = top.vector("gravity", [0.0, 0.0, -9.81])
    name = top.text("name", "")
    if not re.fullmatch(r"[A-Za-z0-9_.-]+", name or "?"):
        top.fail("name", f"must be a short identifier (letters, digits, _ . -), got {name!r}")
    return Description(name=name or "robot", convention=convention, links=parsed,
                       gravity=gravity, title=top.text("title", ""),
                       source=top.text("source", ""), payload=payload, origin=filename)


def _link(table, path: str, filename: str, geometry: set[str], convention: str) -> Link:
    f = _Fields(table, path, filename, LINK_KEYS | geometry)
    kind = f.text("joint", "revolute")
    if kind not in JOINT_TYPES:
        f.fail(f"{path}.joint", f"must be revolute or prismatic, got {kind!r}")
    values = dict(
        joint=JOINT_TYPES[kind], name=f.text("name", ""),
        mass=f.required("mass", minimum=0.0), com=f.vector("com", [0.0, 0.0, 0.0]),
        inertia=f.inertia("inertia", [0.0, 0.0, 0.0]),
        q_min=f.number("q_min"), q_max=f.number("q_max"),
        qd_max=f.number("qd_max", positive=True), tau_max=f.number("tau_max", positive=True),
        viscous=f.number("viscous", 0.0, minimum=0.0), coulomb=f.number("coulomb", 0.0,
                                                                       minimum=0.0),
        motor_inertia=f.number("motor_inertia", 0.0, minimum=0.0),
        gear_ratio=f.number("gear_ratio", 1.0, positive=True))
    if values["q_min"] is not None and values["q_max"] is not None and \
            values["q_min"] > values["q_max"]:
        f.fail(f"{path}.q_min", f"is above q_max ({values['q_min']} > {values['q_max']})")
    if convention == "chain":
        values.update(xyz=f.vector("xyz", [0.0, 0.0, 0.0]), rpy=f.vector("rpy", [0.0, 0.0, 0.0]),
                      axis=f.vector("axis", [0.0, 0.0, 1.0], unit=True))
    else:
        values.update(a=f.number("a", 0.0), alpha=f.angle("alpha"), d=f.number("d", 0.0),
                      theta=f.angle("theta"))
    return Link(**values)
