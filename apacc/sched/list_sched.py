"""Cycle-by-cycle list scheduling of the loop body (docs/scheduling.md, "List scheduler").

Each cycle holds one word, and the scheduler picks it from two candidates:

- a type-1 word: the most urgent ready add and the most urgent ready multiply;
- a type-2 word: the most urgent unread input and the oldest ready output.

The pick, in `_ListScheduler.pick`: when the register budget binds, the word that frees
registers wins; otherwise the word carrying the op with the least slack wins when that op
is urgent; otherwise a full type-1 word wins; a lone add or multiply gives way to an IB
read, which is needed sooner or later anyway while the lone op may find a partner next
cycle; otherwise a balanced lone op (one on the unit with more work left) wins over a
type-2 word that only writes outputs.  So inputs are read just in time: when the units
cannot both be fed, or when their readers become critical.  Outputs go out in the first
type-2 word after they are ready.

Urgency is height (`bounds.heights`, the critical path from a node to the end): an op's
slack at cycle t is aim - t - height, aiming at the larger of the resource and
critical-path bounds (the head-tail bound, often higher, would make ops urgent only in
their last possible cycle, too late when several fall due together).  A second
run replaces each height by what the first schedule allowed (`justified_heights`: how
late the node could have issued, given where its readers went), which moves work that the
first run left to the end, where only one unit had anything to do, to where it fits; the
shorter of the two runs is kept.  At the machine's budget that run is also double-justified
(`apacc.sched.justify`), and the justified body is one more run of the family.  A family
that ends above the lower bound gets `PERTURBED_RUNS` more, with seeded random heights
(`perturbed_runs`).

Register pressure is counted conservatively so that every schedule made fits the budget:
a value holds a register from the cycle its op issues (not from its write, four cycles
later) until its last reader issues.  An op that would exceed the budget waits.  When no
op can ever fit, the next of `STRATEGIES` is tried; when the last one fails too,
`ScheduleError` names the cycle and the count.

Timing comes from the `Machine` (docs/isa.md, "Timing"): results of an op issued at t are
read from t + latency, an IB read at t from t + 1, and at most `rf_writes_per_cycle`
register writes land in one cycle (the input-bus rule).  Every write lands inside the body
that issued it, so nothing is in flight across the branch.
"""

from __future__ import annotations

import bisect
import heapq
import random
import sys
import time
from collections.abc import Iterator
from dataclasses import dataclass, replace
from functools import cached_property

import networkx as nx

from apacc.errors import ScheduleError
from apacc.ir import graph as ir
from apacc.machine import APAC, TYPE1_OPS, Machine
from apacc.sched.bounds import (
    VALUE_OPS,
    heights,
    lower_bounds,
)
from apacc.sched.justify import justify
from apacc.sched.regalloc import most_live, value_intervals
from apacc.sched.schedule import Schedule

SNAPSHOT_EVERY = 32
"""A run kept for forking (`_run`) records its state every this many cycles."""

CUT_EVERY = 8
"""A run that may be cut short (`_ListScheduler.cap`) checks its lower bound
(`_ListScheduler._beyond`) every this many cycles."""

LEVEL_ROWS = {"add": 0, "mul": 1, "input": 2}
"""The rows of `_Shape.levels`: the kinds `_ListScheduler._beyond` counts by height."""

PRESSURE_MARGIN = len(TYPE1_OPS)
"""The budget binds when fewer registers are free than one type-1 word can claim."""

WINDOW_REACH = 3
"""The "window" strategy issues no node further ahead of the first unissued node of the
reference order than this many times (budget - the order's pressure + 1): nodes far ahead
would hold registers that the nodes near the head need (measured on the Panda with
on-chip sin/cos, examples/capacity/panda_none_chip.apl: 1133 cycles at 1x, 1000 at 2x,
918 at 3x, 1013 at 4x; 2307 without a limit)."""

STRATEGIES = ("height", "height, safe", "pressure", "window")
"""Tried in turn until one meets the register budget.  "height": height first, pressure
only where the budget binds, a value counted from the cycle its write lands (exact, but
a write may land when every register is taken: then this strategy gives up).  The others
count a value from the cycle its op issues, so no write ever finds the registers full:
"height, safe" as "height"; "pressure": register pressure first throughout, and an
input is read only when no add or multiply can issue; "window": as "height, safe", but
a node of the reference order (`reference_order`) may issue ahead of the first unissued
one only while the rest could still run in that order within the budget
(`_ListScheduler._inside`), and not further ahead than `WINDOW_REACH` times the
budget's margin over the order's pressure: it never gets stuck when the budget covers
that pressure."""


def list_schedule(g: nx.DiGraph, machine: Machine = APAC, registers: int | None = None,
                  justified: bool = True) -> Schedule:
    """A valid loop-body schedule for graph `g` (registers not yet assigned).

    `justified=False` leaves the justified runs out of the family (`shortest_run`): the
    start the CP-SAT scheduler's neighbourhood search leaves best (`apacc.sched.cpsat`).

    `registers` is the register budget (default: all of the machine's), shared by the
    constants and the live values.  The result is the shortest of a family of runs that
    does not depend on the budget (`shortest_run`), among those that fit it, so more
    registers never give a longer schedule.  Raises `ScheduleError` when it cannot be
    met."""
    budget = machine.registers if registers is None else registers
    if budget > machine.registers:
        raise ScheduleError(f"register budget {budget} exceeds the machine's "
                            f"{machine.registers} registers")
    constants = tuple(ir.constants(g))
    if len(constants) > budget:
        raise ScheduleError(f"register budget {budget} cannot be met: the program has "
                            f"{len(constants)} constants, each in its own register")
    bounds = lower_bounds(g, machine)
    shape = _Shape.of(g, machine, max(bounds.resource, bounds.critical_path))
    value_budget, top = budget - len(constants), machine.registers - len(constants)
    first, *others = tie_breaks(g)
    variants = [(eager_reads(shape, extra), first) for extra in EAGER_READS]
    variants += [(shape, tie) for tie in (first, *others)]
    best: tuple[dict[int, int], int] | None = None
    key = None  # (length, registers) of `best`
    failure = None  # the plain first ranking's: the error to report when every variant fails
    for variant, tie in variants:  # the shortest, then the fewest registers, then the first
        if best is not None and best[1] <= bounds.value:
            break
        try:  # a variant longer than `best` loses: its runs may stop there (`shortest_run`)
            run = shortest_run(variant, value_budget, top, bounds.value, tie,
                               cap=None if best is None else best[1], justified=justified)
        except ScheduleError as e:
            if variant is shape and tie is first:
                failure = e
            continue
        run_key = (run[1], shape.registers(run[0]))
        if key is None or run_key < key:
            best, key = run, run_key
    if best is None:
        assert failure is not None  # the plain first ranking failed too
        raise failure
    if best[1] > bounds.value:
        for run in perturbed_runs(shape, top, bounds.value, first, justified):
            run_key = (run[1], shape.registers(run[0]))
            if run_key[1] <= value_budget and (key is None or run_key < key):
                best, key = run, run_key
                if run[1] <= bounds.value:
                    break
    cycle, length = best
    status = "optimal" if length == bounds.value else "list"
    return Schedule(length=length, cycle=cycle, constants=constants, bounds=bounds,
                    scheduler="list", status=status, best_bound=bounds.value)


