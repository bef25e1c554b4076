"""The DSL frontend: source text -> checked AST -> scalar dataflow IR (language.md).

    parse(text, filename) -> ast.Module
    lower.lower_source(text, filename, defines=..., fold=..., machine=...) -> Lowered
    pretty.pretty(module) -> str       (parse(pretty(m)) == m)

Modules: grammar.lark and parser.py (syntax, error recovery), ast.py (nodes with
positions), pretty.py (canonical text), consteval.py (compile-time scalars), algebra.py
(vec3/mat3 algebra in scalar operations), defines.py (`-D`), symbols.py (names and
scopes), semantics.py (types, unrolling, inlining, diagnostics), emitter.py (the
protocol the walk emits through), ir_emitter.py and lower.py (the IR), runtime.py (state,
`every setpoint:`, `repeat N:`: one graph per block, apacc/ir/blocks.py).  The language
itself is described in language.md.  Every problem of a file is reported at once as one
`SourceError`: `file:line:col: error: message`, the line, a caret and a hint.
"""

from __future__ import annotations

from apacc.diagnostics import Diagnostics
from apacc.frontend import ast
from apacc.frontend.parser import parse_into


def raise_if_errors(diags: Diagnostics) -> None:
    diags.items.sort(key=lambda d: (d.line, d.col))
    diags.raise_if_errors()


def parse(text: str, filename: str = "<source>") -> ast.Module:
    """The program's syntax tree; a SourceError with every syntax error otherwise."""
    diags = Diagnostics(filename, text)
    module = parse_into(text, diags)
    raise_if_errors(diags)
    assert module is not None  # None only after an error, raised above
    return module


__all__ = ["parse", "raise_if_errors"]
