"""Tree-height reduction (docs/ir.md, "balance")."""

from __future__ import annotations

import heapq
from dataclasses import dataclass
from typing import ClassVar

import networkx as nx

from apacc.ir import graph as ir
from apacc.ir.passes.lib.rewrite import Rewriter, remove_dead, use_count


def latency(machine, kind: str) -> int:
    """Cycles from issue until a reader can use the result (the machine's table); a neg
    becomes a multiply (lower-neg); leaves count from 0."""
    if kind in ("add", "mul", "neg"):
        return machine.latency("mul" if kind == "neg" else kind)
    return 0


def ready_times(g: nx.DiGraph, machine) -> dict[int, int]:
    """Earliest cycle each value could exist with unbounded units: the critical path."""
    t: dict[int, int] = {}
    for n in ir.topological(g):
        a = ir.args(g, n)
        t[n] = max((t[x] for x in a), default=0) + latency(machine, ir.op(g, n))
    return t


def chain_leaves(g: nx.DiGraph, root: int) -> list[int]:
    """Operands of the chain of one associative op rooted at `root`, through exclusive
    nodes of the same op, left to right (a repeated operand appears repeatedly)."""
    kind = ir.op(g, root)
    out: list[int] = []
    for a in ir.args(g, root):
        if ir.op(g, a) == kind and use_count(g, a) == 1:
            out.extend(chain_leaves(g, a))
        else:
            out.append(a)
    return out


@dataclass(frozen=True)
class TreeHeightReduction:
    """Chains of + and of * are rebuilt as trees of least height: the operands, weighted
    by the cycle their value is ready (each result takes the machine's AU or MU latency),
    are combined earliest two first (Huffman's rule, optimal for max-plus).  Operation
    counts do not change; a chain is rebuilt only when its result gets ready sooner."""

    name: ClassVar[str] = "balance"

    def apply(self, g: nx.DiGraph, machine) -> nx.DiGraph:
        rw = Rewriter(g)
        t = ready_times(g, machine)
        for n in ir.topological(g):
            if n not in g:
                continue
            kind = ir.op(g, n)
            t[n] = max((t[x] for x in ir.args(g, n)), default=0) + latency(machine, kind)
            if kind not in ("add", "mul") or self._interior(g, n):
                continue
            leaves = chain_leaves(g, n)
            if len(leaves) < 3:
                continue
            mark = len(rw.created)
            new, ready = self._huffman(rw, kind, leaves, t, latency(machine, kind),
                                       ir.data(g, n)["span"])
            if ready < t[n]:
                ir.replace_uses(g, n, new)
                remove_dead(g, [n])
                t[n] = ready
            else:
                remove_dead(g, rw.created[mark:])
        remove_dead(g)
        return g

    @staticmethod
    def _interior(g: nx.DiGraph, n: int) -> bool:
        if use_count(g, n) != 1:
            return False
        (u,) = g.successors(n)
        return ir.op(g, u) == ir.op(g, n)

    @staticmethod
    def _huffman(rw: Rewriter, kind: str, leaves: list[int], t: dict[int, int], lat: int,
                 span) -> tuple[int, int]:
        heap = [(t[x], i, x) for i, x in enumerate(leaves)]
        heapq.heapify(heap)
        order = len(heap)
        while len(heap) > 1:
            ta, _, a = heapq.heappop(heap)
            tb, _, b = heapq.heappop(heap)
            node = rw.make(kind, (a, b), span)
            t[node] = max(ta, tb) + lat
            heapq.heappush(heap, (t[node], order, node))
            order += 1
        ready, _, node = heap[0]
        return node, ready
