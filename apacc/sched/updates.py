"""Landing state updates in their registers (docs/blocks.md, "Scheduling blocks", step 3).

In a block's scheduling graph a state read is a pinned constant (its register holds the
value from block entry) and an update `x := v` is a value v the block computes.  After the
block is scheduled, each update gets the node whose result lands in x's register.  A
write at the end of cycle t is invisible to reads issued in t or earlier (docs/isa.md,
"Timing"), so it may land at the end of the last cycle that reads the old x, not before:

- **direct**: v itself, an add, multiply or IB read where the scheduler put it, when its
  write lands no earlier than the last read of the old x and no other state claimed v;
- **moved**: otherwise, an add or multiply that nothing else in the block reads is issued
  again later, in a free slot of its unit, late enough (the usual case: x := x + dx
  computed early while the old x is read late);
- **copy**: otherwise, a new add `v + 0`.

A moved op or a copy goes in a cycle whose unit is free and that holds no IB/OB transfer,
no earlier than its operands are readable, landing after the last read of the old x and
by the block's last cycle, with room on the input bus where it lands.  Where no such slot
exists the block grows by words (the branch moves to the new last word).  A moved op or a
copy reads its operands when it issues -- for `x := y`, the old y -- so it counts as a
read of those states; placing and checking repeat until nothing moves (each placement
only moves later, so swaps `x := y; y := x` settle within the write offset).
"""

from __future__ import annotations

from collections import Counter, defaultdict
from dataclasses import dataclass, field

import networkx as nx

from apacc.ir import graph as ir
from apacc.machine import TYPE1_OPS, Machine, word_conflict
from apacc.sched.bounds import VALUE_OPS


@dataclass
class Placed:
    """The result: `length` of the block, `cycle` of every node (copies added, moved ops
    at their new cycles), per state the node whose write lands in its register, and the
    states whose op was moved."""

    length: int
    cycle: dict[int, int]
    writer: dict[str, int]
    moved: tuple[str, ...] = ()


def land_updates(g: nx.DiGraph, cycle: dict[int, int], length: int,
                 updates: dict[str, int], proxies: dict[str, int], zero: int | None,
                 machine: Machine) -> Placed:
    """Choose how each of `updates` (state -> value node of g) lands, in the schedule
    `cycle` of `length`; `proxies` maps a state to its read node (a pinned const), `zero`
    is a const node holding 0.0 (needed when a copy is).  Copy nodes are added to g."""
    how: dict[str, str] = {}
    claimed: set[int] = set()
    for x in sorted(updates):
        v = updates[x]
        how[x] = "direct" if ir.op(g, v) in VALUE_OPS and v not in claimed else "copy"
        claimed.add(v)
    while True:
        placed = _Placement(g, cycle, length, updates, proxies, machine)
        placed.place(sorted(x for x in how if how[x] != "direct"), how)
        late = [x for x in sorted(how) if how[x] == "direct"
                and placed.write(updates[x]) < placed.last_read(x)]
        if not late:
            break
        for x in late:
            v = updates[x]
            how[x] = "move" if ir.op(g, v) in TYPE1_OPS and not g.out_degree(v) else "copy"
    writer = {}
    for x in sorted(updates):
        if how[x] == "copy":
            if zero is None:
                raise ValueError("a state copy needs a zero constant")
            c = ir.add_node(g, "add", (updates[x], zero), span=g.nodes[updates[x]]["span"])
            placed.cycle[c] = placed.at[x]
            writer[x] = c
        else:
            if how[x] == "move":
                placed.cycle[updates[x]] = placed.at[x]
            writer[x] = updates[x]
    return Placed(placed.length, placed.cycle, writer,
                  tuple(x for x in sorted(how) if how[x] == "move"))


