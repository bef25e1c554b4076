"""Scheduling the loop body with OR-Tools CP-SAT (docs/scheduling.md, "CP-SAT model").

The list schedule, widened by more list runs than `list_schedule` makes
(`apacc.sched.list_sched.wider_schedule`), is the upper bound, the solver's hint and the
fallback; the lower bound of `bounds.lower_bounds` bounds the makespan from below, and
when that start already meets it the solver does not run.  Each `_add_*` method adds one constraint
family, written as an equation in docs/scheduling.md under the same name.  Registers are
modelled as a cumulative over live intervals; concrete registers are assigned afterwards
(`apacc.sched.regalloc`).

The search is a large neighbourhood search around that start (`apacc.sched.lns`):
on graphs of hundreds of operations the whole model, searched as one, found no shorter
schedule in a minute, while solving one window of the schedule at a time does.  Before
it, `apacc.sched.refute` proves bodies shorter than the start impossible where it
can (counting releases on tail relaxations): the least length it cannot refute is where
the search stops and the best bound the result reports.

Reproducibility: CP-SAT's own multi-threaded search depends on thread timing, so each of
the `workers` searches is a single-threaded search of its own seed (`seed`, `seed + 1`,
...), and the searches go side by side on threads: every search follows the same path on
every run.  Where it stops is decided by deterministic counts, not by the clock
(`apacc.sched.lns`), so the same input gives the same schedule, and the same `.bin`,
wherever the searches reach that point within the time limit.  The limit itself is
wall-clock time and holds: the whole call, list runs and model building included,
ends within `time_limit`, less a margin for the solver to react (`WALL_CLOCK_MARGIN`,
`REACTION_SECONDS`); a search the clock cuts short (a loaded or slow machine) may not
reproduce, and the result says so (`Schedule.cut_by_clock`).
"""

from __future__ import annotations

import copy
import time
from collections.abc import Mapping
from concurrent.futures import ThreadPoolExecutor
from dataclasses import replace
from typing import TextIO

import networkx as nx
from ortools.sat.python import cp_model

from apacc.errors import ScheduleError
from apacc.ir import graph as ir
from apacc.machine import APAC, TYPE1_OPS, TYPE2_OPS, Machine
from apacc.progress import timed
from apacc.sched.bounds import earliest_cycles, heights
from apacc.sched.list_sched import list_schedule, wider_schedule
from apacc.sched.lns import BUDGET_PER_SECOND, Found, neighbourhood_search
from apacc.sched.refute import refuted_length
from apacc.sched.schedule import Schedule

REFUTE_BUDGET_PER_SECOND = 0.01
"""Deterministic time per second of the limit for proving short bodies impossible
(`apacc.sched.refute`), before the neighbourhood search: a length the tail relaxations
refute takes about 0.01 of it, one they do not about 0.3."""
WALL_CLOCK_MARGIN = 0.05
"""Fraction of the time limit kept back for CP-SAT to notice its deadline and return..."""
REACTION_SECONDS = 0.3
"""... and at least this much (what a loaded 2-core machine was measured to need)."""


def cpsat_schedule(g: nx.DiGraph, machine: Machine = APAC, registers: int | None = None,
                   time_limit: float = 60.0, workers: int = 2, seed: int = 0,
                   hint: Schedule | None = None, log: TextIO | None = None,
                   searched: bool = True) -> Schedule:
    """The shortest loop-body schedule CP-SAT finds within `time_limit`, never longer than
    its start: the list schedule's wider start (`wider_schedule`), or `hint` when given
    (a valid schedule for the same budget, taken as it is; status "feasible" when it is
    shorter than the list schedule).  `searched=False`: that start alone, with its status
    ("optimal" on the bound, "feasible" when shorter than the list schedule, else "list").

    `workers` independent single-threaded neighbourhood searches run side by side with
    seeds `seed`, `seed + 1`, ...; the shortest result wins (the lowest seed among
    equals); it is optimal when it meets the lower bound or a search solved the whole
    model (reproducibility: see the module docstring)."""
    if workers < 1:
        raise ValueError(f"workers must be at least 1, got {workers}")
    deadline = time.monotonic() + time_limit - max(WALL_CLOCK_MARGIN * time_limit,
                                                   min(REACTION_SECONDS, time_limit / 2))
    budget = machine.registers if registers is None else registers
    if hint is None:
        listed = replace(list_schedule(g, machine, budget), register={})
        start, widening_cut = wider_schedule(g, machine, budget, listed, deadline)
        improved = start.length < listed.length
    else:
        start, widening_cut = replace(hint, register={}), hint.cut_by_clock
        improved = hint.status == "feasible"
    if start.length <= start.bounds.value:
        return replace(start, scheduler="cpsat", status="optimal",
                       best_bound=start.bounds.value)
    if not searched:
        return replace(start, scheduler="cpsat", status="feasible" if improved else "list",
                       best_bound=start.bounds.value, cut_by_clock=widening_cut)
    lower = refuted_bound(g, machine, budget, start, deadline,
                          REFUTE_BUDGET_PER_SECOND * time_limit)
    if lower >= start.length:
        return replace(start, scheduler="cpsat", status="optimal", best_bound=lower,
                       cut_by_clock=widening_cut)
    seed_start = _search_start(g, machine, budget, start, deadline)

    def search(worker: int) -> Found:
        models: dict[int, _Model] = {}  # the whole model of the current horizon

        def build(horizon: int, cycle: dict[int, int]) -> _Model:
            if horizon not in models:
                models.clear()
                models[horizon] = _Model(g, machine, budget,
                                         replace(start, length=horizon, cycle=cycle))
            return models[horizon].hinted(cycle)

        found = neighbourhood_search(build, seed_start.length, dict(seed_start.cycle),
                                     lower, seed + worker,
                                     BUDGET_PER_SECOND * time_limit, deadline, log, worker)
        if found.cut and log is not None:
            print(f"cpsat: worker {worker} stopped by the wall clock at the {time_limit:g} s "
                  "limit: this result may not reproduce", file=log, flush=True)
        return found

    with timed(time_limit, "CP-SAT", quiet=log is None), \
            ThreadPoolExecutor(max_workers=workers) as pool:
        searches = list(pool.map(search, range(workers)))
    best = min(searches, key=lambda f: f.length)  # the lowest seed among equals
    proven = best.length if any(f.proven for f in searches) else lower
    cut = widening_cut or any(f.cut for f in searches)
    if best.length >= start.length:
        status = ("optimal" if proven >= start.length
                  else "feasible" if improved else "list")
        return replace(start, scheduler="cpsat", status=status,
                       best_bound=min(proven, start.length), cut_by_clock=cut)
    return replace(start, length=best.length, cycle=best.cycle, scheduler="cpsat",
                   status="optimal" if proven >= best.length else "feasible",
                   best_bound=min(proven, best.length), cut_by_clock=cut)