EAGER_READS = (120, 60)
"""The first runs of `list_schedule`'s family: the first tie-break ranking with every
input's height raised by this many cycles, so inputs are read that much sooner than their
own chains ask.  An IB read takes a whole word, so the height rule puts off the read of an
input whose readers are not yet urgent while both units are busy, and the chain behind it
then ends the body late: with the full gain matrix of Eq. 13 every joint's acceleration
waits for all the error terms (examples/capacity/puma560_full_host.apl: 369 cycles against
a bound of 330; 343 at +60, 332 at +120; stanford_full_chip 368 -> 349, its bound;
panda_full_host 603 -> 583; examples/ne_torques.apl 264 -> 262, its bound, at +60).
They go first because, justified (`justify`), they meet the bound most often, and the
family stops there: +120 on the N-E example (292), the PUMA's diagonal- and full-gain
on-chip programs, its plain host program, and Stanford's full-gain programs.  The order
of the family changes no length (the shortest run is kept, and the family stops only at
the bound), only which of two equal runs is kept."""


PERTURBED_RUNS = 8
"""How many perturbed runs (`perturbed_runs`) `list_schedule` adds to its family when the
family ends above the lower bound."""

PERTURBATION = 2
"""A perturbed run adds to each node's height a whole number of cycles drawn from
[0, PERTURBATION]."""

PERTURBED_READS = (0, 60, 120)
"""The input height raises (`eager_reads`) of the perturbed runs, in turn."""

PERTURBATION_SEED = 0
"""The seed of `perturbed_runs`' draws."""


def perturbed_runs(shape: _Shape, budget: int, bound: int, tie: dict[int, int],
                   justified: bool) -> Iterator[tuple[dict[int, int], int]]:
    """`PERTURBED_RUNS` runs (cycles, length) at value budget `budget`, each `_best_run`
    with every node's height raised by a seeded random 0..`PERTURBATION` cycles and the
    inputs' by `PERTURBED_READS` in turn, then justified (`justify`) when `justified`:
    biased random sampling (Kolisch and Hartmann, "Heuristic algorithms for solving the
    resource-constrained project scheduling problem", 1999) around the height rule.
    The deterministic family ended above the bound on 12 of the 18 capacity programs,
    most by one to four cycles, where a choice between ops a cycle or two apart in
    height decides which chain ends late; the perturbed runs make other such choices
    (docs/scheduling.md, "Perturbed runs").  The draws depend on the graph alone (a fixed
    seed, the nodes in the graph's order), so the runs are the same on every machine and
    for every budget of `list_schedule`; a run whose every strategy fails is left out."""
    draw = random.Random(PERTURBATION_SEED)
    for i in range(PERTURBED_RUNS):
        noisy = replace(shape, height={n: h + draw.randint(0, PERTURBATION)
                                       for n, h in shape.height.items()})
        extra = PERTURBED_READS[i % len(PERTURBED_READS)]
        try:
            run, _ = _best_run(eager_reads(noisy, extra) if extra else noisy, budget,
                               bound, tie)
        except _Failed:
            continue
        assert run is not None  # without a cap every run ends
        yield justify(shape, *run) if justified else run


def eager_reads(shape: _Shape, extra: int) -> _Shape:
    """`shape` with every input's height raised by `extra` cycles (`EAGER_READS`)."""
    return replace(shape, height={n: h + extra if shape.kind[n] == "input" else h
                                  for n, h in shape.height.items()})


WIDER_READS = (0, 40, 60, 100)
"""The input height raises (`eager_reads`) of `wider_schedule`'s runs, each with every
tie-break ranking and both aims."""


def wider_schedule(g: nx.DiGraph, machine: Machine, registers: int, start: Schedule,
                   deadline: float) -> tuple[Schedule, bool]:
    """(the shortest of `start` and a wider family of list runs, cut): for the CP-SAT
    scheduler's start (docs/scheduling.md, "CP-SAT model"), which has time to spend.

    `start` is a valid schedule of `g` for register budget `registers`.  The family is
    every tie-break ranking (`tie_breaks`) with every raise of `WIDER_READS`, each aimed
    at the resource and critical-path bounds as `list_schedule` aims, and again at the
    critical-path bound alone, below which no body ends: every op is then urgent from the
    start, so the word with the tallest op always wins.  Each run is `_best_run` at the
    budget itself (not a family over budgets: this result need not be monotonic in the
    budget), not justified (`justify` costs up to seconds a run on the largest programs,
    which the search needs more).  A run replaces the best so far only when it is
    shorter and fits the budget; the search stops
    at the lower bound, and when `time.monotonic()` passes `deadline` (cut: True).
    The machine's 1,100-1,400-op programs take 1-3 s of CPU for all 32 runs."""
    bounds = start.bounds
    if start.length <= bounds.value:
        return start, False
    value_budget = registers - len(start.constants)
    base = _Shape.of(g, machine, max(bounds.resource, bounds.critical_path))
    ties, best = tie_breaks(g), start
    for aim in dict.fromkeys((base.aim, bounds.critical_path)):
        aimed = replace(base, aim=aim)
        for extra in WIDER_READS:
            shape = eager_reads(aimed, extra) if extra else aimed
            for tie in ties:
                if time.monotonic() > deadline:
                    return best, True
                try:
                    run, _ = _best_run(shape, value_budget, bounds.value, tie)
                except _Failed:
                    continue
                assert run is not None  # without a cap every run ends
                cycle, length = run
                if length < best.length and shape.registers(cycle) <= value_budget:
                    best = replace(start, length=length, cycle=cycle, register={})
                    if length <= bounds.value:
                        return best, False
    return best, False


