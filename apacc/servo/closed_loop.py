"""The closed servo loop: a controller driving the simulated arm along a trajectory, tick by
tick, and its tracking report (docs/servo.md, "Closed loop").

Every tick j (time t_j = j tick) the encoders are sampled, the controller is called with the
measured state and the tick's `SetpointState`, and its torque is applied through the
amplifiers' zero-order hold until t_{j+1} (apacc/servo/plant.py).  With `compute_delay` > 0
the new torque takes effect that long after the sample (the servo's computing time; the
previous torque holds meanwhile); with `delay_ticks` = 1 the torque computed from tick j's
sample is applied over tick j+1 (a controller one whole tick late; tick 0 applies its own).
An `encoder` (apacc/servo/conditions.py) quantises and perturbs what the controller
measures.  The arm starts exactly on the trajectory (q_0, qd_0) unless told otherwise.
`run_closed_loops` runs several controllers in lockstep, each on its own copy of the arm,
with one batched plant that advances every copy in one call per tick (issue 15).

`LoopResult` keeps the desired and measured motion and the torques per tick, and reports the
tracking error e = q_d - q per joint (maximum of |e| and RMS over the run).  `loop_report`
and `LoopResult.to_json` give the numbers for machines (keys `max_error_<label>` for every
controller, e.g. `max_error_computed_torque` and `max_error_pd`, and `cycles_per_tick`);
`format_loop_table` gives them for people.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from apacc.dynamics import Robot, puma560
from apacc.errors import ApaccError
from apacc.servo.controllers import SetpointState
from apacc.servo.plant import DEFAULT_STEP, Plant
from apacc.servo.trajectory import Trajectory

Controller = Callable[[int, np.ndarray, np.ndarray, SetpointState], np.ndarray]


@dataclass(frozen=True, eq=False)
class LoopResult:
    """One closed-loop run.  Arrays are (ticks, joints); row j is tick j.

    tau is the torque commanded at tick j as the amplifiers deliver it (saturated);
    cycles_per_tick is the
    controller's own count (the simulated APAC's), None for the float64 controllers."""

    label: str
    trajectory: str
    tick: float
    time: np.ndarray
    q_desired: np.ndarray
    qd_desired: np.ndarray
    q_actual: np.ndarray
    qd_actual: np.ndarray
    tau: np.ndarray
    cycles_per_tick: int | None = None

    @property
    def error(self) -> np.ndarray:
        """Tracking error q_d - q per tick and joint (rad)."""
        return self.q_desired - self.q_actual

    @property
    def max_error_per_joint(self) -> np.ndarray:
        return np.max(np.abs(self.error), axis=0)

    @property
    def rms_error_per_joint(self) -> np.ndarray:
        return np.sqrt(np.mean(self.error**2, axis=0))

    @property
    def max_error(self) -> float:
        """The maximum of |q_d - q| over joints and time (rad)."""
        return float(np.max(self.max_error_per_joint))

    @property
    def max_torque_per_joint(self) -> np.ndarray:
        return np.max(np.abs(self.tau), axis=0)

    def to_json(self, *others: LoopResult) -> str:
        """`loop_report` of this run and `others` as JSON text (sorted keys)."""
        return json.dumps(loop_report((self, *others)), indent=2, sort_keys=True) + "\n"


def run_closed_loop(
    trajectory: Trajectory,
    controller: Controller,
    robot: Robot | None = None,
    step: float = DEFAULT_STEP,
    compute_delay: float = 0.0,
    torque_limit=None,
    q0=None,
    qd0=None,
    label: str | None = None,
    delay_ticks: int = 0,
    encoder=None,
    on_tick: Callable[[], None] | None = None,
) -> LoopResult:
    """Servo `robot` (the PUMA 560 by default) along `trajectory` with `controller`.

    step          -- longest RK4 step of the plant (s); the default, one step per 1 ms tick,
                     is within 1e-12 rad of a 1/32 ms reference (apacc/servo/plant.py)
    compute_delay -- seconds from the encoder sample to the new torque, 0 <= delay < tick
    torque_limit  -- amplifier saturation (N m), a number or one per joint; None: none
    q0, qd0       -- initial state; default the trajectory's first set point
    label         -- name in reports; default the controller's `label` attribute
    delay_ticks   -- 0, or 1 for a torque applied one tick after its sample (then
                     compute_delay is not used)
    encoder       -- what the controller measures (None: the exact state)
    on_tick       -- called after every tick (a progress bar's update)"""
    (result,) = run_closed_loops(trajectory, (controller,), robot, step, compute_delay,
                                 torque_limit, q0, qd0, (label,), delay_ticks, (encoder,),
                                 on_tick)
    return result


def run_closed_loops(
    trajectory: Trajectory,
    controllers: Sequence[Controller],
    robot: Robot | None = None,
    step: float = DEFAULT_STEP,
    compute_delay: float = 0.0,
    torque_limit=None,
    q0=None,
    qd0=None,
    labels: Sequence[str | None] | None = None,
    delay_ticks: int = 0,
    encoders: Sequence | None = None,
    on_tick: Callable[[], None] | None = None,
) -> tuple[LoopResult, ...]:
    """`run_closed_loop` of each of `controllers` on its own copy of the arm, in lockstep:
    one batched plant (apacc/servo/plant.py) advances every copy in one `hold` per tick, so
    the runs share the per-tick work outside the controllers and the dynamics themselves.
    The runs do not interact; each gives what
    `run_closed_loop` of its controller alone gives, to rounding.  labels, encoders: one
    per controller (None: the defaults of `run_closed_loop`); on_tick is called once per
    tick of all runs.  The other arguments are those of `run_closed_loop`, for every run."""
    robot = robot if robot is not None else puma560()
    runs = len(controllers)
    labels = tuple(labels) if labels is not None else (None,) * runs
    encoders = tuple(encoders) if encoders is not None else (None,) * runs
    if not runs or len(labels) != runs or len(encoders) != runs:
        raise ApaccError(f"closed loop: {runs} controllers need as many labels and encoders")
    if trajectory.joints != robot.n:
        raise ApaccError(f"trajectory has {trajectory.joints} joints, {robot.name} has {robot.n}")
    if delay_ticks not in (0, 1):
        raise ApaccError(f"delay_ticks must be 0 or 1, got {delay_ticks}")
    if not 0.0 <= compute_delay < trajectory.tick:
        raise ApaccError(
            f"compute delay {compute_delay} s must be in [0, tick = {trajectory.tick} s)"
        )
    q_start = np.asarray(trajectory.q[0] if q0 is None else q0, dtype=np.float64)
    qd_start = np.asarray(trajectory.qd[0] if qd0 is None else qd0, dtype=np.float64)
    plant = Plant(robot, np.tile(q_start, (runs, 1)), np.tile(qd_start, (runs, 1)), step=step,
                  torque_limit=torque_limit)
    ticks, per = trajectory.ticks, trajectory.ticks_per_segment
    q_d, qd_d, qdd_d = trajectory.desired(np.arange(ticks))
    words = trajectory.host_word_table().reshape(trajectory.segments, -1)
    q_actual, qd_actual = np.empty((runs,) + q_d.shape), np.empty((runs,) + q_d.shape)
    applied = np.empty((runs,) + q_d.shape)
    tau = np.empty((runs, robot.n))
    previous = None
    for j in range(ticks):
        q_actual[:, j], qd_actual[:, j] = plant.q, plant.qd
        if not (_sendable(plant.q) and _sendable(plant.qd)):
            raise ApaccError(_diverged(plant, labels, j, trajectory.tick))
        segment = j // per
        setpoint = SetpointState(
            j, segment, j - segment * per, words[segment], q_d[j], qd_d[j], qdd_d[j]
        )
        for r, controller in enumerate(controllers):
            encoder = encoders[r]
            q, qd = ((plant.q[r].copy(), plant.qd[r].copy()) if encoder is None
                     else encoder.read(plant.q[r], plant.qd[r]))
            tau[r] = _torque(controller(j, q, qd, setpoint), robot, j)
        if delay_ticks:  # the torque of the previous tick's sample holds this tick
            held = tau if previous is None else previous
            plant.hold(held, trajectory.tick)
            applied[:, j] = plant.applied(held)
        else:
            plant.hold(tau if previous is None else previous, compute_delay)
            plant.hold(tau, trajectory.tick - compute_delay)
            applied[:, j] = plant.applied(tau)
        previous = tau.copy()
        if on_tick is not None:
            on_tick()
    return tuple(
        LoopResult(
            label=label if label is not None else str(getattr(controller, "label",
                                                                "controller")),
            trajectory=trajectory.name,
            tick=trajectory.tick,
            time=trajectory.tick_times(),
            q_desired=q_d,
            qd_desired=qd_d,
            q_actual=q_actual[r],
            qd_actual=qd_actual[r],
            tau=applied[r],
            cycles_per_tick=getattr(controller, "cycles_per_tick", None),
        )
        for r, (controller, label) in enumerate(zip(controllers, labels, strict=True))
    )


def loop_report(results) -> dict:
    """The numbers of one or more runs (distinct labels) for JSON.

    Per run: max_error_<label> (rad, over joints and time), max_error_per_joint_<label>,
    rms_error_<label> (per joint), max_torque_<label> (N m, per joint).  Shared:
    cycles_per_tick (the first run's that has one, else None), trajectory, ticks, tick (s),
    and error_ratio_pd_to_computed_torque when both of those runs are present."""
    results = tuple(results)
    labels = [r.label for r in results]
    if not results or len(set(labels)) != len(labels):
        raise ApaccError(f"loop report needs runs with distinct labels, got {labels}")
    cycles = next((r.cycles_per_tick for r in results if r.cycles_per_tick is not None), None)
    report: dict = {
        "cycles_per_tick": cycles,
        "trajectory": results[0].trajectory,
        "ticks": int(results[0].time.size),
        "tick": results[0].tick,
    }
    for r in results:
        report[f"max_error_{r.label}"] = r.max_error
        report[f"max_error_per_joint_{r.label}"] = r.max_error_per_joint.tolist()
        report[f"rms_error_{r.label}"] = r.rms_error_per_joint.tolist()
        report[f"max_torque_{r.label}"] = r.max_torque_per_joint.tolist()
    by_label = {r.label: r for r in results}
    if "pd" in by_label and "computed_torque" in by_label:
        report["error_ratio_pd_to_computed_torque"] = (
            by_label["pd"].max_error / by_label["computed_torque"].max_error
        )
    return report


def format_loop_table(results) -> str:
    """A text table of max and RMS tracking error per joint (rad) for each run."""
    results = tuple(results)
    joints = results[0].q_desired.shape[1]
    head = f"{'controller':<18} {'':>4}" + "".join(f"{f'joint {i + 1}':>11}" for i in range(joints))
    lines = [head + f"{'all':>11}"]
    for r in results:
        for name, per_joint, overall in (
            ("max", r.max_error_per_joint, r.max_error),
            ("rms", r.rms_error_per_joint, float(np.sqrt(np.mean(r.error**2)))),
        ):
            cells = "".join(f"{x:>11.3e}" for x in per_joint)
            lines.append(f"{r.label:<18} {name:>4}{cells}{overall:>11.3e}")
    return "\n".join(lines) + "\n"


def _torque(value, robot: Robot, tick: int) -> np.ndarray:
    tau = np.asarray(value, dtype=np.float64)
    if tau.shape != (robot.n,) or not np.all(np.isfinite(tau)):
        raise ApaccError(
            f"controller returned {value!r} at tick {tick}; expected {robot.n} finite torques"
        )
    return tau


def _sendable(x: np.ndarray) -> bool:
    """Can the host send x as float32 words: finite and within float32's range?"""
    return bool(np.all(np.abs(x) <= np.finfo(np.float32).max))


def _diverged(plant, labels, tick: int, step: float) -> str:
    """The error of a plant whose state no longer fits the words the host sends."""
    runs = [label or f"controller {r + 1}" for r, label in enumerate(labels)
            if not (_sendable(plant.q[r]) and _sendable(plant.qd[r]))]
    return (f"closed loop: the plant's state is beyond float32 at tick {tick} (t = "
            f"{tick * step:.3f} s) in the run of {', '.join(runs)}: the arm's integration "
            "diverged (a stiff plant, e.g. Coulomb friction on a joint of little inertia "
            "without its motor's armature, at this tick)")
