"""`simulate`: run one program on one host stream (docs/simulator.md, "Running a program").

Two engines give the same words and counts: the fast engine (`apacc.sim.fast`, compiled
straight-line blocks) whenever it applies (default host, APAC arithmetic, no trace or VCD),
the reference engine (`apacc.sim.reference`) otherwise; the fast engine hands the last
cycles of every run (and any fault) to the reference engine, so faults are reported by one
piece of code.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from apacc import arith
from apacc.backend.image import Image
from apacc.errors import ApaccError
from apacc.machine import APAC, Machine
from apacc.sim.fast import run_fast
from apacc.sim.host import Host
from apacc.sim.hostio import DEFAULT_SETPOINTS, host_stream
from apacc.sim.program import DecodedProgram
from apacc.sim.reference import HALT, ReferenceEngine
from apacc.sim.state import Boundary, Counters, MachineState
from apacc.sim.trace import TraceWriter
from apacc.sim.vcd import VcdWriter

ENGINES = ("auto", "fast", "reference")


@dataclass
class SimRun:
    """The result of one run.

    end          -- "halt" or "host exhausted"
    counters     -- cycles by kind and unit issues (`total_cycles` is their sum)
    ob_words     -- every word the program wrote to OB, in order (raw 32-bit)
    outputs      -- with an I/O map: (setpoints x len(outputs)) uint32 words of the complete
                    set points; None without one
    output_values -- the same as float32 values (exponent-0 words are 0.0)
    boundaries   -- one `Boundary` per complete set point
    registers    -- the final RF words (None: never written)
    first_issue, last_issue -- M-cycles of the first and last type-1 words (None: none)
    engine       -- which engine ran the bulk of the cycles
    """

    end: str
    counters: Counters
    ob_words: list[int]
    outputs: np.ndarray | None
    output_values: np.ndarray | None
    boundaries: list[Boundary] = field(default_factory=list)
    registers: list = field(default_factory=list)
    first_issue: int | None = None
    last_issue: int | None = None
    machine: Machine = APAC
    refresh: bool = True
    ieee: bool = False
    engine: str = "reference"

    @property
    def total_cycles(self) -> int:
        return self.counters.total

    @property
    def setpoints(self) -> int:
        return len(self.boundaries)

    @property
    def message(self) -> str:
        """How the run ended, said plainly."""
        if self.end == HALT:
            return f"program halted after {self.total_cycles} cycles"
        return (f"host stream exhausted: program waits on IB at cycle {self.total_cycles}")


def simulate(image: Image, *, inputs=None, ib_words=None, machine: Machine = APAC,
             refresh: bool = True, ieee: bool = False, max_cycles: int | None = None,
             host: float | None = None, trace=None, vcd=None,
             setpoints: int = DEFAULT_SETPOINTS, seed: int = 0, engine: str = "auto") -> SimRun:
    """Run `image` until it halts or waits on IB with the host's stream exhausted.

    inputs     -- (setpoints x len(image.inputs)) floats in I/O-map order; with neither
                  this nor `ib_words`, `setpoints` rows of seeded random inputs when the
                  image has an I/O map
    ib_words   -- raw 32-bit words (ints) or values (floats) for hand-written programs
    host       -- host rate in words per M-cycle each way; None: IB topped up whenever it
                  has room, OB drained at once
    trace      -- a text stream or callable that receives one line per M-cycle
    vcd        -- a path or text stream for a Value Change Dump
    engine     -- "auto", or "fast" / "reference" to insist on one (tests compare them)
    Raises MachineFault on a fault, ApaccError on bad inputs.
    """
    if engine not in ENGINES:
        raise ApaccError(f"unknown engine {engine!r}; choose one of {', '.join(ENGINES)}")
    if max_cycles is not None and max_cycles < 1:
        raise ApaccError(f"max cycles must be at least 1, not {max_cycles}")
    stream = host_stream(image, inputs, ib_words, setpoints, seed)
    program = DecodedProgram(image)
    the_host = Host(stream, host)
    observers = _observers(program, machine, trace, vcd)
    fast_ok = host is None and not ieee and not observers
    if engine == "fast" and not fast_ok:
        raise ApaccError("the fast engine needs the default host, APAC arithmetic and no "
                         "trace or VCD")
    use_fast = fast_ok and engine != "reference"
    reference = ReferenceEngine(program, machine, the_host, refresh=refresh, ieee=ieee,
                                max_cycles=max_cycles, outputs_per_setpoint=len(image.outputs),
                                observer=_fan_out(observers))
    try:
        if use_fast:
            state, end = run_fast(program, machine, the_host, reference, refresh=refresh)
        else:
            state = MachineState.reset(machine)
            end = reference.run(state)
    finally:
        for obs in observers:
            obs.close()
    return _result(image, machine, state, end, the_host, refresh, ieee,
                   "fast" if use_fast else "reference")


def _result(image, machine, state, end, host, refresh, ieee, engine) -> SimRun:
    ob = list(host.received)
    outputs = output_values = None
    if image.outputs:
        n = len(image.outputs)
        complete = len(ob) // n
        outputs = np.array(ob[:complete * n], dtype=np.uint32).reshape(complete, n)
        output_values = arith.values(outputs).astype(np.float32).reshape(complete, n)
    return SimRun(end=end, counters=state.counters, ob_words=ob, outputs=outputs,
                  output_values=output_values, boundaries=list(state.boundaries),
                  registers=list(state.rf), first_issue=state.first_issue,
                  last_issue=state.last_issue, machine=machine, refresh=refresh, ieee=ieee,
                  engine=engine)


def _observers(program, machine, trace, vcd) -> list:
    out: list[TraceWriter | VcdWriter] = []
    if trace is not None:
        out.append(TraceWriter(program, machine, trace))
    if vcd is not None:
        out.append(VcdWriter(machine, vcd))
    return out


def _fan_out(observers):
    if not observers:
        return None
    if len(observers) == 1:
        return observers[0]

    def each(record):
        for obs in observers:
            obs(record)

    return each
