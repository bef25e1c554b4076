"""The architectural state of one APAC and the run's counters (docs/isa.md, docs/simulator.md).

`MachineState` is what the reference engine (`apacc.sim.reference`) steps and what the fast
engine hands over to it: RF, PCS, LC, flags, the two destination delay lines, IB and OB, the
M-cycle count.  Register and FIFO contents are raw 32-bit words (ints); an RF entry that was
never written is None.

A delay line of a unit whose write offset is W (`Machine.au_write_offset`, 4 on the APAC)
holds, at the start of active cycle t, the ops issued in t-1 .. t-W: `line[k]` was issued in
t-1-k, and `line[W-1]` writes its register at the end of t.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

from apacc.machine import Machine


@dataclass(frozen=True)
class InFlight:
    """One AU or MU op in its pipeline: where its result goes and where it came from."""

    unit: str  # "AU" | "MU"
    dest: int
    result: int  # the result word (computed at issue: docs/isa.md, "Faults")
    cycle: int  # M-cycle of issue
    pc: int


@dataclass
class Counters:
    """Cycles by kind (every M-cycle is exactly one kind) and unit issues."""

    type1: int = 0
    type2: int = 0
    stall: int = 0
    refresh: int = 0
    au_issues: int = 0
    mu_issues: int = 0

    @property
    def active(self) -> int:
        return self.type1 + self.type2

    @property
    def total(self) -> int:
        return self.type1 + self.type2 + self.stall + self.refresh


@dataclass(frozen=True)
class Boundary:
    """The end of one set point: its last output word entered OB in M-cycle `cycle` - 1;
    the counters as they stood then."""

    cycle: int
    refresh: int
    stall: int
    au_issues: int
    mu_issues: int


@dataclass
class MachineState:
    machine: Machine
    rf: list = field(default_factory=list)
    pcs: list = field(default_factory=lambda: [0])  # pcs[-1] is the PC
    lc: int = 0
    flags_word: int = 0  # the last AU result written back (0: "zero")
    au_line: list = field(default_factory=list)
    mu_line: list = field(default_factory=list)
    ib: deque = field(default_factory=deque)
    ob: deque = field(default_factory=deque)
    cycle: int = 0  # the next M-cycle to run
    counters: Counters = field(default_factory=Counters)
    ob_writes: int = 0  # words the program has put into OB
    boundaries: list = field(default_factory=list)
    first_issue: int | None = None  # M-cycles of the first and last type-1 words
    last_issue: int | None = None
    halted: bool = False

    @classmethod
    def reset(cls, machine: Machine) -> MachineState:
        """The power-on state (docs/isa.md, "Where the paper is silent": reset state)."""
        return cls(machine=machine, rf=[None] * machine.registers,
                   au_line=[None] * machine.au_write_offset,
                   mu_line=[None] * machine.mu_write_offset)

    @property
    def pc(self) -> int:
        return self.pcs[-1]
