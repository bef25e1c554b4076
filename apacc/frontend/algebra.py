"""Typed values and the vector algebra of the DSL, written out in scalar operations
(language.md, "Types and operators").

A `Value` is a scalar, vec3 or mat3 (row-major) of scalar items; an item is either a
compile-time `Known` or a run-time one (an IR node id).  Every operation here is the
textbook formula written with the operations of a `Scalars` object (`add`, `mul`, `neg`,
`sub`), which folds Knowns at compile time and emits IR nodes otherwise -- so the
lowering is structural: cross(a, b) is six multiplies, three negations and three adds,
x - y is x + (-y), nothing is simplified.  A type error raises `TypeMismatch` with a
message and a hint; the caller attaches the position.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

from apacc.frontend import consteval
from apacc.frontend.consteval import Known, reciprocal, structural

SCALAR, VEC3, MAT3 = "scalar", "vec3", "mat3"
TYPES = (SCALAR, VEC3, MAT3)
SIZE = {SCALAR: 1, VEC3: 3, MAT3: 9}
COMPONENTS = ("x", "y", "z")

Item = Known | int


@dataclass(frozen=True)
class Value:
    type: str
    items: tuple[Item, ...]

    @property
    def known(self) -> bool:
        """Every item known at compile time."""
        return all(isinstance(i, Known) for i in self.items)


class TypeMismatch(Exception):
    def __init__(self, message: str, hint: str = ""):
        super().__init__(message)
        self.message = message
        self.hint = hint


class Scalars(Protocol):
    def add(self, a: Item, b: Item) -> Item: ...
    def mul(self, a: Item, b: Item) -> Item: ...
    def neg(self, a: Item) -> Item: ...
    def sub(self, a: Item, b: Item) -> Item: ...


def scalar(item: Item) -> Value:
    return Value(SCALAR, (item,))


def _not_defined(op: str, x: Value, y: Value, hint: str = "") -> TypeMismatch:
    return TypeMismatch(f"'{op}' is not defined for {x.type} and {y.type}", hint)


def add(s: Scalars, x: Value, y: Value) -> Value:
    if x.type != y.type:
        raise _not_defined("+", x, y, _broadcast_hint(x, y))
    return Value(x.type, tuple(s.add(a, b) for a, b in zip(x.items, y.items, strict=True)))


def sub(s: Scalars, x: Value, y: Value) -> Value:
    """x - y component by component (`Scalars.sub`: x + (-y) at run time)."""
    if x.type != y.type:
        raise _not_defined("-", x, y, _broadcast_hint(x, y))
    return Value(x.type, tuple(s.sub(a, b) for a, b in zip(x.items, y.items, strict=True)))


def _broadcast_hint(x: Value, y: Value) -> str:
    if SCALAR in (x.type, y.type):
        return "scalars are not broadcast; build the vector with vec3(...)"
    return ""


def neg(s: Scalars, x: Value) -> Value:
    return Value(x.type, tuple(s.neg(a) for a in x.items))


def _rows(m: Value) -> list[tuple[Item, ...]]:
    return [m.items[3 * r : 3 * r + 3] for r in range(3)]


def _sum(s: Scalars, terms: list[Item]) -> Item:
    total = terms[0]
    for t in terms[1:]:
        total = s.add(total, t)
    return total


def _dot(s: Scalars, a: tuple[Item, ...], b: tuple[Item, ...]) -> Item:
    return _sum(s, [s.mul(p, q) for p, q in zip(a, b, strict=True)])


def mul(s: Scalars, x: Value, y: Value) -> Value:
    """scalar*anything, anything*scalar, mat3*vec3, mat3*mat3."""
    if x.type == SCALAR:
        return Value(y.type, tuple(s.mul(x.items[0], b) for b in y.items))
    if y.type == SCALAR:
        return Value(x.type, tuple(s.mul(a, y.items[0]) for a in x.items))
    if x.type == MAT3 and y.type == VEC3:
        return Value(VEC3, tuple(_dot(s, row, y.items) for row in _rows(x)))
    if x.type == MAT3 and y.type == MAT3:
        cols = _rows(transpose(y))
        return Value(MAT3, tuple(_dot(s, row, col) for row in _rows(x) for col in cols))
    if x.type == VEC3 and y.type == VEC3:
        raise _not_defined("*", x, y, "use cross(a, b) or dot(a, b)")
    raise _not_defined("*", x, y, "a vec3 is a column vector: write transpose(M)*v")


def div(s: Scalars, x: Value, y: Value) -> Value:
    """x / y for a scalar y known at compile time: a multiply by 1/y where x is run-time."""
    if y.type != SCALAR:
        raise _not_defined("/", x, y, "only division by a scalar is defined")
    divisor = y.items[0]
    if not isinstance(divisor, Known):
        raise TypeMismatch("the divisor must be known at compile time",
                           "the APAC has no divider; supply the reciprocal as an input")
    factor = reciprocal(divisor)
    return Value(x.type, tuple(consteval.div(a, divisor) if isinstance(a, Known)
                               else s.mul(a, factor) for a in x.items))


def transpose(m: Value) -> Value:
    _expect("transpose", (m,), (MAT3,))
    return Value(MAT3, tuple(m.items[3 * c + r] for r in range(3) for c in range(3)))


def cross(s: Scalars, a: Value, b: Value) -> Value:
    """(a.y b.z - a.z b.y, a.z b.x - a.x b.z, a.x b.y - a.y b.x)."""
    _expect("cross", (a, b), (VEC3, VEC3))
    (ax, ay, az), (bx, by, bz) = a.items, b.items
    return Value(VEC3, (
        s.add(s.mul(ay, bz), s.neg(s.mul(az, by))),
        s.add(s.mul(az, bx), s.neg(s.mul(ax, bz))),
        s.add(s.mul(ax, by), s.neg(s.mul(ay, bx))),
    ))


def dot(s: Scalars, a: Value, b: Value) -> Value:
    _expect("dot", (a, b), (VEC3, VEC3))
    return scalar(_dot(s, a.items, b.items))


def vec3(*args: Value) -> Value:
    _expect("vec3", args, (SCALAR,) * 3)
    return Value(VEC3, tuple(a.items[0] for a in args))


def mat3(*args: Value) -> Value:
    """Nine scalars, row by row."""
    _expect("mat3", args, (SCALAR,) * 9)
    return Value(MAT3, tuple(a.items[0] for a in args))


def diag(*args: Value) -> Value:
    _expect("diag", args, (SCALAR,) * 3)
    (a,), (b,), (c,) = (v.items for v in args)
    zero = structural(0.0)
    return Value(MAT3, (a, zero, zero, zero, b, zero, zero, zero, c))


def unit_z() -> Value:
    """The unit vector z = (0, 0, 1), the joint axis of every frame."""
    return Value(VEC3, (structural(0.0), structural(0.0), structural(1.0)))


def _expect(func: str, args: tuple[Value, ...], types: tuple[str, ...]) -> None:
    got = tuple(a.type for a in args)
    if got != types:
        want = _signature(types)
        raise TypeMismatch(f"{func} expects {want}, got {_signature(got)}")


def _signature(types: tuple[str, ...]) -> str:
    if len(types) > 3 and len(set(types)) == 1:
        return f"{len(types)} {types[0]}s"
    return "(" + ", ".join(types) + ")"


def component(v: Value, k: int) -> Value:
    """v[k] of a vec3, k = 1..3."""
    if v.type != VEC3:
        raise TypeMismatch(f"a {v.type} has no component [{k}]",
                           "index a mat3 with two indices, M[r, c]" if v.type == MAT3 else "")
    if not 1 <= k <= 3:
        raise TypeMismatch(f"vec3 component {k} is out of range 1..3")
    return scalar(v.items[k - 1])


def member(v: Value, name: str) -> Value:
    """v.x, v.y, v.z of a vec3."""
    if v.type != VEC3 or name not in COMPONENTS:
        raise TypeMismatch(f"a {v.type} has no component .{name}",
                           "a vec3 has components .x, .y and .z" if v.type == VEC3 else "")
    return scalar(v.items[COMPONENTS.index(name)])


def entry(m: Value, r: int, c: int) -> Value:
    """M[r, c] of a mat3, 1-based."""
    if m.type != MAT3:
        raise TypeMismatch(f"a {m.type} has no entry [{r}, {c}]")
    if not (1 <= r <= 3 and 1 <= c <= 3):
        raise TypeMismatch(f"mat3 entry [{r}, {c}] is out of range 1..3")
    return scalar(m.items[3 * (r - 1) + (c - 1)])


def component_name(base: str, kind: str, k: int) -> str:
    """How component k of a named vec3 or mat3 constant is written: `rbar[2].x`,
    `I[2][1, 1]`."""
    if kind == SCALAR:
        return base
    if kind == VEC3:
        return f"{base}.{COMPONENTS[k]}"
    return f"{base}[{k // 3 + 1}, {k % 3 + 1}]"
