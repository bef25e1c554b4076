"""Scheduling a program: every block by a loop-body scheduler (`list_sched.list_schedule`
or `cpsat.cpsat_schedule`), state and constants in registers fixed for the whole program
(docs/blocks.md, "Scheduling blocks"; docs/scheduling.md).  A plain program is one
set-point block without state, so this is the only way from IR to a schedule.

1. **Pinned registers** (`Pool`): r0.. hold the constants of every block, one register per
   distinct float32 word (the constant 0 included when a state update may need a copy),
   then one register per state.  The prologue loads each constant and each state's initial
   value from the init stream; a hold (written by the set-point block before the tick block
   reads it) is not loaded.
2. **A scheduling graph per block** (`scheduling_graph`): the block's graph with its on-chip
   cuts spliced (apacc/ir/onchip.py), one const node per distinct float32 word (the
   others' readers read it: they read the same register), each state read turned into an
   opaque const node named "state:x" (a register readable in every cycle, as constants
   are), each state update removed and recorded.  The block is scheduled by `list_schedule` or
   `cpsat_schedule` with the registers the pool leaves, so the budget is global:
   pinned registers + the largest block's temporaries.
3. **Updates** land in their state registers (apacc/sched/updates.py): the producing op
   written there directly when that is safe, else issued again later when nothing else
   reads it, else a copy `v + 0`.
4. **Registers** (`allocate`): pinned nodes take their pool register, the update writers
   their state's; every other value is coloured by the left-edge algorithm from the first
   register after the pool (the interval rule of apacc/sched/regalloc.py).  Every write
   lands inside its block, so no temporary lives across a block boundary.
5. `apacc.sched.verify.check_schedule` checks the result independently; `schedule` fails
   with `ScheduleError` before that when the words do not fit the program memory.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import TextIO

import networkx as nx

from apacc import arith
from apacc.errors import ApaccError, ScheduleError
from apacc.ir import graph as ir
from apacc.ir import onchip
from apacc.ir.blocks import Block, BlockProgram, StateVar, is_state, state_name, state_of
from apacc.machine import APAC, Machine
from apacc.sched.list_sched import list_schedule
from apacc.sched.regalloc import colour_intervals, live_intervals
from apacc.sched.schedule import SCHEDULERS, Schedule
from apacc.sched.updates import land_updates
from apacc.sched.verify import check_schedule


@dataclass(frozen=True)
class Pinned:
    """One pinned register: a constant word or a state.  `load` is the init-stream word the
    prologue reads into it, None for a hold."""

    register: int
    what: str  # "constant" | "state"
    name: str  # the constant's source name ("" for a literal); the state's name
    load: int | None
    value: float | None = None  # the constant's value as written (first node of its word)


@dataclass(frozen=True)
class Pool:
    """The pinned registers, r0 .. r(len - 1): constants by word, then states."""

    entries: tuple[Pinned, ...]

    @property
    def size(self) -> int:
        return len(self.entries)

    @property
    def pinned_constants(self) -> int:
        """Registers that hold a constant word (the rest hold states)."""
        return sum(p.what == "constant" for p in self.entries)

    def constant(self, word: int) -> int:
        return self._constants()[word]

    def state(self, name: str) -> int:
        return self._states()[name]

    def _constants(self) -> dict[int, int]:
        return {p.load: p.register for p in self.entries
                if p.what == "constant" and p.load is not None}

    def _states(self) -> dict[str, int]:
        return {p.name: p.register for p in self.entries if p.what == "state"}

    @property
    def loads(self) -> tuple[Pinned, ...]:
        """The prologue, in order: every entry with a word to load."""
        return tuple(p for p in self.entries if p.load is not None)


@dataclass(frozen=True)
class BlockSchedule:
    """One scheduled block.

    graph    -- its scheduling graph: state reads as opaque consts "state:x", no state
                outputs, copy adds included
    schedule -- cycles and registers of every node of `graph` (`Schedule` of
                apacc/sched/schedule.py; `length` is the block's words)
    repeat   -- runs per set point
    updates  -- state -> the node of `graph` holding its new value (the update's value)
    writers  -- state -> the node whose write lands in its register (the value, or a copy)
    moved    -- states whose producing op was issued again later (apacc/sched/updates.py)
    """

    name: str
    graph: nx.DiGraph
    schedule: Schedule
    repeat: int
    updates: dict[str, int] = field(default_factory=dict)
    writers: dict[str, int] = field(default_factory=dict)
    moved: tuple[str, ...] = ()

    @property
    def copies(self) -> int:
        return sum(1 for x in self.writers if self.writers[x] != self.updates[x])


@dataclass(frozen=True)
class ProgramSchedule:
    """A scheduled block program: the pool, the blocks, the states and the budget."""

    states: tuple[StateVar, ...]
    pool: Pool
    blocks: tuple[BlockSchedule, ...]
    budget: int
    streamed: tuple[tuple[str, int], ...] = ()  # (IB name, word) of each streamed constant

    @property
    def temporaries(self) -> int:
        """The most registers one block uses beyond the pool."""
        return max((len({r for n, r in b.schedule.register.items()
                         if r >= self.pool.size}) for b in self.blocks), default=0)

    @property
    def registers_used(self) -> int:
        return self.pool.size + self.temporaries

    @property
    def runtime(self) -> bool:
        """Has the program runtime structure: a state or a tick block?"""
        return bool(self.states) or len(self.blocks) > 1

    @property
    def words(self) -> int:
        """Program words: the prologue, every block, the jump back after a tick block."""
        return (len(self.pool.loads) + sum(b.schedule.length for b in self.blocks)
                + (len(self.blocks) > 1))


def schedule(program: BlockProgram, machine: Machine = APAC, scheduler: str = "list",
             registers: int | None = None, time_limit: float = 60.0,
             log: TextIO | None = None) -> ProgramSchedule:
    """A verified schedule of every block of `program` (passes already run; cuts are
    spliced here), registers assigned; `ScheduleError` when the budget or the PM cannot
    be met.  CP-SAT's `time_limit` is shared by the blocks in proportion to their
    scheduling graphs' sizes, so the whole program keeps to it."""
    if scheduler not in SCHEDULERS:
        raise ApaccError(f"unknown scheduler {scheduler!r} (known: {', '.join(SCHEDULERS)})")
    deadline = time.monotonic() + time_limit
    budget = machine.registers if registers is None else registers
    graphs = [scheduling_graph(b, program.states) for b in program.blocks]
    choosing = WIDER if scheduler == "cpsat" and _streamable(program, graphs) else scheduler
    try:
        result = _schedule_graphs(program, graphs, machine, choosing, budget, time_limit, log)
    except ScheduleError as e:
        result, failure = None, e
    if _crowded(program, graphs, result, budget):
        result = _streaming(program, graphs[0][0], result, machine, choosing, budget,
                            deadline, log)
    if result is None:
        raise failure
    if choosing == WIDER:
        result = _searched(program, result, machine, budget, deadline, log)
    if result.words > machine.pm_words:
        raise ScheduleError(pm_overflow(result, machine))
    check_schedule(result, machine)
    return result


WIDER = "wider"
"""The scheduler `schedule` chooses with under "cpsat" whether and which constants a
program that may stream them streams (`_streaming`): `cpsat_schedule` without its
search (`searched=False`: the list schedule's wider start), which then runs once, on the
graph chosen, with what is left of the time limit (`_searched`)."""


def _searched(program: BlockProgram, chosen: ProgramSchedule, machine: Machine,
              budget: int, deadline: float, log: TextIO | None) -> ProgramSchedule:
    """CP-SAT's schedule of the graph `chosen` (a plain program's) was scheduled from,
    hinted with `chosen`'s schedule (nothing lands in a plain program, so it is the
    start), within `deadline`; or `chosen` itself when it is on its bound already or the
    search gives nothing better (the PM words over the PM's size, then the length, then
    the registers)."""
    (block,) = chosen.blocks
    if block.schedule.length <= block.schedule.bounds.value:
        return chosen
    searched = _schedule_graphs(program, [(block.graph, {})], machine, "cpsat", budget,
                                max(deadline - time.monotonic(), 0.0), log, chosen.streamed,
                                [block.schedule])
    return searched if _preference(searched, machine) <= _preference(chosen, machine) else chosen


def _preference(r: ProgramSchedule, machine: Machine) -> tuple:
    """How a plain program's schedules are ranked, the least first: the fewest PM words
    over the PM's size, then the shortest, then the fewest registers, then the fewest
    constants streamed."""
    return (max(r.words - machine.pm_words, 0), r.blocks[0].schedule.length,
            r.registers_used, len(r.streamed))


def _schedule_graphs(program: BlockProgram, graphs: list[tuple[nx.DiGraph, dict[str, int]]],
                     machine: Machine, scheduler: str, budget: int, time_limit: float,
                     log: TextIO | None, streamed: tuple[tuple[str, int], ...] = (),
                     hints: list[Schedule] | None = None) -> ProgramSchedule:
    """Every block scheduled with the pool of `graphs` (PM not checked yet); `hints`, one
    valid schedule per block for CP-SAT to start from (`cpsat_schedule`'s `hint`)."""
    pool = make_pool(graphs, program)
    if pool.size > budget:
        raise ScheduleError(f"register budget {budget} cannot be met: the program pins "
                            f"{pool.size} registers (constants and states)")
    sizes = [len(g) for g, _ in graphs]
    starts = hints if hints is not None else [None] * len(graphs)
    blocks = tuple(_schedule_block(b, g, updates, pool, machine, scheduler, budget,
                                   time_limit * size / sum(sizes), log, hint)
                   for b, (g, updates), size, hint
                   in zip(program.blocks, graphs, sizes, starts, strict=True))
    return ProgramSchedule(program.states, pool, blocks, budget, streamed)


STREAM_STEPS = (8, 16, 32, 64)
"""How many constants a crowded program streams through IB, tried in turn (docs/scheduling.md,
"Streamed constants")."""

CROWDED = 8
"""A schedule is crowded when it leaves fewer than budget / CROWDED registers unused, or
when its pinned constants take more than half the budget."""


def _streamable(program: BlockProgram,
                graphs: list[tuple[nx.DiGraph, dict[str, int]]]) -> bool:
    """May constants be streamed: a plain program (one block, no state) with constants?"""
    return len(program.blocks) == 1 and not program.states and bool(
        ir.constants(graphs[0][0]))


def _crowded(program: BlockProgram, graphs: list[tuple[nx.DiGraph, dict[str, int]]],
             result: ProgramSchedule | None, budget: int) -> bool:
    """Should constants be streamed: a `_streamable` program whose schedule failed, or is
    above its lower bound with registers nearly all taken or with more than half of them
    pinned to constants?  (The second test sees what the first cannot: a justified list
    schedule, `apacc.sched.justify`, holds no more values than the run it came from, and
    often fewer, so a schedule whose runs were short of registers may end with some
    unused: examples/capacity/panda_none_chip.apl ends with 41 of 256 unused, 623 cycles
    against a bound of 592, and streaming 8 of its 147 constants gives 601.)"""
    if not _streamable(program, graphs):
        return False
    if result is None:
        return True
    s = result.blocks[0].schedule
    unused = budget - result.registers_used
    return s.length > s.bounds.value and (unused * CROWDED < budget
                                          or 2 * result.pool.pinned_constants > budget)


def _streaming(program: BlockProgram, g: nx.DiGraph, pinned: ProgramSchedule | None,
               machine: Machine, scheduler: str, budget: int, deadline: float,
               log: TextIO | None) -> ProgramSchedule | None:
    """The best of `pinned` and the schedules that stream the first k constants of
    `stream_order` for each k of STREAM_STEPS in turn: the fewest PM words over the PM's
    size, then the shortest, then the fewest registers (ties: the fewer constants
    streamed).  The steps stop at a schedule on its lower bound, and after a step that
    does no better than the streaming step before it."""
    best = pinned
    order = stream_order(g, None if pinned is None else pinned.blocks[0].schedule.cycle)
    for k in sorted({min(k, len(order)) for k in STREAM_STEPS}):
        h, streamed = stream_constants(g, order[:k])
        try:
            run = _schedule_graphs(program, [(h, {})], machine, scheduler, budget,
                                   max(deadline - time.monotonic(), 0.0), log, streamed)
        except ScheduleError:
            continue
        if best is None or _preference(run, machine) < _preference(best, machine):
            best = run
        elif best.streamed:
            break  # streaming more costs more IB words and gained nothing the last time
        s = best.blocks[0].schedule
        if s.length <= s.bounds.value and best.words <= machine.pm_words:
            break
    return best


def stream_order(g: nx.DiGraph, cycle: Mapping[int, int] | None) -> list[int]:
    """The const nodes of a scheduling graph, the best to stream first: those whose readers
    lie closest together (in `cycle`, a schedule of g, or else in the reference order), so
    that a register read from IB just before the first of them is soon free again; ties:
    fewer readers, then the lower id."""
    if cycle is None:
        from apacc.sched.list_sched import reference_order

        cycle = {n: i for i, n in enumerate(reference_order(g))}

    def span(c: int) -> tuple[int, int, int]:
        at = [cycle[r] for r in ir.users(g, c)]
        return (max(at) - min(at) if at else 0, len(at), c)

    return sorted(ir.constants(g), key=span)


def stream_constants(g: nx.DiGraph, nodes: list[int]
                     ) -> tuple[nx.DiGraph, tuple[tuple[str, int], ...]]:
    """A copy of g in which each const node of `nodes` is an input named "const:VALUE"
    (its float32 value, or its source name) that the host sends with every set point, and
    the (name, word) of each."""
    h = g.copy()
    streamed: list[tuple[str, int]] = []
    for c in nodes:
        d = h.nodes[c]
        word = _word(d["value"])
        name = f"const:{d['name'] or f'{float(arith.values(word)):.9g}'}"
        if any(name == taken for taken, _ in streamed):
            name += f"#{c}"
        d.update(op="input", name=name, value=None, opaque=False)
        streamed.append((name, word))
    ir.check(h)
    return h, tuple(streamed)


def pm_overflow(result: ProgramSchedule, machine: Machine) -> str:
    """The one-line error of a program whose words do not fit the PM: the words needed,
    what used them, the least any schedule of these blocks needs, and a hint."""
    prologue = len(result.pool.loads)
    jump = len(result.blocks) > 1
    least = prologue + jump + sum(b.schedule.bounds.value for b in result.blocks)
    used = ", ".join(f"{b.name} block {b.schedule.length} (lower bound "
                     f"{b.schedule.bounds.value})" for b in result.blocks)
    constants = result.pool.pinned_constants
    if least > machine.pm_words:
        hint = ("no schedule of these blocks fits: compute less on the APAC (e.g. sin/cos "
                "from the host, apacc gen --sincos host) or move work to the host")
    else:
        more = (f"more --registers (the budget is {result.budget} of {machine.registers})"
                if result.budget < machine.registers else
                "fewer values live at once (sin/cos from the host), so that the list "
                "scheduler need not wait for registers")
        hint = (f"a schedule at the lower bound would fit ({least} words): try "
                f"--scheduler cpsat, or {more}")
    return (f"the program needs {result.words} words ({prologue} prologue loads for "
            f"{constants} constants and the states, {used}"
            f"{', the jump back' if jump else ''}); the PM holds {machine.pm_words}; at "
            f"least {least} words whatever the schedule; hint: {hint}")


def scheduling_graph(block: Block, states: tuple[StateVar, ...]
                     ) -> tuple[nx.DiGraph, dict[str, int]]:
    """(the block's scheduling graph, state -> the node its update reads) -- see step 2 of
    the module docstring.  An update that writes the state's own old value is dropped."""
    init = {s.name: s.init for s in states}
    g = onchip.splice(block.graph)
    _pool_constants(g)
    updates: dict[str, int] = {}
    for n in ir.outputs(g):
        name = g.nodes[n]["name"]
        if is_state(name):
            (v,) = ir.args(g, n)
            updates[state_of(name)] = v
            g.remove_node(n)
    for x, v in list(updates.items()):
        if g.nodes[v]["name"] == state_name(x) and g.nodes[v]["op"] == "input":
            del updates[x]  # x := x
    for n in ir.inputs(g):
        name = g.nodes[n]["name"]
        if not is_state(name):
            continue
        if not g.out_degree(n) and n not in updates.values():
            g.remove_node(n)
            continue
        value = init[state_of(name)]
        g.nodes[n].update(op="const", value=0.0 if value is None else float(value),
                          opaque=True)
    ir.check(g)
    return g, updates


def _pool_constants(g: nx.DiGraph) -> None:
    """Readers of a const node whose float32 word an earlier const node has read that one
    instead (both would sit in one register); the later node goes."""
    first: dict[int, int] = {}
    for c in ir.constants(g):
        word = _word(g.nodes[c]["value"])
        if word in first:
            ir.replace_uses(g, c, first[word])
            g.remove_node(c)
        else:
            first[word] = c


def _word(value: float) -> int:
    return int(arith.words(value)[0])


def make_pool(graphs: list[tuple[nx.DiGraph, dict[str, int]]], program: BlockProgram) -> Pool:
    """Constants of every block by word in order of first appearance (the zero a copy
    needs last among them, if any update exists and no block has it), then the states."""
    entries: list[Pinned] = []
    words: set[int] = set()

    def constant(value: float, name: str) -> None:
        word = _word(value)
        if word not in words:
            words.add(word)
            entries.append(Pinned(len(entries), "constant", name, word, value))

    for g, _ in graphs:
        for c in ir.constants(g):
            d = g.nodes[c]
            if not is_state(d["name"]):
                constant(d["value"], d["name"] or "")
    if any(updates for _, updates in graphs):
        constant(0.0, "")
    for s in program.states:
        load = None if s.init is None else _word(s.init)
        entries.append(Pinned(len(entries), "state", s.name, load))
    return Pool(tuple(entries))


def _schedule_block(block: Block, g: nx.DiGraph, updates: dict[str, int], pool: Pool,
                    machine: Machine, scheduler: str, budget: int, time_limit: float,
                    log: TextIO | None, hint: Schedule | None = None) -> BlockSchedule:
    consts = ir.constants(g)
    share = budget - pool.size + len(consts)  # the scheduler's budget: its consts + values
    try:
        if scheduler in ("cpsat", WIDER):
            from apacc.sched.cpsat import cpsat_schedule  # OR-Tools loads only when asked for

            found = cpsat_schedule(g, machine, share, time_limit=time_limit, hint=hint,
                                   log=log, searched=scheduler == "cpsat")
        else:
            found = list_schedule(g, machine, share)
    except ScheduleError as e:
        raise ScheduleError(f"{block.name} block: {e}") from None
    proxies = {state_of(g.nodes[c]["name"]): c for c in consts if is_state(g.nodes[c]["name"])}
    zero = _zero_node(g) if updates else None
    placed = land_updates(g, dict(found.cycle), found.length, updates, proxies, zero, machine)
    sched = replace(found, length=placed.length, cycle=placed.cycle,
                    constants=tuple(ir.constants(g)))
    register = allocate(g, sched, pool, placed.writer, machine, budget, block.name)
    return BlockSchedule(block.name, g, replace(sched, register=register), block.repeat,
                         dict(updates), placed.writer, placed.moved)


def _zero_node(g: nx.DiGraph) -> int:
    """A const 0.0 node for copies: an existing one, or a new one."""
    for c in ir.constants(g):
        d = g.nodes[c]
        if not is_state(d["name"]) and _word(d["value"]) == _word(0.0):
            return c
    return ir.add_node(g, "const", value=0.0)


def allocate(g: nx.DiGraph, sched: Schedule, pool: Pool, writers: dict[str, int],
             machine: Machine, budget: int, block: str) -> dict[int, int]:
    """Registers of every const and value node of a block (see step 4)."""
    register: dict[int, int] = {}
    for c in ir.constants(g):
        d = g.nodes[c]
        register[c] = (pool.state(state_of(d["name"])) if is_state(d["name"])
                       else pool.constant(_word(d["value"])))
    for x, n in writers.items():
        register[n] = pool.state(x)
    intervals = {n: span for n, span in live_intervals(g, sched, machine).items()
                 if n not in register}
    register.update(colour_intervals(
        intervals, range(pool.size, budget),
        lambda start, live: ScheduleError(
            f"register budget {budget} cannot be met: in cycle {start + 1} of the "
            f"{block} block, {live} values are live beside {pool.size} "
            "pinned registers (constants and states)")))
    return register
