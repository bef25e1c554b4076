"""Programs that crowd the machine (issue 11): the capacity table.

    python bench/capacity.py                      list + CP-SAT (60 s) for every program
    python bench/capacity.py --time-limit 5       a shorter CP-SAT run while developing
    python bench/capacity.py --no-cpsat           list scheduler only
    python bench/capacity.py --only panda         the programs whose name contains "panda"
    python bench/capacity.py --write              regenerate examples/capacity/*.apl
    python bench/capacity.py --json FILE          also write the rows as JSON

The sources in examples/capacity/ are `apacc gen` output (docs/robots.md) for the Stanford
arm (joint 3 slides), the Franka Panda (7 joints, modified DH, full link inertias) and
the PUMA 560: torques only (`--law none`), the diagonal Eq. 13 (`--law diagonal`) and
the full Eq. 13 (`--law full` with coupled gains: the generated diagonal matrices are
replaced by `coupled_gains`, symmetric and diagonally dominant), each with host and with
on-chip sin/cos (`--sincos host|chip`).

For each program the table gives the multiplies and adds, the lower bound, the list and
the CP-SAT schedule lengths (and the bound CP-SAT proved, and how many constants CP-SAT's
program streams where that differs: its streaming steps are chosen by the wider start,
docs/scheduling.md), registers used, the constants
pinned in registers and streamed through IB (docs/scheduling.md, "Streamed constants"), PM words,
the compile time of the list schedule, and whether `apacc verify` (bit-exact against the
IR in APAC arithmetic, and against `apacc.dynamics` for the description) passes.  A
program that does not compile shows its one-line error.  Exit status 1 when any program
fails to compile or to verify.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
import time
from pathlib import Path

from apacc.compiler import Options, compile_text
from apacc.errors import ApaccError
from apacc.gen.options import GenOptions
from apacc.gen.source import generate, number
from apacc.robots import load_description
from apacc.verify import verify_program

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples" / "capacity"
ROBOTS = ("stanford", "panda", "puma560")
LAWS = ("none", "diagonal", "full")
SINCOS = ("host", "chip")
KP = 100.0


def programs() -> list[tuple[str, str, str, str]]:
    """(name, robot, law, sincos) of every program of the table."""
    return [(f"{robot}_{law}_{sincos}", robot, law, sincos)
            for robot in ROBOTS for law in LAWS for sincos in SINCOS]


def coupled_gains(n: int, diagonal: float) -> list[list[float]]:
    """A symmetric, diagonally dominant (so positive definite) gain matrix: `diagonal` on
    the diagonal, distinct couplings of 1 % to 5 % of it elsewhere."""
    return [[diagonal if i == j else round(diagonal * 0.01 * (1 + (i + j) % 5), 6)
             for j in range(n)] for i in range(n)]


def source(robot: str, law: str, sincos: str) -> str:
    """The generated program; for the full law with coupled gain matrices."""
    options = GenOptions(law=law, kp=KP, sincos=sincos)
    text = generate(load_description(robot), options)
    if law != "full":
        return text
    n = load_description(robot).n
    for name, gain in (("Kp", options.kp), ("Kv", options.velocity_gain)):
        pattern = re.compile(rf"const {name}\[1\.\.{n}, 1\.\.{n}\] = \(.*?\)\)\n", re.S)
        head = f"const {name}[1..{n}, 1..{n}] = ("
        rows = ["(" + ", ".join(number(v) for v in row) + ")"
                for row in coupled_gains(n, gain)]
        text, count = pattern.subn((head + (",\n" + " " * len(head)).join(rows) + ")\n")
                                   .replace("\\", "\\\\"), text)
        assert count == 1, f"no {name} matrix in the generated source"
    return text.replace("(the paper's K_p^is, K_v^is); a 0 costs nothing",
                        "(the paper's K_p^is, K_v^is), coupled (bench/capacity.py)")


def write_examples() -> None:
    EXAMPLES.mkdir(parents=True, exist_ok=True)
    for name, robot, law, sincos in programs():
        (EXAMPLES / f"{name}.apl").write_text(source(robot, law, sincos))
        print(f"wrote examples/capacity/{name}.apl")


def measure(name: str, time_limit: float, cpsat: bool, samples: int) -> dict:
    path = EXAMPLES / f"{name}.apl"
    text = path.read_text()
    filename = str(path.relative_to(ROOT))
    row: dict = {"program": name}
    began = time.perf_counter()
    try:
        compiled = compile_text(text, filename, Options())
    except ApaccError as e:
        row["error"] = e.message.splitlines()[0]
        return row
    row["compile_s"] = round(time.perf_counter() - began, 2)
    stats = compiled.stats
    row.update({k: stats[k] for k in ("mul_ops", "add_ops", "lower_bound", "schedule_cycles",
                                      "registers_used", "pm_words")})
    row["constants_pinned"] = stats.get("constants_pinned", stats["constants"])
    row["constants_streamed"] = stats.get("constants_streamed", 0)
    result = verify_program(compiled, samples=samples)
    row["verify"] = "PASS" if result.ok else "FAIL"
    if cpsat:
        began = time.perf_counter()
        try:
            solved = compile_text(text, filename,
                                  Options(scheduler="cpsat", time_limit=time_limit))
        except ApaccError as e:
            row["cpsat_error"] = e.message.splitlines()[0]
        else:
            row["cpsat_s"] = round(time.perf_counter() - began, 1)
            row["cpsat_cycles"] = solved.stats["schedule_cycles"]
            row["cpsat_status"] = solved.stats["solver_status"]
            cycles, gap = solved.stats["schedule_cycles"], solved.stats["gap"]
            row["cpsat_bound"] = round(cycles - gap * cycles)
            row["cpsat_streamed"] = solved.stats.get("constants_streamed", 0)
            row["cpsat_verify"] = ("PASS" if verify_program(solved, samples=samples).ok
                                   else "FAIL")
    return row


HEADER = ("| program | mul/add | bound | list | ratio | CP-SAT (bound, status) | gap closed "
          "| registers | constants pinned/streamed | PM words | compile | verify |\n"
          "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|")


def table_row(r: dict) -> str:
    if "error" in r:
        return f"| {r['program']} | {r['error']} |" + " |" * 10
    ratio = r["schedule_cycles"] / r["lower_bound"]
    cpsat, closed = "-", "-"
    if "cpsat_cycles" in r:
        same = r["cpsat_streamed"] == r["constants_streamed"]
        streamed = "" if same else f"; streams {r['cpsat_streamed']}"
        cpsat = f"{r['cpsat_cycles']} ({r['cpsat_bound']}, {r['cpsat_status']}{streamed})"
        gap = r["schedule_cycles"] - r["lower_bound"]
        if gap:  # another streaming's bound bounds only that graph: the cycles alone count
            tighter = max(r["cpsat_bound"] - r["lower_bound"], 0) if same else 0
            won = min(r["schedule_cycles"] - r["cpsat_cycles"] + tighter, gap)
            closed = f"{100 * won / gap:.0f} %"
    elif "cpsat_error" in r:
        cpsat = r["cpsat_error"]
    verify = r["verify"] + ("" if "cpsat_verify" not in r else f" / {r['cpsat_verify']}")
    return (f"| {r['program']} | {r['mul_ops']}/{r['add_ops']} | {r['lower_bound']} "
            f"| {r['schedule_cycles']} | {ratio:.3f} | {cpsat} | {closed} "
            f"| {r['registers_used']} | {r['constants_pinned']}/{r['constants_streamed']} "
            f"| {r['pm_words']} | {r['compile_s']:.1f} s | {verify} |")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--time-limit", type=float, default=60.0, metavar="SEC")
    parser.add_argument("--no-cpsat", action="store_true")
    parser.add_argument("--only", metavar="TEXT", default="")
    parser.add_argument("--samples", type=int, default=200, metavar="N",
                        help="apacc verify set points per program (default 200)")
    parser.add_argument("--write", action="store_true",
                        help="regenerate examples/capacity/*.apl and exit")
    parser.add_argument("--json", metavar="FILE")
    args = parser.parse_args()
    if args.write:
        write_examples()
        return 0
    rows = []
    print(HEADER, flush=True)
    for name, *_ in programs():
        if args.only not in name:
            continue
        row = measure(name, args.time_limit, not args.no_cpsat, args.samples)
        rows.append(row)
        print(table_row(row), flush=True)
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1) + "\n")
    bad = [r for r in rows if "error" in r or r.get("verify") != "PASS"
           or r.get("cpsat_verify", "PASS") != "PASS"]
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
