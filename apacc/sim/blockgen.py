"""Python source for one straight-line block of PM words (docs/simulator.md, "Fast engine").

A block starts at a PC with a known *entry signature*: for each delay-line slot, the
destination register and issuing PC of the op in flight there (or None).  Everything
inside the block is then static: which writes land at the end of each cycle, whether two
of them collide, which register a result goes to.  So the generated function holds no
delay lines at all: an op's result is a local variable (`a3`, `m1`, ...) that is stored
into the register list `R` four cycles later, as straight code.  In-flight results enter as
arguments and leave as the returned tuple, in signature order.

The block ends at a word that branches, calls, returns, loops, halts or loads LC; before a
branch target (so a loop body is compiled once, not once more after the prologue); before a
word that would fault for a reason known now (past the end, invalid word, bus conflict,
double write); or after `MAX_CYCLES` words.  Everything dynamic that can go wrong (an
undefined operand, an exponent-255 operand, a zero, underflowing or overflowing result, an
IB with nothing left, a PCS full or empty, the cycle limit near) either raises inside the
block or calls `bail`: the fast engine then rebuilds the exact machine state at the start
of that cycle (`BlockInfo` says what was in flight) and lets the reference engine run it.
Nothing is mutated in a cycle before the last point where it can bail.

Register values are Python floats (`apacc.arith`, "Scalar values"); arithmetic is the
inlined `apacc.arith.ADD_SOURCE` / `MUL_SOURCE`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from apacc import arith
from apacc.backend.encoding import Cond, Seq, Type1, Type2
from apacc.errors import EncodingError
from apacc.machine import Machine
from apacc.sim.program import DecodedProgram

MAX_CYCLES = 256
_ENDS_BLOCK = frozenset({Seq.JUMP, Seq.CALL, Seq.RETURN, Seq.LOOP, Seq.LOAD_LC, Seq.HALT})


@dataclass(frozen=True)
class Slot:
    """An op in flight at a block boundary: its destination and the PC that issued it."""

    dest: int
    pc: int


Signature = tuple[tuple[Slot | None, ...], tuple[Slot | None, ...]]  # (AU line, MU line)


@dataclass
class Exit:
    """A way out of a block: to `pc` (None: the PC popped from the stack) with `signature`
    in flight, whose results are the local variables `values`."""

    pc: int | None
    signature: Signature
    values: tuple[str, ...]


@dataclass
class BlockInfo:
    """What the engine needs to resume or hand over at any cycle of the block.

    au_vars[i] / mu_vars[i] -- the local holding the result issued in cycle i (None: none)
    au_before[i] etc.       -- issues and type-1 words in cycles 0 .. i-1
    line_cycle[n]           -- the cycle that source line n belongs to
    """

    pc: int
    entry: Signature
    length: int = 0
    au_vars: list = field(default_factory=list)
    mu_vars: list = field(default_factory=list)
    au_dests: list = field(default_factory=list)
    mu_dests: list = field(default_factory=list)
    au_before: list = field(default_factory=lambda: [0])
    mu_before: list = field(default_factory=lambda: [0])
    type1_before: list = field(default_factory=lambda: [0])
    line_cycle: list = field(default_factory=list)
    exits: list = field(default_factory=list)
    loops: bool = False  # an exit leads back to `pc` with `entry` in flight


def entry_names(signature: Signature) -> list[str]:
    """Argument names of a block entered with `signature`, in order."""
    au, mu = signature
    return ([f"ia{k}" for k, s in enumerate(au) if s is not None]
            + [f"im{k}" for k, s in enumerate(mu) if s is not None])


class _Writer:
    """Source lines, each remembered with the cycle it belongs to (`BlockInfo.line_cycle`)."""

    def __init__(self, info: BlockInfo):
        self.lines: list[str] = []
        self.info = info
        self.cycle = 0
        info.line_cycle.append(0)  # line numbers start at 1

    def emit(self, text: str, indent: int = 2) -> None:
        for line in text.splitlines():
            self.lines.append("    " * indent + line)
            self.info.line_cycle.append(self.cycle)


def generate(program: DecodedProgram, machine: Machine, pc: int,
             entry: Signature) -> tuple[BlockInfo, str]:
    """The bookkeeping and the source of the block entered at `pc` with `entry` in flight.

    The source defines `block(<entry values>, *, _me=_ME, _nx=_NX)`: `_me` is this
    BlockInfo (for `bail`, `halt`, `lookup`), `_nx` the engine's list of the blocks each
    exit leads to, bound when the source is executed, so one code object serves every run."""
    info = BlockInfo(pc, entry)
    w = _Writer(info)
    wa, wm = machine.au_write_offset, machine.mu_write_offset
    keep = max(wa, wm) + 1  # result locals are reused after this many cycles
    params = ", ".join(entry_names(entry) + ["*", "_me=_ME", "_nx=_NX"])
    w.emit(f"def block({params}):", 0)
    w.emit("global pos, F, A, NAU, NMU, NT1, LC, T1F, T1L", 1)
    w.emit("R = _R; S = _S; out = _out", 1)
    loop_start = len(w.lines)
    w.emit("try:", 1)
    w.emit("ip = pos; f = F")
    w.emit("if A > AMAX - {length}: bail(_me, 0, locals())")
    length_line = len(w.lines) - 1

    def landing(i: int):
        """(AU (dest, local), MU (dest, local)) writing back at the end of cycle i."""
        out = []
        for off, vars_, dests, line, prefix in ((wa, info.au_vars, info.au_dests, entry[0], "ia"),
                                                (wm, info.mu_vars, info.mu_dests, entry[1], "im")):
            j = i - off
            if j >= 0:
                out.append((dests[j], vars_[j]) if vars_[j] is not None else None)
            else:
                slot = line[-j - 1]
                out.append((slot.dest, f"{prefix}{-j - 1}") if slot else None)
        return out

    i = 0
    while True:
        w.cycle = i
        at = pc + i
        if i == MAX_CYCLES or (i and at in program.labels):
            _exit(w, info, at, wa, wm)
            break
        ins = program.words[at] if at < len(program) else None
        if ins is None or isinstance(ins, EncodingError):
            w.emit(f"bail(_me, {i}, locals())")
            break
        au_land, mu_land = landing(i)
        ib = ins.ib if isinstance(ins, Type2) else None
        dests = [d[0] for d in (au_land, mu_land) if d] + ([ib] if ib is not None else [])
        if len(dests) > machine.rf_writes_per_cycle or len(set(dests)) < len(dests):
            w.emit(f"bail(_me, {i}, locals())")
            break
        if isinstance(ins, Type1):
            _type1(w, info, ins, i, keep)
        else:
            info.au_vars.append(None)
            info.mu_vars.append(None)
            info.au_dests.append(None)
            info.mu_dests.append(None)
        info.au_before.append(info.au_before[-1] + (isinstance(ins, Type1) and ins.au is not None))
        info.mu_before.append(info.mu_before[-1] + (isinstance(ins, Type1) and ins.mu is not None))
        info.type1_before.append(info.type1_before[-1] + isinstance(ins, Type1))
        final = isinstance(ins, Type2) and ins.seq in _ENDS_BLOCK
        if isinstance(ins, Type2):
            _type2_reads(w, ins, i, machine, final, info)
        for land in (au_land, mu_land):
            if land is not None:
                w.emit(f"R[{land[0]}] = {land[1]}")
        if au_land is not None:
            w.emit(f"f = {au_land[1]}")
        if ib is not None:
            w.emit(f"R[{ib}] = v")
        if final and isinstance(ins, Type2):  # (final implies a type-2 word)
            info.length = i + 1
            _sequence(w, info, ins, at, wa, wm, machine)
            break
        i += 1
    info.length = info.length or i
    w.lines[length_line] = w.lines[length_line].format(length=info.length)
    w.emit("except (TypeError, ArithmeticOverflow) as e:", 1)
    w.emit("bail(_me, _me.line_cycle[e.__traceback__.tb_lineno], locals())")
    if info.loops:
        _loop_in_place(w, loop_start)
    return info, "\n".join(w.lines) + "\n"


def _type1(w: _Writer, info: BlockInfo, ins: Type1, i: int, keep: int) -> None:
    for op, template, prefix, vars_, dests in (
            (ins.au, arith.ADD_SOURCE, "a", info.au_vars, info.au_dests),
            (ins.mu, arith.MUL_SOURCE, "m", info.mu_vars, info.mu_dests)):
        if op is None:
            vars_.append(None)
            dests.append(None)
            continue
        name = f"{prefix}{i % keep}"
        second = "x" if op.src2 == op.src1 else f"R[{op.src2}]"
        w.emit(f"x = R[{op.src1}]; y = {second}")
        w.emit(template.format(x="x", y="y", r=name))
        vars_.append(name)
        dests.append(op.dest)


def _type2_reads(w: _Writer, ins: Type2, i: int, machine: Machine, final: bool,
                 info: BlockInfo) -> None:
    """Everything of a type-2 word before its writes land, bail checks first."""
    if ins.ib is not None:
        w.emit(f"if ip >= n: bail(_me, {i}, locals())")
    if final and ins.seq != Seq.LOAD_LC:
        w.emit(f"taken = {_condition(ins, machine)}")
        if ins.seq == Seq.CALL:
            w.emit(f"if taken and len(STACK) >= {machine.pcs_depth - 1}: "
                   f"bail(_me, {i}, locals())")
        elif ins.seq == Seq.RETURN:
            w.emit(f"if taken and not STACK: bail(_me, {i}, locals())")
    if ins.ob is not None:
        w.emit(f"o = R[{ins.ob}]")
        w.emit("if o is None: raise TypeError")
        w.emit("out.append(o)")
        w.emit(f"if len(out) == NB: boundary(A + {i}, NAU + {info.au_before[i]}, "
               f"NMU + {info.mu_before[i]})")
    if ins.ib is not None:
        w.emit("v = S[ip]; ip += 1")


def _condition(ins: Type2, machine: Machine) -> str:
    """The condition as an expression, sampled at the start of the cycle.  With the
    default host the IB holds min(ib_depth, words left) and the OB is empty."""
    holds = {
        Cond.ALWAYS: "True",
        Cond.IB_FULL: f"n - ip >= {machine.ib_depth}",
        Cond.OB_FULL: "False",
        Cond.ADD_POS: "f > 0.0",
        Cond.ADD_NEG: "f < 0.0",
        Cond.ADD_ZERO: "f == 0.0",
        Cond.IB_EMPTY: "ip >= n",
        Cond.OB_EMPTY: "True",
    }[Cond(ins.cond)]
    return f"not ({holds})" if ins.invert else holds


def _exit_signature(info: BlockInfo, wa: int, wm: int) -> tuple[Signature, tuple[str, ...]]:
    """What is in flight after the block's `length` cycles, and the locals holding it."""
    n = info.length
    lines, values = [], []
    for off, vars_, dests, line, prefix in ((wa, info.au_vars, info.au_dests, info.entry[0], "ia"),
                                            (wm, info.mu_vars, info.mu_dests, info.entry[1], "im")):
        slots = []
        for k in range(off):
            j = n - 1 - k
            if j >= 0:
                slots.append(Slot(dests[j], info.pc + j) if vars_[j] is not None else None)
                if vars_[j] is not None:
                    values.append(vars_[j])
            else:
                slot = line[k - n]
                slots.append(slot)
                if slot is not None:
                    values.append(f"{prefix}{k - n}")
        lines.append(tuple(slots))
    # values must follow entry_names order: all AU slots, then all MU slots
    return (lines[0], lines[1]), tuple(values)


