"""Admission: refuse, before any scheduling, a program that cannot or need not be
scheduled (docs/isa.md, "Limits").

- A program with no outputs computes nothing the host can see (an empty file, a file of
  comments, a program whose results are all dead): an error, not an empty `.bin`.
- A program whose words cannot fit the PM however it is scheduled: every add and multiply
  needs a type-1 word (one AU and one MU issue each), every IB read and every OB write a
  type-2 word (at most one of each a word; docs/isa.md, "Word formats"; a state lives in
  a register and moves nothing), so a block needs
  at least max(adds, muls) + max(IB reads, OB writes) words, and at least its longest chain
  of dependent adds and multiplies (each waits for its operand's latency) plus its last
  word and the branch; the blocks' sum above the PM size is refused at once, in time linear
  in the program, instead of after a schedule.
- A constant register whose value does not fit in float32 (folding in the IR passes can
  make one the frontend did not see).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable

import networkx as nx

from apacc.arith import FLOAT32_MAX
from apacc.errors import ScheduleError
from apacc.ir import graph as ir
from apacc.ir.blocks import is_transfer
from apacc.machine import TYPE1_OPS, Machine


def words_lower_bound(g: nx.DiGraph, machine: Machine) -> int:
    """PM words the block `g` needs at least, whatever the schedule (module docstring):
    its operation count, and its longest chain of dependent adds and multiplies."""
    ops = Counter(d["op"] for _, d in g.nodes(data=True)
                  if d["op"] not in ("input", "output") or is_transfer(d.get("name")))
    return max(max(ops["add"], ops["mul"]) + max(ops["input"], ops["output"]),
               longest_chain(g, machine))


def longest_chain(g: nx.DiGraph, machine: Machine) -> int:
    """Cycles from the first to the last word of the longest chain of dependent adds and
    multiplies, plus its last word and the branch after it: each op issues at least its
    operand's latency after the op it reads (inputs and states ignored, so the bound holds
    whatever the block reads)."""
    issue: dict[int, int] = {}
    for n in ir.topological(g):
        d = g.nodes[n]
        if d["op"] in TYPE1_OPS:
            issue[n] = max((issue[a] + machine.latency(g.nodes[a]["op"])
                            for a in d["args"] if a in issue), default=0)
    return max(issue.values(), default=-2) + 2


def admit_outputs(g: nx.DiGraph, machine: Machine, filename: str) -> None:
    """Before the passes (which keep every output): more OB writes than PM words can never
    fit, and the passes on such a program would only waste time."""
    outputs = sum(1 for _, d in g.nodes(data=True)
                  if d["op"] == "output" and is_transfer(d.get("name")))
    if outputs > machine.pm_words:
        raise ScheduleError(f"{filename}: error: the program has {outputs} outputs; each "
                            f"needs its own OB word and the PM holds {machine.pm_words}")


def admit(graphs: Iterable[nx.DiGraph], machine: Machine, filename: str) -> None:
    """`ScheduleError` ("FILE: error: ...") unless the blocks' graphs can make a program."""
    graphs = list(graphs)
    outputs = sum(1 for g in graphs for _, d in g.nodes(data=True)
                  if d["op"] == "output" and is_transfer(d.get("name")))
    if not outputs:
        raise ScheduleError(f"{filename}: error: the program has no outputs, so it computes "
                            "nothing (declare one with 'output y' and assign it)")
    for g in graphs:
        for _, d in g.nodes(data=True):
            if d["op"] == "const" and not abs(d["value"]) <= FLOAT32_MAX:
                raise ScheduleError(f"{filename}: error: the constant {d['value']:g} does not "
                                    f"fit in the APAC's float32 (largest magnitude "
                                    f"{FLOAT32_MAX:.8g})")
    need = sum(words_lower_bound(g, machine) for g in graphs)
    if need > machine.pm_words:
        chain = sum(longest_chain(g, machine) for g in graphs)
        why = (f"its longest chain of dependent adds and multiplies takes {chain} cycles"
               if chain == need else "adds or multiplies, plus IB and OB transfers")
        raise ScheduleError(f"{filename}: error: the program needs at least {need} words "
                            f"({why}); the PM holds {machine.pm_words}")
