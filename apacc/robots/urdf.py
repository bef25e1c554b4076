"""URDF import: the serial chain between two links of a URDF as a `chain` description
(docs/robots.md, "URDF").  Needs the optional extra `urdf` (urdf_parser_py, the ROS URDF
parser): `pip install 'apacc[urdf]'`.

The chain runs from `base` (default: the root link) to `tip` (default: the only leaf; a
tree with several needs --tip).  Each revolute, continuous or prismatic joint on the way is
one link of the description: its origin (xyz, rpy: URDF's R = Rz(yaw) Ry(pitch) Rx(roll))
and axis as written, the child link's inertial (origin xyz/rpy, mass, ixx..izz) turned into
a centre of mass and an inertia tensor in the link frame.  A fixed joint is folded away:
its transform joins the next moving joint's origin, and its child's inertial joins the
link it is welded to (parallel-axis theorem); the base link's own inertial carries no load
and is left out.  Joint limits (lower, upper, velocity, effort) and dynamics (damping ->
viscous, friction -> Coulomb) are kept.  Floating and planar joints are errors.
"""

from __future__ import annotations

import math

import numpy as np

from apacc.errors import ApaccError
from apacc.robots.description import Description, Link, float3, rpy_matrix

MOVING = {"revolute": "R", "continuous": "R", "prismatic": "P"}


def _parser():
    try:
        from urdf_parser_py import urdf
    except ImportError:
        raise ApaccError("URDF import needs urdf_parser_py: pip install 'apacc[urdf]'") from None
    return urdf


def _pose(origin) -> np.ndarray:
    pose = np.eye(4)
    if origin is not None:
        pose[:3, :3] = rpy_matrix(origin.rpy or (0.0, 0.0, 0.0))
        pose[:3, 3] = origin.xyz or (0.0, 0.0, 0.0)
    return pose


def _rpy(rotation: np.ndarray) -> tuple[float, float, float]:
    """URDF roll, pitch, yaw of a rotation matrix (R = Rz(yaw) Ry(pitch) Rx(roll))."""
    pitch = math.asin(max(-1.0, min(1.0, -rotation[2, 0])))
    if abs(rotation[2, 0]) < 1 - 1e-12:
        roll = math.atan2(rotation[2, 1], rotation[2, 2])
        yaw = math.atan2(rotation[1, 0], rotation[0, 0])
    else:  # gimbal lock: put everything in yaw
        roll, yaw = 0.0, math.atan2(-rotation[0, 1], rotation[1, 1])
    return roll, pitch, yaw


