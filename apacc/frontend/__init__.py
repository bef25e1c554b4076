"""The DSL frontend: source text -> checked AST -> scalar dataflow IR (language.md).

    compile_source(text, filename, defines=..., fold=...) -> Lowered
    parse(text, filename) -> ast.Program
    pretty(program) -> str             (parse(pretty(p)) == p)

Modules: grammar.lark and parser.py (syntax, error recovery), ast.py (nodes with
positions), pretty.py (canonical text), consteval.py (compile-time scalars), algebra.py
(vec3/mat3 algebra in scalar operations), defines.py (`-D`), symbols.py (names and
scopes), semantics.py (types, unrolling, inlining, diagnostics), emitter.py and lower.py
(the IR).  The language itself is described in language.md.  Every problem of a file is
reported at once as one `SourceError`: `file:line:col: error: message`, the line, a
caret and a hint.
"""

from __future__ import annotations

import hashlib
from collections.abc import Mapping
from dataclasses import dataclass

import networkx as nx

from apacc.frontend import ast
from apacc.frontend.diagnostics import Diagnostics
from apacc.frontend.lower import lower
from apacc.frontend.parser import parse_into
from apacc.frontend.pretty import pretty


@dataclass
class Lowered:
    """The result of `compile_source`: the IR `graph` straight from the source (no pass has
    run), the `diagnostics` (warnings only, since errors raise) and the sha256 hex digest
    of the source text."""

    graph: nx.DiGraph
    diagnostics: Diagnostics
    source_hash: str


def _raise_if_errors(diags: Diagnostics) -> None:
    diags.items.sort(key=lambda d: (d.line, d.col))
    diags.raise_if_errors()


def parse(text: str, filename: str = "<source>") -> ast.Program:
    """The program's syntax tree; a SourceError with every syntax error otherwise."""
    diags = Diagnostics(filename, text)
    program = parse_into(text, diags)
    _raise_if_errors(diags)
    return program


def compile_source(text: str, filename: str = "<source>", *,
                   defines: Mapping[str, float] | None = None, fold: bool = True) -> Lowered:
    """Parse, check and lower one source file.

    defines -- `-D` overrides: "Kp" -> 50.0, "m[2]" -> 18.0 (scalar consts only)
    fold    -- False: every constant computed from a `const` becomes an opaque const node
    Raises SourceError listing every error (and warning) of the file."""
    diags = Diagnostics(filename, text)
    program = parse_into(text, diags)
    _raise_if_errors(diags)
    graph = lower(program, diags, defines=defines, fold=fold)
    _raise_if_errors(diags)
    diags.items.sort(key=lambda d: (d.line, d.col))
    return Lowered(graph, diags, hashlib.sha256(text.encode()).hexdigest())


__all__ = ["Lowered", "compile_source", "parse", "pretty"]
