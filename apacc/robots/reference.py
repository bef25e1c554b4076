"""The numpy torque reference `apacc verify` checks a robot program against (docs/robots.md,
"Verifying against the description"; docs/verify.md).

A `RobotCheck` is a description and how the program uses it: the control law, the gains,
and whether friction and armature are in it.  It comes from the program's container
metadata (key "robot", written by `apacc gen`, apacc/robots/embed.py) or from a
description given with `apacc verify --robot`, the rest then read off the program: the law
from its inputs (qdd[i]: none; q_d[i]...: Eq. 13), the gains from its constants named Kp,
Kv (one for all joints, Kp[i] per joint, or Kp[i, s] a matrix), friction from an input
sgn[i] or constants Fv[i], armature from constants Ia[i].

`sample_inputs` draws physical set points: joint positions inside the joint limits (and
within [-pi, pi]; a prismatic joint without limits in [0, 1] m), rates in [-2, 2], the
desired motion near the measured one, c[i] and s[i] the cosine and sine of the (float32)
q[i], sgn[i] the sign of the (float32) qd[i].  `torques` is apacc.dynamics.rne of the
description at those set points, qdd from Eq. 13 as the program computes it.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from apacc import arith
from apacc.dynamics import rne
from apacc.errors import ApaccError
from apacc.gen.options import GenOptions
from apacc.robots.description import Description

_ELEMENT = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)(?:\[(\d+)(?:, (\d+))?\])?\Z")


@dataclass(frozen=True)
class RobotCheck:
    """What the reference needs: the arm, the law and its gain matrices, the terms."""

    description: Description
    law: str
    kp: np.ndarray  # (n, n)
    kv: np.ndarray
    friction: bool
    armature: bool

    @property
    def note(self) -> str:
        terms = [t for t, on in (("friction", self.friction), ("armature", self.armature)) if on]
        law = "" if self.law == "none" else " and 13"
        extra = f", with {' and '.join(terms)}" if terms else ""
        return f"{self.description.title or self.description.name}, Eqs. 3-9{law}{extra}"


def check_from_metadata(robot: dict, constants: dict[str, float]) -> RobotCheck:
    """The check of a program `apacc gen` wrote (metadata key "robot")."""
    description = Description.from_dict(robot["description"], "<container metadata>")
    gen = GenOptions.from_dict(robot["gen"])
    kp, kv = _gains(description.n, constants, gen.kp, gen.velocity_gain)
    return RobotCheck(description, gen.law, kp, kv, gen.friction, gen.armature)


def check_from_program(description: Description, input_names, constants: dict[str, float]
                       ) -> RobotCheck:
    """The check of any program against `description` (`apacc verify --robot`)."""
    families = {m.group(1) for name in input_names if (m := _ELEMENT.match(name))}
    law = "none" if "qdd" in families else "diagonal"
    missing = {"q", "qd"} | ({"qdd"} if law == "none" else {"q_d", "qd_d", "qdd_d"})
    if not missing <= families:
        absent = ", ".join(sorted(missing - families))
        raise ApaccError(f"verify --robot: the program reads no {absent}[i]; a robot program"
                         " reads q[i], qd[i] and qdd[i] or q_d[i], qd_d[i], qdd_d[i]")
    kp, kv = _gains(description.n, constants, None, None)
    if law != "none" and (kp is None or kv is None):
        raise ApaccError("verify --robot: the program has no constants named Kp and Kv")
    names = {m.group(1) for k in constants if (m := _ELEMENT.match(k))}
    friction = "sgn" in families or "Fv" in names
    return RobotCheck(description, law, kp, kv, friction, "Ia" in names)


def _gains(n: int, constants: dict[str, float], kp_default, kv_default):
    """Kp, Kv as (n, n) matrices from the program's constants, else the defaults."""
    out = []
    for name, default in (("Kp", kp_default), ("Kv", kv_default)):
        matrix = None if default is None else float(default) * np.eye(n)
        if name in constants:
            matrix = constants[name] * np.eye(n)
        for key, value in constants.items():
            m = _ELEMENT.match(key)
            if m is None or m.group(1) != name or m.group(2) is None:
                continue
            matrix = np.zeros((n, n)) if matrix is None else matrix
            i = int(m.group(2)) - 1
            j = i if m.group(3) is None else int(m.group(3)) - 1
            if 0 <= i < n and 0 <= j < n:
                matrix[i, j] = value
        out.append(matrix)
    return out


def _float32(x: np.ndarray) -> np.ndarray:
    return arith.values(arith.words(np.asarray(x, dtype=float)))


def sample_inputs(check: RobotCheck, names, count: int, seed: int = 0) -> dict[str, np.ndarray]:
    """Reproducible physical set points for the inputs `names` (module docstring)."""
    description = check.description
    n = description.n
    rng = np.random.default_rng(seed)
    low, high = description.limits("q_min"), description.limits("q_max")
    q = np.empty((count, n))
    for k, link in enumerate(description.links):
        default = (-np.pi, np.pi) if link.joint == "R" else (0.0, 1.0)
        lo = default[0] if low is None else max(low[k], default[0] if link.joint == "R"
                                                else -np.inf)
        hi = default[1] if high is None else min(high[k], default[1] if link.joint == "R"
                                                 else np.inf)
        if not np.isfinite(lo) or not np.isfinite(hi):
            lo, hi = default
        q[:, k] = rng.uniform(lo, hi, count)
    q = _float32(q)
    qd = _float32(rng.uniform(-2, 2, (count, n)))
    values = {"q": q, "qd": qd, "c": np.cos(q), "s": np.sin(q), "sgn": np.sign(qd),
              "q_d": q + rng.uniform(-0.05, 0.05, (count, n)),
              "qd_d": rng.uniform(-2, 2, (count, n)), "qdd_d": rng.uniform(-5, 5, (count, n)),
              "qdd": rng.uniform(-5, 5, (count, n))}
    out = {}
    for name in names:
        m = _ELEMENT.match(name)
        family, index = (m.group(1), m.group(2)) if m else (name, None)
        if family in values and index is not None and 1 <= int(index) <= n:
            out[name] = _float32(values[family][:, int(index) - 1])
        else:
            out[name] = _float32(rng.uniform(-1, 1, count))
    return out


def torques(check: RobotCheck, inputs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """tau[i] of apacc.dynamics.rne at the sampled set points."""
    n = check.description.n

    def column(family: str) -> np.ndarray:
        try:
            return np.stack([inputs[f"{family}[{i}]"] for i in range(1, n + 1)], axis=1)
        except KeyError as e:
            raise ApaccError(f"verify: the robot program does not read {e.args[0]}") from None

    q, qd = column("q"), column("qd")
    if check.law == "none":
        qdd = column("qdd")
    else:
        qdd = (column("qdd_d") + (column("qd_d") - qd) @ check.kv.T
               + (column("q_d") - q) @ check.kp.T)
    model = check.description.robot(friction=check.friction, armature=check.armature)
    tau = rne(model, q, qd, qdd)
    return {f"tau[{i}]": tau[:, i - 1] for i in range(1, n + 1)}
