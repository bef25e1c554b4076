"""Compile time against program size (issue 14): the frontend, the IR passes, admission and
the list scheduler on generated sources of growing size; prints a table and the growth.

Source classes (`SOURCES`):

    straight N  16 inputs, N statements `tK = tJ * xA + xB` over the last 64 names (nothing
                is dead at the end, most earlier statements are), 8 outputs each summing 8
                of the last locals
    chain N     N chained locals `aK = aJ * y + x`, J = K - 1: one long dependence chain
    sum N       one output, the sum of N inputs written as one expression of N terms
    outputs N   N outputs `yK = a * K + b` (more than the PM's 1,024 are refused at once)

Sources of more than 10,000 lines of code are refused while lexing
(apacc/frontend/parser.py, MAX_STATEMENTS; the PM holds 1,024 words), and a program whose
words cannot fit the PM after the passes by admission (apacc/sched/admission.py); the
table shows such a row as `refused` with the time it took.  The list scheduler runs on
the optimised graph of every admitted program (`list s`); `total s` is the whole
compile up to the schedule.  The last lines state the growth: seconds per 1,000
statements of each class at each size, and the exponent k of time ~ size^k between the
smallest and the largest compiled size of a class.

    python bench/scale.py [--quick] [--classes straight,chain,sum,outputs]
"""

from __future__ import annotations

import argparse
import math
import os
import random
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from apacc.cli import RECURSION_LIMIT  # noqa: E402
from apacc.errors import ApaccError  # noqa: E402
from apacc.frontend.lower import lower_source  # noqa: E402
from apacc.ir.blocks import optimise  # noqa: E402
from apacc.ir.graph import op_counts  # noqa: E402
from apacc.machine import APAC  # noqa: E402
from apacc.sched.admission import admit, admit_outputs  # noqa: E402
from apacc.sched.list_sched import list_schedule  # noqa: E402


def straight(statements: int, seed: int = 14) -> str:
    rng = random.Random(seed)
    lines = ["input " + ", ".join(f"x{i}" for i in range(16))]
    names = [f"x{i}" for i in range(16)]
    for k in range(statements):
        j = rng.choice(names[-64:])
        lines.append(f"t{k} = {j} * x{rng.randrange(16)} + x{rng.randrange(16)}")
        names.append(f"t{k}")
    outs = [f"y{i}" for i in range(8)]
    lines.append("output " + ", ".join(outs))
    lines += [f"{o} = {' + '.join(names[-1 - 8 * i - m] for m in range(8))}"
              for i, o in enumerate(outs)]
    return "\n".join(lines) + "\n"


def chain(statements: int) -> str:
    lines = ["input x, y", "output w", "a0 = x"]
    lines += [f"a{k} = a{k - 1} * y + x" for k in range(1, statements)]
    lines.append(f"w = a{statements - 1}")
    return "\n".join(lines) + "\n"


def sum_of_terms(terms: int) -> str:
    names = [f"x{i}" for i in range(terms)]
    return f"input {', '.join(names)}\noutput y\ny = {' + '.join(names)}\n"


def many_outputs(outputs: int) -> str:
    lines = ["input a, b", "output " + ", ".join(f"y{i}" for i in range(outputs))]
    lines += [f"y{i} = a * {i + 1} + b" for i in range(outputs)]
    return "\n".join(lines) + "\n"


SOURCES = {"straight": straight, "chain": chain, "sum": sum_of_terms,
           "outputs": many_outputs}
SIZES = {"straight": (1000, 3000, 10000, 100000), "chain": (150, 300, 600),
         "sum": (250, 500, 990), "outputs": (200, 400, 800, 5000)}
QUICK = {"straight": (1000, 10000), "chain": (150, 600), "sum": (250, 990),
         "outputs": (200, 800)}


def measure(kind: str, size: int) -> dict:
    """Seconds per stage of one source, and how it ended."""
    text = SOURCES[kind](size)
    row: dict = {"class": kind, "size": size, "bytes": len(text), "nodes": 0}
    start = t = time.perf_counter()
    try:
        lowered = lower_source(text, f"{kind}{size}.apl")
        row["frontend_s"] = time.perf_counter() - t
        t = time.perf_counter()
        for block in lowered.program.blocks:
            admit_outputs(block.graph, APAC, "scale.apl")
        optimised, _ = optimise(lowered.program, APAC)
        row["passes_s"] = time.perf_counter() - t
        graph = optimised.setpoint.graph
        counts = op_counts(graph)
        row["nodes"] = counts["mul_ops"] + counts["add_ops"]
        admit([graph], APAC, "scale.apl")
        t = time.perf_counter()
        row["result"] = f"{list_schedule(graph, APAC).length} cycles"
        row["list_s"] = time.perf_counter() - t
    except ApaccError as e:
        message = e.message.splitlines()[0].split("error: ", 1)[-1]
        row["result"] = "refused: " + message[:48]
    row["total_s"] = time.perf_counter() - start
    return row


def cell(row: dict, key: str) -> str:
    return f"{row[key]:.2f}" if key in row else "-"


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--classes", default=",".join(SOURCES))
    p.add_argument("--quick", action="store_true", help="two sizes per class")
    args = p.parse_args()
    sys.setrecursionlimit(max(sys.getrecursionlimit(), RECURSION_LIMIT))  # as `apacc` does
    sizes = QUICK if args.quick else SIZES
    print(f"{'class':<9}{'size':>7}{'bytes':>9}{'ops':>6}{'frontend s':>11}{'passes s':>9}"
          f"{'list s':>8}{'total s':>8}  result", flush=True)
    rows = []
    for kind in args.classes.split(","):
        for size in sizes[kind]:
            r = measure(kind, size)
            rows.append(r)
            print(f"{kind:<9}{size:>7}{r['bytes']:>9}{r['nodes']:>6}{cell(r, 'frontend_s'):>11}"
                  f"{cell(r, 'passes_s'):>9}{cell(r, 'list_s'):>8}{r['total_s']:>8.2f}  "
                  f"{r['result']}", flush=True)
    print("\ngrowth (seconds per 1,000 statements, or terms, or outputs):")
    for kind in args.classes.split(","):
        done = [r for r in rows if r["class"] == kind and "list_s" in r]
        per = ", ".join(f"{r['size']}: {1000 * r['total_s'] / r['size']:.2f}"
                        for r in rows if r["class"] == kind)
        line = f"  {kind:<9}{per}"
        if len(done) >= 2 and done[-1]["size"] > done[0]["size"]:
            k = (math.log(done[-1]["total_s"] / done[0]["total_s"])
                 / math.log(done[-1]["size"] / done[0]["size"]))
            line += f"; time ~ size^{k:.2f} from {done[0]['size']} to {done[-1]['size']}"
        print(line)
    load = os.getloadavg()
    print(f"load average {load[0]:.2f} / {load[1]:.2f} / {load[2]:.2f} on {os.cpu_count()} "
          "cores (a loaded machine stretches every time)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
