"""A verified program schedule -> program words (docs/scheduling.md, "From schedule to
words"; docs/blocks.md, "Program layout").

    0         prologue: `rK = ib` per constant and per state initial value (pool order)
    SP        the set-point block; its last word also carries `lc = N` (or `goto SP`
              when there is no tick block)
    TICK      the tick block; its last word also carries `loop TICK`
    TICK+Lt   `goto SP`

Within a block, cycle t is a type-1 word when an add or a multiply issues in it
(`rD = rA + rB | rD = rA * rB`), else a type-2 word with that cycle's IB read and OB
write (docs/isa.md, "Word formats"); the control parts ride on the block's last word,
which the schedulers keep type 2.  The init stream holds the prologue's words in order.

The I/O map lists one whole set point: the set-point block's IB reads in read order, then
for each tick n = 1..N the tick block's as `NAME@n`; likewise the OB writes.  A program
with runtime structure (a state or a tick block) also gets metadata `blocks` -- per
block, its address, words, repeat count and the unprefixed names in order -- and `states`,
each state's register and initial value (docs/container.md, "Block programs"); a plain
program has neither and reads back as one set-point block (apacc/backend/blockmap.py).
Beside the image comes one annotation per PM word naming what the word does in source
terms: the source line (from the node's span) of each add and multiply, the names read
and written, the state an op lands in, and the constant (as written) or state loaded.
`check_layout` checks the emitted control words against the layout.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Mapping
from dataclasses import dataclass

import networkx as nx

from apacc.arith import values
from apacc.backend.encoding import AluOp, Seq, Type1, Type2, decode, encode
from apacc.backend.image import Image
from apacc.errors import ScheduleError
from apacc.ir import graph as ir
from apacc.ir.blocks import is_state, state_of
from apacc.machine import APAC, Machine
from apacc.sched.program import BlockSchedule, ProgramSchedule
from apacc.sched.schedule import Schedule


@dataclass(frozen=True)
class Layout:
    """Where everything is: word counts and addresses of a program."""

    prologue: int
    setpoint: int
    setpoint_end: int
    tick: int | None
    tick_end: int | None
    repeat: int
    words: int

    def cycles_per_setpoint(self) -> int:
        """Issued words per set point: the set-point block, N ticks, the jump back
        (refresh cycles not counted)."""
        setpoint = self.setpoint_end - self.setpoint + 1
        if self.tick is None or self.tick_end is None:
            return setpoint
        return setpoint + self.repeat * (self.tick_end - self.tick + 1) + 1


def layout_of(program: ProgramSchedule) -> Layout:
    prologue = len(program.pool.loads)
    sp = program.blocks[0].schedule.length
    if len(program.blocks) == 1:
        return Layout(prologue, prologue, prologue + sp - 1, None, None, 0, prologue + sp)
    tick = program.blocks[1]
    start = prologue + sp
    return Layout(prologue, prologue, prologue + sp - 1, start, start + tick.schedule.length - 1,
                  tick.repeat, start + tick.schedule.length + 1)


def emit_program(program: ProgramSchedule, machine: Machine = APAC,
                 metadata: dict | None = None) -> tuple[Image, list[str], Layout]:
    """The image of a verified `ProgramSchedule`, one annotation per PM word, the layout;
    the control words are checked against the layout (`check_layout`)."""
    layout = layout_of(program)
    pm: list[int] = []
    notes: list[str] = []
    for p in program.pool.loads:
        pm.append(encode(Type2(ib=p.register)))
        value = f"{float(values(p.load)) if p.value is None else p.value:.9g}"
        if p.what == "state":
            notes.append(f"state {p.name} = {value}")
        else:
            notes.append(f"constant {p.name} = {value}" if p.name else f"constant {value}")
    ends = [(Seq.LOAD_LC, 0, layout.repeat, f"load LC: {layout.repeat} ticks")
            if layout.tick is not None
            else (Seq.JUMP, layout.setpoint, 0, "next set point"),
            (Seq.LOOP, layout.tick, 0, "next tick")]
    io_in, io_out, blocks = [], [], []
    for b, end in zip(program.blocks, ends, strict=False):
        address = len(pm)
        _emit_block(b, end, pm, notes)
        reads, writes = _transfers(b)
        blocks.append({"name": b.name, "address": address, "words": b.schedule.length,
                       "repeat": b.repeat, "inputs": reads, "outputs": writes})
        runs = range(1, b.repeat + 1) if b is not program.blocks[0] else [None]
        for n in runs:
            io_in += [name if n is None else f"{name}@{n}" for name in reads]
            io_out += [name if n is None else f"{name}@{n}" for name in writes]
    if layout.tick is not None:
        pm.append(encode(Type2(seq=Seq.JUMP, target=layout.setpoint)))
        notes.append("next set point")
    metadata = dict(metadata or {})
    if program.streamed:  # docs/container.md, "streamed"
        word = dict(program.streamed)
        metadata["streamed"] = [{"position": i, "name": name, "word": word[name]}
                                for i, name in enumerate(io_in) if name in word]
        io_in = [name for name in io_in if name not in word]
    if program.runtime:
        metadata["blocks"] = blocks
        metadata["states"] = [{"name": p.name, "register": p.register,
                               "init": None if p.load is None else float(values(p.load))}
                              for p in program.pool.entries if p.what == "state"]
    image = Image(pm=tuple(pm), init=tuple(p.load for p in program.pool.loads
                                           if p.load is not None),
                  inputs=tuple(io_in), outputs=tuple(io_out), metadata=metadata)
    check_layout(image, layout, machine)
    return image, notes, layout


def _transfers(b: BlockSchedule) -> tuple[list[str], list[str]]:
    """The block's IB-read and OB-write names, in cycle order."""
    g, cycle = b.graph, b.schedule.cycle
    order = sorted(cycle, key=lambda n: (cycle[n], n))
    return ([g.nodes[n]["name"] for n in order if ir.op(g, n) == "input"],
            [g.nodes[n]["name"] for n in order if ir.op(g, n) == "output"])


