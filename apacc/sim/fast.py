"""The fast engine: compiled blocks for the default host (docs/simulator.md, "Fast engine").

The PM is compiled lazily into Python functions, one per (PC, entry signature)
(`apacc.sim.blockgen`); a block returns the next block and the results it leaves in flight,
and the driver loop is just `fn, args = fn(*args)`.  The engine models the default host
only (IB topped up whenever it has room, OB drained at once), under which the machine never
stalls; refresh cycles are then a function of the active-cycle count alone: with period P,
active cycle a runs in M-cycle a + a // (P - 1).

Whenever a block cannot go on (a fault, the host stream exhausted, a halt, the cycle limit
near) it calls `bail`, which rebuilds the exact `MachineState` at the start of that cycle
and raises `Handover`; `run_fast` then lets the reference engine finish the run, so every
fault and every end of run is decided by `apacc.sim.reference`.
"""

from __future__ import annotations

from collections import OrderedDict, deque
from typing import Any, overload

import numpy as np

from apacc import arith
from apacc.errors import ArithmeticOverflow
from apacc.machine import Machine
from apacc.sim.blockgen import BlockInfo, Signature, Slot, generate
from apacc.sim.codecache import compile_cached
from apacc.sim.host import Host
from apacc.sim.program import DecodedProgram
from apacc.sim.reference import HALT, ReferenceEngine
from apacc.sim.state import Boundary, Counters, InFlight, MachineState

_NO_LIMIT = 1 << 62
_SHORT_STREAM = 64  # words; below it `stream_values` converts word by word


class ZeroWord(float):
    """An IB word with exponent field 0 but other bits set: value 0.0, its bits kept for
    an OB transfer."""

    word: int

    def __new__(cls, word: int):
        self = super().__new__(cls, 0.0)
        self.word = word
        return self


class NonFiniteWord:
    """An IB word with exponent field 255.  Not a float, so arithmetic on it raises
    TypeError and the reference engine reports the fault; an OB transfer sends its bits."""

    __slots__ = ("word",)

    def __init__(self, word: int):
        self.word = word


def value_of(word: int):
    """How the fast engine holds a register word."""
    exp = (word >> 23) & 0xFF
    if exp == 0:
        return ZeroWord(word) if word else 0.0
    if exp == 0xFF:
        return NonFiniteWord(word)
    return arith.word_value(word)


def stream_values(stream: list[int]) -> list:
    """`value_of` of every host word, vectorised for the usual (normal or zero) words of a
    long stream (a closed loop's tick feeds a few dozen, for which numpy costs more)."""
    if len(stream) < _SHORT_STREAM:
        return [value_of(w) for w in stream]
    words = np.asarray(stream, dtype=np.uint32)
    out = arith.values(words).tolist()
    exp = (words >> np.uint32(23)) & np.uint32(0xFF)
    for i in np.flatnonzero(((exp == 0) & (words != 0)) | (exp == 0xFF)).tolist():
        out[i] = value_of(stream[i])
    return out


@overload
def word_of(value: None) -> None: ...
@overload
def word_of(value: float | NonFiniteWord) -> int: ...
def word_of(value) -> int | None:
    """The word a register value stands for (None: a register nothing has written)."""
    if value is None:
        return None
    if type(value) is float:
        return arith.value_word(value)
    return value.word


def words_of(registers: list) -> list:
    """`word_of` of every register value, vectorised for the usual ones (floats and None:
    None becomes nan in a float64 array, and no float a register holds is nan)."""
    try:
        values = np.array(registers, dtype=np.float64)
    except TypeError:  # a NonFiniteWord
        return [word_of(v) for v in registers]
    out = values.astype(np.float32).view(np.uint32).tolist()
    for i in np.flatnonzero(np.isnan(values)).tolist():
        out[i] = None
    for i in np.flatnonzero(values == 0.0).tolist():  # every zero is the word 0, -0.0 too
        v = registers[i]
        out[i] = v.word if type(v) is ZeroWord else 0
    return out


_CACHE: OrderedDict = OrderedDict()
_CACHE_SIZE = 512


def compiled(program: DecodedProgram, machine: Machine, pc: int, signature: Signature):
    """(BlockInfo, code object) of a block; kept across runs of the same program, since the
    code depends only on the PM words, the machine, the PC and the entry signature."""
    key = (program.raw, machine, pc, signature)
    hit = _CACHE.get(key)
    if hit is None:
        info, source = generate(program, machine, pc, signature)
        hit = info, compile_cached(source, f"<apacc block at pc {pc}>")
        _CACHE[key] = hit
        if len(_CACHE) > _CACHE_SIZE:
            _CACHE.popitem(last=False)
    else:
        _CACHE.move_to_end(key)
    return hit


