"""Sums of products as terms, and their rebuilds (docs/ir.md, "factor", "distribute").

A sum is seen as terms coefficient * product of factors (`Term`), three ways (`MODES`);
`variants` are the rebuilds `factor` chooses from, `rebuild_as` rebuilds a sum under one
policy (used by `factor` and `distribute`)."""

from __future__ import annotations

from collections import Counter
from functools import partial
from itertools import combinations

import networkx as nx

from apacc.ir import graph as ir
from apacc.ir.passes.lib.rewrite import Rewriter, known, use_count
from apacc.ir.passes.lib.terms import build_product, product_factors, sum_leaves

Term = tuple[float, tuple[int, ...]]  # coefficient, factors sorted by id


MODES = ("exclusive", "deep", "expand")


def shared_pairs(g: nx.DiGraph, roots: list[int], limit: int,
                 expanded: dict[int, list[Term]] | None = None) -> dict[tuple[int, int], int]:
    """Products of two factors that the multiplied-out sums of two or more roots contain,
    with how many: a rebuild that creates one is charged only its share.  `expanded`, if
    given, receives each root's multiplied-out terms (valid while g is unchanged)."""
    count: Counter = Counter()
    for n in roots:
        pairs: set[tuple[int, int]] = set()
        terms = _terms(g, n, "expand", limit)
        if expanded is not None:
            expanded[n] = terms
        for _, factors in terms:
            pairs.update(combinations(factors, 2))
        count.update(pairs)
    return {p: k for p, k in count.items() if k >= 2}


def _terms(g: nx.DiGraph, root: int, mode: str, limit: int,
           dissolve: frozenset[int] = frozenset(), leaves: list | None = None) -> list[Term]:
    """The terms of the sum at root, seen the way `mode` says (see the class docstring);
    nodes in `dissolve` are flattened (a mul) or multiplied out (an add) even if shared.
    `leaves`: the root's `sum_leaves`, if known for g as it is."""
    deep = mode != "exclusive"
    terms = []
    for leaf in sum_leaves(g, root) if leaves is None else leaves:
        if leaf.exclusive or deep or leaf.node in dissolve:
            coef, factors = product_factors(g, leaf.node, deep, dissolve)
        else:
            v = known(g, leaf.node)
            coef, factors = (v, []) if v is not None else (1.0, [leaf.node])
        terms.append((leaf.sign * coef, tuple(sorted(factors))))
    if mode == "expand" or dissolve:
        return _expand(g, terms, limit, dissolve, expand_exclusive=mode == "expand")
    return terms


def _expand(g: nx.DiGraph, terms: list[Term], limit: int, dissolve: frozenset[int],
            expand_exclusive: bool) -> list[Term]:
    """Multiply out sums among the factors (exclusive ones, and those in `dissolve`) while
    the terms stay within limit."""
    out: list[Term] = []
    work = list(terms)
    while work:
        coef, factors = work.pop(0)
        inner = next((f for f in factors if ir.op(g, f) == "add" and (
            f in dissolve or (expand_exclusive and use_count(g, f) == 1))), None)
        leaves = sum_leaves(g, inner) if inner is not None else []
        if inner is None or len(out) + len(work) + len(leaves) > limit:
            out.append((coef, factors))
            continue
        rest = _without(factors, inner)
        for leaf in leaves:
            c, f = product_factors(g, leaf.node, True, dissolve)
            work.append((coef * leaf.sign * c, tuple(sorted(rest + tuple(f)))))
    return out


def variants(g: nx.DiGraph, root: int, lookahead: int, limit: int,
             expanded: list[Term] | None = None) -> list:
    """The candidate rebuilds of the sum at root, each a function of a Rewriter: every
    view, with each of the `lookahead` most shared factors taken first; a view with the
    same terms as an earlier one adds nothing (its rebuilds would be the same).
    `expanded`: the root's "expand" terms, if known for g as it is."""
    span = ir.data(g, root)["span"]
    builds = []
    seen = []
    leaves = sum_leaves(g, root)  # one walk for the three views
    deep: list[Term] = []
    for mode in MODES:
        if mode == "expand":  # the deep view multiplied out
            terms = expanded if expanded is not None else _expand(
                g, deep, limit, frozenset(), expand_exclusive=True)
        else:
            terms = _terms(g, root, mode, limit, leaves=leaves)
            if mode == "deep":
                deep = terms
        if terms in seen:
            continue
        seen.append(terms)
        builds += [partial(_rebuild, terms=terms, span=span, pick=k)
                   for k in range(max(1, min(lookahead, _choices(terms))))]
    return builds


def rebuild_as(g: nx.DiGraph, root: int, policy: tuple[str, int, bool], limit: int,
               dissolve: frozenset[int] = frozenset()):
    """The rebuild of the sum at root that `policy` = (mode, pick, coef_first) names."""
    mode, pick, coef_first = policy
    return partial(_rebuild, terms=_terms(g, root, mode, limit, dissolve),
                   span=ir.data(g, root)["span"], pick=pick, coef_first=coef_first)


def _rebuild(rw: Rewriter, terms: list[Term], span, pick: int, coef_first: bool = False) -> int:
    node, sign = build_sum(rw, [_unsigned(rw, t) for t in terms], span, pick, coef_first)
    return node if sign > 0 else rw.neg(node, span)


