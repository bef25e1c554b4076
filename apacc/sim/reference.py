"""The reference engine: one M-cycle at a time, exactly as docs/isa.md states the machine.

Each step of `cycle()` is one rule of docs/isa.md, in the order the hardware applies them:

1. the host acts (docs/simulator.md, "Host model");
2. a refresh cycle (c mod `refresh_period` = `refresh_period` - 1) freezes everything;
3. fetch PM[PC] (fault past the end or on an invalid word);
4. an IB transfer from an empty IB or an OB transfer into a full OB freezes everything
   (a stall), or ends the run when the IB is empty and the host has nothing left;
5. conditions are sampled (flags and FIFO levels before this word acts);
6. reads: type-1 operands, the OB source (fault on a register never written);
   type-1 results are computed now (overflow is reported at the issuing word);
7. the writes landing at the end of the cycle: the ops issued `au_write_offset` and
   `mu_write_offset` active cycles ago and this word's IB transfer; more than
   `rf_writes_per_cycle` is a bus conflict, two on one register a double write;
   an AU write sets the flags;
8. the delay lines advance, the sequencer sets the next PC (PCS, LC).

Arithmetic goes through `self.add` / `self.mul`, the word functions of `apacc.arith` by
default; the batch engine replaces them to record the dataflow instead (with register
contents that are value ids, not words).  An `observer` (trace, VCD) sees every cycle.
"""

from __future__ import annotations

from apacc import arith
from apacc.backend.encoding import Cond, Seq, Type1
from apacc.errors import ArithmeticOverflow, EncodingError
from apacc.machine import Machine
from apacc.sim import faults
from apacc.sim.host import Host
from apacc.sim.program import DecodedProgram
from apacc.sim.state import Boundary, InFlight, MachineState

HALT = "halt"
HOST_EXHAUSTED = "host exhausted"


class CycleRecord:
    """What an observer is told about one M-cycle."""

    __slots__ = ("cycle", "kind", "pc", "landed", "writes", "state")

    def __init__(self, cycle, kind, pc, landed, writes, state):
        self.cycle = cycle  # M-cycle number
        self.kind = kind  # "type1" | "type2" | "stall" | "refresh" | "drain"
        self.pc = pc
        self.landed = landed  # (AU op, MU op) that wrote back this cycle (InFlight or None)
        self.writes = writes  # [(register, word, source)] landed at the end of the cycle
        self.state = state  # the MachineState after the cycle (delay lines advanced)


