"""Double justification of a loop-body schedule (docs/scheduling.md, "Justification").

Valls, Ballestin and Quintanilla ("Justification and RCPSP: a technique that pays",
European Journal of Operational Research 165, 2005) improve a list schedule by moving
every operation as late as it can go, latest first, and then as early as it can go,
earliest first.  The right pass packs the end of the body against its last word; the left
pass then pulls everything back to the front, and gaps a list scheduler leaves where its
greedy pick ran ahead of the work (a unit idle while its work was still waiting) close.
A round never makes the body longer (the left pass only moves ops earlier), and rounds
repeat while one shortens it.

A node moves only to a cycle where the result is still a valid body (docs/isa.md,
"Timing", "Word formats", "Input bus"):

- a reader issues at least the latency of what it reads after it (`Machine.latency`);
- a word holds at most one op per unit, and an add or multiply never shares a word
  with an IB read or an OB write; the last word is no add or multiply (it branches);
- at most `rf_writes_per_cycle` register writes land in a cycle, each by the end of the
  body's last cycle;
- the most values live at once (`regalloc.most_live`: a value from the cycle its write
  lands until its last reader issues) never exceeds `registers`, by default the number
  the body came with: justification trades no registers for cycles, so a body that fit a
  budget still fits it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Protocol

import numpy as np

from apacc.machine import TYPE1_OPS, TYPE2_OPS, Machine
from apacc.sched.regalloc import value_intervals

SLOT = {kind: i for i, kind in enumerate((*TYPE1_OPS, *TYPE2_OPS))}
"""A word's slots, the type-1 ones (AU, MU) first, then the transfers (IB, OB)."""

TYPE1_SLOTS = len(TYPE1_OPS)
"""Slots below this index hold a type-1 op."""


class BodyTables(Protocol):
    """What justification reads of a graph (`list_sched._Shape` has it): each scheduled
    node's kind, distinct value operands, readers, latency and write offset (the nodes
    that write a register only), and the machine."""

    @property
    def machine(self) -> Machine: ...
    @property
    def kind(self) -> Mapping[int, str]: ...
    @property
    def operands(self) -> Mapping[int, Sequence[int]]: ...
    @property
    def readers(self) -> Mapping[int, Sequence[int]]: ...
    @property
    def latency(self) -> Mapping[int, int]: ...
    @property
    def offset(self) -> Mapping[int, int]: ...


def justify(tables: BodyTables, cycle: Mapping[int, int], length: int,
            registers: int | None = None) -> tuple[dict[int, int], int]:
    """(cycles, length) of `cycle`, a valid body of `length` words, double-justified
    until a round no longer shortens it (the module docstring); never longer, and never
    more than `registers` values live at once (default: as many as `cycle` has)."""
    best = dict(cycle), length
    while True:
        late = _Body(tables, dict(best[0]), best[1], registers)
        registers = late.cap
        late.right()
        body = _Body(tables, *late.shifted(), registers)
        body.left()
        shorter = body.result()
        if shorter[1] >= best[1]:
            return best
        best = shorter


