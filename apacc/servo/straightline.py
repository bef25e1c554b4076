"""Straight-line Python from a traced scalar computation (used by apacc/servo/plant_dynamics.py).

A function written with + - * / on numbers can be run once on `Term`s instead of floats:
every operation with a Term records one line of Python, and the lines become a function of
the inputs (`Trace.compile`).  Numbers that are not Terms (the robot's constants) are
computed at trace time, so the generated code keeps only what depends on the inputs, and
operations whose result is known exactly are not emitted: x * 0 = 0, x * 1 = x, x * -1 = -x,
x + 0 = x, x - 0 = x, 0 - x = -x, x / 1 = x, and negations move into constants or
turn the operation around: -(-x) = x, -(x k) = x (-k), (-x) k = x (-k), a + (-b) = a - b,
(-a) + b = b - a, a - (-b) = a + b, (-a)(-b) = a b, (-x) / k = x / (-k) (all exact in IEEE
arithmetic).  An operation already recorded on the same
operands is not recorded again (common subexpressions).  Each emitted line is the
operation the float computation would do, in the same order, so the generated function
returns what the function itself returns on floats, up to the sign of a zero.

For a small arm the per-operation cost of numpy on tiny arrays dominates an evaluation of its
dynamics; generated straight-line float code does the same arithmetic without it (issue 15).
"""

from __future__ import annotations

import math
import re
from collections import Counter
from collections.abc import Callable, Sequence


class Term:
    """A value of the traced computation: a local variable of the generated code."""

    __slots__ = ("name", "trace")

    def __init__(self, trace: Trace, name: str):
        self.trace = trace
        self.name = name

    def __add__(self, other):
        return self.trace.binary("+", self, other)

    def __radd__(self, other):
        return self.trace.binary("+", other, self)

    def __sub__(self, other):
        return self.trace.binary("-", self, other)

    def __rsub__(self, other):
        return self.trace.binary("-", other, self)

    def __mul__(self, other):
        return self.trace.binary("*", self, other)

    def __rmul__(self, other):
        return self.trace.binary("*", other, self)

    def __truediv__(self, other):
        return self.trace.binary("/", self, other)

    def __rtruediv__(self, other):
        return self.trace.binary("/", other, self)

    def __neg__(self):
        return self.trace.negate(self)


Value = Term | float


