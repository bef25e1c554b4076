"""Names of a program: symbols, scopes and the placeholders of failed evaluation.

A `Symbol` is one declared name (const, input, output, local, family, parameter, loop
variable, function) with its value or family elements and what the checks need: where
each element was assigned and which were read.  Scopes chain to the top level; shadowing
is allowed only across a function boundary (apacc/frontend/language.md, "Declarations").
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass, field

from apacc.frontend import ast
from apacc.frontend.algebra import Value


class Poison:
    """The value of an expression that had an error; using it reports nothing more."""


POISON = Poison()


@dataclass(eq=False)
class Symbol:
    """A declared name.  kind: const, input, output, local, family, param, loop, function,
    state.
    A family has `range` (lo, hi) and `elements`; anything else has `value`.  `where` maps
    each assigned element (None for a non-family) to its statement, `used` the elements
    read."""

    name: str
    kind: str
    pos: ast.Pos
    type: str | None = None
    range: tuple[int, int] | None = None
    value: Value | FamilyRef | Poison | None = None
    elements: dict[int | tuple[int, int], Value | Poison] = field(default_factory=dict)
    where: dict[int | tuple[int, int] | None, ast.Pos] = field(default_factory=dict)
    used: set[int | tuple[int, int] | None] = field(default_factory=set)
    definition: ast.Def | None = None
    labels: dict[int | None, str] = field(default_factory=dict)
    broken: bool = False  # its declaration had an error: uses report nothing more
    cols: tuple[int, int] | None = None  # a 2-D const family's second range; keys (i, j)

    @property
    def family(self) -> bool:
        return self.range is not None

    def element_name(self, k) -> str:
        if isinstance(k, tuple):
            return f"{self.name}[{k[0]}, {k[1]}]"
        return self.name if k is None else f"{self.name}[{k}]"

    def declared(self) -> str:
        """How it was declared: `q[1..6]`, `K[1..6, 1..6]` or `q`."""
        if self.range is None:
            return self.name
        cols = "" if self.cols is None else f", {self.cols[0]}..{self.cols[1]}"
        return f"{self.name}[{self.range[0]}..{self.range[1]}{cols}]"

    def keys(self) -> list:
        if self.range is None:
            return [None]
        rows = range(self.range[0], self.range[1] + 1)
        if self.cols is None:
            return list(rows)
        return [(i, j) for i in rows for j in range(self.cols[0], self.cols[1] + 1)]


@dataclass(frozen=True)
class FamilyRef:
    """A family named without an index: only indexing it, or passing it on, is allowed."""

    symbol: Symbol


class Scope:
    """Names of one block.  Loop bodies get a fresh scope per iteration; a function body's
    scope sees the top level but may shadow it (its parameters often do)."""

    def __init__(self, parent: Scope | None, function: bool = False):
        self.parent = parent
        self.function = function
        self.symbols: dict[str, Symbol] = {}

    def lookup(self, name: str) -> Symbol | None:
        scope: Scope | None = self
        while scope is not None:
            if name in scope.symbols:
                return scope.symbols[name]
            scope = scope.parent
        return None

    def clash(self, name: str) -> Symbol | None:
        """The symbol a new `name` here would collide with (shadowing is allowed only
        across a function boundary)."""
        scope: Scope | None = self
        while scope is not None:
            if name in scope.symbols:
                return scope.symbols[name]
            if scope.function:
                return None
            scope = scope.parent
        return None

    def visible(self) -> list[str]:
        names: list[str] = []
        scope: Scope | None = self
        while scope is not None:
            names += scope.symbols
            scope = scope.parent
        return names

    @property
    def top(self) -> bool:
        return self.parent is None


KIND = {"const": "const", "input": "input", "output": "output", "local": "local",
        "family": "family", "param": "parameter", "loop": "loop variable",
        "function": "function", "state": "state"}


def a_kind(kind: str) -> str:
    """`an input`, `a const`: the kind of a symbol with its article."""
    word = KIND[kind]
    return ("an " if word[0] in "aeiou" else "a ") + word


def nearest(name: str, candidates: list[str]) -> str:
    """`did you mean 'x'?` for the closest candidate, or ''."""
    close = difflib.get_close_matches(name, sorted(set(candidates)), n=1, cutoff=0.6)
    return f"did you mean '{close[0]}'?" if close else ""


def plural(names: list[str], one: str, many: str) -> str:
    return f"{one} {names[0]}" if len(names) == 1 else f"{many} {', '.join(names)}"
