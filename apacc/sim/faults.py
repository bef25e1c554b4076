"""Machine faults as one line each (docs/isa.md, "Faults"; docs/simulator.md, "Faults").

Every message names the fault, the M-cycle (counted from 0 at reset, frozen cycles
included), the PC and the disassembled instruction, then what went wrong:

    fault: bus conflict at cycle 6, pc 6 [r3 = ib]: ...
"""

from __future__ import annotations

from apacc.errors import MachineFault

UNDEFINED_READ = "undefined register read"
BUS_CONFLICT = "bus conflict"
DOUBLE_WRITE = "double write"
PCS_OVERFLOW = "PCS overflow"
PCS_UNDERFLOW = "PCS underflow"
PC_PAST_END = "PC past end of program"
INVALID_WORD = "invalid word"
ARITHMETIC_OVERFLOW = "arithmetic overflow"
MAX_CYCLES = "max cycles"


def machine_fault(kind: str, cycle: int, pc: int, instruction: str, detail: str) -> MachineFault:
    """The MachineFault for `kind` at `cycle` while `pc` holds `instruction`."""
    return MachineFault(f"fault: {kind} at cycle {cycle}, pc {pc} [{instruction}]: {detail}")
