"""From the optimised dataflow graph to a verified loop-body schedule (docs/scheduling.md).

`schedule` runs one scheduler (`list_sched.list_schedule` or `cpsat.cpsat_schedule`),
checks the program fits the PM, assigns registers (`regalloc.allocate_registers`) and
checks the result with the independent verifier (`verify.verify`).
"""

from __future__ import annotations

from typing import TextIO

import networkx as nx

from apacc.errors import ApaccError, ScheduleError
from apacc.machine import APAC, Machine
from apacc.sched.list_sched import list_schedule
from apacc.sched.regalloc import allocate_registers
from apacc.sched.schedule import SCHEDULERS, Schedule
from apacc.sched.verify import verify


def schedule(g: nx.DiGraph, machine: Machine = APAC, scheduler: str = "list",
             registers: int | None = None, time_limit: float = 60.0,
             log: TextIO | None = None) -> Schedule:
    """A verified schedule of `g` with registers assigned; `ScheduleError` when the register
    budget or the program memory cannot be met."""
    if scheduler not in SCHEDULERS:
        raise ApaccError(f"unknown scheduler {scheduler!r} (known: {', '.join(SCHEDULERS)})")
    if scheduler == "cpsat":
        from apacc.sched.cpsat import cpsat_schedule  # OR-Tools loads only when asked for

        found = cpsat_schedule(g, machine, registers, time_limit=time_limit, log=log)
    else:
        found = list_schedule(g, machine, registers)
    words = len(found.constants) + found.length
    if words > machine.pm_words:
        raise ScheduleError(f"the program needs {words} words ({len(found.constants)} "
                            f"constants + {found.length} loop-body cycles); the PM holds "
                            f"{machine.pm_words}")
    found = allocate_registers(g, found, machine, registers)
    verify(g, found, machine, registers)
    return found
