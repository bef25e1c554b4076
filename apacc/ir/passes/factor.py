"""Factoring of common terms (docs/ir.md, "factor")."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import networkx as nx

from apacc.ir import graph as ir
from apacc.ir.passes.lib.rewrite import Rewriter, measure, pays, remove_dead, replace_if
from apacc.ir.passes.lib.sums import shared_pairs, variants
from apacc.ir.passes.lib.terms import is_interior_add


@dataclass(frozen=True)
class FactorCommonTerms:
    """a*c + b*c -> (a+b)*c where it saves multiplies.  Each sum is flattened into terms
    coefficient * product of factors; like terms merge (x*c1 + x*c2 -> x*(c1+c2), the
    coefficients added in float64); then the factor (a node, or a constant coefficient)
    shared by the most terms is taken out of them, and the rest recursively.  Terms are
    seen three ways: through exclusive products only; also through shared products of
    inputs and constants and shared x*c; and, in addition, with exclusive sums inside
    products multiplied out (w2*(w1*r2 - w2*r1) -> r2*w1*w2 - r1*w2*w2), up to
    `expand_limit` terms.  Each view is rebuilt taking first each of the `lookahead` most
    shared factors.  The cheapest rebuild is kept if it saves MU operations, or as many
    and fewer adds.  A product of two factors that the multiplied-out views of several
    sums contain is charged only its share (with `anticipate`: the first sum to build
    w1*w2 builds it for all), and a negation `neg_cost`."""

    name: ClassVar[str] = "factor"
    lookahead: int = 1
    expand_limit: int = 24
    anticipate: bool = True
    neg_cost: float = 1.0

    def apply(self, g: nx.DiGraph, machine) -> nx.DiGraph:
        rw = Rewriter(g)
        roots = [n for n in ir.topological(g)
                 if ir.op(g, n) == "add" and not is_interior_add(g, n)]
        expanded: dict[int, list] = {}  # root -> its "expand" terms, until g changes
        shared = shared_pairs(g, roots, self.expand_limit, expanded) if self.anticipate else {}

        def weight(h: nx.DiGraph, n: int) -> float:
            if ir.op(h, n) != "mul":
                return 1.0
            a, b = sorted(ir.args(h, n))
            return 1.0 / shared.get((a, b), 1)

        for n in roots:
            if n not in g or ir.op(g, n) != "add" or is_interior_add(g, n):
                continue
            builds = variants(g, n, self.lookahead, self.expand_limit, expanded.get(n))
            costs = [measure(g, rw, n, b, weight, self.neg_cost) for b in builds]
            best = min(range(len(builds)), key=lambda i: costs[i])
            # measured on this very graph: a rebuild that does not pay is not tried again
            if pays(costs[best]) and replace_if(g, rw, n, builds[best], pays, weight,
                                                self.neg_cost)[0]:
                expanded.clear()  # g changed: every root's terms may have
        remove_dead(g)
        return g
