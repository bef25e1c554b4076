"""Doubling by the multiplier (docs/ir.md, "undouble")."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import networkx as nx

from apacc.ir import graph as ir
from apacc.ir.passes.lib.rewrite import Rewriter, remove_dead
from apacc.ir.passes.unitload import lowers_load, unit_counts


@dataclass(frozen=True)
class AddToMul:
    """x+x -> x*2 while the AU is the busier unit: the reverse of `double`.  Each
    conversion moves one operation from the AU to the MU, so it is made only while it
    lowers max(MU, AU) (apacc/ir/passes/unitload.py), that is while AU operations exceed
    MU operations by two or more; a graph whose MU is the bottleneck is left alone."""

    name: ClassVar[str] = "undouble"

    def apply(self, g: nx.DiGraph, machine) -> nx.DiGraph:
        rw = Rewriter(g)
        mu, au = unit_counts(g)
        for n in ir.nodes_of(g, "add"):
            a, b = ir.args(g, n)
            if a != b or not lowers_load(mu, au, (1, -1)):
                continue
            new = rw.mul(a, rw.const(2.0, span=ir.data(g, n)["span"]), ir.data(g, n)["span"])
            ir.replace_uses(g, n, new)
            mu, au = mu + (new in rw.created), au - 1
        remove_dead(g)
        return g
