"""The DSL frontend: source text -> checked AST -> scalar dataflow IR (language.md).

    compile_source(text, filename, defines=..., fold=...) -> Lowered
    compile_blocks(text, filename, defines=..., fold=..., machine=...) -> LoweredBlocks
    parse(text, filename) -> ast.Program
    pretty(program) -> str             (parse(pretty(p)) == p)

Modules: grammar.lark and parser.py (syntax, error recovery), ast.py (nodes with
positions), pretty.py (canonical text), consteval.py (compile-time scalars), algebra.py
(vec3/mat3 algebra in scalar operations), defines.py (`-D`), symbols.py (names and
scopes), semantics.py (types, unrolling, inlining, diagnostics), emitter.py and lower.py
(the IR), runtime.py (state, `every setpoint:`, `repeat N:`: one graph per block,
apacc/ir/blocks.py).  The language itself is described in language.md.  Every problem of a file is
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
from apacc.frontend.lower import lower, lower_blocks
from apacc.frontend.parser import parse_into
from apacc.frontend.pretty import pretty
from apacc.frontend.runtime import RUNTIME_STATEMENTS, has_runtime_blocks, uses_on_chip
from apacc.ir.blocks import BlockProgram
from apacc.machine import APAC, Machine


@dataclass
class Lowered:
    """The result of `compile_source`: the IR `graph` straight from the source (no pass has
    run), the `diagnostics` (warnings only, since errors raise) and the sha256 hex digest
    of the source text."""

    graph: nx.DiGraph
    diagnostics: Diagnostics
    source_hash: str


@dataclass
class LoweredBlocks:
    """The result of `compile_blocks`: the `program` straight from the source (no pass has
    run), the `diagnostics` (warnings only) and the sha256 hex digest of the source."""

    program: BlockProgram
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
    if has_runtime_blocks(program):
        at = _first_runtime(program.body)
        diags.error("this program has runtime blocks: compile it with "
                    "apacc.frontend.compile_blocks", at.line, at.col,
                    hint="compile_source makes the one graph of a program without them")
        _raise_if_errors(diags)
    graph = lower(program, diags, defines=defines, fold=fold)
    _raise_if_errors(diags)
    diags.items.sort(key=lambda d: (d.line, d.col))
    return Lowered(graph, diags, hashlib.sha256(text.encode()).hexdigest())


def compile_blocks(text: str, filename: str = "<source>", *,
                   defines: Mapping[str, float] | None = None, fold: bool = True,
                   machine: Machine = APAC) -> LoweredBlocks:
    """Parse, check and lower any program to a block program (apacc/ir/blocks.py): one
    set-point block and no state for a program without runtime blocks.  `machine` bounds
    the repeat count (`lc_max`).  Raises SourceError listing every error of the file."""
    diags = Diagnostics(filename, text)
    program = parse_into(text, diags)
    _raise_if_errors(diags)
    blocks = lower_blocks(program, diags, defines=defines, fold=fold, machine=machine)
    _raise_if_errors(diags)
    diags.items.sort(key=lambda d: (d.line, d.col))
    return LoweredBlocks(blocks, diags, hashlib.sha256(text.encode()).hexdigest())


def needs_blocks(text: str, filename: str = "<source>") -> bool:
    """Does the source need the block compiler: state, runtime blocks or on-chip sin/cos?
    False for text that does not parse (its compilation reports the syntax errors)."""
    diags = Diagnostics(filename, text)
    program = parse_into(text, diags)
    return program is not None and (has_runtime_blocks(program) or uses_on_chip(program))


def _first_runtime(body) -> ast.Pos:
    for s in body:
        if isinstance(s, RUNTIME_STATEMENTS):
            return s.pos
        if isinstance(s, ast.For | ast.Def):
            inner = _first_runtime(s.body)
            if inner is not ast.NOWHERE:
                return inner
    return ast.NOWHERE


__all__ = ["Lowered", "LoweredBlocks", "compile_blocks", "compile_source", "parse", "pretty",
           "needs_blocks"]
