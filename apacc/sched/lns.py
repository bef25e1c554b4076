"""Large neighbourhood search around a schedule with CP-SAT (docs/scheduling.md, "CP-SAT
model", "Search: large neighbourhoods").

On graphs of some hundreds of operations the whole CP-SAT model (`apacc.sched.cpsat`)
rarely finds a schedule shorter than the list schedule: its search space is every op's
whole window.  This search keeps most of the current schedule and lets CP-SAT rearrange
one time window of it at a time.  A neighbourhood is the window [a, a + W) of the
current schedule's cycles:

- the ops issued before a keep their cycles;
- the ops issued in [a, a + W) are free (within the model's constraints);
- the ops issued from a + W on keep their order on their own unit (each one issues at
  least one cycle after the one before it on its unit in the current schedule), but not
  their cycles: the whole rest of the body may move up when the window is packed
  tighter.

Each neighbourhood is solved for the shortest body, hinted with the current schedule, so
the result is never longer; a result as long as the current one is kept too, so that
the search moves on.  The window starts at `WINDOW` cycles; a neighbourhood solved to
optimality without a gain widens the next one by `WINDOW_STEP`, one cut by its limit
narrows it by as much, and one whose limit came before even the hinted schedule loaded
(too large a model for the limit) halves it.  A neighbourhood with a = 0 and W at least
the body is the whole model: when it is solved to optimality the search has proven the
optimum.

Reproducibility: window starts come from `random.Random(seed)`, each solve is a
single-threaded CP-SAT search with a deterministic time limit, and the search stops when
the sum of its solves' costs reaches `budget` (`BUDGET_PER_SECOND` per second of the time
limit), a solve costing its deterministic time plus `SOLVE_CHARGE`.  So the same input
gives the same schedule, unless the wall clock (`deadline`) stops the search first; the
result then says so (`cut`).
"""

from __future__ import annotations

import random
import time
from collections.abc import Callable
from dataclasses import dataclass
from itertools import pairwise
from typing import Protocol, TextIO

from ortools.sat.python import cp_model

WINDOW = 100
"""Cycles of the first neighbourhood's window: about 170 ops of a full body."""
WINDOW_STEP = 20
WINDOW_MIN = 20
SOLVE_LIMIT = 0.3
"""Deterministic time of one neighbourhood's solve."""
SOLVE_CHARGE = 0.02
"""What a solve costs from the budget besides its deterministic time: building and
presolving the model, which CP-SAT's deterministic time barely counts."""
BUDGET_PER_SECOND = 0.05
"""The budget per second of a time limit, measured on the unloaded 2-core reference
machine: CP-SAT's deterministic time on these models runs at about 0.02-0.3 units a
second."""
UNIT_KINDS = ("add", "mul", "input", "output")


class ScheduleModel(Protocol):
    """What a neighbourhood needs of `apacc.sched.cpsat._Model`."""

    model: cp_model.CpModel
    start: dict[int, cp_model.IntVar]
    length: cp_model.IntVar
    kind: dict[int, str]


@dataclass(frozen=True)
class Found:
    """The search's best schedule (`cycle`, `length`), whether it proved that length
    optimal, and whether the wall clock stopped it."""

    length: int
    cycle: dict[int, int]
    proven: bool
    cut: bool


def neighbourhood_search(build: Callable[[int, dict[int, int]], ScheduleModel], length: int,
                         cycle: dict[int, int], lower: int, seed: int, budget: float,
                         deadline: float, log: TextIO | None = None,
                         worker: int = 0) -> Found:
    """The shortest schedule found from (`cycle`, `length`), a valid schedule, by solving
    neighbourhoods (module docstring) until `budget` is spent, the body meets `lower`,
    the optimum is proven or `deadline` (`time.monotonic()`) passes.  `build(horizon,
    hint)` is the whole model of bodies at most `horizon` long, hinted with `hint`."""
    rng = random.Random(seed)
    width, spent, solves = WINDOW, 0.0, 0
    began = time.monotonic()
    while spent < budget and length > lower:
        left = deadline - time.monotonic()
        if left <= 0:
            return Found(length, cycle, False, True)
        a = rng.randrange(max(1, length - width // 2)) if width < length else 0
        m = build(length, cycle)
        whole = _restrict(m, cycle, a, a + width)
        solver, status, cost = bounded_solve(  # linearization 0: measured 6x faster here
            m.model, min(SOLVE_LIMIT, budget - spent), left, random_seed=seed + solves,
            linearization_level=0)
        solves += 1
        spent += cost
        cut = status != cp_model.OPTIMAL and time.monotonic() >= deadline  # by the clock
        if status in (cp_model.OPTIMAL, cp_model.FEASIBLE):
            found = int(solver.value(m.length))
            if found < length and log is not None:
                gap = 100 * (found - lower) / found
                print(f"cpsat: worker {worker} {time.monotonic() - began:7.2f} s  length "
                      f"{found}  bound {lower}  gap {gap:.1f} %  (window [{a}, {a + width}))",
                      file=log, flush=True)
            if status == cp_model.OPTIMAL and whole:
                return Found(found, _cycles(solver, m), True, False)
            if status == cp_model.OPTIMAL and found == length:
                width = min(width + WINDOW_STEP, length)
            length, cycle = found, _cycles(solver, m)
        if status == cp_model.FEASIBLE:
            width = max(WINDOW_MIN, width - WINDOW_STEP)
        elif status != cp_model.OPTIMAL:  # not even the hint within the limit: far too wide
            width = max(WINDOW_MIN, width // 2)
        if cut:
            return Found(length, cycle, False, True)
    return Found(length, cycle, False, False)


def bounded_solve(model: cp_model.CpModel, deterministic: float, seconds: float,
                  **parameters: int) -> tuple[cp_model.CpSolver, cp_model.CpSolverStatus, float]:
    """(solver, status, cost) of one single-threaded CP-SAT solve of `model` within
    `deterministic` units and `seconds` of wall time, with CP-SAT `parameters` besides;
    the cost is its deterministic time plus `SOLVE_CHARGE`, what it takes from a budget."""
    solver = cp_model.CpSolver()
    solver.parameters.num_workers = 1
    for name, value in parameters.items():
        setattr(solver.parameters, name, value)
    solver.parameters.max_deterministic_time = deterministic
    solver.parameters.max_time_in_seconds = seconds
    status = solver.solve(model)
    return solver, status, solver.deterministic_time + SOLVE_CHARGE


def _restrict(m: ScheduleModel, cycle: dict[int, int], a: int, b: int) -> bool:
    """Adds the neighbourhood [a, b) of `cycle` to model `m`; whether it is the whole
    model (nothing fixed, nothing ordered)."""
    for n, t in cycle.items():
        if t < a:
            m.model.add(m.start[n] == t)
    whole = a == 0
    for kind in UNIT_KINDS:
        later = sorted((t, n) for n, t in cycle.items() if t >= b and m.kind[n] == kind)
        for (_, u), (_, v) in pairwise(later):
            m.model.add(m.start[v] >= m.start[u] + 1)
            whole = False
    return whole


def _cycles(solver: cp_model.CpSolver, m: ScheduleModel) -> dict[int, int]:
    return {n: int(solver.value(s)) for n, s in m.start.items()}