class _Body:
    """The slots and live values of a body under justification, one node lifted out and
    put back at a time."""

    def __init__(self, tables: BodyTables, cycle: dict[int, int], length: int,
                 registers: int | None):
        self.t, self.length = tables, length
        self.cycle = cycle
        self.unit = {n: SLOT[k] for n, k in tables.kind.items()}
        self.rf_writes = tables.machine.rf_writes_per_cycle
        self.slots: list[list[int | None]] = [[None] * len(SLOT) for _ in range(length)]
        self.type1 = [0] * length  # adds and multiplies in each word
        self.type2 = [0] * length  # IB reads and OB writes in each word
        reach = max(tables.offset.values(), default=0) + 1
        self.landing = [0] * (length + reach)  # writes landing at the end of each cycle
        for n, at in cycle.items():
            self._place(n, at)
        steps = np.zeros(length + reach + 1, dtype=np.int64)
        intervals = value_intervals(cycle, tables.offset, tables.readers)
        self.end = {v: end for v, (_, end) in intervals.items()}  # each value's last read
        for start, end in intervals.values():
            steps[start] += 1
            steps[end] -= 1
        self.live = np.cumsum(steps)  # values live in each cycle: [write lands, end)
        self.cap = int(np.max(self.live)) if registers is None else registers

    def _place(self, n: int, at: int, step: int = 1) -> None:
        """Put n in cycle `at` (step 1) or lift it out of its slot (step -1)."""
        unit = self.unit[n]
        self.slots[at][unit] = n if step > 0 else None
        (self.type1 if unit < TYPE1_SLOTS else self.type2)[at] += step
        if n in self.t.offset:
            self.landing[at + self.t.offset[n]] += step
        if step > 0:
            self.cycle[n] = at

    def _fits(self, n: int, at: int) -> bool:
        """May n (lifted out) issue in cycle `at`, as far as words and the bus go?"""
        unit = self.unit[n]
        if self.slots[at][unit] is not None:
            return False
        if unit < TYPE1_SLOTS:
            if self.type2[at] or at >= self.length - 1:
                return False
        elif self.type1[at]:
            return False
        offset = self.t.offset.get(n)
        if offset is None:
            return True
        lands = at + offset
        return lands < self.length and self.landing[lands] < self.rf_writes

    def _shift_live(self, n: int, at: int) -> list[tuple[int, int]]:
        """Move n to cycle `at` in the live counts: its own value's interval starts
        elsewhere (and ends elsewhere if nothing reads it), and an operand's ends where
        its last reader now is.  Return the ranges [lo, hi) whose count rose."""
        live, raised, cycle, offset = self.live, [], self.cycle, self.t.offset
        old = cycle[n]
        cycle[n] = at
        changes = []  # (old cycle, new cycle, +1 for a start, -1 for an end)
        if n in offset:
            changes.append((old + offset[n], at + offset[n], 1))
            if not self.t.readers[n]:
                self.end[n] = at + offset[n] + 1
                changes.append((old + offset[n] + 1, self.end[n], -1))
        for a in self.t.operands[n]:
            last = self.end[a]
            if at > last:
                self.end[a] = at
            elif old == last and at < old:
                self.end[a] = max(cycle[r] for r in self.t.readers[a])
            if self.end[a] != last:
                changes.append((last, self.end[a], -1))
        for was, now, edge in changes:
            lo, hi = min(was, now), max(was, now)
            rise = (now < was) == (edge > 0)  # a start moved earlier, an end later
            live[lo:hi] += 1 if rise else -1
            if rise:
                raised.append((lo, hi))
        return raised

    def _move(self, n: int, cycles: range) -> None:
        """Lift n out and put it in the first cycle of `cycles` it fits, else back."""
        old = self.cycle[n]
        self._place(n, old, -1)
        for at in cycles:
            if not self._fits(n, at):
                continue
            raised = self._shift_live(n, at)
            if all(np.max(self.live[lo:hi]) <= self.cap for lo, hi in raised):
                self._place(n, at)
                return
            self._shift_live(n, old)
        self._place(n, old)

    def right(self) -> None:
        """Every node as late as it fits, the latest first."""
        cycle, latency, readers = self.cycle, self.t.latency, self.t.readers
        for n in sorted(cycle, key=lambda n: (-cycle[n], n)):
            reads = readers[n]
            latest = (min(cycle[r] for r in reads) - latency[n] if reads
                      else self.length - 1)
            self._move(n, range(latest, cycle[n], -1))

    def shifted(self) -> tuple[dict[int, int], int]:
        """(cycles, length) of the body moved up so that its first word is cycle 0 (every
        rule holds under a shift)."""
        first = min(self.cycle.values(), default=0)
        return {n: at - first for n, at in self.cycle.items()}, self.length - first

    def left(self) -> None:
        """Every node as early as it fits, the earliest first."""
        cycle, latency, operands = self.cycle, self.t.latency, self.t.operands
        for n in sorted(cycle, key=lambda n: (cycle[n], n)):
            earliest = max((cycle[a] + latency[a] for a in operands[n]), default=0)
            self._move(n, range(earliest, cycle[n]))

    def result(self) -> tuple[dict[int, int], int]:
        """(cycles, length): the body ends after its last word, after the branch word that
        follows its last add or multiply, and after its last register write lands."""
        end = 1
        offset = self.t.offset
        for n, at in self.cycle.items():
            end = max(end, at + (2 if self.unit[n] < TYPE1_SLOTS else 1), at + offset.get(n, 0) + 1)
        return dict(self.cycle), end