@dataclass(frozen=True)
class _Shape:
    """What every run on one graph shares: the graph, the machine, the aim (the larger of
    the resource and critical-path bounds), each node's kind, distinct value operands,
    readers and height, the reference order's pressure, and the machine's timing per
    node, looked up once here rather than at every query of a run: whether the node
    writes a register (`VALUE_OPS`), its write offset and its latency (0 for an output)."""

    g: nx.DiGraph
    machine: Machine
    aim: int
    kind: dict[int, str]
    operands: dict[int, list[int]]
    readers: dict[int, list[int]]
    height: dict[int, int]
    tail: dict[int, int]  # `bounds.heights`, whatever `height` ranks by (`_beyond`)
    profile: list[int]  # `reference_profile`
    order: list[int]  # `reference_order`
    writes: dict[int, bool]  # kind in VALUE_OPS
    offset: dict[int, int]  # `Machine.write_offset`, for the nodes that write
    latency: dict[int, int]  # `Machine.latency`

    @property
    def reference(self) -> int:
        """The reference order's pressure."""
        return max(self.profile, default=0)

    @classmethod
    def of(cls, g: nx.DiGraph, machine: Machine, aim: int) -> _Shape:
        kind = {n: k for n in g.nodes if (k := ir.op(g, n)) != "const"}
        order = reference_order(g)
        operands = {n: sorted({a for a in ir.args(g, n) if a in kind}) for n in kind}
        readers = {n: ir.users(g, n) for n in kind}
        writes = {n: k in VALUE_OPS for n, k in kind.items()}
        offset = {n: machine.write_offset(k) for n, k in kind.items() if writes[n]}
        latency = {n: machine.latency(k) for n, k in kind.items()}
        tall = heights(g, machine)
        return cls(g, machine, aim, kind, operands, readers, tall, tall,
                   reference_profile(g, order), order, writes, offset, latency)

    @cached_property
    def tall(self) -> list[int]:
        """The distinct heights (`tail`) of the adds, multiplies and inputs, tallest
        first: the levels of `_ListScheduler._beyond`."""
        return sorted({h for n, h in self.tail.items() if self.kind[n] in LEVEL_ROWS},
                      reverse=True)

    @cached_property
    def places(self) -> dict[int, tuple[int, int]]:
        """Each add, multiply and input's (row, level): its `LEVEL_ROWS` row and the
        place of its height in `tall`."""
        level = {h: i for i, h in enumerate(self.tall)}
        return {n: (LEVEL_ROWS[k], level[self.tail[n]])
                for n, k in self.kind.items() if k in LEVEL_ROWS}

    @cached_property
    def levels(self) -> list[list[int]]:
        """Nodes of each row at each level (`places`)."""
        counts = [[0] * len(self.tall) for _ in LEVEL_ROWS]
        for row, level in self.places.values():
            counts[row][level] += 1
        return counts

    @cached_property
    def facts(self) -> dict[int, tuple]:
        """What `_ListScheduler._issue` reads of a node, in one lookup: its kind, its place
        (`places`; None for an output), value operands, whether it writes a register,
        write offset (0 if not), readers and latency."""
        places = self.places
        return {n: (k, places.get(n), self.operands[n], self.writes[n], self.offset.get(n, 0),
                    self.readers[n], self.latency[n]) for n, k in self.kind.items()}

    @cached_property
    def counts(self) -> dict[str, int]:
        """Nodes of each scheduled kind."""
        counts = dict.fromkeys(("input", "add", "mul", "output"), 0)
        for k in self.kind.values():
            counts[k] += 1
        return counts

    @cached_property
    def profile_max(self) -> _RangeMax:
        """Maxima of `profile` over ranges."""
        return _RangeMax(self.profile)

    @cached_property
    def start(self) -> tuple[dict[int, int], dict[int, int], list[int], list[int]]:
        """What every run starts from: readers and operands left per node, the inputs,
        and the nodes ready at once (no value operands, not inputs)."""
        return ({n: len(r) for n, r in self.readers.items()},
                {n: len(a) for n, a in self.operands.items()}, ir.inputs(self.g),
                [n for n, k in self.kind.items() if k != "input" and not self.operands[n]])

    @property
    def floor(self) -> int:
        """Value registers every schedule needs at least: an op's distinct value operands
        are all live when it issues."""
        return max([0] + [len(a) for a in self.operands.values()])

    def registers(self, cycle: dict[int, int]) -> int:
        """`most_live(cycle_intervals(g, cycle, machine))` for a run's cycles, the
        intervals built from the tables above rather than from the graph."""
        return most_live(value_intervals(cycle, self.offset, self.readers))


def ladder(top_least: int, floor: int, reference: int) -> list[int]:
    """The value budgets of the runs below the machine's (descending): top_least - 1,
    top_least - 2, top_least - 4, ... down to `floor`, the reference order's pressure
    (where the last strategy always fits) and `floor` itself."""
    steps = {top_least - 2 ** k for k in range(top_least.bit_length() + 1)}
    steps |= {floor, reference}
    return sorted((b for b in steps if floor <= b < top_least), reverse=True)