class Handover(Exception):
    """Raised by a block to hand the run to the reference engine at an exact cycle."""

    def __init__(self, state: MachineState):
        super().__init__("handover")
        self.state = state


class FastEngine:
    def __init__(self, program: DecodedProgram, machine: Machine, stream: list[int], refresh: bool,
                 max_cycles: int | None, outputs_per_setpoint: int):
        self.program = program
        self.machine = machine
        self.stream = stream
        self.refresh = refresh
        self.n_out = outputs_per_setpoint
        self.blocks: dict[tuple[int, Signature], object] = {}
        self.boundaries: list[Boundary] = []
        self.sent = 0  # the host's words in the IB or consumed, at the handover
        self.received: list[int] = []  # the words the host took from OB since the (re)start
        self.ob_base = 0  # OB words written before the (re)start (`resume`)
        period = machine.refresh_period
        amax = _NO_LIMIT if max_cycles is None else (
            max_cycles - max_cycles // period if refresh else max_cycles)
        # The generated blocks' globals: the machine's registers and counters by name.
        self.ns: dict[str, Any] = dict(arith.FAST_NAMESPACE)
        self.ns.update(
            ArithmeticOverflow=ArithmeticOverflow, _R=[None] * machine.registers,
            _S=stream_values(stream), n=len(stream), _out=[], pos=0, F=0.0, A=0,
            NAU=0, NMU=0, NT1=0, T1F=-1, T1L=-1, LC=0, STACK=[], AMAX=amax,
            NB=outputs_per_setpoint or -1, boundary=self._boundary, bail=self._bail,
            halt=self._halt, lookup=self._lookup)

    def run(self) -> MachineState:
        """Run blocks from reset until one hands over; the state at that cycle."""
        empty = ((None,) * self.machine.au_write_offset, (None,) * self.machine.mu_write_offset)
        return _trampoline(self.block(0, empty), ())

    def extend(self, words: list[int]) -> None:
        """The host has more words to send: append them to its stream (a closed-loop
        session, apacc/sim/session.py)."""
        self.stream.extend(words)
        self.ns["_S"].extend(stream_values(words))
        self.ns["n"] = len(self.stream)

    def resume(self, state: MachineState, position: int,
               registers_unchanged: bool = False) -> MachineState:
        """Run blocks from `state` until one hands over; the state at that cycle.

        `state` is a state at the start of an active cycle that this machine reached under
        the default host with no stall cycles (so refresh is still a function of the
        active-cycle count), with the OB drained; `position` is the stream index of the
        IB's head word.  The registers, delay lines, LC, PCS and counters are taken from
        it (`registers_unchanged`: `state` is this engine's last handover and nothing has
        written a register since, so its register values are still those of the RF);
        `received` then holds the OB words written from here on."""
        ns = self.ns
        active = state.counters.active
        if state.counters.stall or state.ob or state.halted or \
                state.cycle != self._cycle_of(active):
            raise ValueError("the fast engine resumes only a running, stall-free state "
                             "with the OB drained")
        if not registers_unchanged:
            ns["_R"] = [None if w is None else value_of(w) for w in state.rf]
        ns["pos"] = position
        ns["F"] = value_of(state.flags_word)
        ns["A"] = active
        ns["NAU"], ns["NMU"] = state.counters.au_issues, state.counters.mu_issues
        ns["NT1"] = state.counters.type1
        ns["T1F"] = -1 if state.first_issue is None else self._active_of(state.first_issue)
        ns["T1L"] = -1 if state.last_issue is None else self._active_of(state.last_issue)
        ns["LC"] = state.lc
        ns["STACK"] = list(state.pcs[:-1])
        ns["_out"] = []
        ns["NB"] = self.n_out - state.ob_writes % self.n_out if self.n_out else -1
        self.ob_base = state.ob_writes
        self.boundaries = state.boundaries
        au, mu = (tuple(None if op is None else Slot(op.dest, op.pc) for op in line)
                  for line in (state.au_line, state.mu_line))
        signature = (au, mu)
        values = [value_of(op.result) for line in (state.au_line, state.mu_line)
                  for op in line if op is not None]
        return _trampoline(self.block(state.pc, signature), tuple(values))

    def block(self, pc: int, signature: Signature):
        """The function of the block at `pc` entered with `signature` (compiled once)."""
        fn = self.blocks.get((pc, signature))
        if fn is None:
            info, code = compiled(self.program, self.machine, pc, signature)
            links: list = []
            links.extend(self._stub(links, k, e) for k, e in enumerate(info.exits))
            self.ns["_ME"], self.ns["_NX"] = info, links
            exec(code, self.ns)
            fn = self.blocks[(pc, signature)] = self.ns.pop("block")
        return fn

    def _stub(self, links: list, k: int, e):
        def link(*values):
            fn = links[k] = self.block(e.pc, e.signature)
            return fn(*values)

        return link

    def _lookup(self, pc: int, info: BlockInfo, k: int):
        return self.block(pc, info.exits[k].signature)

    def _cycle_of(self, active: int) -> int:
        """The M-cycle in which active cycle `active` runs (no stalls under this host)."""
        if not self.refresh:
            return active
        return active + active // (self.machine.refresh_period - 1)

    def _active_of(self, cycle: int) -> int:
        """The active-cycle count of M-cycle `cycle` (not a refresh cycle; no stalls)."""
        if not self.refresh:
            return cycle
        return cycle - cycle // self.machine.refresh_period

    def _boundary(self, active: int, au: int, mu: int) -> None:
        c = self._cycle_of(active)
        self.boundaries.append(Boundary(c + 1, c - active, 0, au, mu))
        self.ns["NB"] += self.n_out

    def _bail(self, info: BlockInfo, i: int, local: dict) -> None:
        raise Handover(self._state_at(info, i, local, halted=False))

    def _halt(self, info: BlockInfo, local: dict) -> None:
        raise Handover(self._state_at(info, info.length, local, halted=True))

    def _state_at(self, info: BlockInfo, i: int, local: dict, halted: bool) -> MachineState:
        """The machine at the start of cycle i of the block (after it, for a halt)."""
        ns, m = self.ns, self.machine
        active = ns["A"] + i
        st = MachineState.reset(m)
        st.rf = words_of(ns["_R"])
        for unit, line, vars_, dests, entry, prefix in (
                ("AU", st.au_line, info.au_vars, info.au_dests, info.entry[0], "ia"),
                ("MU", st.mu_line, info.mu_vars, info.mu_dests, info.entry[1], "im")):
            for k in range(len(line)):
                j = i - 1 - k
                if j >= 0:
                    if vars_[j] is not None:
                        line[k] = InFlight(unit, dests[j], word_of(local[vars_[j]]),
                                           self._cycle_of(active - 1 - k), info.pc + j)
                elif (slot := entry[k - i]) is not None:
                    line[k] = InFlight(unit, slot.dest, word_of(local[f"{prefix}{k - i}"]),
                                       self._cycle_of(active - 1 - k), slot.pc)
        st.pcs = list(ns["STACK"]) + [info.pc + i - (1 if halted else 0)]
        st.lc = ns["LC"]
        st.flags_word = word_of(local["f"])
        ip = local["ip"]
        sent = ip + min(m.ib_depth, len(self.stream) - ip)
        st.ib = deque(self.stream[ip:sent])
        st.cycle = self._cycle_of(active - 1) + 1 if halted else self._cycle_of(active)
        type1 = ns["NT1"] + info.type1_before[i]
        st.counters = Counters(type1=type1, type2=active - type1, refresh=st.cycle - active,
                               au_issues=ns["NAU"] + info.au_before[i],
                               mu_issues=ns["NMU"] + info.mu_before[i])
        issuing = [j for j in range(i) if info.type1_before[j + 1] > info.type1_before[j]]
        first, last = ns["T1F"], ns["T1L"]
        if issuing:
            first = first if first >= 0 else ns["A"] + issuing[0]
            last = ns["A"] + issuing[-1]
        if first >= 0:
            st.first_issue, st.last_issue = self._cycle_of(first), self._cycle_of(last)
        st.ob_writes = self.ob_base + len(ns["_out"])
        st.boundaries = self.boundaries
        st.halted = halted
        self.sent = sent
        self.received = [word_of(v) for v in ns["_out"]]
        return st


def run_fast(program: DecodedProgram, machine: Machine, host: Host, reference: ReferenceEngine, *,
             refresh: bool) -> tuple[MachineState, str]:
    """Run with compiled blocks, then let `reference` finish from the handover cycle."""
    engine = FastEngine(program, machine, host.stream, refresh, reference.max_cycles,
                        reference.outputs_per_setpoint)
    state = engine.run()
    host.sent = engine.sent
    host.received = engine.received
    if state.halted:
        reference.drain(state)
        host.received.extend(state.ob)
        state.ob.clear()
        return state, HALT
    return state, reference.run(state)


def _trampoline(fn, args) -> MachineState:
    """Call block functions, each returning the next (function, arguments), until one
    hands over; the state it hands over."""
    try:
        while True:
            fn, args = fn(*args)
    except Handover as h:
        return h.state
