"""Register allocation for a finished block schedule (docs/scheduling.md, "Register
allocation").

Interval colouring (the left-edge algorithm of Hashimoto and Stevens, 1971): constants and
states are pinned first (apacc/sched/program.py's pool); then every value's
live interval [write, last read) -- from the end of its write cycle to the end of its last
read cycle, since docs/isa.md lets a register be rewritten in the cycle its old value is
last read -- is coloured in order of its start with the lowest free register.  For
interval graphs this uses exactly as many registers as the most values live at once, so
the allocation is optimal for the schedule.  A value nobody reads still takes its
register for the one cycle after its write.
"""

from __future__ import annotations

import heapq
from collections.abc import Mapping, Sequence

import networkx as nx

from apacc.ir import graph as ir
from apacc.machine import APAC, Machine
from apacc.sched.bounds import VALUE_OPS
from apacc.sched.schedule import Schedule


def live_intervals(g: nx.DiGraph, schedule: Schedule, machine: Machine = APAC
                   ) -> dict[int, tuple[int, int]]:
    """Value node -> (start, end): it holds its register from the end of cycle `start`
    to the end of cycle `end`."""
    return cycle_intervals(g, schedule.cycle, machine)


def cycle_intervals(g: nx.DiGraph, cycle: Mapping[int, int], machine: Machine = APAC
                    ) -> dict[int, tuple[int, int]]:
    """`live_intervals` of the issue cycles `cycle` (node -> body cycle)."""
    offset = {n: machine.write_offset(kind) for n in cycle
              if (kind := ir.op(g, n)) in VALUE_OPS}
    return value_intervals(cycle, offset, {n: ir.users(g, n) for n in offset})


def value_intervals(cycle: Mapping[int, int], offset: Mapping[int, int],
                    readers: Mapping[int, Sequence[int]]) -> dict[int, tuple[int, int]]:
    """The live interval (start, end) of every node of `offset` (node -> write offset: the
    nodes that write a register) issued at `cycle`: from its write to its last reader's
    issue (`readers`: node -> the nodes that read it), one cycle when nobody reads it."""
    intervals, when = {}, cycle.__getitem__
    for n, write in offset.items():
        start, reads = cycle[n] + write, readers[n]
        intervals[n] = (start, max(map(when, reads)) if reads else start + 1)
    return intervals


def most_live(intervals: dict[int, tuple[int, int]]) -> int:
    """The most values live at once: the registers `colour_intervals` uses for them."""
    events = sorted([(end, -1) for _, end in intervals.values()]
                    + [(start, 1) for start, _ in intervals.values()])
    live = peak = 0
    for _, change in events:  # at one cycle, ends (-1) free before starts (+1) claim
        live += change
        peak = max(peak, live)
    return peak


def colour_intervals(intervals: dict[int, tuple[int, int]], registers: range,
                     overflow) -> dict[int, int]:
    """Node -> register for live intervals (start, end): the greedy colouring of an
    interval graph in order of start, each value taking the lowest register free at its
    start; optimal, it uses exactly the largest number of values live at once.  When
    `registers` runs out, raises `overflow(start, live)` for the cycle and the count."""
    free = list(registers)
    busy: list[tuple[int, int]] = []  # (end, register) of values holding one
    register = {}
    for n in sorted(intervals, key=lambda n: (intervals[n], n)):
        start, end = intervals[n]
        while busy and busy[0][0] <= start:
            heapq.heappush(free, heapq.heappop(busy)[1])
        if not free:
            raise overflow(start, len(busy) + 1)
        r = heapq.heappop(free)
        register[n] = r
        heapq.heappush(busy, (end, r))
    return register