def shortest_run(shape: _Shape, value_budget: int, top: int, bound: int,
                 tie: dict[int, int], cap: int | None = None, justified: bool = True
                 ) -> tuple[dict[int, int], int]:
    """The shortest run that fits `value_budget` value registers, from a family of runs
    fixed by the graph alone: `_best_run` at the machine's budget `top`, that run
    justified (`justify`: never longer, never more values live), and `_best_run` at each
    budget of `ladder` below the least budget that top run depends on.  A run fits
    every budget from the registers it uses (`most_live`) up, so a larger budget chooses
    among more runs and never gets a longer schedule.

    A run reports the least budget at which it makes every decision the same way
    (`_ListScheduler.least_budget`); ladder budgets at or above it are the same run and
    are skipped.  The search stops when a fitting run meets `bound`; among runs of one
    length the one using the fewest registers wins (ties: the first).  The result's
    length is the least over the family's runs that fit, whatever the order.

    With `cap`, a result longer than `cap` is of no use to the caller (it raises or
    returns any such result); the runs below `top` then stop as soon as they cannot
    beat `cap` or the best length so far (`_best_run`), and the result is the same
    whenever it is not longer than `cap`.  The run at `top` never stops early: its least
    budget fixes the ladder."""
    if value_budget < shape.floor:
        raise ScheduleError(f"register budget cannot be met: an operation reads "
                            f"{shape.floor} values and {value_budget} registers are left "
                            "after the constants")
    best: tuple[dict[int, int], int] | None = None
    best_key = None  # (length, registers) of `best`
    failure: ScheduleError | None = None
    covered = None  # the least budget the last run stands for
    forks: dict = {}  # `_run`
    steps = [top]
    while steps:
        budget = steps.pop(0)
        if covered is not None and budget >= covered:
            continue
        lengths = [n for n in (cap, best_key and best_key[0]) if n is not None]
        limit = None if budget == top else min(lengths, default=sys.maxsize)
        try:
            run, covered = _best_run(shape, budget, bound, tie, forks, limit)
        except _Failed as e:
            failure, covered = failure or e.error, e.least
        else:
            if run is None:  # stopped: longer than `limit`
                continue
            found = [run]
            if justified and budget == top and run[1] > bound:
                found.append(justify(shape, *run))
            for candidate in found:
                key = (candidate[1], shape.registers(candidate[0]))
                if key[1] <= value_budget and (best_key is None or key < best_key):
                    best, best_key = candidate, key
            if best_key is not None and best_key[0] <= bound:
                break
        if budget == top:
            steps = ladder(covered, shape.floor, shape.reference)
    if best is None:
        raise failure or ScheduleError(
            f"register budget cannot be met: {value_budget} registers are left after the "
            "constants, fewer than the list scheduler's schedules need")
    return best


class _Failed(Exception):
    """Every strategy failed at a budget; `least` as in `_best_run`."""

    def __init__(self, error: ScheduleError, least: int):
        super().__init__(error.message)
        self.error, self.least = error, least


class _Cut(Exception):
    """A run stopped, longer than its cap (`_run`); `least` as in `_best_run`."""

    def __init__(self, least: int):
        super().__init__(f"stopped; least budget {least}")
        self.least = least


def _best_run(shape: _Shape, budget: int, bound: int, tie: dict[int, int],
              forks: dict | None = None, cap: int | None = None
              ) -> tuple[tuple[dict[int, int], int] | None, int]:
    """((cycles, length), least budget making the same decisions) at value budget
    `budget`: the shorter of the height run and the justified run (not needed when the
    first meets `bound`) of the first strategy that meets the budget, equally tall ops
    ranked by `tie`; `_Failed` when none does.  `forks` as in `_run`.

    With `cap` (None: every run to its end), the justified run stops as soon as its
    lower bound (`_ListScheduler._beyond`) shows that it cannot be shorter than the
    first run, or than `cap` + 1: whatever it would have done, failed or not, the
    answer is then the first run, or longer than `cap` (None).  The least budget
    reported is the stopped run's least budget so far: at every budget from there up to
    `budget`, every run before it and the first run are the same runs, and the
    justified run makes the same decisions up to that cycle, so it stops there too,
    with the same answer; skipping those budgets (`shortest_run`'s `covered`) skips
    nothing the full runs could have given.  (The first run cannot be stopped: a
    justified run after it may be shorter than `cap` whatever the first run's length.)"""
    failure = None
    least = 0
    for strategy in STRATEGIES:
        try:
            first, first_least = _run(shape, budget, strategy, shape.height, tie, forks)
        except _Failed as e:
            failure, least = e.error, max(least, e.least)
            continue
        least = max(least, first_least)
        if first[1] <= bound:
            return first, least
        limit = None if cap is None else min(cap, first[1] - 1)
        try:
            again, again_least = _run(shape, budget, strategy,
                                      justified_heights(shape, *first), tie, forks, limit)
        except _Failed as e:
            return first, max(least, e.least)
        except _Cut as e:  # `again` would not have been shorter than `limit` + 1
            return (first if cap is None or first[1] <= cap else None), max(least, e.least)
        least = max(least, again_least)
        return (again if again[1] < first[1] else first), least
    assert failure is not None
    raise _Failed(failure, least)


def _run(shape: _Shape, budget: int, strategy: str, height: dict[int, int],
         tie: dict[int, int], forks: dict | None, cap: int | None = None
         ) -> tuple[tuple[dict[int, int], int], int]:
    """((cycles, length), least budget) of one `_ListScheduler` run; `_Failed` when it
    fails; `_Cut` when it stops with every end it could have longer than `cap`
    (`_ListScheduler._beyond`).

    `forks` (one per tie: `shortest_run`'s runs descend in budget) keeps the last run of
    each strategy, by height and by justified height, and the ranks by height.  A run
    makes the same decisions at every budget from its least budget so far up to its own
    (`_ListScheduler._fits`), so a run at a lower budget with the same heights is that
    run up to its last snapshot whose least budget fits, and is resumed from there; when
    the whole run fits, its result is the answer.  ("window" depends on the budget
    itself: never forked.)"""
    if forks is None or strategy == "window":
        run = _ListScheduler(shape, budget, strategy, height, tie)
    else:
        key = (strategy, height is shape.height)
        source = forks.get(key)
        if (source is not None and budget <= source.value_budget
                and source.height == height):
            if source.result is not None and source.least_budget <= budget:
                return source.result, source.least_budget
            run = _ListScheduler(shape, budget, strategy, height, tie, source.rank)
            run.resume(source)
        else:
            run = _ListScheduler(shape, budget, strategy, height, tie,
                                 forks.get("rank") if height is shape.height else None)
            run.snapshots = []
        forks[key] = run
        if height is shape.height:
            forks["rank"] = run.rank
    run.cap = cap
    try:
        return run.schedule(), run.least_budget
    except ScheduleError as e:
        raise _Failed(e, run.least_budget) from None


def justified_heights(shape: _Shape, cycle: dict[int, int], length: int) -> dict[int, int]:
    """Heights measured on a finished schedule: length minus the latest cycle each node
    could have issued in without moving its readers."""
    height = {}
    readers, latency = shape.readers, shape.latency
    for n, tallest in shape.height.items():
        reads = readers[n]
        latest = min(cycle[r] for r in reads) - latency[n] if reads else length - tallest
        height[n] = length - latest
    return height


def ranks(height: dict[int, int], tie: dict[int, int]) -> dict[int, tuple[int, int, int]]:
    """The order ready ops and unread inputs are served in, first first: the tallest (the
    longest chain to the end of the body), then the larger `tie`, then the lowest id."""
    return {n: (-h, -tie.get(n, 0), n) for n, h in height.items()}