def _unsigned(rw: Rewriter, term: Term) -> Term:
    """The term with each sign-flipped opaque factor -x replaced by x and a sign."""
    coef, factors = term
    out = []
    for f in factors:
        p = rw.partner(f)
        if p is not None:
            coef, f = -coef, p
        out.append(f)
    return coef, tuple(sorted(out))


def merge_like_terms(terms: list[Term]) -> list[Term]:
    """Terms with the same factors become one, their coefficients summed; zero terms go."""
    merged: dict[tuple[int, ...], float] = {}
    for coef, factors in terms:
        merged[factors] = merged.get(factors, 0.0) + coef
    return [(c, f) for f, c in merged.items() if c != 0.0]


def _candidates(terms: list[Term], coef_first: bool) -> list[tuple[int, str, object]]:
    """Factors shared by two or more terms, most shared first (constant coefficients
    before nodes with `coef_first`, else after at equal count)."""
    atoms: dict[int, int] = {}  # in how many terms each factor occurs
    coefs: dict[float, int] = {}
    for c, f in terms:
        for a in (f if len(f) < 2 else set(f)):
            atoms[a] = atoms.get(a, 0) + 1
        c = abs(c)
        if c != 1.0:
            coefs[c] = coefs.get(c, 0) + 1
    found: list[tuple[int, str, object]] = [(-k, "atom", a) for a, k in atoms.items() if k >= 2]
    found += [(-k, "coef", c) for c, k in coefs.items() if k >= 2]
    if coef_first:
        return sorted(found, key=lambda t: (t[1] != "coef", t[0], t[2]))
    return sorted(found, key=lambda t: (t[0], t[1], t[2]))


def _choices(terms: list[Term]) -> int:
    return len(_candidates(merge_like_terms(terms), False))


def build_sum(rw: Rewriter, terms: list[Term], span, pick: int = 0,
              coef_first: bool = False) -> tuple[int, int]:
    """(node, sign) with sign * node = the sum of `terms`, factored greedily; `pick`
    chooses which candidate factor is taken out first (0: the most shared).  With
    `coef_first`, terms with equal constant coefficients are grouped before any node is
    factored out, which keeps products of nodes intact for other sums to share."""
    terms = merge_like_terms(terms)
    if len(terms) <= 1:
        return build_term(rw, terms[0] if terms else (0.0, ()), span)
    candidates = _candidates(terms, coef_first)
    if not candidates:
        return signed_sum(rw, [build_term(rw, t, span) for t in terms], span)
    _, kind, factor = candidates[min(pick, len(candidates) - 1)]
    if kind == "atom":
        assert isinstance(factor, int)  # a node
        group = [(c, _without(f, factor)) for c, f in terms if factor in f]
        rest = [t for t in terms if factor not in t[1]]
        inner, sign = build_sum(rw, group, span, coef_first=coef_first)
        part = _times(rw, factor, inner, sign, span)
    else:
        assert isinstance(factor, int | float)  # a coefficient
        group = [(c / factor, f) for c, f in terms if abs(c) == factor]
        rest = [t for t in terms if abs(t[0]) != factor]
        inner, sign = build_sum(rw, group, span, coef_first=coef_first)
        part = _times(rw, inner, rw.const(factor), sign, span)
    if not rest:
        return part
    return signed_sum(rw, [part, build_sum(rw, rest, span, coef_first=coef_first)], span)


def build_term(rw: Rewriter, term: Term, span) -> tuple[int, int]:
    coef, factors = term
    if factors and abs(coef) == 1.0:
        return build_product(rw, 1.0, list(factors), span), int(coef)
    return build_product(rw, coef, list(factors), span), 1


def signed_sum(rw: Rewriter, parts: list[tuple[int, int]], span) -> tuple[int, int]:
    """(node, sign) with sign * node the sum of sign * node over parts, with at most one
    negation: (sum of the positive parts) + neg(sum of the negative ones), constant parts
    taking their sign for free; a difference and its negation are built as one node
    (the orientation whose positive side holds the lowest id) with opposite signs."""
    g = rw.g
    pos: list[int] = []
    negs: list[int] = []
    for node, sign in parts:
        if known(g, node) == 0.0:
            continue
        if sign < 0 and known(g, node) is not None:
            node, sign = rw.negated_const(node), 1
        (pos if sign > 0 else negs).append(node)
    if not pos and not negs:
        return rw.const(0.0, span=span), 1
    if not pos:
        return rw.chain("add", negs, span), -1
    if not negs:
        return rw.chain("add", pos, span), 1
    sign = 1
    if min(negs) < min(pos):  # one orientation for a difference and its negation
        pos, negs, sign = negs, pos, -1
    total = rw.add(rw.chain("add", pos, span), rw.neg(rw.chain("add", negs, span), span), span)
    return total, sign


def _times(rw: Rewriter, a: int, b: int, sign: int, span) -> tuple[int, int]:
    """a * b with the sign, folding a unit or zero and pushing the sign into a constant."""
    g = rw.g
    for x, y in ((a, b), (b, a)):
        v = known(g, y)
        if v == 1.0:
            return x, sign
        if v == 0.0:
            return y, 1
        if v is not None and sign < 0:
            return rw.mul(x, rw.negated_const(y), span), 1
    return rw.mul(a, b, span), sign


def _without(factors: tuple[int, ...], atom: int) -> tuple[int, ...]:
    i = factors.index(atom)
    return factors[:i] + factors[i + 1:]
