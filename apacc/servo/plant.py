"""The simulated arm: forward dynamics integrated by fixed-step RK4 under a zero-order-held
torque, sampled by ideal encoders (docs/servo.md, "Plant").

The torque the servo outputs at a tick is held by the amplifiers until the next one (a
zero-order hold); over each hold interval the arm's state (q, qd) is advanced by classical
RK4 steps of D(q) qdd = tau - b(q, qd) in equal steps no longer than `step`.  For an
all-revolute standard-DH arm the dynamics are the straight-line float code of
apacc/servo/plant_dynamics.py, whose steps agree with `apacc.dynamics.rk4_step` (from the
Newton-Euler Eqs. 3-9) to rounding; any other arm
takes `apacc.dynamics.rk4_step` itself.  The encoders and tachometers are ideal unless an `encoder`
(apacc/servo/conditions.py: quantisation and noise) is given: `sample()` returns the exact
state, or what that encoder reads of it.  An optional `torque_limit` saturates the
amplifiers.  The state may be one arm, (n,) arrays, or a batch of independent copies of it,
(rows, n) arrays advanced together by each `hold` (the closed loop runs its controllers in
lockstep on one plant, apacc/servo/closed_loop.py).
"""

from __future__ import annotations

import math

import numpy as np

from apacc.dynamics import Robot, kinetic_energy, potential_energy, rk4_step
from apacc.errors import ApaccError
from apacc.servo.plant_dynamics import ArmDynamics

DEFAULT_STEP = 1e-3
"""One RK4 step per 1 ms servo tick: against a 1/32 ms reference the closed-loop motion
differs by 1e-12 rad (a quarter-tick step: 1e-14), eight orders below the tracking errors
the loop reports (docs/servo.md, "Plant"), at a quarter of the cost."""


class Plant:
    """State (q, qd) of `robot` at time `time`, advanced by `hold(tau, duration)`: (n,)
    arrays, or (rows, n) for a batch of arms (then `tau` is (rows, n) too)."""

    def __init__(
        self,
        robot: Robot,
        q,
        qd,
        step: float = DEFAULT_STEP,
        torque_limit=None,
        gravity=None,
        encoder=None,
    ):
        if not step > 0:
            raise ApaccError(f"plant: integration step must be > 0, got {step}")
        self.robot = robot
        self.step = float(step)
        self.gravity = gravity
        self.dynamics = ArmDynamics(robot, gravity) if ArmDynamics.fits(robot) else None
        self.q = _joint_vector(robot, q, "q")
        self.qd = _joint_vector(robot, qd, "qd", self.q.shape)
        self.torque_limit = None
        if torque_limit is not None:
            limit = np.broadcast_to(np.asarray(torque_limit, dtype=np.float64), (robot.n,))
            if not np.all(limit > 0):
                raise ApaccError("plant: torque limits must be > 0")
            self.torque_limit = limit.copy()
        self.time = 0.0
        self.encoder = encoder

    def sample(self) -> tuple[np.ndarray, np.ndarray]:
        """What the encoders (q) and tachometers (qd) read now: copies of the state, or the
        encoder's reading of it."""
        if self.encoder is not None:
            return self.encoder.read(self.q, self.qd)
        return self.q.copy(), self.qd.copy()

    def applied(self, tau) -> np.ndarray:
        """The torque the amplifiers deliver for a commanded `tau` (saturated if limited)."""
        tau = _joint_vector(self.robot, tau, "tau", self.q.shape)
        if self.torque_limit is None:
            return tau
        return np.clip(tau, -self.torque_limit, self.torque_limit)

    def hold(self, tau, duration: float) -> None:
        """Advance `duration` seconds with the applied torque of `tau` held constant."""
        if duration <= 0:
            return
        tau = self.applied(tau)
        steps = max(1, math.ceil(duration / self.step - 1e-9))
        dt = duration / steps
        q, qd = self.q, self.qd
        if self.dynamics is not None:
            q, qd = self.dynamics.rk4_step(q, qd, tau, dt, steps)
        else:
            for _ in range(steps):
                q, qd = rk4_step(self.robot, q, qd, tau, dt, self.gravity)
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(qd))):
            raise ApaccError(f"plant: the arm's state is no longer finite at t = {self.time:.6g} s")
        self.q, self.qd = q, qd
        self.time += duration

    def energy(self):
        """Kinetic plus potential energy (J), zero potential at the base origin: a float, or
        one per row of a batch."""
        energy = (kinetic_energy(self.robot, self.q, self.qd)
                  + potential_energy(self.robot, self.q, self.gravity))
        return float(energy) if self.q.ndim == 1 else energy


def _joint_vector(robot: Robot, value, name: str, shape=None) -> np.ndarray:
    """`value` as float64 joint values: (n,) or (rows, n), or exactly `shape` if given."""
    vector = np.array(value, dtype=np.float64)
    fits = (vector.shape == shape if shape is not None
            else vector.ndim in (1, 2) and vector.shape[-1] == robot.n and vector.size)
    if not fits or not np.all(np.isfinite(vector)):
        rows = "" if shape is None or len(shape) == 1 else " rows of"
        raise ApaccError(f"plant: {name} must be{rows} {robot.n} finite numbers, got {value!r}")
    return vector
