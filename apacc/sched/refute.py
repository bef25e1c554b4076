"""Proving that no body of a given length exists: counting cuts and tail relaxations
(docs/scheduling.md, "Refutation: counting cuts").

The head-tail bound (`apacc.sched.bounds`) says that the set S(0, b) of the ops taller than
b needs words(S) cycles before L - b.  When it needs exactly L - b of them, say with more
multiplies than adds, the multiplies and IB reads of S fill every cycle of [0, L - b):
each one takes a cycle of its own (one MU issue per word, one IB read per word, no
multiply beside a transfer), and each issues before L - b (its height exceeds b).  So in
a body of exactly L cycles every other multiply and IB read issues at L - b or later
(`counting_releases`), a fact CP-SAT does not derive from the model itself.  (An OB
write may still share a word with an IB read of S: it gets no such release.)

With those releases, a body of L cycles is refuted on a *tail relaxation*: the ops whose
latest issue cycle is at least L - `tail` (a set closed under readers), with their earliest
cycles from the whole graph and every constraint among them (`apacc.sched.cpsat`'s model).
Leaving ops out only removes constraints, so a relaxation that CP-SAT proves infeasible
proves the whole problem infeasible; and the tail, where the heights bind, is a small
model CP-SAT often refutes in its presolve.  No body of L cycles means none shorter
either: an empty cycle put before the first word of a shorter body gives one of L.
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable, Mapping

from ortools.sat.python import cp_model

from apacc.machine import TYPE1_OPS
from apacc.sched.lns import ScheduleModel, bounded_solve

TAILS = (40, 60, 80, 100)
"""The tail relaxations tried for each length, smallest first (cycles before the end)."""
SOLVE_LIMIT = 0.05
"""Deterministic time of one relaxation's solve: the refutations that work take about 0.01."""


def counting_releases(kind: Mapping[int, str], height: Mapping[int, int],
                      length: int) -> dict[int, int]:
    """The earliest cycle the counting argument of the module docstring allows each
    multiply, add and IB read in a body of exactly `length` cycles, where it says more
    than cycle 0 (`height`: `bounds.heights(g, machine, in_body=False)`)."""
    release: dict[int, int] = {}
    tallest = max(height.values(), default=0)
    by_height: dict[int, list[int]] = {}
    for n in kind:
        by_height.setdefault(height[n], []).append(n)
    counts: Counter[str] = Counter()
    for b in range(tallest - 1, 0, -1):  # S(0, b) grows as b falls
        counts.update(kind[n] for n in by_height.get(b + 1, ()))
        if counts["output"] or not counts:
            continue
        for unit in TYPE1_OPS:
            if counts[unit] + counts["input"] != length - b:
                continue
            if counts[unit] < max(counts["add"], counts["mul"]):
                continue  # the other unit's ops need more words than this
            for n, k in kind.items():
                if k in (unit, "input") and height[n] <= b:
                    release[n] = max(release.get(n, 0), length - b)
    return release


def refuted_length(build: Callable[[set[int], dict[int, int], int], ScheduleModel],
                   kind: Mapping[int, str], est: Mapping[int, int],
                   low_height: Mapping[int, int], body_height: Mapping[int, int],
                   lower: int, upper: int, deadline: float, total: float) -> int:
    """The least length from `lower` up to `upper` (a valid schedule's length, never
    refuted) that the tail relaxations do not refute: no valid body is shorter.

    `build(nodes, earliest, length)` is the CP-SAT model of bodies of at most `length`
    cycles over `nodes` with those earliest cycles; `low_height` and `body_height` are
    `bounds.heights` without and with `in_body`.  Each solve gets `SOLVE_LIMIT` of
    deterministic time and all of them `total`, within `deadline` (`time.monotonic()`)."""
    relaxations: list[set[int]] = []  # the ops of each tail, closed under readers
    for tail in TAILS:
        keep = {n for n in kind if body_height[n] <= tail}
        if len(keep) > (len(relaxations[-1]) if relaxations else 0):
            relaxations.append(keep)
    length, spent = lower, 0.0
    while length < upper:
        release = counting_releases(kind, low_height, length)
        earliest = {n: max(est[n], release.get(n, 0)) for n in kind}
        for keep in relaxations:
            if spent >= total or time.monotonic() >= deadline:
                return length
            m = build(keep, earliest, length)
            m.model.add(m.length == length)
            _, status, cost = bounded_solve(m.model, min(SOLVE_LIMIT, total - spent),
                                            max(0.0, deadline - time.monotonic()))
            spent += cost
            if status == cp_model.INFEASIBLE:
                break
        else:
            return length
        length += 1
    return length