class _ListScheduler:
    """The state of one list-scheduling run; `schedule()` runs it (`rank`: `ranks(height,
    tie)`, when known).

    Every decision that depends on the budget raises `least_budget` as `_fits` does; where
    a query's answer is already known (`_binding` once per cycle; the pick among ready ops
    under a binding budget, which asks about every candidate at once) it is asked once."""

    def __init__(self, shape: _Shape, value_budget: int, strategy: str,
                 height: dict[int, int], tie: dict[int, int],
                 rank: dict[int, tuple[int, int, int]] | None = None):
        self.shape, self.machine, self.value_budget = shape, shape.machine, value_budget
        self.aim, self.height = shape.aim, height
        self.always_binding = strategy == "pressure"
        self.least_budget = 0  # the least budget at which every decision so far is the same
        self.count_from_write = strategy == "height"
        self.lazy_reads = strategy == "pressure"
        self.order = shape.order if strategy == "window" else []
        self.position = {n: i for i, n in enumerate(self.order)}
        self.spots: dict[str, list[int]] = {  # "window": positions in the sorted lists
            "add": [], "mul": [], "output": [],
            "input": sorted(self.position[n] for n in shape.start[2]) if self.order else []}
        self.head = 0  # the first unissued node of `order`
        self.furthest = -1  # the furthest position of `order` issued
        self.limit: int | None = None  # `_window_limit`, until the next issue
        self.profile_max = shape.profile_max
        self.reference = shape.reference
        if self.order:
            self.least_budget = value_budget  # `_inside` depends on the budget itself
        self.kind, self.operands, self.readers = shape.kind, shape.operands, shape.readers
        self.writes, self.offset = shape.writes, shape.offset
        self.rf_writes = shape.machine.rf_writes_per_cycle
        self.rank = rank if rank is not None else ranks(height, tie)
        readers_left, operands_left, inputs, sources = shape.start
        self.readers_left, self.operands_left = dict(readers_left), dict(operands_left)
        self.ready_at = dict.fromkeys(self.kind, 0)
        self.latency = shape.latency
        self.remaining = dict(shape.counts)
        self.cycle: dict[int, int] = {}
        self.ready: dict[str, list] = {"add": [], "mul": [], "output": []}
        self.unread = [(self.rank[n], n) for n in inputs]
        self.unread.sort()  # a heap, and sorted (`_top`)
        self.in_flight: list[tuple[int, int]] = []  # (ready cycle, node)
        self.occupied = 0  # values whose register is claimed
        self.landings: list[int] = []  # cycles whose write claims a register (exact count)
        self.releases: list[int] = []  # cycles at which an unread value's register frees
        self.landing: dict[int, int] = {}  # RF writes landing per cycle
        self.last_landing = -1
        self.binds: bool | None = None  # `_binding()` in the current cycle, once asked
        self.clock = (0, -1, 1)  # `schedule`'s cycle, last type-1 word and end, at start
        self.cap: int | None = None  # stop once the length provably exceeds it (`_beyond`)
        self.bus_waits = False  # did a candidate of this cycle's pick wait for a bus slot?
        self.facts = shape.facts
        self.tall, self.tail = shape.tall, shape.tail
        self.left = [list(row) for row in shape.levels]  # `levels` of the unissued nodes
        self.first_level = 0  # no level before it has a node left (`_beyond`)
        self.snapshots: list[tuple] | None = None  # `_snapshot`s, when kept (`_run`)
        self.result: tuple[dict[int, int], int] | None = None  # `schedule`'s, once done
        for n in sources:
            self._make_ready(n)

    # ---------------------------------------------------------------- the main loop

    def schedule(self) -> tuple[dict[int, int], int]:
        """Issue every node; return (cycle of each node, body length)."""
        t, last_type1, end = self.clock
        kind, readers, offset, snapshots = self.kind, self.readers, self.offset, self.snapshots
        cap = self.cap
        while len(self.cycle) < len(kind):
            if snapshots is not None and not t % SNAPSHOT_EVERY and (
                    not snapshots or snapshots[-1][0] < t):
                snapshots.append(self._snapshot(t, last_type1, end))
            self._advance_to(t)
            if cap is not None and not t % CUT_EVERY and self._beyond(t, end, cap):
                raise _Cut(self.least_budget)
            word = self.pick(t)
            if not word and self._stuck(t):
                raise ScheduleError(
                    f"register budget cannot be met: at cycle {t}, "
                    f"{self.value_budget - self._free()} live values fill the "
                    f"{self.value_budget} registers left after the constants, and every "
                    "ready operation needs one more")
            for n in word:
                self._issue(n, t)
                if kind[n] in TYPE1_OPS:
                    last_type1 = t
                    if not readers[n]:
                        end = max(end, t + offset[n] + 1)
            if not self._fits(self.occupied):
                raise ScheduleError(f"register budget cannot be met: at cycle {t + 1}, "
                                    f"{self.occupied} live values need the "
                                    f"{self.value_budget} registers left after the constants")
            if word:
                end = max(end, t + 1)
                t += 1
            else:
                t = self._idle_until(t)
        self.result = self.cycle, max(end, last_type1 + 2)
        return self.result

    def _idle_until(self, t: int) -> int:
        """The next cycle whose pick may differ from the empty pick of cycle t: when no
        candidate waited for a bus slot (`bus_waits`), nothing a pick reads changes
        until a node becomes ready, a write lands or a register frees (or the run
        becomes `_stuck`), so the cycles before are empty too; they are skipped up to
        the next cycle that takes a snapshot or checks `_beyond`, so every decision,
        snapshot and check is that of the run going one cycle at a time."""
        if self.bus_waits:
            return t + 1
        soon = [u for u in (self.in_flight and self.in_flight[0][0],
                            self.landings and self.landings[0],
                            self.releases and self.releases[0], self.last_landing + 1)
                if u and u > t]
        if self.snapshots is not None:
            soon.append(t + SNAPSHOT_EVERY - t % SNAPSHOT_EVERY)
        if self.cap is not None:
            soon.append(t + CUT_EVERY - t % CUT_EVERY)
        return min(soon, default=t + 1)

    def _snapshot(self, t: int, last_type1: int, end: int) -> tuple:
        """The run's state at the start of cycle t (before `_advance_to`), for `resume`."""
        return (t, self.least_budget, (t, last_type1, end), self.occupied, self.last_landing,
                *(dict(d) for d in (self.cycle, self.readers_left, self.operands_left,
                                    self.ready_at, self.remaining, self.landing)),
                *(list(h) for h in (self.ready["add"], self.ready["mul"],
                                    self.ready["output"], self.unread, self.in_flight,
                                    self.landings, self.releases)),
                [list(row) for row in self.left])

    def resume(self, source: _ListScheduler) -> None:
        """Start from the last snapshot of `source`, a run with the same heights and tie at
        a budget at least this one's, whose least budget fits this one's: up to there
        `source` made every decision as this run would (`_fits`).  Its snapshots up to
        there are this run's too."""
        kept = source.snapshots or []
        i = max(j for j, snap in enumerate(kept) if snap[1] <= self.value_budget)
        (_, self.least_budget, self.clock, self.occupied, self.last_landing, cycle, readers_left,
         operands_left, ready_at, remaining, landing, *heaps, left) = kept[i]
        self.left = [list(row) for row in left]
        self.cycle, self.readers_left, self.operands_left = (
            dict(cycle), dict(readers_left), dict(operands_left))
        self.ready_at, self.remaining, self.landing = (
            dict(ready_at), dict(remaining), dict(landing))
        adds, muls, outputs, unread, in_flight, landings, releases = (list(h) for h in heaps)
        self.ready = {"add": adds, "mul": muls, "output": outputs}
        self.unread, self.in_flight, self.landings, self.releases = (
            unread, in_flight, landings, releases)
        self.snapshots = kept[:i + 1]

    def pick(self, t: int) -> list[int]:
        """The word for cycle t: free registers when the budget binds, else serve the
        most urgent op when it is urgent, else keep both units busy, else read an input
        rather than run a lone op, else run a balanced lone op rather than only write.
        (The "pressure" strategy reads inputs only when no add or multiply can issue.)"""
        self.binds = True if self.always_binding else None
        self.bus_waits = False
        type1: list[int] = []
        for unit in TYPE1_OPS:  # the type-1 word
            best = self._best_ready(unit, type1, t)
            if best is not None:
                type1.append(best)
        type2 = self._type2_word(t)
        if not type1 or not type2:
            return type1 or type2
        if self._binding():
            net1, net2 = self._net(type1), self._net(type2)
            if net1 != net2:
                return type1 if net1 < net2 else type2
        if self.lazy_reads:
            return type1
        slack1, slack2 = self._slack(type1, t), self._slack(type2, t)
        if min(slack1, slack2) <= 0 and slack1 != slack2:
            return type1 if slack1 < slack2 else type2
        if len(type1) == len(TYPE1_OPS):
            return type1
        if self.kind[type2[-1]] == "input":  # an unread input goes last (`_type2_word`)
            return type2
        return type1 if self._balanced(type1) else type2

    def _can_issue(self, n: int, word: list[int], t: int) -> bool:
        """Could n, a ready op or an unread input (its operands are readable at t), issue
        at t beside `word`: a bus slot, registers?"""
        if not self._bus_free(n, word, t):
            self.bus_waits = True
            return False
        registers = self.occupied + self._net([*word, n])
        if registers > self.value_budget:  # `_fits`, written out
            return False
        if registers > self.least_budget:
            self.least_budget = registers
        return True

    def _bus_free(self, n: int, word: list[int], t: int) -> bool:
        """Is there an RF write slot left where n's write lands, beside `word`'s?"""
        if not self.writes[n]:
            return True
        lands = t + self.offset[n]
        writes = self.landing.get(lands, 0)
        for m in word:
            writes += self.writes[m] and t + self.offset[m] == lands
        return writes < self.rf_writes

    # ---------------------------------------------------------------- candidate words

    def _type2_word(self, t: int) -> list[int]:
        word = []
        output, unread = self._top(self.ready["output"], "output"), self._top(self.unread, "input")
        if output is not None:
            word.append(output)
        if unread is not None and self._can_issue(unread, word, t):
            word.append(unread)
        return word

    def _best_ready(self, kind: str, word: list[int], t: int) -> int | None:
        """The most urgent ready op of `kind` that can issue beside `word` (a type-1 word
        holding at most the add); when the budget binds, `_freeing_most`."""
        heap = self.ready[kind]
        if self.order:
            top = self._top(heap, kind)
        else:  # `_top`, written out
            cycle = self.cycle
            while heap and heap[0][1] in cycle:
                heapq.heappop(heap)
            top = heap[0][1] if heap else None
        if top is None:
            return None
        if not (self._binding() if self.binds is None else self.binds):
            # `_can_issue(top, word, t)`, written out: the common case
            offset, left, operands = self.offset, self.readers_left, self.operands
            lands = t + offset[top]
            writes = self.landing.get(lands, 0)
            registers = self.occupied + 1
            mine = operands[top]
            if word:  # the add beside this multiply
                m = word[0]
                writes += t + offset[m] == lands
                registers += 1
                for a in operands[m]:
                    registers -= left[a] == (2 if a in mine else 1)
                for a in mine:
                    registers -= left[a] == 1 and a not in operands[m]
            else:
                for a in mine:
                    registers -= left[a] == 1
            if writes >= self.rf_writes:
                self.bus_waits = True
                return None
            if registers > self.value_budget:
                return None
            if registers > self.least_budget:
                self.least_budget = registers
            return top
        return self._freeing_most(heap, word, t)

    def _freeing_most(self, heap: list, word: list[int], t: int) -> int | None:
        """`_best_ready` when the budget binds: of the ready ops in `heap` whose registers
        fit beside `word`, the one freeing the most, then the most urgent, if its write
        finds a bus slot.  Every candidate's registers are asked about (`_fits`): only
        the largest count that fits can raise `least_budget`."""
        cycle = self.cycle
        if len(heap) > 2 * (len(self.kind) - len(cycle)):
            heap[:] = [entry for entry in heap if entry[1] not in cycle]
            if not self.order:  # a window's list stays sorted
                heapq.heapify(heap)
        claimed = self.occupied + self._net(word)
        room = self.value_budget - claimed  # the largest net that fits
        beside = self.operands[word[0]] if word else ()
        left, operands, window = self.readers_left, self.operands, bool(self.order)
        best, best_net, best_entry, most = None, 0, None, None
        for entry in heap:
            n = entry[1]
            if n in cycle or window and not self._inside(n):
                continue
            net = 1  # one register claimed, minus the operands it reads last
            for a in operands[n]:
                if left[a] == (2 if a in beside else 1):
                    net -= 1
            if net > room:
                continue
            if most is None or net > most:
                most = net
            if best is None or net < best_net or net == best_net and entry < best_entry:
                best, best_net, best_entry = n, net, entry
        if best is None or most is None:  # both set by the first fitting candidate
            return None
        self._fits(claimed + most)
        if self._bus_free(best, word, t):
            return best
        self.bus_waits = True
        return None

    def _top(self, heap: list, kind: str) -> int | None:
        """The heap's first unissued node (the first inside the window, if there is one:
        for "window" the heaps are sorted lists, read from the front; `kind`: of the heap's
        nodes, whose positions `spots` keeps)."""
        cycle = self.cycle
        if not self.order:
            while heap and heap[0][1] in cycle:
                heapq.heappop(heap)
            return heap[0][1] if heap else None
        if self.limit is None:
            self.limit = self._window_limit()
        head, limit, position = self.head, self.limit, self.position
        spots = self.spots[kind]
        if not spots:
            return None
        if spots[0] > limit:  # only the head may issue
            i = bisect.bisect_left(spots, head)
            return self.order[head] if i < len(spots) and spots[i] == head else None
        for _, n in heap:  # `_inside`, written out (no issued node is left: `_issue`)
            p = position[n]
            if p <= limit or p == head:
                return n
        return None

    def _inside(self, n: int) -> bool:
        """May n issue now?  Always, except for "window": the nodes of the reference order
        before `head` have issued, and E, the issued nodes after it.  Running the rest in
        that order, one node at a time, never has more values live than the profile's
        after the same node plus |E| (E's values at the most), and from the furthest
        node of E on no more than the profile's.  So n may issue when it is the head, or
        when the profile's maximum over [head, furthest position of E and n) plus |E| + 1
        fits the budget: then the head can always issue next, and the run never gets
        stuck while the budget covers the reference order's pressure."""
        if not self.order:
            return True
        p = self.position[n]
        if self.limit is None:
            self.limit = self._window_limit()
        return p == self.head or p <= self.limit

    def _window_limit(self) -> int:
        """The last position `_inside` admits beside the head, until the next issue.  Up to
        the furthest position of E the profile's maximum is that over [head, furthest]
        whatever n is; beyond it, the maximum only grows with n's position, so the
        positions that fit are those before the first profile entry that does not, and
        before the reach of `WINDOW_REACH`."""
        head, furthest, profile_max = self.head, self.furthest, self.profile_max
        reach = head + WINDOW_REACH * (self.value_budget - self.reference + 1)
        room = self.value_budget - (len(self.cycle) - head) - 1  # the peak that fits
        if profile_max(head, furthest + 1) > room:
            return -1
        start = max(head, furthest + 1)
        fits, beyond = start - 1, min(reach, len(self.order)) - 1
        if beyond <= fits:
            return beyond
        while fits < beyond:  # the last position whose range max from `start` fits
            mid = (fits + beyond + 1) // 2
            if profile_max(start, mid + 1) <= room:
                fits = mid
            else:
                beyond = mid - 1
        return fits

    # ---------------------------------------------------------------- measures

    def _free(self) -> int:
        return self.value_budget - self.occupied

    def _fits(self, registers: int) -> bool:
        """Do `registers` values fit the value budget?  Every decision that depends on the
        budget asks this, so a yes raises `least_budget`: the run is the same at every
        budget from `least_budget` up to its own."""
        if registers > self.value_budget:
            return False
        if registers > self.least_budget:
            self.least_budget = registers
        return True

    def _binding(self) -> bool:
        """Does the budget bind: fewer registers free than one type-1 word can claim
        (always, for the "pressure" strategy)?  Asked once per cycle: nothing a pick
        looks at changes the registers claimed."""
        if self.binds is None:
            self.binds = not self._fits(self.occupied + len(self.landings) + PRESSURE_MARGIN)
        return self.binds

    def _net(self, word: list[int]) -> int:
        """Registers claimed minus registers freed if `word` (a word: at most two nodes)
        issued now; an operand frees its register when every reader it has left is in
        the word."""
        left, operands, writes = self.readers_left, self.operands, self.writes
        if not word:
            return 0
        if len(word) == 1:
            n = word[0]
            net = int(writes[n])
            for a in operands[n]:
                net -= left[a] == 1
            return net
        m, n = word
        net = writes[m] + writes[n]
        first, second = operands[m], operands[n]
        for a in first:
            net -= left[a] == (2 if a in second else 1)
        for a in second:
            net -= left[a] == 1 and a not in first
        return net

    def _slack(self, word: list[int], t: int) -> int:
        height = self.height
        tallest = height[word[0]]
        for n in word:
            if height[n] > tallest:
                tallest = height[n]
        return self.aim - t - tallest

    def _balanced(self, word: list[int]) -> bool:
        """Does `word` shrink the larger of the remaining add and multiply counts?"""
        adds, muls = self.remaining["add"], self.remaining["mul"]
        most = max(adds, muls)
        for n in word:
            kind = self.kind[n]
            adds -= kind == "add"
            muls -= kind == "mul"
        return max(adds, muls) < most

    def _beyond(self, t: int, end: int, cap: int) -> bool:
        """Is every end of this run, from the start of cycle t on, longer than `cap`?
        The nodes still to issue whose height (`bounds.heights`)
        exceeds b issue in [t, L - b) of a body of length L, one word a cycle: so L >= t +
        b + their words (max(adds, multiplies) + IB reads; with b = 0 and the OB writes,
        max(IB reads, OB writes)), the head-tail bound of docs/scheduling.md on what is
        left; L >= r + height for a node in flight, ready at r; and L >= `end`, the length
        so far.  The heights are tried tallest first,
        from the tallest left (`first_level`), until no lower one can exceed `cap`: their
        words are at most those of all that is left."""
        remaining = self.remaining
        adds_left, muls_left, reads_left = (remaining["add"], remaining["mul"],
                                            remaining["input"])
        if (end > cap or t + max(adds_left, muls_left) + max(reads_left, remaining["output"])
                > cap):
            return True
        tail = self.tail
        for ready, n in self.in_flight:  # n issues at `ready` at the soonest
            if ready + tail[n] > cap:
                return True
        adds, muls, reads = self.left
        tall, first = self.tall, self.first_level
        while first < len(tall) and not (adds[first] or muls[first] or reads[first]):
            first += 1
        self.first_level = first
        most = t - 1 + max(adds_left, muls_left) + reads_left  # less the height
        a = m = i = 0
        for level in range(first, len(tall)):
            h = tall[level]
            if h + most <= cap:
                return False
            a += adds[level]
            m += muls[level]
            i += reads[level]
            if t + h - 1 + max(a, m) + i > cap:
                return True
        return False

    def _stuck(self, t: int) -> bool:
        """Nothing fits now and nothing in flight can change that."""
        return not self.in_flight and not self.releases and self.last_landing < t

    # ---------------------------------------------------------------- state changes

    def _advance_to(self, t: int) -> None:
        in_flight, landings, releases = self.in_flight, self.landings, self.releases
        if in_flight and in_flight[0][0] <= t:
            if self.order:
                while in_flight and in_flight[0][0] <= t:
                    self._make_ready(heapq.heappop(in_flight)[1])
            else:  # `_make_ready`, written out
                kind, ready, rank, ready_at = self.kind, self.ready, self.rank, self.ready_at
                while in_flight and in_flight[0][0] <= t:
                    n = heapq.heappop(in_flight)[1]
                    k = kind[n]
                    heapq.heappush(ready[k], (((ready_at[n], n) if k == "output" else rank[n]),
                                              n))
        while landings and landings[0] <= t:
            heapq.heappop(landings)
            self.occupied += 1
        while releases and releases[0] <= t:
            heapq.heappop(releases)
            self.occupied -= 1

    def _make_ready(self, n: int) -> None:
        kind = self.kind[n]
        key = (self.ready_at[n], n) if kind == "output" else self.rank[n]
        if self.order:
            bisect.insort(self.ready[kind], (key, n))
            bisect.insort(self.spots[kind], self.position[n])
        else:
            heapq.heappush(self.ready[kind], (key, n))

    def _issue(self, n: int, t: int) -> None:
        kind, place, operands, writes, offset, readers, latency = self.facts[n]
        self.cycle[n] = t
        self.remaining[kind] -= 1
        if place is not None:
            self.left[place[0]][place[1]] -= 1
        if self.order:
            self.furthest = max(self.furthest, self.position[n])
            while self.head < len(self.order) and self.order[self.head] in self.cycle:
                self.head += 1
            self.limit = None
            waiting = self.unread if kind == "input" else self.ready[kind]  # sorted lists
            key = (self.ready_at[n], n) if kind == "output" else self.rank[n]
            del waiting[bisect.bisect_left(waiting, (key, n))]
            spots = self.spots[kind]
            del spots[bisect.bisect_left(spots, self.position[n])]
        left = self.readers_left
        for a in operands:
            left[a] -= 1
            if not left[a]:
                self.occupied -= 1
        if not writes:
            return
        writes_at = t + offset
        if self.count_from_write:
            heapq.heappush(self.landings, writes_at)
        else:
            self.occupied += 1
        self.landing[writes_at] = self.landing.get(writes_at, 0) + 1
        if writes_at > self.last_landing:
            self.last_landing = writes_at
        if not readers:
            heapq.heappush(self.releases, writes_at + 1)
        available = t + latency
        operands_left, ready_at = self.operands_left, self.ready_at
        for u in readers:
            operands_left[u] -= 1
            if ready_at[u] < available:
                ready_at[u] = available
            if not operands_left[u]:
                heapq.heappush(self.in_flight, (ready_at[u], u))