def _search_start(g: nx.DiGraph, machine: Machine, budget: int, start: Schedule,
                  deadline: float) -> Schedule:
    """Where the neighbourhood search starts: the wider start of the list schedule made
    without justified runs (`list_schedule(justified=False)`) when that schedule is longer
    than `start`, else `start` itself.  A justified body is packed so tightly that
    windows of it rarely rearrange into a shorter one: on
    examples/capacity/puma560_full_host.apl the search from the justified list schedule
    (331 cycles) found nothing in 50 s, and from the unjustified one (336) it reached
    330, the bound.  The result is never longer than `start`: a search that ends longer
    keeps `start` (`cpsat_schedule`).  Past `deadline` it is `start`: the search it
    would start cannot run, and the list runs would only overrun the time limit (by
    1.8 s of 6 beside two busy processes under coverage tracing)."""
    if time.monotonic() > deadline:
        return start
    try:
        raw = replace(list_schedule(g, machine, budget, justified=False), register={})
    except ScheduleError:
        return start
    if raw.length <= start.length:
        return start
    return wider_schedule(g, machine, budget, raw, deadline)[0]


def refuted_bound(g: nx.DiGraph, machine: Machine, budget: int, start: Schedule,
                  deadline: float, total: float) -> int:
    """`apacc.sched.refute.refuted_length` on this module's model: the least body length
    from the lower bound up to `start`'s (a valid schedule of g for register `budget`)
    that no tail relaxation refutes, within `total` deterministic time and `deadline`."""

    def build(keep: set[int], earliest: dict[int, int], length: int) -> _Model:
        sub = g.subgraph(n for n in g if n in keep or n not in start.cycle).copy()
        cycle = {n: t for n, t in start.cycle.items() if n in keep}
        return _Model(sub, machine, budget, replace(start, length=length, cycle=cycle),
                      earliest)

    return refuted_length(build, {n: ir.op(g, n) for n in start.cycle},
                          earliest_cycles(g, machine), heights(g, machine, in_body=False),
                          heights(g, machine), start.bounds.value, start.length, deadline,
                          total)