def _exit(w: _Writer, info: BlockInfo, to_pc: int | None, wa: int, wm: int,
          indent: int = 2, dynamic: str = "") -> None:
    if not info.length:
        info.length = w.cycle
    signature, values = _exit_signature(info, wa, wm)
    index = len(info.exits)
    issuing = [j for j in range(info.length) if info.type1_before[j + 1] > info.type1_before[j]]
    if issuing:
        w.emit(f"if T1F < 0: T1F = A + {issuing[0]}", indent)
        w.emit(f"T1L = A + {issuing[-1]}", indent)
    info.exits.append(Exit(to_pc, signature, values))
    tup = f"({', '.join(values)},)" if values else "()"
    counts = (("NAU", info.au_before), ("NMU", info.mu_before), ("NT1", info.type1_before))
    w.emit("; ".join([f"pos = ip; F = f; A += {info.length}"]
                     + [f"{name} += {before[info.length]}" for name, before in counts
                        if before[info.length]]), indent)
    if to_pc == info.pc and signature == info.entry:  # back to this block's start
        info.loops = True
        if values:
            w.emit(f"{', '.join(entry_names(signature))} = {', '.join(values)}", indent)
        w.emit("continue", indent)
        return
    target = f"lookup({dynamic}, _me, {index})" if dynamic else f"_nx[{index}]"
    w.emit(f"return {target}, {tup}", indent)


