"""Negation elimination for an adder that can only add (docs/ir.md, "negation")."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import networkx as nx

from apacc.ir import graph as ir
from apacc.ir.passes.lib.rewrite import copy_leaf, fresh_graph, is_const, remove_dead, use_count
from apacc.ir.passes.lib.signs import choose_signs, score, sole_path, strip_negs
from apacc.ir.passes.lib.terms import is_interior_add, sum_leaves


@dataclass(frozen=True)
class NegationElimination:
    """Every value is rebuilt as sign * node, the sign carried up to where it must be
    paid: through a product for free (-a*b = -(a*b)), into a constant for free (a const
    -c is just another register), and at a sum, whose signed leaves are grouped as
    (positives) + neg(negatives) so a sum pays at most one negation.  A leaf whose
    negation is free -- a constant, a value whose negation already exists, an exclusive
    product with a constant factor (a - b*c -> a + b*(-c)), an exclusive sum of such --
    goes to whichever side needs it.  Signs left at outputs are paid there.  A shared
    value either hands its sign to each reader or pays it once where it is computed: both
    rebuilds are made and the cheaper kept (the input if neither is cheaper).  Then the
    sign every value is computed in is chosen anew (apacc/ir/passes/lib/signs.py) for the
    fewest values whose negation must exist, if that is cheaper still.  Every neg left costs
    one MU multiply.  Node ids are renumbered."""

    name: ClassVar[str] = "negation"

    def apply(self, g: nx.DiGraph, machine) -> nx.DiGraph:
        best = min([g] + [_SignRebuild(g, float_shared).run() for float_shared in (True, False)],
                   key=score)
        return min((best, choose_signs(best)), key=score)


class _SignRebuild:
    """One rebuild of g.  With `float_shared` False, a value read more than once is made
    positive where it is computed (one neg, shared by its readers) instead of handing its
    sign to every reader."""

    def __init__(self, g: nx.DiGraph, float_shared: bool) -> None:
        self.g = g
        self.float_shared = float_shared
        self.h, self.rw = fresh_graph(g)
        self.rep: dict[int, tuple[int, int]] = {}  # g node -> (h node, sign)
        self.owner: dict[int, int | None] = {}  # h node -> the one g node it stands for
        self.sole: set[int] = set()  # h nodes with exactly one reader, for good
        self.negof: dict[int, int] = {}  # h node -> h node holding its negation
        self.sums: dict[tuple, tuple[int, int]] = {}  # signed leaves -> (h node, sign)

    def run(self) -> nx.DiGraph:
        g, h, rw = self.g, self.h, self.rw
        for n in ir.topological(g):
            d = ir.data(g, n)
            kind = d["op"]
            if kind in ("input", "const"):
                self._claim(n, copy_leaf(rw, d), 1)
            elif kind == "neg" and d["args"][0] in self.rep:  # else inside a flattened sum
                m, s = self.rep[d["args"][0]]
                self.rep[n] = (m, -s)
            elif kind == "mul":
                self._claim(n, *self._product(n))
            elif kind == "add" and not is_interior_add(g, n):
                self._claim(n, *self._sum(n))
            elif kind == "output":
                m, s = self.rep[d["args"][0]]
                if s < 0:
                    m = self._flip(m, self._exclusive(d["args"][0]))
                ir.add_node(h, "output", (m,), name=d["name"], span=d["span"])
        remove_dead(h)
        return h

    def _claim(self, n: int, m: int, sign: int) -> None:
        if sign < 0 and not self.float_shared and use_count(self.g, n) > 1:
            m, sign = self._flip(m, False), 1
        self.rep[n] = (m, sign)
        self.owner[m] = n if self.owner.get(m, n) == n else None

    def _exclusive(self, n: int) -> bool:
        """True when the h node standing for g node n has n's one use as its only reader."""
        base, _ = strip_negs(self.g, n)
        m, _ = self.rep[base]
        return sole_path(self.g, n) and self.owner.get(m) == base

    def _product(self, n: int) -> tuple[int, int]:
        (ma, sa), (mb, sb) = (self.rep[a] for a in ir.args(self.g, n))
        span = ir.data(self.g, n)["span"]
        sign = sa * sb
        if sign < 0:
            for (x, y), a in zip(((ma, mb), (mb, ma)), ir.args(self.g, n), strict=True):
                if is_const(self.h, x) or x in self.negof or self._shared_neg(a):
                    return self.rw.mul(self._flip(x, False), y, span), 1
        return self.rw.mul(ma, mb, span), sign

    def _shared_neg(self, a: int) -> bool:
        """A neg of g read more than once: g pays for it, so making it costs nothing."""
        return ir.op(self.g, a) == "neg" and use_count(self.g, a) > 1

    def _sum(self, n: int) -> tuple[int, int]:
        span = ir.data(self.g, n)["span"]
        pos: list[int] = []
        negs: list[int] = []
        free: list[tuple[int, int, bool]] = []
        for leaf in sum_leaves(self.g, n):
            m, s = self.rep[leaf.node]
            exclusive = leaf.exclusive and self.owner.get(m) == leaf.node
            if exclusive:
                self.sole.add(m)
            item = (m, leaf.sign * s, exclusive)
            if self._free(m, exclusive):
                free.append(item)
            else:
                (pos if item[1] > 0 else negs).append(m)
        key = tuple(sorted((m, e) for m, e, _ in
                           [(m, 1, 0) for m in pos] + [(m, -1, 0) for m in negs] + free))
        flipped = tuple(sorted((m, -e) for m, e in key))
        if key in self.sums:
            return self.sums[key]
        if flipped in self.sums:
            node, sign = self.sums[flipped]
            return node, -sign
        sign = -1 if negs and not pos else 1
        parts = pos if sign > 0 else negs
        parts += [m if e == sign else self._flip(m, x) for m, e, x in free]
        total = self._chain(parts, span)
        if negs and pos:
            subtrahend = self._chain(negs, span)
            total = self.rw.add(total, self._flip(subtrahend, subtrahend in self.sole), span)
        self.sums[key] = (total, sign)
        return total, sign

    def _chain(self, parts: list[int], span) -> int:
        """parts added left to right; the partial sums it creates have one reader each."""
        acc = parts[0]
        for p in parts[1:]:
            if acc in self.rw.created[-1:]:
                self.sole.add(acc)
            acc = self.rw.add(acc, p, span)
        return acc

    def _free(self, m: int, exclusive: bool) -> bool:
        """Whether -m can be had without a new MU operation."""
        h = self.h
        if is_const(h, m) or m in self.negof:
            return True
        if not exclusive:
            return False
        kind = ir.op(h, m)
        if kind == "mul":
            return any(self._free(a, a in self.sole) for a in ir.args(h, m))
        if kind == "add":
            return all(self._free(a, a in self.sole) for a in ir.args(h, m))
        return False

    def _flip(self, m: int, exclusive: bool) -> int:
        """A node holding -m: free when `_free`, else one neg."""
        h, rw = self.h, self.rw
        if m in self.negof:
            return self.negof[m]
        if is_const(h, m):
            return rw.negated_const(m)
        span = ir.data(h, m)["span"]
        if exclusive and ir.op(h, m) in ("mul", "add"):
            a, b = ir.args(h, m)
            if ir.op(h, m) == "mul":
                for x, y in ((a, b), (b, a)):
                    if self._free(x, x in self.sole):
                        return rw.mul(self._flip(x, x in self.sole), y, span)
            elif self._free(m, True):
                return rw.add(self._flip(a, a in self.sole), self._flip(b, b in self.sole), span)
        k = rw.neg(m, span)
        self.negof[m], self.negof[k] = k, m
        return k