def _inertial(link, pose: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """(mass, centre of mass, inertia about it) of a URDF link in the frame `pose` maps its
    frame into."""
    inertial = link.inertial
    if inertial is None or inertial.mass is None:
        return 0.0, np.zeros(3), np.zeros((3, 3))
    i = inertial.inertia
    tensor = np.zeros((3, 3)) if i is None else np.array(
        [[i.ixx, i.ixy, i.ixz], [i.ixy, i.iyy, i.iyz], [i.ixz, i.iyz, i.izz]], dtype=float)
    frame = pose @ _pose(inertial.origin)
    rotation = frame[:3, :3]
    return float(inertial.mass), frame[:3, 3].copy(), rotation @ tensor @ rotation.T


def _combine(a, b):
    """Two rigid bodies (mass, com, inertia about com) in one frame, as one."""
    (ma, ca, ia), (mb, cb, ib) = a, b
    total = ma + mb
    if total == 0:
        return 0.0, np.zeros(3), ia + ib
    centre = (ma * ca + mb * cb) / total

    def shift(m, r):
        return m * (float(r @ r) * np.eye(3) - np.outer(r, r))

    return total, centre, ia + shift(ma, ca - centre) + ib + shift(mb, cb - centre)


def description_from_urdf(text: str, filename: str, base: str | None = None,
                          tip: str | None = None) -> Description:
    """The chain base..tip of the URDF `text` (module docstring)."""
    urdf = _parser()
    try:
        robot = urdf.URDF.from_xml_string(text.encode())
    except Exception as e:  # the parser raises whatever its XML layer raises
        message = str(e).splitlines()[0] if str(e) else type(e).__name__
        raise ApaccError(f"{filename}: error: not a readable URDF: {message}") from None
    links = {link.name: link for link in robot.links}
    children: dict[str, list] = {}
    for joint in robot.joints:
        children.setdefault(joint.parent, []).append(joint)
    base = base or robot.get_root()
    if base not in links:
        raise ApaccError(f"{filename}: error: no link named {base!r} (--base)")
    if tip is None:
        leaves = sorted(name for name in links if name not in children and name != base)
        if len(leaves) != 1:
            raise ApaccError(f"{filename}: error: the tree has {len(leaves)} leaves "
                             f"({', '.join(leaves)}); choose one with --tip")
        tip = leaves[0]
    if tip not in links:
        raise ApaccError(f"{filename}: error: no link named {tip!r} (--tip)")
    try:
        names = robot.get_chain(base, tip, joints=True, links=False)
    except Exception:
        names = None
    if not names:
        raise ApaccError(f"{filename}: error: no chain of joints from {base!r} to {tip!r}")
    joints = {j.name: j for j in robot.joints}
    pending = np.eye(4)  # fixed transforms since the last moving joint's frame
    out: list[dict] = []
    for name in names:
        joint = joints[name]
        step = pending @ _pose(joint.origin)
        child = links[joint.child]
        if joint.type == "fixed":
            if out:  # welded to the last moving link
                out[-1]["body"] = _combine(out[-1]["body"], _inertial(child, step))
            pending = step
            continue
        if joint.type not in MOVING:
            raise ApaccError(f"{filename}: error: joint {name!r} is {joint.type}; a serial arm "
                             "has revolute, continuous, prismatic or fixed joints")
        out.append({"joint": joint, "pose": step, "body": _inertial(child, np.eye(4))})
        pending = np.eye(4)
    if not out:
        raise ApaccError(f"{filename}: error: no moving joint from {base!r} to {tip!r}")
    return Description(name=_identifier(robot.name), convention="chain",
                       links=tuple(_link(item, filename) for item in out),
                       title=robot.name or "URDF arm", source=f"URDF {filename}",
                       origin=filename)


def _identifier(name: str | None) -> str:
    text = "".join(ch if ch.isalnum() or ch in "_.-" else "_" for ch in (name or "urdf"))
    return text or "urdf"


def _link(item: dict, filename: str) -> Link:
    joint, pose = item["joint"], item["pose"]
    mass, com, inertia = item["body"]
    axis = np.array(joint.axis if joint.axis is not None else (1.0, 0.0, 0.0), dtype=float)
    if not np.all(np.isfinite(axis)) or not np.linalg.norm(axis) > 0:
        raise ApaccError(f"{filename}: error: joint {joint.name!r} has no usable axis")
    limit, dynamics = joint.limit, joint.dynamics
    revolute_limits = joint.type != "continuous" and limit is not None
    return Link(
        joint=MOVING[joint.type], name=joint.name, mass=mass,
        com=float3(com),
        inertia=tuple(tuple(float(x) for x in row) for row in 0.5 * (inertia + inertia.T)),
        xyz=float3(pose[:3, 3]), rpy=_rpy(pose[:3, :3]),
        axis=float3(axis / np.linalg.norm(axis)),
        q_min=float(limit.lower) if revolute_limits and limit.lower is not None else None,
        q_max=float(limit.upper) if revolute_limits and limit.upper is not None else None,
        qd_max=float(limit.velocity) if limit is not None and limit.velocity else None,
        tau_max=float(limit.effort) if limit is not None and limit.effort else None,
        viscous=float(dynamics.damping or 0.0) if dynamics is not None else 0.0,
        coulomb=float(dynamics.friction or 0.0) if dynamics is not None else 0.0)
