"""Sums and products seen through their exclusive operands (docs/ir.md, "Terms").

A node is *exclusive* to its reader when that reader is its only use: rewriting the
reader may then rebuild the node freely, since nothing else sees it.  `sum_leaves`
flattens a sum through exclusive adds (and negations, which only flip a sign) into
signed leaves; `product_factors` flattens a product through exclusive muls into a
float64 coefficient (the product of its non-opaque constants and signs) and the list of
its other factors.  Passes that rebuild a flattened sum or product stay correct for any
real numbers: only + and * are reassociated and commuted, constants are multiplied or
added in float64.
"""

from __future__ import annotations

from typing import NamedTuple

import networkx as nx

from apacc.ir import graph as ir
from apacc.ir.passes.lib.rewrite import Rewriter, is_const, known, use_count
from apacc.ir.passes.lib.signs import strip_negs


class Leaf(NamedTuple):
    """One signed operand of a flattened sum; `exclusive` when every node between it and
    the sum's root (the leaf included) has that path as its only use.  (A named tuple:
    the passes make them by the thousand, a frozen dataclass costs three times as much.)"""

    node: int
    sign: int
    exclusive: bool


def is_interior_add(g: nx.DiGraph, n: int) -> bool:
    """True when the add n is flattened into the sum of its only reader (n and the negs
    between them used once each)."""
    nodes, succ = g.__dict__["_node"], g.__dict__["_succ"]
    if nodes[n]["op"] != "add":
        return False
    while True:
        readers = succ[n]
        if len(readers) != 1:
            return False
        (u,) = readers
        d = nodes[u]
        if d["args"].count(n) != 1:  # use_count(g, n) == 1
            return False
        if d["op"] != "neg":
            return d["op"] == "add"
        n = u


def sum_leaves(g: nx.DiGraph, root: int) -> list[Leaf]:
    """The signed leaves of the sum rooted at add `root`, left to right (each operand seen
    through its negs, `strip_negs`, and exclusive when `sole_path`; both walks are made
    here at once, on networkx's dicts, as this is the passes' innermost loop)."""
    leaves: list[Leaf] = []
    nodes, succ = g.__dict__["_node"], g.__dict__["_succ"]

    def walk(n: int, sign: int) -> None:
        for x in nodes[n]["args"]:
            s = sign
            exclusive = True
            while True:
                if exclusive:
                    readers = succ[x]  # one use: one reader, reading x in one slot
                    exclusive = len(readers) == 1 and nodes[next(iter(readers))][
                        "args"].count(x) == 1
                d = nodes[x]
                if d["op"] != "neg":
                    break
                x, s = d["args"][0], -s
            if exclusive and d["op"] == "add":
                walk(x, s)
            else:
                leaves.append(Leaf(x, s, exclusive))

    walk(root, 1)
    return leaves


def product_factors(g: nx.DiGraph, n: int, through_scaled: bool,
                    dissolve: frozenset[int] = frozenset()) -> tuple[float, list[int]]:
    """(coefficient, factors) with n = coefficient * product(factors), flattening n itself
    and, below it, exclusive muls, the muls in `dissolve` and every neg; with
    `through_scaled`, also shared muls by a non-opaque constant and shared products of
    inputs and constants (x*0.5, c[i]*cos(alpha[i]) read elsewhere too)."""
    coef = 1.0
    factors: list[int] = []
    nodes = g.__dict__["_node"]

    def walk(m: int, top: bool) -> None:
        nonlocal coef
        d = nodes[m]
        while d["op"] == "neg":  # strip_negs
            m = d["args"][0]
            d = nodes[m]
            coef = -coef
        kind = d["op"]
        if kind == "const" and not d["opaque"]:  # known(g, m)
            coef *= d["value"]
            return
        if kind == "mul" and (top or use_count(g, m) == 1 or m in dissolve or (
                through_scaled and (_primitive(g, m) or any(
                    known(g, a) is not None for a in d["args"])))):
            for a in d["args"]:
                walk(a, False)
            return
        factors.append(m)

    walk(n, True)
    return coef, factors


def _primitive(g: nx.DiGraph, m: int) -> bool:
    """A product of inputs and constants only (such as c[i]*cos(alpha[i]) or x*0.5)."""
    return all(ir.op(g, strip_negs(g, a)[0]) in ("input", "const") for a in ir.args(g, m))


def build_product(rw: Rewriter, coef: float, factors: list[int], span) -> int:
    """coef * product(factors): constant factors first (sorted by id, so equal products of
    parameters are one node), then the others by id, then the coefficient; a coefficient
    of -1 is a neg, of 0 the const 0."""
    g = rw.g
    if coef == 0.0:
        return rw.const(0.0, span=span)
    atoms = sorted(factors, key=lambda n: (not is_const(g, n), n))
    if not atoms:
        return rw.const(coef, span=span)
    prod = rw.chain("mul", atoms, span)
    if coef == -1.0:
        return rw.neg(prod, span)
    if coef != 1.0:
        prod = rw.mul(prod, rw.const(coef, span=span), span)
    return prod