@dataclass
class _Placement:
    """One round of placing the moved ops and copies."""

    g: nx.DiGraph
    original: dict[int, int]
    length: int
    updates: dict[str, int]
    proxies: dict[str, int]
    machine: Machine
    at: dict[str, int] = field(default_factory=dict)  # state -> cycle of its moved op / copy
    cycle: dict[int, int] = field(init=False)

    def __post_init__(self):
        self.cycle = dict(self.original)
        self.kind: dict[str, str] = {}
        self.slots = _Slots(self.g, self.cycle, self.machine)

    def write(self, n: int) -> int:
        return self.cycle[n] + self.machine.write_offset(ir.op(self.g, n))

    def reads_of(self, x: str, skip: str | None = None) -> list[int]:
        """Cycles in which the old value of state x is read (by placed copies too), but
        not by the moved op that lands state `skip` (it may read what it overwrites)."""
        proxy = self.proxies.get(x)
        if proxy is None:
            return []
        moved = {self.updates[y] for y, k in self.kind.items() if k == "move"}
        reads = [self.cycle[u] for u in ir.users(self.g, proxy)
                 if u in self.cycle and not (skip is not None and u == self.updates[skip]
                                             and u in moved)]
        reads += [self.at[y] for y, k in self.kind.items()
                  if k == "copy" and y in self.at and self.updates[y] == proxy]
        return reads

    def last_read(self, x: str, skip: str | None = None) -> int:
        return max(self.reads_of(x, skip), default=-1)

    def place(self, states: list[str], how: dict[str, str]) -> None:
        for x in states:
            self.kind[x] = how[x]
            if how[x] == "move":
                v = self.updates[x]
                self.slots.release(ir.op(self.g, v), self.cycle[v])  # its scheduled slot
        changed = True
        while changed:
            changed = False
            for x in states:
                earliest = self._earliest(x)
                if x in self.at and self.at[x] >= earliest:
                    continue
                unit = self._unit(x)
                if x in self.at:
                    self.slots.release(unit, self.at[x])
                t = earliest
                while True:
                    offset = self.machine.write_offset(unit)
                    self.length = max(self.length, t + offset + 1)  # grow only past the end
                    if self.slots.fits(unit, t, self.length):
                        break
                    t += 1
                self.slots.take(unit, t)
                self.at[x] = t
                if self.kind[x] == "move":
                    self.cycle[self.updates[x]] = t
                changed = True

    def _unit(self, x: str) -> str:
        return ir.op(self.g, self.updates[x]) if self.kind[x] == "move" else "add"

    def _earliest(self, x: str) -> int:
        v = self.updates[x]
        if self.kind[x] == "move":
            operands = [a for a in ir.args(self.g, v) if ir.op(self.g, a) != "const"]
        else:
            operands = [] if ir.op(self.g, v) == "const" else [v]
        ready = max((self.cycle[a] + self.machine.latency(ir.op(self.g, a))
                     for a in operands), default=0)
        lands = self.last_read(x, skip=x) - self.machine.write_offset(self._unit(x))
        return max(ready, lands, 0)


class _Slots:
    """Which cycles can take one more add or multiply: the word format allows it
    (`apacc.machine.word_conflict`: its unit free, no IB/OB transfer), room on the input
    bus where it lands."""

    def __init__(self, g: nx.DiGraph, cycle: dict[int, int], machine: Machine):
        self.machine = machine
        self.busy = {unit: Counter(t for n, t in cycle.items() if ir.op(g, n) == unit)
                     for unit in TYPE1_OPS}
        self.units: dict[int, list[str]] = defaultdict(list)  # the other ops' units
        for n, t in cycle.items():
            if ir.op(g, n) in ("input", "output"):
                self.units[t].append(machine.write_res[ir.op(g, n)].unit)
        self.landing = Counter(t + machine.write_offset(ir.op(g, n))
                               for n, t in cycle.items() if ir.op(g, n) in VALUE_OPS)

    def fits(self, unit: str, t: int, length: int) -> bool:
        lands = t + self.machine.write_offset(unit)
        word = [*self.units[t], *(self.machine.write_res[u].unit for u in TYPE1_OPS
                                   for _ in range(self.busy[u][t]))]
        return (lands <= length - 1
                and word_conflict([*word, self.machine.write_res[unit].unit]) is None
                and self.landing[lands] < self.machine.rf_writes_per_cycle)

    def take(self, unit: str, t: int) -> None:
        self.busy[unit][t] += 1
        self.landing[t + self.machine.write_offset(unit)] += 1

    def release(self, unit: str, t: int) -> None:
        self.busy[unit][t] -= 1
        self.landing[t + self.machine.write_offset(unit)] -= 1