class ReferenceEngine:
    def __init__(self, program: DecodedProgram, machine: Machine, host: Host, *,
                 refresh: bool = True, ieee: bool = False, max_cycles: int | None = None,
                 outputs_per_setpoint: int = 0, observer=None):
        self.program = program
        self.machine = machine
        self.host = host
        self.refresh = refresh
        self.max_cycles = max_cycles
        self.outputs_per_setpoint = outputs_per_setpoint
        self.observer = observer
        self.add = (lambda a, b: arith.au_add_word(a, b, True)) if ieee else arith.au_add_word
        self.mul = (lambda a, b: arith.mu_mul_word(a, b, True)) if ieee else arith.mu_mul_word

    def run(self, state: MachineState) -> str:
        """Step `state` until the program halts (then drain the pipelines) or waits on an
        empty IB with the host exhausted; return HALT or HOST_EXHAUSTED."""
        while True:
            end = self.cycle(state)
            if end is not None:
                break
        if end == HALT:
            self.drain(state)
        self.host.received.extend(state.ob)
        state.ob.clear()
        return end

    # -- one M-cycle -------------------------------------------------------------------

    def cycle(self, st: MachineState) -> str | None:
        m = self.machine
        c = st.cycle
        if self.max_cycles is not None and c >= self.max_cycles:
            raise self._fault(st, faults.MAX_CYCLES,
                              f"the run reached the limit of {self.max_cycles} cycles; "
                              "raise it with --max-cycles N")
        self.host.act(st)
        if self.refresh and c % m.refresh_period == m.refresh_period - 1:
            return self._frozen(st, "refresh")
        pc = st.pc
        if pc >= len(self.program):
            raise self._fault(st, faults.PC_PAST_END,
                              "the PC ran past the last word" if pc == len(self.program)
                              else "a branch target lies past the last word")
        ins = self.program.words[pc]
        if isinstance(ins, EncodingError):
            raise self._fault(st, faults.INVALID_WORD, ins.message.split(": ", 1)[-1])
        landed = (st.au_line[-1], st.mu_line[-1])
        if isinstance(ins, Type1):
            kind = "type1"
            issued = self._issue(st, ins, pc)
            if st.first_issue is None:
                st.first_issue = c
            st.last_issue = c
            st.counters.type1 += 1
            writes = self._land(st, None)
            self._advance(st, issued)
            st.pcs[-1] = pc + 1
        else:
            if ins.ib is not None and not st.ib:
                return HOST_EXHAUSTED if self.host.exhausted else self._stalled(st)
            if ins.ob is not None and len(st.ob) >= m.ob_depth:
                return self._stalled(st)
            kind = "type2"
            issued = (None, None)
            taken = self._condition(st, ins.cond) != ins.invert
            if ins.ob is not None:
                st.ob.append(self._read(st, ins.ob))
                self._count_output(st)
            ib_write = (ins.ib, st.ib.popleft()) if ins.ib is not None else None
            st.counters.type2 += 1
            writes = self._land(st, ib_write)
            self._advance(st, issued)
            self._sequence(st, ins, pc, taken)
        if self.observer is not None:
            self._observe(st, c, kind, pc, landed, writes)
        st.cycle += 1
        return HALT if st.halted else None

    def drain(self, st: MachineState) -> None:
        """After a halt: the ops still in the pipelines write back (docs/isa.md, "Halt");
        these cycles are not counted."""
        cycle = st.cycle
        for _ in range(max(self.machine.au_write_offset, self.machine.mu_write_offset)):
            landed = (st.au_line[-1], st.mu_line[-1])
            writes = self._land(st, None, cycle)
            self._advance(st, (None, None))
            if self.observer is not None:
                self._observe(st, cycle, "drain", st.pc, landed, writes)
            cycle += 1

    # -- the rules -----------------------------------------------------------------------

    def _frozen(self, st: MachineState, kind: str) -> str | None:
        """A refresh or stall cycle; `cycle`'s result for it (None: the run goes on)."""
        if kind == "refresh":
            st.counters.refresh += 1
        else:
            st.counters.stall += 1
        if self.observer is not None:
            self._observe(st, st.cycle, kind, st.pc, (None, None), [])
        st.cycle += 1
        return None

    def _stalled(self, st: MachineState) -> str | None:
        """A stall cycle, then every following cycle in which the host moves no word (so
        the machine stays stalled): counted as stall or refresh cycles in one loop, up to
        the cycle limit.  With an observer each cycle goes through `cycle`, to be seen."""
        self._frozen(st, "stall")
        if self.observer is not None:
            return None
        limit = self.max_cycles
        start = st.cycle
        k = self.host.quiet_cycles(st, (1 << 62) if limit is None else max(limit - start, 0))
        refreshes = 0
        if self.refresh:  # cycles t with t % P == P - 1 in [start, start + k)
            period = self.machine.refresh_period
            refreshes = (start + k) // period - start // period
        st.counters.refresh += refreshes
        st.counters.stall += k - refreshes
        st.cycle += k
        return None

    def _read(self, st: MachineState, register: int) -> int:
        word = st.rf[register]
        if word is None:
            raise self._fault(st, faults.UNDEFINED_READ,
                              f"r{register} is read but nothing has written it")
        return word

    def _issue(self, st: MachineState, ins: Type1, pc: int):
        issued: list[InFlight | None] = []
        for unit, op, fn in (("AU", ins.au, self.add), ("MU", ins.mu, self.mul)):
            if op is None:
                issued.append(None)
                continue
            a, b = self._read(st, op.src1), self._read(st, op.src2)
            try:
                result = fn(a, b)
            except ArithmeticOverflow as e:
                raise self._fault(st, faults.ARITHMETIC_OVERFLOW,
                                  f"{unit} r{op.src1} {'+' if unit == 'AU' else '*'} "
                                  f"r{op.src2}: {e.message}") from None
            issued.append(InFlight(unit, op.dest, result, st.cycle, pc))
            if unit == "AU":
                st.counters.au_issues += 1
            else:
                st.counters.mu_issues += 1
        return tuple(issued)

    def _condition(self, st: MachineState, cond: Cond) -> bool:
        m = self.machine
        if cond == Cond.ALWAYS:
            return True
        if cond == Cond.IB_FULL:
            return len(st.ib) >= m.ib_depth
        if cond == Cond.OB_FULL:
            return len(st.ob) >= m.ob_depth
        if cond == Cond.IB_EMPTY:
            return not st.ib
        if cond == Cond.OB_EMPTY:
            return not st.ob
        positive, negative, zero = arith.flags(st.flags_word)
        return {Cond.ADD_POS: positive, Cond.ADD_NEG: negative, Cond.ADD_ZERO: zero}[cond]

    def _land(self, st: MachineState, ib_write, cycle: int | None = None):
        """Apply the writes landing at the end of this cycle; fault on a conflict."""
        au, mu = st.au_line[-1], st.mu_line[-1]
        writes = []
        if ib_write is not None:
            writes.append((ib_write[0], ib_write[1], "IB"))
        for op in (au, mu):
            if op is not None:
                writes.append((op.dest, op.result, op.unit))
        if len(writes) > self.machine.rf_writes_per_cycle:
            raise self._fault(st, faults.BUS_CONFLICT, self._landing_detail(writes, au, mu)
                              + f"; the input bus carries {self.machine.rf_writes_per_cycle}",
                              cycle)
        dests = [w[0] for w in writes]
        if len(set(dests)) < len(dests):
            twice = next(d for d in dests if dests.count(d) > 1)
            raise self._fault(st, faults.DOUBLE_WRITE,
                              f"r{twice} is written twice at the end of this cycle: "
                              + self._landing_detail(writes, au, mu), cycle)
        for dest, word, _ in writes:
            st.rf[dest] = word
        if au is not None:
            st.flags_word = au.result
        return writes

    def _landing_detail(self, writes, au, mu) -> str:
        parts = [f"IB -> r{dest}" for dest, _, source in writes if source == "IB"]
        ops = [op for op in (au, mu) if op is not None]
        if len(ops) == 2 and (au.cycle, au.pc) == (mu.cycle, mu.pc):
            parts.append(f"AU -> r{au.dest} and MU -> r{mu.dest} (issued together in cycle "
                         f"{au.cycle} at pc {au.pc} [{self.program.describe(au.pc)}])")
        else:
            parts.extend(f"{op.unit} -> r{op.dest} (issued in cycle {op.cycle} at pc {op.pc} "
                         f"[{self.program.describe(op.pc)}])" for op in ops)
        return f"{len(writes)} writes land: " + ", ".join(parts)

    def _advance(self, st: MachineState, issued) -> None:
        au, mu = issued
        st.au_line[1:] = st.au_line[:-1]
        st.au_line[0] = au
        st.mu_line[1:] = st.mu_line[:-1]
        st.mu_line[0] = mu

    def _count_output(self, st: MachineState) -> None:
        st.ob_writes += 1
        n = self.outputs_per_setpoint
        if n and st.ob_writes % n == 0:
            k = st.counters
            st.boundaries.append(Boundary(st.cycle + 1, k.refresh, k.stall, k.au_issues,
                                          k.mu_issues))

    def _sequence(self, st: MachineState, ins, pc: int, taken: bool) -> None:
        seq = ins.seq
        nxt = pc + 1
        if seq == Seq.JUMP and taken:
            nxt = ins.target
        elif seq == Seq.CALL and taken:
            if len(st.pcs) >= self.machine.pcs_depth:
                raise self._fault(st, faults.PCS_OVERFLOW,
                                  f"all {self.machine.pcs_depth} PCS entries are in use "
                                  f"(return addresses {', '.join(map(str, st.pcs[:-1]))})")
            st.pcs[-1] = pc + 1
            st.pcs.append(ins.target)
            return
        elif seq == Seq.RETURN and taken:
            if len(st.pcs) == 1:
                raise self._fault(st, faults.PCS_UNDERFLOW,
                                  "return with only the PC on the stack")
            st.pcs.pop()
            return
        elif seq == Seq.LOOP:
            st.lc = (st.lc - 1) & self.machine.lc_max
            if st.lc:
                nxt = ins.target
        elif seq == Seq.LOAD_LC:
            st.lc = ins.count
        elif seq == Seq.HALT and taken:
            st.halted = True
            return
        st.pcs[-1] = nxt

    def _fault(self, st: MachineState, kind: str, detail: str, cycle: int | None = None):
        cycle = st.cycle if cycle is None else cycle
        where = st.pc
        text = self.program.describe(where)
        if st.halted:
            text += "; draining after the halt"
        return faults.machine_fault(kind, cycle, where, text, detail)

    def _observe(self, st, cycle, kind, pc, landed, writes) -> None:
        self.observer(CycleRecord(cycle, kind, pc, landed, writes, st))