def _emit_block(b: BlockSchedule, end: tuple, pm: list[int], notes: list[str]) -> None:
    g, s = b.graph, b.schedule
    reg = s.register
    at = ops_by_cycle(g, s)
    seq, target, count, what = end
    updated = {n: x for x, n in b.writers.items()}
    for t in range(s.length):
        word = at.get(t, {})
        last = t == s.length - 1
        pm.append(encode(cycle_instruction(g, word, reg, *((seq, target, count) if last
                                                           else (Seq.NEXT, 0, 0)))))
        notes.append(annotate(g, word, what if last else "", updated))


def _name(g: nx.DiGraph, n: int) -> str:
    name = g.nodes[n]["name"]
    return state_of(name) if is_state(name) else name


def ops_by_cycle(g: nx.DiGraph, schedule: Schedule) -> dict[int, dict[str, int]]:
    """Block cycle -> {op kind: node} of what issues in it (at most one of each kind)."""
    at: dict[int, dict[str, int]] = defaultdict(dict)
    for n, t in schedule.cycle.items():
        at[t][ir.op(g, n)] = n
    return at


def cycle_instruction(g: nx.DiGraph, word: dict[str, int], reg, seq: Seq, target: int,
                      count: int) -> Type1 | Type2:
    """The instruction of one block cycle (docs/scheduling.md, "What a schedule is"): a
    type-1 word if an add or a mul issues, else a type-2 word with the cycle's IB read and
    OB write and the sequencing part `seq`, `target`, `count` (the block's last word)."""
    if "add" in word or "mul" in word:
        return Type1(au=_alu(g, word.get("add"), reg), mu=_alu(g, word.get("mul"), reg))
    return Type2(ib=reg[word["input"]] if "input" in word else None,
                 ob=reg[ir.args(g, word["output"])[0]] if "output" in word else None,
                 seq=seq, target=target, count=count)


def _alu(g: nx.DiGraph, n: int | None, reg) -> AluOp | None:
    if n is None:
        return None
    a, b = ir.args(g, n)
    return AluOp(reg[a], reg[b], reg[n])


def source_of(g: nx.DiGraph, n: int) -> str:
    """Where node n came from, for listings: `file:line label`."""
    span = g.nodes[n]["span"]
    if span is None:
        return f"{ir.op(g, n)} node {n}"
    where = f"{span.file}:{span.line}"
    return f"{where} {span.label}" if span.label else where


def annotate(g: nx.DiGraph, word: dict[str, int], control: str,
             updated: Mapping[int, str]) -> str:
    """The listing comment of one cycle: the source of its ops, the values it reads and
    writes, the state each op's result lands in (`updated`: node -> state), and `control`
    (what the last word does)."""
    parts: list[str] = []
    for kind in ("add", "mul"):
        if kind in word and source_of(g, word[kind]) not in parts:
            parts.append(source_of(g, word[kind]))
    if "input" in word:
        parts.append(f"read {_name(g, word['input'])}")
    if "output" in word:
        parts.append(f"write {_name(g, word['output'])}")
    for kind in ("input", "add", "mul"):
        if word.get(kind) in updated:
            parts.append(f"-> state {updated[word[kind]]}")
    if control:
        parts.append(control)
    return "; ".join(parts)


def check_layout(image: Image, layout, machine: Machine = APAC) -> None:
    """Raise `ScheduleError` unless the emitted control words are those of `layout` (an
    `apacc.backend.emit.Layout`): the last set-point word loads LC with the repeat
    count (or jumps back without a tick block), the last tick word loops to the tick block,
    the word after it jumps to the set-point block, and nothing else branches."""
    problems = []
    expected = {layout.setpoint_end: (Seq.LOAD_LC, 0, layout.repeat) if layout.tick is not None
                else (Seq.JUMP, layout.setpoint, 0)}
    if layout.tick is not None:
        expected[layout.tick_end] = (Seq.LOOP, layout.tick, 0)
        expected[layout.tick_end + 1] = (Seq.JUMP, layout.setpoint, 0)
    for pc, raw in enumerate(image.pm):
        ins = decode(raw)
        seq = (Seq(ins.seq), ins.target, ins.count) if isinstance(ins, Type2) else None
        want = expected.get(pc)
        if want is None:
            if seq is not None and seq[0] != Seq.NEXT:
                problems.append(f"word {pc}: unexpected {seq[0].name.lower()}")
        elif isinstance(ins, Type1) or seq != want:
            problems.append(f"word {pc}: expected {want[0].name.lower()} (target {want[1]}, "
                            f"count {want[2]}), found {seq}")
    if len(image.pm) != layout.words:
        problems.append(f"the image has {len(image.pm)} words, the layout {layout.words}")
    if len(image.pm) > machine.pm_words:
        problems.append(f"{len(image.pm)} words; the PM holds {machine.pm_words}")
    if problems:
        raise ScheduleError("invalid block program words:\n  " + "\n  ".join(problems))
