"""The two reference servo controllers in float64, and what every controller is handed
(docs/servo.md, "Controllers").

A controller is any callable `controller(tick_index, q_measured, qd_measured, setpoint) ->
tau` (joint torques, N m), called once per servo tick by apacc/servo/closed_loop.py;
`setpoint` is a `SetpointState`.  An optional `label` attribute names it in reports, and an
optional `cycles_per_tick` attribute (the simulated APAC's) is copied into the result.

- `ComputedTorque`: the paper's control law, Eq. 13 substituted into the Newton-Euler
  Eqs. 3-9: tau = rne(q, qd, qdd_d + Kv (qd_d - qd) + Kp (q_d - q)), with the example's
  Kp = 100, Kv = 20 (critically damped, Kv = 2 sqrt(Kp)).
- `JointPD`: the PUMA's own scheme ("Current Control Methods"): an independent position plus
  derivative servo per joint with constant gains and no model -- no gravity compensation, no
  feedforward: tau_i = Kp_i (q_d,i - q_i) + Kv_i (qd_d,i - qd_i).  The gains are tuned
  critically damped at nominal inertia: with D_ii the diagonal of the mass matrix at `home`,
  Kp_i = D_ii w^2 and Kv_i = 2 D_ii w, w the closed-loop natural frequency (10 rad/s by
  default, the bandwidth of the computed-torque gains, sqrt(100)).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from apacc.dynamics import Robot, mass_matrix, rne
from apacc.servo.trajectory import HOME

KP = 100.0
KV = 20.0
PD_NATURAL_FREQUENCY = 10.0


@dataclass(frozen=True)
class SetpointState:
    """What the servo knows of the motion at one tick.

    tick, segment, tick_in_segment -- j, k = j // N and n = j - k N
    host_words  -- the words the host sent at set point k (apacc/servo/trajectory.py,
                   `Trajectory.host_words`); a new segment starts when tick_in_segment is 0
    q_d, qd_d, qdd_d -- the desired motion at this tick (closed form, float64)
    """

    tick: int
    segment: int
    tick_in_segment: int
    host_words: np.ndarray
    q_d: np.ndarray
    qd_d: np.ndarray
    qdd_d: np.ndarray

    @property
    def new_segment(self) -> bool:
        return self.tick_in_segment == 0


class ComputedTorque:
    """Eq. 13 in the N-E equations, float64: the model-based controller the APAC runs."""

    label = "computed_torque"

    def __init__(self, robot: Robot, kp=KP, kv=KV):
        self.robot = robot
        self.kp = np.broadcast_to(np.asarray(kp, dtype=np.float64), (robot.n,)).copy()
        self.kv = np.broadcast_to(np.asarray(kv, dtype=np.float64), (robot.n,)).copy()

    def __call__(self, tick: int, q, qd, setpoint: SetpointState) -> np.ndarray:
        qdd = setpoint.qdd_d + self.kv * (setpoint.qd_d - qd) + self.kp * (setpoint.q_d - q)
        return rne(self.robot, q, qd, qdd)


class JointPD:
    """The PUMA scheme: constant-gain joint PD, critically damped at nominal inertia."""

    label = "pd"

    def __init__(self, robot: Robot, natural_frequency: float = PD_NATURAL_FREQUENCY, home=HOME):
        inertia = np.diag(mass_matrix(robot, np.asarray(home, dtype=np.float64)))
        self.natural_frequency = float(natural_frequency)
        self.kp = inertia * self.natural_frequency**2
        self.kv = 2.0 * inertia * self.natural_frequency

    def __call__(self, tick: int, q, qd, setpoint: SetpointState) -> np.ndarray:
        return self.kp * (setpoint.q_d - q) + self.kv * (setpoint.qd_d - qd)