def tie_breaks(g: nx.DiGraph) -> tuple[dict[int, int], ...]:
    """The ways equally tall ops are ranked, one list-scheduling run each (the shortest
    is kept): by id alone; the op with more readers first; the op more adds and
    multiplies depend on first; the op more nodes of any kind depend on first.  The last
    three start the work that opens the most other work, so the units are fed early and
    the end of the body is left the shortest tail: 303 -> 300 cycles on
    examples/ne_dynamics.apl.  No one order is best on every program (each alone made
    some of the generated arms of bench/gen_bench.py longer), so all are run."""
    index = {n: i for i, n in enumerate(g.nodes)}
    units = sum(1 << index[n] for n in g.nodes if ir.op(g, n) in TYPE1_OPS)
    below: dict[int, int] = {}
    for n in reversed(ir.topological(g)):
        mask = 0
        for u in ir.users(g, n):
            mask |= below[u] | 1 << index[u]
        below[n] = mask
    scheduled = [n for n in below if ir.op(g, n) != "const"]
    return ({}, {n: len(ir.users(g, n)) for n in scheduled},
            {n: (below[n] & units).bit_count() for n in scheduled},
            {n: below[n].bit_count() for n in scheduled})


def reference_order(g: nx.DiGraph) -> list[int]:
    """The source order (`ir.topological`) with each input moved to just before its first
    reader and each output to just after what it writes: the order the last strategy
    follows, and whose register pressure it needs."""
    position = {n: i for i, n in enumerate(ir.topological(g))}

    def place(n: int) -> tuple[int, ...]:
        kind = ir.op(g, n)
        if kind == "input":
            readers = ir.users(g, n)
            return (min(position[u] for u in readers) if readers else len(position), 0, n)
        if kind == "output":
            return (*place(ir.args(g, n)[0]), n)
        return (position[n], 1, n)

    return sorted((n for n in g.nodes if ir.op(g, n) != "const"), key=place)


