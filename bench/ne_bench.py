"""The N-E example against the paper's hand-scheduled program: two tables, one run.

    python bench/ne_bench.py [--time-limit SEC] [--setpoints N]

Compiles examples/ne_dynamics.apl with the list scheduler and with CP-SAT (60 s by
default), runs both programs on the simulator with refresh on and off, and prints op
counts, bounds, cycles, time and utilization per set point, MFLOPS and compile times beside
the paper's figures (250 us, 73 %, 2.93 MFLOPS for the torques alone, refresh not counted).

The second table has a row per program: the whole loop body (ne_dynamics.apl), the torques
alone (ne_torques.apl: q-dot-dot as inputs, the paper's benchmark) and the paper's hand
schedule; for each, with the list scheduler, the op counts, bound and cycles, the cycles
each pass added by issue 13 saves (the cycles without it minus those with it; gauss
together with the negation pass that places its signs), and the compile time with the
default pipeline against the pipeline without those passes (median of `--repeat` runs
after a warm-up, process CPU time, so the other jobs on a shared machine count less).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

from apacc.compiler import Options, compile_text
from apacc.ir.passes import DEFAULT_PIPELINE
from apacc.machine import APAC, PAPER
from apacc.sim import simulate
from apacc.sim.report import make_report
from apacc.verify import sample_inputs

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
EXAMPLE = EXAMPLES / "ne_dynamics.apl"
PROGRAMS = {"ne_dynamics.apl (whole body)": "ne_dynamics.apl",
            "ne_torques.apl (torques only)": "ne_torques.apl"}
NEW_PASSES = {"gauss": ("gauss", "negation"), "difference": ("difference",),
              "undouble": ("undouble",)}
"""The passes of issue 13, each with the passes that only serve it (removed together)."""


def without(pipeline: tuple[str, ...], group: tuple[str, ...]) -> tuple[str, ...]:
    """`pipeline` with the run of passes `group` (found where its first pass is) left out."""
    i = pipeline.index(group[0])
    assert pipeline[i:i + len(group)] == group, (pipeline, group)
    return pipeline[:i] + pipeline[i + len(group):]


def compile_program(name: str, pipeline: tuple[str, ...]) -> tuple[dict, float]:
    """(stats, process CPU seconds) of one list-scheduled compilation."""
    start = time.process_time()
    compiled = compile_text((EXAMPLES / name).read_text(), f"examples/{name}",
                            Options(pipeline=pipeline))
    return compiled.stats, time.process_time() - start


def program_row(name: str, repeat: int) -> dict:
    """One row of the per-program table (see the module docstring)."""
    base = DEFAULT_PIPELINE
    for group in NEW_PASSES.values():
        base = without(base, group)
    without_them, _ = compile_program(name, base)  # also warms the caches for the timing
    times = {"default": [], "without": []}
    for _ in range(repeat):
        stats, seconds = compile_program(name, DEFAULT_PIPELINE)
        times["default"].append(seconds)
        times["without"].append(compile_program(name, base)[1])
    row = {"mul ops": stats["mul_ops"], "add ops": stats["add_ops"],
           "lower bound": stats["lower_bound"], "cycles": stats["schedule_cycles"],
           "us": stats["schedule_cycles"] * APAC.cycle_us}
    for pass_name, group in NEW_PASSES.items():
        other, _ = compile_program(name, without(DEFAULT_PIPELINE, group))
        row[f"saved by {pass_name}"] = other["schedule_cycles"] - stats["schedule_cycles"]
    row["cycles without them"] = without_them["schedule_cycles"]
    row["compile s"] = float(np.median(times["default"]))
    row["compile s without them"] = float(np.median(times["without"]))
    return row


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
    p.add_argument("--repeat", type=int, default=3, help="compile-time runs per program")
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
    print()
    rows = {label: program_row(name, args.repeat) for label, name in PROGRAMS.items()}
    rows["paper (hand, torques only)"] = {"cycles": PAPER.us_per_torque / APAC.cycle_us,
                                          "us": PAPER.us_per_torque}
    keys = list(rows[next(iter(PROGRAMS))])
    width = max(map(len, rows))
    print(f"| {'program (list scheduler)':<{width}} | " + " | ".join(keys) + " |")
    print(f"|{'-' * (width + 2)}|" + "---:|" * len(keys))
    for label, row in rows.items():
        print(f"| {label:<{width}} | " + " | ".join(fmt(k, row.get(k)) for k in keys) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
