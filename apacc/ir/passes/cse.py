"""Common-subexpression elimination (docs/ir.md, "cse")."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import networkx as nx

from apacc.ir import graph as ir
from apacc.ir.passes.lib.rewrite import const_key, remove_dead


@dataclass(frozen=True)
class CommonSubexpressions:
    """Two nodes computing the same op of the same operands become one; + and * commute,
    so a*b and b*a are one node.  Consts merge when their float64 values are
    bit-identical and their opacity is the same; opaque consts merge only when they
    also have the same name (two parameters that happen to be equal stay two).  The
    lower id survives, so its span and name are kept."""

    name: ClassVar[str] = "cse"

    def apply(self, g: nx.DiGraph, machine) -> nx.DiGraph:
        seen: dict[tuple, int] = {}
        for n in ir.topological(g):
            key = self._key(g, n)
            if key is None:
                continue
            first = seen.setdefault(key, n)
            if first != n:
                ir.replace_uses(g, n, first)
        remove_dead(g)
        return g

    @staticmethod
    def _key(g: nx.DiGraph, n: int) -> tuple | None:
        d = ir.data(g, n)
        if d["op"] == "output":
            return None
        if d["op"] == "input":
            return ("input", d["name"])
        if d["op"] == "const":
            return ("const",) + const_key(d["value"], d["opaque"], d["name"])
        a = sorted(d["args"]) if d["op"] in ir.COMMUTATIVE else list(d["args"])
        return (d["op"], *a)