def reference_profile(g: nx.DiGraph, order: list[int] | None = None) -> list[int]:
    """Values live after each node of `reference_order` (`order`, when known), run one
    node at a time (a value nobody reads counted live to the end); its maximum is the
    reference order's pressure, which the "window" strategy fits."""
    readers_left = {n: len(ir.users(g, n)) for n in g.nodes}
    live = 0
    profile = []
    for n in reference_order(g) if order is None else order:
        for a in set(ir.args(g, n)):
            if ir.op(g, a) != "const":
                readers_left[a] -= 1
                live -= readers_left[a] == 0
        live += ir.op(g, n) != "output"
        profile.append(live)
    return profile


class _RangeMax:
    """Maxima of a fixed list over ranges [lo, hi) in O(1) (a sparse table)."""

    def __init__(self, values: list[int]):
        self.rows = [list(values)]
        width = 1
        while 2 * width <= len(values):
            last = self.rows[-1]
            self.rows.append([max(last[i], last[i + width])
                              for i in range(len(values) - 2 * width + 1)])
            width *= 2

    def __call__(self, lo: int, hi: int) -> int:
        if hi <= lo:
            return 0
        k = (hi - lo).bit_length() - 1
        return max(self.rows[k][lo], self.rows[k][hi - (1 << k)])
