"""AST -> the block program of apacc/ir/blocks.py, one scalar dataflow graph of
apacc/ir/graph.py per block (docs/ir.md; language.md, "Lowering").

`lower_source` parses, checks and lowers a source file; `lower_program` lowers any
program: a plain one (no state, no runtime blocks) by `lower` to one set-point block, one
with runtime blocks by apacc/frontend/runtime.py.  `lower` runs the semantic walk
(apacc/frontend/semantics.py) with an `IREmitter` (apacc/frontend/ir_emitter.py), which
turns each run-time scalar operation into one IR node -- structurally, with no
simplification: x - y is add(x, neg(y)), a*0 is a multiply.  A compile-time `Known` that
meets a run-time operand becomes one const node (one per Known per statement), named by
its source text when it comes from a `const` (`cos(alpha[2])`), and opaque when
`fold=False` and it does: `--no-fold` keeps robot parameters as opaque constant
registers while the 0s and 1s written in the source stay ordinary constants.

Inputs get their nodes at the declaration, in declaration order; outputs get theirs after
the whole program, in declaration order, so IB and OB orders are those of the source.
Every node's `Span` has the text it came from and `label`, the statement it belongs to
(its equation tag such as "eq3", or "w[3] = ..."), for listings and plots.
"""

from __future__ import annotations

import hashlib
from collections.abc import Mapping
from dataclasses import dataclass

import networkx as nx

from apacc.diagnostics import Diagnostics
from apacc.frontend import ast, raise_if_errors
from apacc.frontend.defines import Defines
from apacc.frontend.ir_emitter import IREmitter
from apacc.frontend.parser import parse_into
from apacc.frontend.runtime import BlockEmitter, RuntimeElaborator, has_runtime_blocks
from apacc.frontend.semantics import Elaborator
from apacc.ir.blocks import SETPOINT, TICK, Block, BlockProgram
from apacc.ir.graph import new_graph
from apacc.machine import APAC, Machine


@dataclass
class Lowered:
    """The result of `lower_source`: the block `program` straight from the source (no pass
    has run; a plain program is one set-point block without state), the `diagnostics`
    (warnings only, since errors raise) and the sha256 hex digest of the source text."""

    program: BlockProgram
    diagnostics: Diagnostics
    source_hash: str

    @property
    def graph(self) -> nx.DiGraph:
        """The one graph of a plain program; ValueError for one with runtime structure."""
        if self.program.states or self.program.tick:
            raise ValueError("this program has state or a tick block: use .program")
        return self.program.setpoint.graph


def lower_source(text: str, filename: str = "<source>", *,
                 defines: Mapping[str, float] | None = None, fold: bool = True,
                 machine: Machine = APAC) -> Lowered:
    """Parse, check and lower one source file to a block program (apacc/ir/blocks.py).

    defines -- `-D` overrides: "Kp" -> 50.0, "m[2]" -> 18.0 (scalar consts only)
    fold    -- False: every constant computed from a `const` becomes an opaque const node
    machine -- bounds the repeat count (`lc_max`)
    Raises SourceError listing every error (and warning) of the file."""
    diags = Diagnostics(filename, text)
    module = parse_into(text, diags)
    raise_if_errors(diags)
    assert module is not None  # None only after an error, raised above
    program = lower_program(module, diags, defines=defines, fold=fold, machine=machine)
    raise_if_errors(diags)
    assert program is not None  # None only after an error, raised above
    return Lowered(program, diags, hashlib.sha256(text.encode()).hexdigest())


def lower_program(program: ast.Module, diags: Diagnostics, *,
                  defines: Mapping[str, float] | None = None, fold: bool = True,
                  machine: Machine = APAC) -> BlockProgram | None:
    """The block program of a program with runtime blocks (apacc/frontend/runtime.py), or
    of a plain program (one set-point block, no state); None when `diags` has an error."""
    if not has_runtime_blocks(program):
        graph = lower(program, diags, defines=defines, fold=fold)
        return None if diags.errors else BlockProgram((), (Block(SETPOINT, graph),))
    emitter = BlockEmitter(diags.file, fold)
    walk = RuntimeElaborator(diags, emitter, Defines.parse(defines), machine)
    walk.run(program)
    if diags.errors:
        return None
    blocks = [Block(SETPOINT, emitter.graphs.get(SETPOINT, new_graph()))]
    if TICK in emitter.graphs:
        blocks.append(Block(TICK, emitter.graphs[TICK], walk.repeat))
    return BlockProgram(tuple(walk.states), tuple(blocks))


def lower(program: ast.Module, diags: Diagnostics, *,
          defines: Mapping[str, float] | None = None, fold: bool = True) -> nx.DiGraph:
    """The IR graph of a program without runtime blocks; problems go to `diags` (the graph
    is meaningless if any is an error)."""
    emitter = IREmitter(diags.file, fold)
    Elaborator(diags, emitter, Defines.parse(defines)).run(program)
    return emitter.graph
