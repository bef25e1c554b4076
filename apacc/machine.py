"""Every parameter of the APAC, once (docs/isa.md, "Machine parameters").

This module is apacc's scheduling model in the sense of LLVM's SchedMachineModel:
the whole timing and every size of the machine live here, and every other module
reads them from a `Machine` instance.  The default instance `APAC` holds the values
of the paper (Lee, Mudge, Turney 1981, "Special Purpose Processor Architecture").
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property


@dataclass(frozen=True)
class WriteRes:
    """One operation class: the unit it issues on ("au", "mu", "ib", "ob"), the cycles
    from its issue until a reader may issue, and the cycle after issue at whose end it
    writes its register (None: it writes none)."""

    unit: str
    latency: int
    write_offset: int | None


TYPE1_UNITS = frozenset({"au", "mu"})
TYPE2_UNITS = frozenset({"ib", "ob"})

OP_UNITS = {"add": "au", "mul": "mu", "input": "ib", "output": "ob"}
"""The unit each IR op kind that issues in a word issues on (docs/isa.md, "Word formats")."""

TYPE1_OPS = tuple(kind for kind, unit in OP_UNITS.items() if unit in TYPE1_UNITS)
"""The op kinds of a type-1 word, one per unit: ("add", "mul")."""

TYPE2_OPS = tuple(kind for kind, unit in OP_UNITS.items() if unit in TYPE2_UNITS)
"""The op kinds of a type-2 word, the transfers: ("input", "output")."""


def word_conflict(units) -> str | None:
    """The word-format rule (docs/isa.md, "Word formats"): one word issues at most one op
    per unit, and a type-1 op (AU, MU) never shares a word with an IB/OB transfer (type
    2).  `units` lists the unit of each op in one word; the broken rule, or None."""
    units = list(units)
    for unit in sorted(set(units)):
        if units.count(unit) > 1:
            return f"{units.count(unit)} {unit.upper()} ops in one word"
    if TYPE1_UNITS & set(units) and TYPE2_UNITS & set(units):
        return "a type-1 op and an IB/OB transfer in one word"
    return None


@dataclass(frozen=True)
class Machine:
    """Sizes and timing of one APAC-like machine.

    cycle_ns           -- one M-cycle ("targeted at 500 nS")
    au_stages          -- adder pipeline depth (align, add, normalise)
    mu_stages          -- multiplier pipeline depth (CSA tree, CPA, normalise)
    transfer_cycles    -- RF -> unit operand transfer ("one M-cycle to move data")
    writeback_cycles   -- unit output -> RF over the input bus
    registers          -- RF words (256 x 32)
    data_bits          -- RF word width
    pm_words           -- program memory words (1K x 50)
    pm_word_bits       -- program word width
    pcs_depth          -- program counter stack entries (4 x 10 bit)
    pc_bits            -- width of a PM address
    lc_bits            -- loop counter width
    ib_depth, ob_depth -- input/output FIFO depth (32 words each)
    rf_writes_per_cycle -- RF writes the multiplexed input bus carries per M-cycle
    refresh_period     -- PM refresh steals one M-cycle in every `refresh_period`
    """

    cycle_ns: float = 500.0
    au_stages: int = 3
    mu_stages: int = 3
    transfer_cycles: int = 1
    writeback_cycles: int = 1
    registers: int = 256
    data_bits: int = 32
    pm_words: int = 1024
    pm_word_bits: int = 50
    pcs_depth: int = 4
    pc_bits: int = 10
    lc_bits: int = 16
    ib_depth: int = 32
    ob_depth: int = 32
    rf_writes_per_cycle: int = 2
    refresh_period: int = 16

    @property
    def au_latency(self) -> int:
        """Cycles from an add's issue until an instruction can read its result (5)."""
        return self.transfer_cycles + self.au_stages + self.writeback_cycles

    @property
    def mu_latency(self) -> int:
        """Cycles from a multiply's issue until an instruction can read its result (5)."""
        return self.transfer_cycles + self.mu_stages + self.writeback_cycles

    @property
    def au_write_offset(self) -> int:
        """An add issued in cycle t writes its register at the end of cycle t + this (4)."""
        return self.au_latency - 1

    @property
    def mu_write_offset(self) -> int:
        """A multiply issued in cycle t writes its register at the end of cycle t + this (4)."""
        return self.mu_latency - 1

    @property
    def ib_latency(self) -> int:
        """An IB transfer in cycle t writes at the end of t; readable from t + 1."""
        return 1

    @cached_property
    def write_res(self) -> dict[str, WriteRes]:
        """The timing of each operation class, as data (LLVM's `WriteRes`): the IR op
        kinds that issue in a word and write a register ("input", "add", "mul"), and
        "output" (an OB transfer writes no register; its latency is 0)."""
        return {
            "input": WriteRes(OP_UNITS["input"], self.ib_latency, self.ib_latency - 1),
            "add": WriteRes(OP_UNITS["add"], self.au_latency, self.au_write_offset),
            "mul": WriteRes(OP_UNITS["mul"], self.mu_latency, self.mu_write_offset),
            "output": WriteRes(OP_UNITS["output"], 0, None),
        }

    def latency(self, kind: str) -> int:
        """Cycles from an op's issue until a reader may issue; a constant sits in its
        register for the whole program, always readable (0)."""
        return 0 if kind == "const" else self.write_res[kind].latency

    def write_offset(self, kind: str) -> int:
        """An op issued in cycle t writes its register at the end of cycle t + this."""
        offset = self.write_res[kind].write_offset
        if offset is None:
            raise ValueError(f"a {kind} op writes no register")
        return offset

    @property
    def lc_max(self) -> int:
        """Largest loop count the LC holds."""
        return (1 << self.lc_bits) - 1

    @property
    def cycle_us(self) -> float:
        return self.cycle_ns / 1000.0

    @property
    def peak_mflops(self) -> float:
        """Both units streaming: two results per M-cycle (4 MFLOPS at 500 ns)."""
        return 2.0 / self.cycle_us


APAC = Machine()


@dataclass(frozen=True)
class PaperFigures:
    """The paper's measured figures for its hand-scheduled N-E torque program
    ("Simulation of Gross Motion for the PUMA Arm"): torques only, refresh not counted."""

    us_per_torque: float = 250.0
    utilization: float = 0.73
    mflops: float = 2.93
    setpoint_budget_us: float = 1000.0


PAPER = PaperFigures()
