"""Double cross products as one matrix per vector, before scalarisation (docs/ir.md,
"Vector-level common subexpressions").

The N-E recursion writes, for several vectors r of one link (the joint offset, the
centre of mass), w x (w x r) + w' x r.  Written out component by component (as
`algebra.cross` does), each r costs its own products; the customised recursion of
Khalil and Kleinfinger computes the matrix U = [w']x + [w]x^2 once per link (w w^T -
(w.w) I plus the skew matrix of w') and each r as U r.  The scalar passes cannot see
that sharing (the squares w2*w2 + w3*w3 of U's diagonal are split between the
components of every r), so the lowering finds it here, where the vectors are still
vectors: `cross(a, cross(a, r))` is lowered as S(a) r with S(a) = [a]x^2 built once per
a, and S(a) r + cross(c, r) as (S(a) + [c]x) r with that sum built once per (a, c).
Both are identities of real arithmetic, so every later check (the float64 reference,
apacc.dynamics) holds unchanged.  A Value is recognised by its items: the same run-time
nodes and the same compile-time constant objects, so nothing is merged that is not the
same value.
"""

from __future__ import annotations

import dataclasses
from typing import TypeGuard

from apacc.frontend import algebra, ast, pretty
from apacc.frontend.algebra import MAT3, Scalars, Value
from apacc.frontend.consteval import structural


class CrossProducts:
    """`cross` and `add` of the lowering, remembering how each vec3 was made; the
    rewrite is made for the pairs (a, c) of `enable`'s program only."""

    def __init__(self, s: Scalars) -> None:
        self.s = s
        self.origin: dict[Value, tuple[str, Value, Value]] = {}  # value -> (how, a, r)
        self.matrices: dict[tuple, Value] = {}
        self.shared: set[tuple[str, str]] = set()

    def enable(self, program: ast.Module) -> None:
        """Rewrite a x (a x r) + c x r only for the (a, c) written so for two or more r:
        for one r the matrix costs more than the scalar passes make of the products
        (measured on the generated Panda: 465 -> 476 multiplies)."""
        self.shared = shared_pairs(program)

    def cross(self, a: Value, b: Value) -> Value:
        """a x b, remembered; a x (a x r) remembered as such."""
        out = algebra.cross(self.s, a, b)
        made = self.origin.get(b)
        if made is not None and made[0] == "cross" and made[1] == a:
            self.origin[out] = ("double", a, made[2])
        else:
            self.origin[out] = ("cross", a, b)
        return out

    def add(self, x: Value, y: Value, left: ast.Expr, right: ast.Expr) -> Value:
        """x + y; a x (a x r) + c x r (either order) as (S(a) + [c]x) r when the source
        expressions `left` and `right` are such a pair for a shared (a, c)."""
        for p, q, key in ((self.origin.get(x), self.origin.get(y), pattern(left, right)),
                          (self.origin.get(y), self.origin.get(x), pattern(right, left))):
            if p is not None and q is not None and p[0] == "double" and q[0] == "cross" \
                    and p[2] == q[2] and key is not None and key[:2] in self.shared:
                return algebra.mul(self.s, self._u(p[1], q[1]), p[2])
        return algebra.add(self.s, x, y)

    def _square(self, a: Value) -> Value:
        key = ("square", a)
        if key not in self.matrices:
            k = skew(self.s, a)
            self.matrices[key] = algebra.mul(self.s, k, k)
        return self.matrices[key]

    def _u(self, a: Value, c: Value) -> Value:
        key = ("u", a, c)
        if key not in self.matrices:
            self.matrices[key] = algebra.add(self.s, skew(self.s, c), self._square(a))
        return self.matrices[key]


def skew(s: Scalars, a: Value) -> Value:
    """[a]x, the matrix with [a]x r = a x r."""
    x, y, z = a.items
    zero = structural(0.0)
    return Value(MAT3, (zero, s.neg(z), y,
                        z, zero, s.neg(x),
                        s.neg(y), x, zero))


def pattern(double: ast.Expr, single: ast.Expr) -> tuple[str, str, str] | None:
    """(a, c, r) as source text when `double` is cross(a, cross(a, r)) and `single` is
    cross(c, r), else None."""
    if not (_is_cross(double) and _is_cross(single)):
        return None
    a, inner = double.args
    if not _is_cross(inner):
        return None
    a_text, r_text = pretty.expr(a), pretty.expr(inner.args[1])
    if pretty.expr(inner.args[0]) != a_text or pretty.expr(single.args[1]) != r_text:
        return None
    return a_text, pretty.expr(single.args[0]), r_text


def _is_cross(e: ast.Expr) -> TypeGuard[ast.Call]:
    return isinstance(e, ast.Call) and e.func == "cross" and len(e.args) == 2


def shared_pairs(node: object) -> set[tuple[str, str]]:
    """The (a, c) of the sums a x (a x r) + c x r in the program, either order, written
    for two or more different r."""
    found: dict[tuple[str, str], set[str]] = {}
    stack = [node]
    while stack:
        n = stack.pop()
        if isinstance(n, ast.Binary) and n.op == "+":
            for key in (pattern(n.left, n.right), pattern(n.right, n.left)):
                if key is not None:
                    found.setdefault(key[:2], set()).add(key[2])
        if dataclasses.is_dataclass(n) and not isinstance(n, ast.Pos):
            stack.extend(getattr(n, f.name) for f in dataclasses.fields(n))
        elif isinstance(n, (tuple, list)):
            stack.extend(n)
    return {key for key, rs in found.items() if len(rs) >= 2}