class _Model:
    """The CP-SAT model of one graph: issue cycle `start[n]` per node, `length`."""

    def __init__(self, g: nx.DiGraph, machine: Machine, budget: int, upper: Schedule,
                 earliest: Mapping[int, int] | None = None):
        self.g, self.m = g, machine
        self.model = cp_model.CpModel()
        self.kind = {n: ir.op(g, n) for n in upper.cycle}
        self.height = heights(g, machine)
        est = earliest_cycles(g, machine) if earliest is None else earliest
        self.horizon = horizon = upper.length
        self.intervals: dict[tuple[int, int], cp_model.IntervalVar] = {}
        self.length = self.model.new_int_var(upper.bounds.value, horizon, "length")
        self.start = {n: self.model.new_int_var(est[n], horizon - self.height[n], f"s{n}")
                      for n in sorted(self.kind)}
        self._add_precedences()
        self._add_makespan()
        self._add_unit_capacity()
        self._add_word_types()
        self._add_input_bus()
        self.live: list[tuple[int, list[int], cp_model.IntVar, cp_model.IntVar]] = []
        # (value, readers, end, size) of (R)
        self._add_register_pressure(budget - len(upper.constants))
        self.model.minimize(self.length)
        self._hint(upper.cycle)

    def _hint(self, cycle: Mapping[int, int]) -> None:
        """Hints every variable from the valid schedule `cycle`: a complete hint, so CP-SAT
        starts from that schedule."""
        self.model.clear_hints()
        for n, s in self.start.items():
            self.model.add_hint(s, cycle[n])
        self.model.add_hint(self.length, max(cycle[n] + self.height[n] for n in cycle))
        for n, readers, end, size in self.live:
            at = cycle[n] + self.m.write_offset(self.kind[n])
            last = max((cycle[u] for u in readers), default=at + 1)
            self.model.add_hint(end, last)
            self.model.add_hint(size, last - at)

    def hinted(self, cycle: dict[int, int]) -> _Model:
        """A copy of this model (CP-SAT's `clone`, far cheaper than building it again),
        hinted with `cycle`, to which a neighbourhood's constraints can be added."""
        other = copy.copy(self)
        other.model = self.model.clone()
        by_index = other.model.get_int_var_from_proto_index
        other.start = {n: by_index(v.index) for n, v in self.start.items()}
        other.length = by_index(self.length.index)
        other.live = [(n, readers, by_index(e.index), by_index(z.index))
                      for n, readers, e, z in self.live]
        other.intervals = {}
        other._hint(cycle)
        return other

    def of(self, *kinds: str) -> list[int]:
        return [n for n in sorted(self.kind) if self.kind[n] in kinds]

    def unit(self, n: int, offset: int = 0) -> cp_model.IntervalVar:
        """The one-cycle interval [start[n] + offset, start[n] + offset + 1)."""
        if (n, offset) not in self.intervals:
            self.intervals[n, offset] = self.model.new_fixed_size_interval_var(
                self.start[n] + offset, 1, f"i{n}+{offset}")
        return self.intervals[n, offset]

    def _add_precedences(self) -> None:
        """(P) s_v >= s_u + latency(u) for every operand u of v that is not a constant."""
        for v in self.start:
            for a in sorted(set(ir.args(self.g, v))):
                if a in self.start:
                    lat = self.m.latency(self.kind[a])
                    self.model.add(self.start[v] >= self.start[a] + lat)

    def _add_makespan(self) -> None:
        """(M) L >= s_n + h_n for every node."""
        for n, s in self.start.items():
            self.model.add(self.length >= s + self.height[n])

    def _add_unit_capacity(self) -> None:
        """(U) NoOverlap of the one-cycle intervals of the adds, of the muls, of the IB
        reads and of the OB writes."""
        for kind in ("add", "mul", "input", "output"):
            self.model.add_no_overlap([self.unit(n) for n in self.of(kind)])

    def _add_word_types(self) -> None:
        """(W) The word-format rule of `apacc.machine.word_conflict`: a type-1 op never
        shares a word with a transfer, so NoOverlap of the one-cycle intervals of the
        adds with the IB reads, of the muls with the IB reads, and the same with the OB
        writes (with (U), exactly the rule; NoOverlap propagates it far faster than a
        cumulative of demands 1 and 2 would)."""
        for unit in TYPE1_OPS:
            for transfer in TYPE2_OPS:
                ops, moves = self.of(unit), self.of(transfer)
                if ops and moves:
                    self.model.add_no_overlap([self.unit(n) for n in ops + moves])

    def _add_input_bus(self) -> None:
        """(B) Cumulative, capacity rf_writes_per_cycle, of the one-cycle write intervals
        [s_n + offset_n, s_n + offset_n + 1) of every value."""
        values = self.of("input", "add", "mul")
        writes = [self.unit(n, self.m.write_offset(self.kind[n])) for n in values]
        if len(writes) > self.m.rf_writes_per_cycle:
            self.model.add_cumulative(writes, [1] * len(writes), self.m.rf_writes_per_cycle)

    def _add_register_pressure(self, capacity: int) -> None:
        """(R) Cumulative, capacity budget - constants, of the live intervals [w_n, e_n):
        w_n = s_n + offset_n, e_n = max of the readers' s (w_n + 1 if none).  Left out
        when there are no more values than registers."""
        values = self.of("input", "add", "mul")
        if len(values) <= capacity:
            return
        live = []
        for n in values:
            written = self.start[n] + self.m.write_offset(self.kind[n])
            readers = ir.users(self.g, n)
            end = self.model.new_int_var(0, self.horizon + 1, f"e{n}")
            if readers:
                self.model.add_max_equality(end, [self.start[u] for u in readers])
            else:
                self.model.add(end == written + 1)
            size = self.model.new_int_var(1, self.horizon + 1, f"l{n}")
            self.live.append((n, readers, end, size))
            live.append(self.model.new_interval_var(written, size, end, f"live{n}"))
        self.model.add_cumulative(live, [1] * len(live), capacity)
