"""Reassociation of constant factors (docs/ir.md, "reassociate")."""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial
from typing import ClassVar

import networkx as nx

from apacc.ir import graph as ir
from apacc.ir.passes.lib.rewrite import Rewriter, pays, remove_dead, replace_if, use_count
from apacc.ir.passes.lib.terms import build_product, product_factors


def is_product_root(g: nx.DiGraph, n: int) -> bool:
    """A mul that is not an exclusive operand of another mul (through negs)."""
    if ir.op(g, n) != "mul":
        return False
    while use_count(g, n) == 1:
        (n,) = g.successors(n)
        if ir.op(g, n) == "mul":
            return False
        if ir.op(g, n) != "neg":
            return True
    return True


@dataclass(frozen=True)
class ReassociateConstants:
    """c1*(c2*x) -> (c1*c2)*x: every product, seen through its exclusive muls (and through
    shared x*c when that pays), gets one constant coefficient, the float64 product of its
    non-opaque constants and signs; opaque factors are grouped first so equal parameter
    products are shared.  A rewrite is kept only if it does not add operations."""

    name: ClassVar[str] = "reassociate"

    def apply(self, g: nx.DiGraph, machine) -> nx.DiGraph:
        rw = Rewriter(g)
        for n in ir.topological(g):
            if n not in g or not is_product_root(g, n):
                continue
            span = ir.data(g, n)["span"]
            for through_scaled in (False, True):
                coef, factors = product_factors(g, n, through_scaled)
                build = partial(build_product, coef=coef, factors=factors, span=span)
                accept = (lambda d: d <= (0, 0)) if not through_scaled else pays
                if replace_if(g, rw, n, build, accept)[0]:
                    break
        remove_dead(g)
        return g
