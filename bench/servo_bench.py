"""Servo-loop benchmark (docs/servo.md): the float64 reference controllers on the bundled
default trajectory, and the accuracy of the on-chip interpolation and sin/cos.

    /work/venv/bin/python bench/servo_bench.py [--json FILE] [--plot FILE.png]

Prints the max and RMS tracking error per joint of computed torque (Eq. 13 with Eqs. 3-9,
Kp = 100, Kv = 20) and of the PUMA's joint PD (critically damped at nominal inertia, no
gravity compensation), their ratio, the wall time of each run, then the interpolation drift
and sin/cos error in APAC arithmetic.  The closed-loop runs take about a minute.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from apacc import arith
from apacc.dynamics import puma560
from apacc.fileio import write_atomic
from apacc.servo import ComputedTorque, JointPD, default_trajectory, run_closed_loop
from apacc.servo.closed_loop import format_loop_table
from apacc.servo.interpolation import (
    TICK_UPDATE,
    drift_bound,
    interpolate_apac,
    interpolate_float64,
    setup_oplist,
)
from apacc.servo.sincos import Q_RANGE, SINCOS, sincos_apac, sincos_float64


def closed_loop_section(json_path: str | None, plot_path: str | None) -> None:
    robot = puma560()
    trajectory = default_trajectory()
    print(
        f"trajectory {trajectory.name}: {trajectory.duration:.3f} s, {trajectory.segments} "
        f"set points every {trajectory.setpoint_period * 1e3:g} ms, {trajectory.ticks} ticks "
        f"of {trajectory.tick * 1e3:g} ms"
    )
    results = []
    for controller in (ComputedTorque(robot), JointPD(robot)):
        start = time.perf_counter()
        results.append(run_closed_loop(trajectory, controller, robot))
        print(f"  {controller.label}: {time.perf_counter() - start:.1f} s wall")
    pd = JointPD(robot)
    print(
        f"PD gains, critically damped at w = {pd.natural_frequency:g} rad/s and the nominal inertia"
    )
    print(f"  Kp = {np.array2string(pd.kp, precision=4)} N m/rad")
    print(f"  Kv = {np.array2string(pd.kv, precision=4)} N m s/rad")
    print()
    print("tracking error |q_d - q| (rad)")
    print(format_loop_table(results), end="")
    ratio = results[1].max_error / results[0].max_error
    print(f"max error ratio PD / computed torque: {ratio:.0f}")
    if json_path:
        write_atomic(json_path, results[0].to_json(results[1]))
    if plot_path:
        from apacc.servo.plot import plot_loop

        plot_loop(results[0], results[1], plot_path)


def interpolation_section() -> None:
    trajectory = default_trajectory()
    n = trajectory.ticks_per_segment
    words = trajectory.host_word_table()
    sent = arith.values(words)
    exact = interpolate_float64(sent, trajectory.tick, n)
    chip = interpolate_apac(words, trajectory.tick, n)
    start = setup_oplist(trajectory.tick)
    bounds = drift_bound(words, trajectory.tick, n)
    print()
    print(
        f"interpolation over {n}-tick segments: setup {start.counts()} per joint and set "
        f"point, tick {TICK_UPDATE.counts()} per joint"
    )
    print(f"{'signal':<8}{'APAC drift':>14}{'bound':>14}")
    for name, a, b, bound in zip(("q_d", "qd_d", "qdd_d"), chip, exact, bounds, strict=True):
        print(f"{name:<8}{np.max(np.abs(arith.values(a) - b)):>14.3e}{np.max(bound):>14.3e}")


def sincos_section() -> None:
    q = np.linspace(-Q_RANGE, Q_RANGE, 2_000_001)
    w = arith.words(q)
    exact = arith.values(w)
    c, s = sincos_apac(w)
    c64, s64 = sincos_float64(exact)
    print()
    print(f"sin/cos on |q| <= {Q_RANGE:.6f} ({q.size} points): {SINCOS.counts()} per angle")
    print(f"{'':<18}{'cos':>12}{'sin':>12}")
    print(
        f"{'APAC arithmetic':<18}{np.max(np.abs(arith.values(c) - np.cos(exact))):>12.3e}"
        f"{np.max(np.abs(arith.values(s) - np.sin(exact))):>12.3e}"
    )
    print(
        f"{'float64 method':<18}{np.max(np.abs(c64 - np.cos(exact))):>12.3e}"
        f"{np.max(np.abs(s64 - np.sin(exact))):>12.3e}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", help="write the closed-loop report as JSON")
    parser.add_argument("--plot", help="write the closed-loop plot as PNG")
    args = parser.parse_args()
    closed_loop_section(args.json, args.plot)
    interpolation_section()
    sincos_section()


if __name__ == "__main__":
    main()
