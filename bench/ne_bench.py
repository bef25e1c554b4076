"""The N-E example against the paper's hand-scheduled program: one table, one run.

    python bench/ne_bench.py [--time-limit SEC] [--setpoints N]

Compiles examples/ne_dynamics.apl with the list scheduler and with CP-SAT (60 s by
default), runs both programs on the simulator with refresh on and off, and prints op
counts, bounds, cycles, time and utilization per set point, MFLOPS and compile times beside
the paper's figures (250 us, 73 %, 2.93 MFLOPS for the torques alone, refresh not counted).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

from apacc.compiler import Options, compile_text
from apacc.machine import APAC, PAPER
from apacc.sim import simulate
from apacc.sim.report import make_report
from apacc.verify import sample_inputs

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "ne_dynamics.apl"


def measure(scheduler: str, time_limit: float, setpoints: int) -> dict:
    text = EXAMPLE.read_text()
    start = time.perf_counter()
    compiled = compile_text(text, "examples/ne_dynamics.apl",
                            Options(scheduler=scheduler, time_limit=time_limit))
    seconds = time.perf_counter() - start
    image = compiled.image
    inputs = sample_inputs(image.inputs, setpoints, seed=1)
    rows = np.stack([inputs[n] for n in image.inputs], axis=1)
    runs = {refresh: make_report(simulate(image, inputs=rows, refresh=refresh), APAC)
            for refresh in (True, False)}
    s = compiled.stats
    on, off = runs[True], runs[False]
    return {
        "mul ops": s["mul_ops"],
        "add ops": s["add_ops"],
        "lower bound (cycles)": s["lower_bound"],
        "schedule (cycles)": s["schedule_cycles"],
        "solver status": s["solver_status"],
        "cycles per set point, refresh off": off["cycles_per_setpoint"],
        "cycles per set point, refresh on": on["cycles_per_setpoint"],
        "us per set point, refresh off": off["us_per_setpoint"],
        "us per set point, refresh on": on["us_per_setpoint"],
        "AU utilization, refresh off": s["add_ops"] / off["cycles_per_setpoint"],
        "MU utilization, refresh off": s["mul_ops"] / off["cycles_per_setpoint"],
        "both units, refresh off": off["steady_utilization"],
        "MFLOPS, refresh off": off["steady_mflops"],
        "MFLOPS, refresh on": on["steady_mflops"],
        "registers used": s["registers_used"],
        "PM words": s["pm_words"],
        "compile time (s)": seconds,
    }


PAPER_COLUMN = {
    "us per set point, refresh off": PAPER.us_per_torque,
    "cycles per set point, refresh off": PAPER.us_per_torque / APAC.cycle_us,
    "both units, refresh off": PAPER.utilization,
    "MFLOPS, refresh off": PAPER.mflops,
}


def fmt(key: str, value) -> str:
    if value is None:
        return ""
    if "utilization" in key or key.startswith("both units"):
        return f"{value:.1%}"
    if isinstance(value, float):
        return f"{value:.2f}" if value != int(value) else f"{value:.0f}"
    return str(value)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--time-limit", type=float, default=60.0)
    p.add_argument("--setpoints", type=int, default=100)
    args = p.parse_args(argv)
    columns = {"list": measure("list", args.time_limit, args.setpoints),
               "cpsat": measure("cpsat", args.time_limit, args.setpoints)}
    keys = list(columns["list"])
    width = max(map(len, keys))
    print(f"| {'examples/ne_dynamics.apl':<{width}} | list | CP-SAT ({args.time_limit:g} s) "
          "| paper (hand, torques only) |")
    print(f"|{'-' * (width + 2)}|---:|---:|---:|")
    for k in keys:
        print(f"| {k:<{width}} | {fmt(k, columns['list'][k])} | {fmt(k, columns['cpsat'][k])} "
              f"| {fmt(k, PAPER_COLUMN.get(k))} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
