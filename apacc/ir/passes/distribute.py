"""Multiplying out shared sums and products (docs/ir.md, "distribute")."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import networkx as nx

from apacc.ir import graph as ir
from apacc.ir.passes.lib.rewrite import Rewriter, Transaction, remove_dead, use_count
from apacc.ir.passes.lib.signs import strip_negs
from apacc.ir.passes.lib.sums import rebuild_as
from apacc.ir.passes.lib.terms import is_interior_add, sum_leaves


def sum_root_of(g: nx.DiGraph, n: int) -> int | None:
    """The sum whose terms contain n: up through exclusive muls and negs to an add, then
    up through interior adds; None when n is read any other way."""
    while ir.op(g, n) in ("mul", "neg"):
        if use_count(g, n) != 1:
            return None
        (n,) = g.successors(n)
    if ir.op(g, n) != "add":
        return None
    while is_interior_add(g, n):
        (n,) = g.successors(n)
        while ir.op(g, n) == "neg":
            (n,) = g.successors(n)
    return n


def reader_roots(g: nx.DiGraph, x: int) -> list[int] | None:
    """The sums reading x (or its negation) inside their terms, in id order, or None if
    some reader is not a sum's term."""
    roots: set[int] = set()
    readers = list(g.successors(x))
    for u in readers:
        if ir.op(g, u) == "neg":
            readers.extend(g.successors(u))
            continue
        root = u if ir.op(g, u) == "add" else sum_root_of(g, u)
        if root is None:
            return None
        top = sum_root_of(g, root) if ir.op(g, root) != "add" else root
        if top is None:
            return None
        roots.add(top)
    return sorted(roots)


def is_primitive(g: nx.DiGraph, n: int) -> bool:
    """A mul of inputs and constants (c[i]*cos(alpha[i])): one of a rotation's elements."""
    return ir.op(g, n) == "mul" and all(
        ir.op(g, strip_negs(g, a)[0]) in ("input", "const") for a in ir.args(g, n))


def closure(g: nx.DiGraph, x: int, limit: int) -> list[int] | None:
    """The sums to rebuild together when x is multiplied out: those reading x and, when x
    is a primitive product, those reading any primitive product that shares an input
    with one already taken or that a sum already taken reads, transitively (the rows of
    every R v and R^T v of one rotation, whose elements c*cos(alpha), s*sin(alpha), ...
    share c and s); None beyond `limit` sums."""
    roots = reader_roots(g, x)
    if roots is None or not is_primitive(g, x):
        return roots
    found = set(roots)
    products = [x]
    seen = {x}

    def take(q: int) -> None:
        if q not in seen and is_primitive(g, q):
            seen.add(q)
            products.append(q)

    for p in products:
        for a in _inputs_of(g, p):
            for q in g.successors(a):
                take(q)
        for r in reader_roots(g, p) or []:
            if r not in found:
                found.add(r)
            for leaf in sum_leaves(g, r):
                for q in _products_under(g, leaf.node):
                    take(q)
        if len(found) > limit:
            return None
    return sorted(found)


def _inputs_of(g: nx.DiGraph, p: int) -> list[int]:
    return [a for a in (strip_negs(g, b)[0] for b in ir.args(g, p)) if ir.op(g, a) == "input"]


def _products_under(g: nx.DiGraph, n: int) -> list[int]:
    """Primitive products among the factors of the term n."""
    n, _ = strip_negs(g, n)
    if ir.op(g, n) != "mul":
        return []
    return [strip_negs(g, a)[0] for a in ir.args(g, n) if is_primitive(g, strip_negs(g, a)[0])]


POLICY = ("deep", 0, True)  # through shared products, constant coefficients first


@dataclass(frozen=True)
class Distribute:
    """A shared sum x, or a shared product x of inputs and constants, is multiplied out
    into every sum that reads it (w x (w x r): the shared w x r into both outer
    components; c*cos(alpha): into every sum reading an element of the same rotation);
    all those sums are rebuilt by the factor pass's rules with x and shared products of
    inputs and constants seen through, constant coefficients taken out first (which
    keeps products such as w1*w2 whole, for all the sums to share), and the change is
    kept if all those sums together then cost fewer MU operations (or as many and fewer
    adds; a negation costs
    `neg_cost`, the negation pass places signs afterwards).  It finds what one sum at a
    time cannot: products such as w1*w2 shared by many sums, or the c*v2 - s*v1 shared
    by two rows of R^T v once the elements c*cos(alpha), ... are seen through."""

    name: ClassVar[str] = "distribute"
    expand_limit: int = 32
    max_readers: int = 16
    neg_cost: float = 0.0

    def apply(self, g: nx.DiGraph, machine) -> nx.DiGraph:
        rw = Rewriter(g)
        tried: set[tuple[int, tuple[int, ...]]] = set()  # (x or its rotation, sums) in vain
        for x in ir.topological(g):
            if x not in g or use_count(g, x) < 2 or not (
                    ir.op(g, x) == "add" or is_primitive(g, x)):
                continue
            roots = closure(g, x, self.max_readers)
            if not roots or len(roots) > self.max_readers:
                continue
            key = (-1 if is_primitive(g, x) else x, tuple(roots))
            if key in tried:
                continue
            tried.add(key)
            t = self._rebuild(g, rw, roots, x)
            if t.delta() < (0, 0):
                t.commit()
                tried.clear()
            else:
                t.undo()
        remove_dead(g)
        return g

    def _rebuild(self, g, rw, roots, x) -> Transaction:
        t = Transaction(g, rw, self.neg_cost)
        for r in roots:
            if r in g and ir.op(g, r) == "add":
                t.replace(r, rebuild_as(g, r, POLICY, self.expand_limit, frozenset({x}))(rw))
        return t
