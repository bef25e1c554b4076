"""Three-multiply plane rotations (docs/ir.md, "gauss")."""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass
from typing import ClassVar

import networkx as nx

from apacc.ir import graph as ir
from apacc.ir.passes.lib.rewrite import Rewriter, Transaction, known, remove_dead
from apacc.ir.passes.lib.signs import strip_negs
from apacc.ir.passes.lib.sums import signed_sum
from apacc.ir.passes.lib.terms import is_interior_add, sum_leaves
from apacc.ir.passes.unitload import lowers_load, unit_counts

Slot = tuple[int, int]  # (sum root, leaf index)
CUT_PREFIX = "sincos:"  # apacc.ir.onchip.CUT_PREFIX (onchip imports the passes, not back)


@dataclass(frozen=True)
class Quartet:
    """Two sums P and Q holding the four products of {a, b} x {x, y} as
    P = sp*(a*x + sigma*b*y) + ..., Q = sq*(a*y + tau*b*x) + ...; `slots` are the four
    leaves (P's a*x, P's b*y, Q's a*y, Q's b*x)."""

    a: int
    b: int
    x: int
    y: int
    sp: int
    sigma: int
    sq: int
    tau: int
    slots: tuple[Slot, Slot, Slot, Slot]

    def seen_as(self, angle: tuple[int, int]) -> Quartet:
        """The same quartet with the products' other factors as the angle: P's
        a*x + sigma*b*y is x*a + sigma*y*b, and Q's a*y + tau*b*x is
        tau*(x*b + tau*y*a), so angle {x, y} has vector (a, b), Q's sign taking tau."""
        if {self.a, self.b} == set(angle):
            return self
        return Quartet(self.x, self.y, self.a, self.b, self.sp, self.sigma,
                       self.sq * self.tau, self.tau, self.slots)


@dataclass(frozen=True)
class GaussRotations:
    """Plane rotations in three multiplies while the MU is the busier unit: two sums
    P = a*x + sigma*b*y + ... and Q = a*y + tau*b*x + ... (any signs) become
    t = a*(x + y), P = t + (sigma*b - a)*y + ..., Q = t + (tau*b - a)*x + ...: one
    multiply fewer and one add more per pair of sums, plus the sums b - a and b + a once
    per angle (a, b), shared by every rotation by that angle (c[i], s[i] of one joint
    rotate w, w', the accelerations, forces and moments).  The angle of a set of products
    is the factor pair they share most; each angle, both ways round, is rewritten only if
    that lowers max(MU, AU) of the whole graph (apacc/ir/passes/unitload.py), negations
    it makes counted as multiplies.  Products of an on-chip sin or cos (a cut input,
    apacc/ir/onchip.py) are left alone: the sequence spliced in for it after the passes
    is not in the graph, so the load it adds cannot be counted here.  Run the negation
    pass after it to place the signs."""

    name: ClassVar[str] = "gauss"

    def apply(self, g: nx.DiGraph, machine) -> nx.DiGraph:
        rw = Rewriter(g)
        tried: set[frozenset[int]] = set()
        found = None  # the quartets by angle, until a rotation changes the graph
        while True:
            if found is None:
                found = _by_angle(_quartets(g))
            angles = {k: v for k, v in found.items() if frozenset(k) not in tried}
            if not angles:
                break
            angle = min(angles, key=lambda k: (-len(angles[k]), k))
            tried.add(frozenset(angle))
            if _rotate_best(g, rw, angle, angles[angle]):
                found = None
        remove_dead(g)
        return g


def _products(g: nx.DiGraph) -> dict[frozenset[int], list[tuple[Slot, int, int, int]]]:
    """Every sum leaf that is a product of two non-constant factors, by factor pair:
    (slot, sign, first factor, second factor) with leaf value sign*first*second."""
    found: dict[frozenset[int], list] = defaultdict(list)
    for root in ir.nodes_of(g, "add"):
        if is_interior_add(g, root):
            continue
        for i, leaf in enumerate(sum_leaves(g, root)):
            if ir.op(g, leaf.node) != "mul":
                continue
            (u, su), (v, sv) = (strip_negs(g, a) for a in ir.args(g, leaf.node))
            if u == v or not (_angle_factor(g, u) and _angle_factor(g, v)):
                continue
            found[frozenset((u, v))].append(((root, i), leaf.sign * su * sv, u, v))
    return found


def _angle_factor(g: nx.DiGraph, n: int) -> bool:
    """A factor a rotation may be found in: not a known constant, not a cut input."""
    return known(g, n) is None and not (ir.data(g, n)["name"] or "").startswith(CUT_PREFIX)


