"""A compiled torque program (what `apacc gen` writes: one set point = one servo tick) on
the simulated APAC, as a closed-loop controller (docs/servo.md, "Any arm in the loop").

Every tick the host sends the program's inputs, in its I/O map's order, and reads the
torques back:

  q[i], qd[i]               the measurement (encoders and tachometers), float32 words
  q_d[i], qd_d[i], qdd_d[i] the desired motion at this tick (the host interpolates)
  qdd[i]                    (a program without a control law) qdd_d + Kv e' + Kp e
  c[i], s[i]                cos and sin of the measured q[i] (the host's table look-up)
  sgn[i]                    the sign of the measured qd[i] (for Coulomb friction)

The simulator's cycles from one wait for input to the next are the tick's machine time.
"""

from __future__ import annotations

import numpy as np

from apacc import arith
from apacc.backend.image import Image, with_streamed
from apacc.errors import ApaccError
from apacc.machine import APAC, Machine
from apacc.servo.apac_controller import ELEMENT, ChipController
from apacc.servo.controllers import KP, KV, SetpointState

KNOWN = ("q", "qd", "q_d", "qd_d", "qdd_d", "qdd", "c", "s", "sgn")


class TorqueProgramController(ChipController):
    """A single-block torque program in the loop (module docstring)."""

    every_tick_a_setpoint = True

    def __init__(self, image: Image, joints: int, machine: Machine = APAC,
                 refresh: bool = True, label: str = "computed_torque"):
        self.inputs = []
        for name in image.inputs:
            m = ELEMENT.match(name)
            if m is None or m.group(1) not in KNOWN or int(m.group(2)) > joints:
                raise ApaccError(f"torque program: input {name!r} is not one of "
                                 f"{', '.join(f'{k}[i]' for k in KNOWN)} for {joints} joints")
            self.inputs.append((m.group(1), int(m.group(2)) - 1))
        outputs = []
        for name in image.outputs:
            m = ELEMENT.match(name)
            if m is None or m.group(1) != "tau":
                raise ApaccError(f"torque program: output {name!r} is not tau[i]")
            outputs.append(int(m.group(2)) - 1)
        if sorted(outputs) != list(range(joints)):
            raise ApaccError(f"torque program: it must write tau[1..{joints}], each once")
        self.outputs = outputs
        self.joints = joints
        self.image = image
        super().__init__(image, machine, refresh, label, "torque program")

    def __call__(self, tick: int, q, qd, setpoint: SetpointState) -> np.ndarray:
        q, qd = np.asarray(q, dtype=float), np.asarray(qd, dtype=float)
        values = {"q": q, "qd": qd, "q_d": setpoint.q_d, "qd_d": setpoint.qd_d,
                  "qdd_d": setpoint.qdd_d, "c": np.cos(q), "s": np.sin(q), "sgn": np.sign(qd),
                  "qdd": setpoint.qdd_d + KV * (setpoint.qd_d - qd) + KP * (setpoint.q_d - q)}
        words = [int(arith.words(np.array([values[kind][j]]))[0]) for kind, j in self.inputs]
        sent = with_streamed(self.image, [words]).ravel().tolist()  # the streamed constants
        return self._exchange(tick, sent, self.outputs, setpoint.new_segment)
