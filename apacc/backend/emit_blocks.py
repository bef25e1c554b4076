"""A verified block-program schedule -> program words (docs/blocks.md, "Program layout").

    0         prologue: `rK = ib` per constant and per state initial value (pool order)
    SP        the set-point block; its last word also carries `lc = N` (or `goto SP`
              when there is no tick block)
    TICK      the tick block; its last word also carries `loop TICK`
    TICK+Lt   `goto SP`

Within a block, cycle t is a type-1 word when an add or a multiply issues in it, else a
type-2 word with that cycle's IB read and OB write (as apacc/backend/emit.py does for a
single-block program); the control parts ride on the block's last word, which the
schedulers keep type 2.  The init stream holds the prologue's words in order.

The I/O map lists one whole set point: the set-point block's IB reads in read order, then
for each tick n = 1..N the tick block's as `NAME@n`; likewise the OB writes.  Metadata
`blocks` gives, per block, its address, words, repeat count and the unprefixed names in
order, and `states` each state's register and initial value (docs/container.md, "Block
programs").  One annotation per PM word names what the word does in source terms.
"""

from __future__ import annotations

from dataclasses import dataclass

import networkx as nx

from apacc.arith import values
from apacc.backend.emit import annotate, cycle_instruction, ops_by_cycle
from apacc.backend.encoding import Seq, Type2, encode
from apacc.backend.image import Image
from apacc.ir import graph as ir
from apacc.ir.blocks import is_state, state_of
from apacc.machine import APAC, Machine
from apacc.sched.blocks import BlockSchedule, ProgramSchedule


@dataclass(frozen=True)
class Layout:
    """Where everything is: word counts and addresses of a block program."""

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
        if self.tick is None:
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


def emit_block_program(program: ProgramSchedule, machine: Machine = APAC,
                       metadata: dict | None = None) -> tuple[Image, list[str], Layout]:
    """The image of a verified `ProgramSchedule`, one annotation per PM word, the layout."""
    layout = layout_of(program)
    pm: list[int] = []
    notes: list[str] = []
    for p in program.pool.loads:
        pm.append(encode(Type2(ib=p.register)))
        value = f"{float(values(p.load)):.9g}"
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
    states = [{"name": p.name, "register": p.register,
               "init": None if p.load is None else float(values(p.load))}
              for p in program.pool.entries if p.what == "state"]
    image = Image(
        pm=tuple(pm),
        init=tuple(p.load for p in program.pool.loads),
        inputs=tuple(io_in),
        outputs=tuple(io_out),
        metadata={**(metadata or {}), "blocks": blocks, "states": states},
    )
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
        notes.append(annotate(g, word, what if last else "", updated, _name))


def _name(g: nx.DiGraph, n: int) -> str:
    name = g.nodes[n]["name"]
    return state_of(name) if is_state(name) else name
