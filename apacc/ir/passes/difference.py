"""Differences from a negated sum (docs/ir.md, "difference")."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import networkx as nx

from apacc.ir import graph as ir
from apacc.ir.passes.lib.rewrite import Rewriter, Transaction, known
from apacc.ir.passes.unitload import lowers_load, unit_counts


@dataclass(frozen=True)
class DifferenceFromSum:
    """x + neg(y) -> -(x + y) + (x + x) when -(x + y) is in the graph, as neg(x + y) or
    as neg(x) + neg(y) (which becomes neg(x + y)), while that lowers max(MU, AU)
    (apacc/ir/passes/unitload.py), the negations that become dead counted as the MU
    multiplies by -1 they are once lowered.  The per-angle values of `gauss`, s - c and
    -(c + s) of one joint, are the case it is for: each angle then needs one negation,
    not two, and one more add (s + s).  The difference is ready one add later (the sum,
    its negation, then the add)."""

    name: ClassVar[str] = "difference"

    def apply(self, g: nx.DiGraph, machine) -> nx.DiGraph:
        rw = Rewriter(g)
        mu, au = unit_counts(g)
        for n in ir.nodes_of(g, "add"):
            for x, y, negated_sum in _candidates(g, rw, n):
                tx = Transaction(g, rw)
                span = ir.data(g, n)["span"]
                if ir.op(g, negated_sum) == "add":  # neg(x) + neg(y): one negation
                    new_sum = rw.neg(rw.add(x, y, span), span)
                    tx.replace(negated_sum, new_sum)
                    negated_sum = new_sum
                tx.replace(n, rw.add(negated_sum, rw.add(x, x, span), span))
                delta = tx.delta()
                if lowers_load(mu, au, delta):
                    tx.commit()
                    mu, au = mu + int(delta[0]), au + int(delta[1])
                    break
                tx.undo()
        return g


def _candidates(g: nx.DiGraph, rw: Rewriter, n: int) -> list[tuple[int, int, int]]:
    """(x, y, a node computing -(x + y)) for each reading of the sum n as x + neg(y), x
    not a known constant: neg(x + y) if the graph has it, else neg(x) + neg(y)."""
    if n not in g:
        return []
    found = []
    a, b = ir.args(g, n)
    for x, m in ((a, b), (b, a)):
        if ir.op(g, m) != "neg" or known(g, x) is not None:
            continue
        (y,) = ir.args(g, m)
        if y == x:
            continue
        total = rw.find("add", (x, y))
        negated = rw.find("neg", (total,)) if total is not None else None
        if negated is None:
            minus_x = rw.find("neg", (x,))
            negated = rw.find("add", (minus_x, m)) if minus_x is not None else None
        if negated is not None and negated != n:
            found.append((x, y, negated))
    return found
