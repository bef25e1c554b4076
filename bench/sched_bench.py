"""Scheduler benchmark: bounds, list and CP-SAT lengths, gaps, times and registers
(docs/scheduling.md, "Measurements").

    python bench/sched_bench.py [--time-limit SEC] [--no-cpsat] [--json FILE]
    python bench/sched_bench.py --programs [--against REV] [--only TEXT] [--repeat N]

Graphs: seeded random dataflow DAGs of several sizes (the generator of tests/sched) and,
when the frontend and passes are there, the N-E example (examples/ne_dynamics.apl after
the default pass pipeline).  Times are wall-clock seconds on this machine; the gap is
(length - lower bound) / lower bound.  CP-SAT runs only where the op count is at most
--cpsat-max-ops.

`--programs`: the list scheduler's own time per program (the examples, `--no-fold`,
examples/capacity/ and `apacc gen` of each built-in robot): every block graph the compiler
hands `list_schedule`, timed alone (CPU seconds, the best of --repeat), and the cycles
its runs simulated (`_ListScheduler.pick` calls, a count of the work that does not
depend on the machine's load).  With `--against REV`, apacc/sched/list_sched.py of that
git revision runs on the same graphs beside it: its time and cycles, the speed-up, and
whether both give the same schedule (length and every cycle) and the same error, call by
call.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "sched"))

from schedkit import random_graph, schedule  # noqa: E402

from apacc.ir import graph as ir  # noqa: E402

SYNTHETIC = [
    ("random-100", dict(seed=1, ops=100, inputs=12, outputs=4, locality=30)),
    ("random-300", dict(seed=2, ops=300, inputs=18, outputs=6, locality=60)),
    ("random-700", dict(seed=3, ops=700, inputs=24, outputs=6, locality=120, reach=0.02)),
    ("random-2000", dict(seed=4, ops=2000, inputs=30, outputs=8, locality=150, reach=0.0)),
    ("random-10000", dict(seed=5, ops=10000, inputs=40, outputs=10, locality=100, reach=0.0)),
]


def ne_example():
    """The optimised N-E graph, or None when the frontend or the passes are missing."""
    try:
        from apacc.frontend.lower import lower_source
        from apacc.ir.passes import run_pipeline
    except ImportError:
        return None
    path = ROOT / "examples" / "ne_dynamics.apl"
    if not path.exists():
        return None
    graph = lower_source(path.read_text(), "examples/ne_dynamics.apl").graph
    return run_pipeline(graph)[0]


def measure(name: str, g, time_limit: float, cpsat: bool) -> dict:
    from apacc.machine import Machine

    counts = ir.op_counts(g)
    machine = Machine(pm_words=1 << 20)  # synthetic graphs may exceed the real PM
    t = time.perf_counter()
    listed = schedule(g, machine)
    list_time = time.perf_counter() - t
    row = {
        "graph": name, "ops": counts["add_ops"] + counts["mul_ops"], "adds": counts["add_ops"],
        "muls": counts["mul_ops"], "inputs": counts["inputs"], "outputs": counts["outputs"],
        "constants": counts["constants"], "resource_bound": listed.bounds.resource,
        "critical_path_bound": listed.bounds.critical_path,
        "head_tail_bound": listed.bounds.head_tail, "lower_bound": listed.bounds.value,
        "list": listed.length, "list_s": round(list_time, 3),
        "list_gap": round(listed.length / listed.bounds.value - 1, 4),
        "registers": len(set(listed.register.values())),
    }
    if cpsat:
        t = time.perf_counter()
        solved = schedule(g, machine, scheduler="cpsat", time_limit=time_limit)
        row.update(cpsat=solved.length, cpsat_s=round(time.perf_counter() - t, 1),
                   cpsat_status=solved.status, best_bound=solved.best_bound,
                   cpsat_gap=round(solved.length / solved.best_bound - 1, 4),
                   cpsat_registers=len(set(solved.register.values())))
    return row


def table(rows: list[dict]) -> str:
    head = (f"{'graph':<13} {'ops':>6} {'add/mul':>11} {'in/out':>7} {'res':>6} {'cp':>5} "
            f"{'h-t':>6} "
            f"{'list':>6} {'gap':>6} {'time':>7} {'cpsat':>6} {'status':>8} {'bound':>6} "
            f"{'gap':>6} {'time':>6} {'regs':>5}")
    lines = [head, "-" * len(head)]
    for r in rows:
        cp = (f"{r['cpsat']:>6} {r['cpsat_status']:>8} {r['best_bound']:>6} "
              f"{100 * r['cpsat_gap']:>5.1f}% {r['cpsat_s']:>5.1f}s" if "cpsat" in r
              else f"{'-':>6} {'-':>8} {'-':>6} {'-':>6} {'-':>6}")
        lines.append(
            f"{r['graph']:<13} {r['ops']:>6} {r['adds']:>5}/{r['muls']:<5} "
            f"{r['inputs']:>3}/{r['outputs']:<3} {r['resource_bound']:>6} "
            f"{r['critical_path_bound']:>5} {r['head_tail_bound']:>6} {r['list']:>6} "
            f"{100 * r['list_gap']:>5.1f}% "
            f"{r['list_s']:>6.2f}s {cp} {r['registers']:>5}")
    return "\n".join(lines)


def program_sources() -> list[tuple[str, str, dict]]:
    """(name, source text, compiler options) of every program `--programs` times."""
    from apacc.gen import GenOptions, generate
    from apacc.robots import builtin_names, load_description

    examples = ROOT / "examples"
    found = [(name, (examples / f"{name}.apl").read_text(), {})
             for name in ("ne_dynamics", "ne_torques", "ne_servo", "ne_servo_min")]
    found.append(("ne_dynamics --no-fold", found[0][1], {"fold": False}))
    found += [(f"capacity/{path.stem}", path.read_text(), {})
              for path in sorted((examples / "capacity").glob("*.apl"))]
    found += [(f"gen {robot}", generate(load_description(robot), GenOptions()), {})
              for robot in builtin_names()]
    return found


def block_graphs(text: str, name: str, options: dict) -> list[tuple]:
    """(graph, machine, registers) of each `list_schedule` call compiling `text` makes,
    the failing ones too (a program that does not fit the PM still schedules)."""
    from unittest import mock

    import apacc.sched.program as program
    from apacc.compiler import Options, compile_text
    from apacc.errors import ApaccError

    calls, real = [], program.list_schedule

    def spy(g, machine, registers=None):
        calls.append((g.copy(), machine, registers))
        return real(g, machine, registers)

    with mock.patch.object(program, "list_schedule", spy):
        try:
            compile_text(text, name, Options(**options))
        except ApaccError:
            pass
    return calls


def revision_module(rev: str):
    """apacc/sched/list_sched.py as of git revision `rev`, loaded as its own module."""
    import subprocess
    import types

    source = subprocess.run(["git", "-C", str(ROOT), "show", f"{rev}:apacc/sched/list_sched.py"],
                            capture_output=True, text=True, check=True).stdout
    module = types.ModuleType(f"list_sched_at_{rev}")
    sys.modules[module.__name__] = module  # dataclasses look their module up
    exec(compile(source, f"{rev}:apacc/sched/list_sched.py", "exec"), module.__dict__)
    return module


def timed(module, calls: list[tuple], repeat: int) -> tuple[float, list]:
    """(best CPU seconds over `repeat` rounds of every call, each call's outcome)."""
    from apacc.errors import ScheduleError

    best, outcomes = float("inf"), []
    for _ in range(repeat):
        outcomes, began = [], time.process_time()
        for g, machine, registers in calls:
            try:
                s = module.list_schedule(g, machine, registers)
                outcomes.append((s.length, sorted(s.cycle.items())))
            except ScheduleError as e:
                outcomes.append(e.message)
        best = min(best, time.process_time() - began)
    return best, outcomes


def picks(module, calls: list[tuple]) -> int:
    """Cycles the runs of `module.list_schedule` simulate on `calls` (its picks), counted
    in a round of their own so that the count costs the timed rounds nothing."""
    from unittest import mock

    from apacc.errors import ScheduleError

    count = [0]
    real = module._ListScheduler.pick

    def pick(self, t):
        count[0] += 1
        return real(self, t)

    with mock.patch.object(module._ListScheduler, "pick", pick):
        for g, machine, registers in calls:
            try:
                module.list_schedule(g, machine, registers)
            except ScheduleError:
                pass
    return count[0]


def program_rows(only: str, against: str | None, repeat: int) -> list[dict]:
    import apacc.sched.list_sched as current

    before = revision_module(against) if against else None
    rows = []
    for name, text, options in program_sources():
        if only not in name:
            continue
        calls = block_graphs(text, name, options)
        after_s, outcome = timed(current, calls, repeat)
        ops = sum(ir.op(g, n) in ("add", "mul") for g, _, _ in calls for n in g.nodes)
        row = {"program": name, "blocks": len(calls), "ops": ops, "list_s": round(after_s, 3),
               "cycles": picks(current, calls)}
        if before is not None:
            before_s, old = timed(before, calls, repeat)
            row.update(before_s=round(before_s, 3), same=old == outcome,
                       before_cycles=picks(before, calls))
        rows.append(row)
        print(program_table(rows[-1:], against).splitlines()[2], flush=True)
    return rows


def program_table(rows: list[dict], against: str | None) -> str:
    head = f"| {'program':<34} | blocks |   ops |"
    head += (f" {against or 'before'} s | after s | speed-up | cycles before |     after |"
             " same |" if against else " list s |    cycles |")
    lines = [head, "|" + "|".join("-" * len(c) for c in head.split("|")[1:-1]) + "|"]
    for r in [*rows, total_row(rows, against)] if rows else rows:
        line = f"| {r['program']:<34} | {r['blocks']:>6} | {r['ops']:>5} |"
        if against:
            line += (f" {r['before_s']:>{len(against) + 2}.2f} | {r['list_s']:>7.2f} | "
                     f"{r['before_s'] / max(r['list_s'], 1e-9):>7.2f}x | "
                     f"{r['before_cycles']:>13,} | {r['cycles']:>9,} | "
                     f"{'yes' if r['same'] else 'NO':>4} |")
        else:
            line += f" {r['list_s']:>6.2f} | {r['cycles']:>9,} |"
        lines.append(line)
    return "\n".join(lines)


def total_row(rows: list[dict], against: str | None) -> dict:
    """The sums of `rows`, as one more row."""
    total = {"program": "total", "same": all(r.get("same", True) for r in rows)}
    keys = ["blocks", "ops", "list_s", "cycles"]
    keys += ["before_s", "before_cycles"] if against else []
    total.update({k: sum(r[k] for r in rows) for k in keys})
    return total


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--programs", action="store_true",
                   help="the list scheduler's time per program instead (see above)")
    p.add_argument("--against", metavar="REV",
                   help="with --programs: also time list_sched.py of this git revision")
    p.add_argument("--only", default="", metavar="TEXT",
                   help="with --programs: the programs whose name contains TEXT")
    p.add_argument("--repeat", type=int, default=1, metavar="N",
                   help="with --programs: the best of N rounds")
    p.add_argument("--time-limit", type=float, default=60.0, help="CP-SAT seconds per graph")
    p.add_argument("--cpsat-max-ops", type=int, default=1000,
                   help="run CP-SAT only on graphs with at most this many ops")
    p.add_argument("--no-cpsat", action="store_true", help="list scheduler only")
    p.add_argument("--json", metavar="FILE", help="also write the rows as JSON")
    args = p.parse_args()
    if args.programs:
        rows = program_rows(args.only, args.against, args.repeat)
        print()
        print(program_table(rows, args.against))
        if args.json:
            Path(args.json).write_text(json.dumps(rows, indent=2) + "\n")
        return 1 if any(not r.get("same", True) for r in rows) else 0
    if args.against:
        p.error("--against needs --programs")
    graphs = [(name, random_graph(**kw)) for name, kw in SYNTHETIC]
    ne = ne_example()
    if ne is not None:
        graphs.append(("ne_dynamics", ne))
    rows = []
    for name, g in graphs:
        ops = sum(ir.op(g, n) in ("add", "mul") for n in g.nodes)
        rows.append(measure(name, g, args.time_limit,
                            not args.no_cpsat and ops <= args.cpsat_max_ops))
        print(table(rows[-1:]).splitlines()[-1] if len(rows) > 1 else table(rows), flush=True)
    print()
    print(table(rows))
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