class Trace:
    """The lines recorded so far, and the inputs they may read."""

    def __init__(self) -> None:
        self.lines: list[str] = []
        self.emitted = 0  # lines of the last compiled function
        self._known: dict[tuple, Term] = {}
        self._negated: dict[str, Term] = {}  # name of -x: x
        self._scaled: dict[str, tuple[Term, float]] = {}  # name of x k (k a constant): x, k
        self._operands: list[tuple[str, ...]] = []  # the Terms each line reads

    def input(self, name: str) -> Term:
        """An argument of the generated function (not of the form t<digits>, the names of
        recorded lines)."""
        if not name.isidentifier() or _TERM.fullmatch(name):
            raise ValueError(f"straight-line code: {name!r} cannot name an input")
        return Term(self, name)

    def _record(self, key: tuple, expression: str, operands: tuple[str, ...]) -> Term:
        term = self._known.get(key)
        if term is None:
            term = self._known[key] = Term(self, f"t{len(self.lines)}")
            self.lines.append(f"{term.name} = {expression}")
            self._operands.append(operands)
        return term

    def binary(self, op: str, a: Value, b: Value) -> Value:
        """a op b, folded where the result is known exactly."""
        if not isinstance(a, Term | float | int) or not isinstance(b, Term | float | int):
            return NotImplemented
        minus_a, minus_b = self._inner(a), self._inner(b)  # x where a (b) is -x
        if op == "*":
            for x, y in ((a, b), (b, a)):
                if not isinstance(x, Term):
                    if x == 0:
                        return 0.0
                    if x == 1:
                        return y
                    if x == -1:
                        return -y
                    inner = self._inner(y)
                    if inner is not None:  # (-z) k = z (-k)
                        return self.binary("*", inner, -x)
            if minus_a is not None and minus_b is not None:
                return self.binary("*", minus_a, minus_b)
        elif op == "+":
            if not isinstance(a, Term) and a == 0:
                return b
            if not isinstance(b, Term) and b == 0:
                return a
            if minus_b is not None:
                return self.binary("-", a, minus_b)
            if minus_a is not None:
                return self.binary("-", b, minus_a)
        elif op == "-":
            if not isinstance(b, Term) and b == 0:
                return a
            if not isinstance(a, Term) and a == 0:
                return -b
            if minus_b is not None:
                return self.binary("+", a, minus_b)
        elif op == "/":
            if not isinstance(b, Term) and b == 1:
                return a
            if not isinstance(b, Term) and minus_a is not None:  # (-z) / k = z / (-k)
                return self.binary("/", minus_a, -b)
        left, right = _text(a), _text(b)
        if op in "+*" and right < left:  # commutative: one key for both orders
            key = (op, right, left)
        else:
            key = (op, left, right)
        term = self._record(key, f"{left} {op} {right}", _names(a, b))
        if op == "*" and isinstance(a, Term) and not isinstance(b, Term):
            self._scaled[term.name] = (a, float(b))
        elif op == "*" and isinstance(b, Term) and not isinstance(a, Term):
            self._scaled[term.name] = (b, float(a))
        return term

    def negate(self, a: Term) -> Value:
        """-a; -(-x) is x and -(x k) is x (-k)."""
        inner = self._negated.get(a.name)
        if inner is not None:
            return inner
        if a.name in self._scaled:
            x, k = self._scaled[a.name]
            return self.binary("*", x, -k)
        term = self._record(("neg", a.name), f"-{a.name}", (a.name,))
        self._negated[term.name] = a
        return term

    def _inner(self, value: Value) -> Term | None:
        """x if `value` is the recorded -x, else None."""
        return self._negated.get(value.name) if isinstance(value, Term) else None

    def call(self, function: str, a: Value) -> Value:
        """function(a), a name the generated code is given (`compile`'s namespace)."""
        return self._record((function, _text(a)), f"{function}({_text(a)})", _names(a))

    def compile(self, name: str, arguments: Sequence[str], results: Sequence[Value],
                namespace: dict) -> Callable:
        """The function `name(*arguments)` returning the tuple of `results`.  Lines whose
        value no result needs are left out; a value used once is written into the line
        that uses it, in parentheses (the same operations in the same order, fewer local
        variables)."""
        returned = [_text(r) for r in results]
        live = set(_names(*results))
        kept = []
        for line, operands in zip(reversed(self.lines), reversed(self._operands), strict=True):
            target = line.split(" = ", 1)[0]
            if target in live:
                kept.append((target, line.split(" = ", 1)[1], operands))
                live.update(operands)
        kept.reverse()
        uses = Counter(returned)
        for _, _, operands in kept:
            uses.update(operands)
        inline: dict[str, tuple[str, int]] = {}  # name: (expression, parenthesis depth)

        body = []
        for target, expression, _ in kept:
            depth = 0

            def substitute(match: re.Match) -> str:
                nonlocal depth
                text = match.group(0)
                if text not in inline:
                    return text
                inner, level = inline.pop(text)
                depth = max(depth, level + 1)
                return f"({inner})"

            expression = _TERM.sub(substitute, expression)
            if uses[target] == 1 and target not in returned and depth < _MAX_DEPTH:
                inline[target] = expression, depth
            else:
                body.append(f"{target} = {expression}")
        self.emitted = len(kept)
        lines = "\n    ".join(body) or "pass"
        source = (f"def {name}({', '.join(arguments)}):\n    {lines}\n"
                  f"    return ({', '.join(returned)},)\n")
        scope = dict(namespace)
        exec(compile(source, f"<apacc {name}>", "exec"), scope)
        return scope[name]


_TERM = re.compile(r"\bt[0-9]+\b")  # a recorded line's name in an expression
_MAX_DEPTH = 40  # nested parentheses per line, well inside the parser's limit


def _names(*values: Value) -> tuple[str, ...]:
    return tuple(v.name for v in values if isinstance(v, Term))


def _text(value: Value) -> str:
    if isinstance(value, Term):
        return value.name
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"straight-line code: constant {value!r} is not finite")
    return repr(value)
