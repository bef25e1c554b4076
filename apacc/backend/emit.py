"""A verified schedule -> program words (docs/scheduling.md, "From schedule to words").

The program is a prologue and a loop body (docs/isa.md, "Word formats"):

- prologue: one type-2 word `rK = ib` per constant, in `Schedule.constants` order; the
  init stream holds the constants' float32 words (`arith.words`) in the same order;
- body, from address P = number of constants: cycle t is a type-1 word when an add or a
  multiply issues in it (`rD = rA + rB | rD = rA * rB`), else a type-2 word with the IB
  read and OB write of that cycle; the last word also carries `goto P`.

The I/O map lists the inputs in IB-read order and the outputs in OB-write order.  Beside
the image comes one annotation per PM word naming what the word does in source terms:
the source line (from the node's span) of each add and multiply, the names read and
written, and the constant loaded.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Callable, Mapping

import networkx as nx

from apacc.arith import words
from apacc.backend.encoding import AluOp, Seq, Type1, Type2, encode
from apacc.backend.image import Image
from apacc.ir import graph as ir
from apacc.machine import APAC, Machine
from apacc.sched.schedule import Schedule


def emit_program(g: nx.DiGraph, schedule: Schedule, machine: Machine = APAC,
                 metadata: dict | None = None) -> tuple[Image, list[str]]:
    """The image of `schedule` (registers assigned) and one annotation per PM word."""
    holders = [*schedule.constants, *(n for n in schedule.cycle if ir.op(g, n) != "output")]
    if any(n not in schedule.register for n in holders):
        raise ValueError("emit_program needs a schedule with registers assigned")
    reg = schedule.register
    pm, notes = [], []
    for c in schedule.constants:
        pm.append(encode(Type2(ib=reg[c])))
        notes.append(f"constant {_constant_name(g, c)}")
    start = len(pm)
    at = ops_by_cycle(g, schedule)
    for t in range(schedule.length):
        word = at.get(t, {})
        branch = t == schedule.length - 1
        pm.append(encode(cycle_instruction(g, word, reg, *((Seq.JUMP, start, 0) if branch
                                                           else (Seq.NEXT, 0, 0)))))
        notes.append(annotate(g, word, "next set point" if branch else ""))
    order = sorted(schedule.cycle, key=lambda n: (schedule.cycle[n], n))
    image = Image(
        pm=tuple(pm),
        init=tuple(int(w) for c in schedule.constants for w in words(g.nodes[c]["value"])),
        inputs=tuple(g.nodes[n]["name"] for n in order if ir.op(g, n) == "input"),
        outputs=tuple(g.nodes[n]["name"] for n in order if ir.op(g, n) == "output"),
        metadata=dict(metadata or {}),
    )
    return image, notes


def ops_by_cycle(g: nx.DiGraph, schedule: Schedule) -> dict[int, dict[str, int]]:
    """Body cycle -> {op kind: node} of what issues in it (at most one of each kind)."""
    at: dict[int, dict[str, int]] = defaultdict(dict)
    for n, t in schedule.cycle.items():
        at[t][ir.op(g, n)] = n
    return at


def cycle_instruction(g: nx.DiGraph, word: dict[str, int], reg, seq: Seq, target: int,
                      count: int) -> Type1 | Type2:
    """The instruction of one body cycle (docs/scheduling.md, "What a schedule is"): a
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


def _constant_name(g: nx.DiGraph, c: int) -> str:
    d = g.nodes[c]
    value = f"{d['value']:.9g}"
    return f"{d['name']} = {value}" if d["name"] else value


def source_of(g: nx.DiGraph, n: int) -> str:
    """Where node n came from, for listings: `file:line label`."""
    span = g.nodes[n]["span"]
    if span is None:
        return f"{ir.op(g, n)} node {n}"
    where = f"{span.file}:{span.line}"
    return f"{where} {span.label}" if span.label else where


def annotate(g: nx.DiGraph, word: dict[str, int], control: str = "",
             updated: Mapping[int, str] | None = None,
             name_of: Callable[[nx.DiGraph, int], str] | None = None) -> str:
    """The listing comment of one cycle: the source of its ops, the values it reads and
    writes (named by `name_of`, default the node's name), the state each op's result
    lands in (`updated`: node -> state), and `control` (what the last word does)."""
    name_of = name_of or (lambda graph, n: graph.nodes[n]["name"])
    updated = updated or {}
    parts: list[str] = []
    for kind in ("add", "mul"):
        if kind in word and source_of(g, word[kind]) not in parts:
            parts.append(source_of(g, word[kind]))
    if "input" in word:
        parts.append(f"read {name_of(g, word['input'])}")
    if "output" in word:
        parts.append(f"write {name_of(g, word['output'])}")
    for kind in ("input", "add", "mul"):
        if word.get(kind) in updated:
            parts.append(f"-> state {updated[word[kind]]}")
    if control:
        parts.append(control)
    return "; ".join(parts)
