"""Algebraic identities (docs/ir.md, "identities")."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import networkx as nx

from apacc.ir import graph as ir
from apacc.ir.passes.lib.rewrite import Rewriter, known, remove_dead


@dataclass(frozen=True)
class AlgebraicIdentities:
    """x*0 -> 0, x*1 -> x, x*-1 -> neg x, x+0 -> x, neg neg x -> x, x + neg x -> 0, for
    non-opaque constants only (an opaque 0 or 1 is a register like any other)."""

    name: ClassVar[str] = "identities"

    def apply(self, g: nx.DiGraph, machine) -> nx.DiGraph:
        rw = Rewriter(g)
        for n in ir.topological(g):
            if n in g:
                new = self._simplify(g, rw, n)
                if new is not None and new != n:
                    ir.replace_uses(g, n, new)
        remove_dead(g)
        return g

    @staticmethod
    def _simplify(g: nx.DiGraph, rw: Rewriter, n: int) -> int | None:
        kind, a = ir.op(g, n), ir.args(g, n)
        span = ir.data(g, n)["span"]
        if kind == "neg" and ir.op(g, a[0]) == "neg":
            return ir.args(g, a[0])[0]
        if kind not in ("add", "mul"):
            return None
        for x, c in ((a[0], a[1]), (a[1], a[0])):
            v = known(g, c)
            if kind == "mul" and v == 0.0:
                return rw.const(0.0, span=span)
            if v == (1.0 if kind == "mul" else 0.0):
                return x
            if kind == "mul" and v == -1.0:
                return rw.neg(x, span)
        if kind == "add" and any(ir.op(g, x) == "neg" and ir.args(g, x)[0] == y
                                 for x, y in ((a[0], a[1]), (a[1], a[0]))):
            return rw.const(0.0, span=span)
        return None
