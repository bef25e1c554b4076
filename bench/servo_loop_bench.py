"""Closed-loop benchmark of the full servo program (docs/servo.md, "The servo program in the
loop"): examples/ne_servo.apl compiled and run on the simulated APAC, servoing the simulated
PUMA 560 along the bundled default trajectory, against the PUMA's joint PD.

    python bench/servo_loop_bench.py

Prints one table: PM words; the chip's cycles per tick with and without PM refresh (the
worst tick, a set point's first, and the worst other tick) and microseconds per tick at
the machine's cycle time; the max and RMS tracking error of both controllers over the whole
motion and their ratio; the wall time of each run and the simulator's speed inside the loop.

The program's control flow does not depend on data, so its cycle counts do not depend on
the motion: the no-refresh figures come from the first two set points alone.  The two
full runs take about a minute each (the plant's RK4 dominates).
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from apacc.compiler import Options, compile_text
from apacc.dynamics import puma560
from apacc.servo import JointPD, default_trajectory, run_closed_loop, run_closed_loops
from apacc.servo.apac_controller import ApacController
from apacc.servo.plant import DEFAULT_STEP
from apacc.servo.trajectory import Trajectory

SOURCE = Path(__file__).resolve().parents[1] / "examples" / "ne_servo.apl"


def main() -> None:
    start = time.perf_counter()
    image = compile_text(SOURCE.read_text(), "examples/ne_servo.apl", Options()).image
    compile_s = time.perf_counter() - start
    robot = puma560()
    trajectory = default_trajectory()

    short = Trajectory(q=trajectory.q[:3], qd=trajectory.qd[:3], name="first two set points")
    no_refresh = ApacController(image, refresh=False)
    run_closed_loop(short, no_refresh, robot)

    chip = Timed(ApacController(image))
    start = time.perf_counter()
    apac, pd = run_closed_loops(trajectory, (chip, JointPD(robot)), robot)
    loop_s = time.perf_counter() - start
    sim_s, chip = chip.seconds, chip.controller
    fine = run_closed_loops(trajectory, (ApacController(image), JointPD(robot)), robot,
                            step=DEFAULT_STEP / 4)
    drift = [float(np.max(np.abs(run.q_actual - ref.q_actual)))
             for run, ref in zip((apac, pd), fine, strict=True)]

    on, off = chip.timing(), no_refresh.timing()
    cycle_us = chip.machine.cycle_us
    rows = [
        ("program", "examples/ne_servo.apl", f"compiled in {compile_s:.1f} s"),
        ("PM words", f"{len(image.pm)}", f"of {chip.machine.pm_words}"),
        ("trajectory", trajectory.name, f"{trajectory.segments} set points, "
                                        f"{trajectory.ticks} ticks of "
                                        f"{trajectory.tick * 1e3:g} ms"),
        ("cycles per tick, worst (set point's first)",
         f"{on['cycles_per_setpoint_tick']}", f"{off['cycles_per_setpoint_tick']} no refresh"),
        ("cycles per tick, other ticks", f"{on['cycles_per_plain_tick']}",
         f"{off['cycles_per_plain_tick']} no refresh"),
        ("cycles per tick, mean", f"{on['mean_cycles_per_tick']:.1f}",
         f"{off['mean_cycles_per_tick']:.1f} no refresh"),
        ("us per tick, worst", f"{on['cycles_per_tick'] * cycle_us:.1f}",
         f"{off['cycles_per_tick'] * cycle_us:.1f} no refresh; "
         f"tick {trajectory.tick * 1e6:g} us"),
        ("us per tick, other ticks", f"{on['cycles_per_plain_tick'] * cycle_us:.1f}",
         f"{off['cycles_per_plain_tick'] * cycle_us:.1f} no refresh"),
        ("max error, computed torque on the APAC (rad)", f"{apac.max_error:.3e}",
         f"per joint {_joints(apac.max_error_per_joint)}"),
        ("rms error, computed torque on the APAC (rad)", f"{_rms(apac):.3e}",
         f"per joint {_joints(apac.rms_error_per_joint)}"),
        ("max error, joint PD (rad)", f"{pd.max_error:.3e}",
         f"per joint {_joints(pd.max_error_per_joint)}"),
        ("rms error, joint PD (rad)", f"{_rms(pd):.3e}",
         f"per joint {_joints(pd.rms_error_per_joint)}"),
        ("max error ratio PD / computed torque", f"{pd.max_error / apac.max_error:.0f}", ""),
        ("integration error, APAC run (rad)", f"{drift[0]:.1e}",
         f"max |q| difference, {DEFAULT_STEP * 1e3:g} ms RK4 step against "
         f"{DEFAULT_STEP * 250:g} ms"),
        ("integration error, PD run (rad)", f"{drift[1]:.1e}", "the same"),
        ("wall time, both runs in lockstep (s)", f"{loop_s:.1f}",
         f"simulator {sim_s:.1f} s ({chip.session.cycles / sim_s / 1e6:.2f} M cycles/s), "
         f"plant and the rest {loop_s - sim_s:.1f} s"),
    ]
    width = max(len(r[0]) for r in rows)
    for name, value, note in rows:
        print(f"{name:<{width}}  {value:>22}  {note}".rstrip())


class Timed:
    """A controller with the wall time spent in it (the simulator's share of a loop)."""

    def __init__(self, controller):
        self.controller = controller
        self.label = controller.label
        self.seconds = 0.0

    def __call__(self, *args):
        start = time.perf_counter()
        tau = self.controller(*args)
        self.seconds += time.perf_counter() - start
        return tau

    @property
    def cycles_per_tick(self):
        return self.controller.cycles_per_tick


def _joints(values) -> str:
    return " ".join(f"{v:.2e}" for v in values)


def _rms(run) -> float:
    return float(np.sqrt(np.mean(run.error**2)))


if __name__ == "__main__":
    main()