def _quartets(g: nx.DiGraph) -> list[Quartet]:
    """Every quartet of the graph, once each, in a deterministic order."""
    products = _products(g)
    by_root: dict[int, list] = defaultdict(list)
    for entries in products.values():
        for e in entries:
            by_root[e[0][0]].append(e)
    seen: set[frozenset[Slot]] = set()
    out: list[Quartet] = []
    for root in sorted(by_root):
        leaves = sorted(by_root[root])
        for i, (slot1, s1, p, q) in enumerate(leaves):
            for slot2, s2, r, s in leaves[i + 1:]:
                if len({p, q, r, s}) < 4:
                    continue
                for a, x, b, y in ((p, q, r, s), (p, q, s, r)):
                    for slot3, s3, *_ in products.get(frozenset((a, y)), ()):
                        if slot3[0] == root:
                            continue
                        for slot4, s4, *_ in products.get(frozenset((b, x)), ()):
                            if slot4[0] != slot3[0]:
                                continue
                            slots = (slot1, slot2, slot3, slot4)
                            if frozenset(slots) in seen:
                                continue
                            seen.add(frozenset(slots))
                            out.append(Quartet(a, b, x, y, s1, s1 * s2, s3, s3 * s4, slots))
    return out


def _by_angle(quartets: list[Quartet]) -> dict[tuple[int, int], list[Quartet]]:
    """Quartets by the angle they can be rotated by (each quartet under both of its
    readings), keeping for each angle a set whose leaves do not overlap."""
    angles: dict[tuple[int, int], list[Quartet]] = defaultdict(list)
    used: dict[tuple[int, int], set[Slot]] = defaultdict(set)
    for q in quartets:
        for angle in ((min(q.a, q.b), max(q.a, q.b)), (min(q.x, q.y), max(q.x, q.y))):
            if used[angle].isdisjoint(q.slots):
                used[angle].update(q.slots)
                angles[angle].append(q.seen_as(angle))
    return dict(angles)


def _rotate_best(g: nx.DiGraph, rw: Rewriter, angle: tuple[int, int],
                 quartets: list[Quartet]) -> bool:
    """Rewrite every quartet of `angle` with t = angle[0]*(...) or t = angle[1]*(...),
    whichever lowers the unit load more; keep neither if neither lowers it."""
    mu, au = unit_counts(g)
    best = None
    for first in angle:
        tx = Transaction(g, rw)
        _rotate(g, rw, tx, first, quartets)
        delta = tx.delta()
        tx.undo()
        if lowers_load(mu, au, delta) and (best is None or
                                           lowers_load(mu + best[0][0], au + best[0][1],
                                                       (delta[0] - best[0][0],
                                                        delta[1] - best[0][1]))):
            best = (delta, first)
    if best is None:
        return False
    tx = Transaction(g, rw)
    _rotate(g, rw, tx, best[1], quartets)
    tx.commit()
    return True


def _rotate(g: nx.DiGraph, rw: Rewriter, tx: Transaction, first: int,
            quartets: list[Quartet]) -> None:
    """The rewrite of the class docstring, with a = `first`, in transaction tx."""
    removed: dict[int, set[int]] = defaultdict(set)
    added: dict[int, list[tuple[int, int]]] = defaultdict(list)
    for q in quartets:
        if q.a != first:  # a*x + s*b*y = s*(b*y + s*a*x): b takes a's place
            q = Quartet(q.b, q.a, q.y, q.x, q.sp * q.sigma, q.sigma, q.sq * q.tau, q.tau,
                        q.slots)
        (p_root, _), _, (q_root, _), _ = q.slots
        span = ir.data(g, p_root)["span"]
        t = rw.mul(q.a, rw.add(q.x, q.y, span), span)
        for root, sign, k_sign, other in ((p_root, q.sp, q.sigma, q.y),
                                          (q_root, q.sq, q.tau, q.x)):
            k = signed_pair(rw, (q.b, k_sign), (q.a, -1), span)
            added[root] += [(t, sign), (rw.mul(k, other, span), sign)]
        for root, index in q.slots:
            removed[root].add(index)
    leaves = {root: sum_leaves(g, root) for root in removed}  # before any root changes
    rebuilt = []
    for root in sorted(removed):
        parts = [(leaf.node, leaf.sign) for i, leaf in enumerate(leaves[root])
                 if i not in removed[root]] + added[root]
        node, sign = signed_sum(rw, parts, ir.data(g, root)["span"])
        rebuilt.append((root, node if sign > 0 else rw.neg(node, ir.data(g, root)["span"])))
    for root, node in rebuilt:
        tx.replace(root, node)


def signed_pair(rw: Rewriter, first: tuple[int, int], second: tuple[int, int], span) -> int:
    """A node computing s1*n1 + s2*n2 for first = (n1, s1), second = (n2, s2), the sign
    inside the node: n1 + neg(n2) for a difference, and for -(n1 + n2) whichever of
    neg(n1 + n2) and neg(n1) + neg(n2) needs fewer new negations."""
    (n1, s1), (n2, s2) = first, second
    if s1 > 0 and s2 > 0:
        return rw.add(n1, n2, span)
    if s1 > 0 or s2 > 0:
        pos, neg = (n1, n2) if s1 > 0 else (n2, n1)
        return rw.add(pos, rw.neg(neg, span), span)
    have = sum(rw.find("neg", (n,)) is not None for n in (n1, n2))
    total = rw.find("add", (n1, n2))
    if have == 2 or (have == 1 and (total is None or rw.find("neg", (total,)) is None)):
        return rw.add(rw.neg(n1, span), rw.neg(n2, span), span)
    return rw.neg(rw.add(n1, n2, span), span)