def _loop_in_place(w: _Writer, first: int) -> None:
    """Wrap the lines from `first` (the try statement) to the end in `while True:`: an
    exit back to the block's own start is then a `continue`, not a trip through the
    engine's trampoline (a tight loop runs many times faster)."""
    w.lines[first:] = ["    " + line for line in w.lines[first:]]
    w.lines.insert(first, "    while True:")
    w.info.line_cycle.insert(first + 1, 0)  # line_cycle[n] belongs to source line n


def _sequence(w: _Writer, info: BlockInfo, ins: Type2, at: int, wa: int, wm: int,
              machine: Machine) -> None:
    seq = ins.seq
    nxt = at + 1
    if seq == Seq.LOAD_LC:
        w.emit(f"LC = {ins.count}")
        _exit(w, info, nxt, wa, wm)
        return
    if seq == Seq.LOOP:
        w.emit(f"LC = (LC - 1) & {machine.lc_max}")
        w.emit("if LC:")
        _exit(w, info, ins.target, wa, wm, 3)
        _exit(w, info, nxt, wa, wm)
        return
    w.emit("if taken:")
    if seq == Seq.JUMP:
        _exit(w, info, ins.target, wa, wm, 3)
    elif seq == Seq.CALL:
        w.emit(f"STACK.append({nxt})", 3)
        _exit(w, info, ins.target, wa, wm, 3)
    elif seq == Seq.RETURN:
        _exit(w, info, None, wa, wm, 3, dynamic="STACK.pop()")
    else:  # HALT
        w.emit("halt(_me, locals())", 3)
    _exit(w, info, nxt, wa, wm)
