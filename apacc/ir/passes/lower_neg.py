"""Lowering of negations to multiplies (docs/ir.md, "lower-neg")."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import networkx as nx

from apacc.ir import graph as ir
from apacc.ir.passes.lib.rewrite import Rewriter, remove_dead


@dataclass(frozen=True)
class LowerNeg:
    """neg x -> mul(x, const -1.0): the APAC has no negate, so a negation is one MU
    multiply by a register holding -1.  Afterwards the graph has only input, const, add,
    mul and output nodes, which is what the scheduler accepts."""

    name: ClassVar[str] = "lower-neg"

    def apply(self, g: nx.DiGraph, machine) -> nx.DiGraph:
        rw = Rewriter(g)
        for n in ir.nodes_of(g, "neg"):
            span = ir.data(g, n)["span"]
            (x,) = ir.args(g, n)
            ir.replace_uses(g, n, rw.mul(x, rw.const(-1.0, span=span), span))
        remove_dead(g)
        return g
