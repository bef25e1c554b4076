"""Doubling by the adder (docs/ir.md, "double")."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import networkx as nx

from apacc.ir import graph as ir
from apacc.ir.passes.lib.rewrite import Rewriter, known, remove_dead


@dataclass(frozen=True)
class DoubleToAdd:
    """x*2 -> x+x while the MU is the busier unit: a conversion moves one operation from
    the MU to the AU, so it is done only while MU ops exceed AU ops by two or more (then
    it lowers the larger of the two counts, the resource bound on the cycle count)."""

    name: ClassVar[str] = "double"

    def apply(self, g: nx.DiGraph, machine) -> nx.DiGraph:
        rw = Rewriter(g)
        counts = ir.op_counts(g)
        mu, au = counts["mul_ops"], counts["add_ops"]
        for n in ir.nodes_of(g, "mul"):
            if mu < au + 2:
                break
            a, b = ir.args(g, n)
            x = a if known(g, b) == 2.0 else b if known(g, a) == 2.0 else None
            if x is None:
                continue
            new = rw.add(x, x, ir.data(g, n)["span"])
            ir.replace_uses(g, n, new)
            mu, au = mu - 1, au + (new in rw.created)
        remove_dead(g)
        return g
