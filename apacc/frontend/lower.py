"""AST -> the scalar dataflow IR of apacc/ir/graph.py (docs/ir.md; language.md, "Lowering").

`lower` runs the semantic walk (apacc/frontend/semantics.py) with an `IREmitter`, which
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

from collections.abc import Iterator, Mapping
from contextlib import contextmanager

import networkx as nx

from apacc.frontend import ast
from apacc.frontend.consteval import Known
from apacc.frontend.defines import Defines
from apacc.frontend.diagnostics import Diagnostics
from apacc.frontend.semantics import Elaborator
from apacc.ir import onchip
from apacc.ir.blocks import SETPOINT, TICK, Block, BlockProgram
from apacc.ir.graph import Span, add_node, new_graph
from apacc.machine import APAC, Machine


class IREmitter:
    """Builds the graph; `statement` and `at` say which source the next nodes come from."""

    def __init__(self, filename: str, fold: bool):
        self.graph = new_graph()
        self.filename = filename
        self.fold = fold
        self.label = ""
        self.pos = ast.NOWHERE
        self.consts: dict[int, tuple[Known, int]] = {}
        self.cuts: dict[tuple[int, int], str] = {}  # (id(graph), argument node) -> cut name
        self.halves: dict[tuple[int, str, str], int] = {}

    def statement(self, label: str, pos: ast.Pos) -> None:
        self.label = label
        self.pos = pos
        self.consts = {}

    @contextmanager
    def at(self, pos: ast.Pos) -> Iterator[None]:
        outer, self.pos = self.pos, pos
        try:
            yield
        finally:
            self.pos = outer

    def _span(self, pos: ast.Pos | None = None, label: str | None = None) -> Span:
        p = self.pos if pos is None else pos
        return Span(self.filename, p.line, p.col, p.end_line, p.end_col,
                    self.label if label is None else label)

    def input(self, name: str) -> int:
        return add_node(self.graph, "input", name=name, span=self._span())

    def const(self, value: Known) -> int:
        cached = self.consts.get(id(value))
        if cached is not None and cached[0] is value:
            return cached[1]
        node = add_node(self.graph, "const", value=value.value,
                        name=value.text if value.named else None,
                        opaque=value.named and not self.fold, span=self._span())
        self.consts[id(value)] = (value, node)
        return node

    def add(self, a: int, b: int) -> int:
        return add_node(self.graph, "add", (a, b), span=self._span())

    def mul(self, a: int, b: int) -> int:
        return add_node(self.graph, "mul", (a, b), span=self._span())

    def neg(self, a: int) -> int:
        return add_node(self.graph, "neg", (a,), span=self._span())

    def sincos(self, a: int, half: str) -> int:
        """cos ("c") or sin ("s") of node a on the chip: one cut per argument node
        (apacc/ir/onchip.py), each half an input node made once."""
        key = (id(self.graph), a)
        cut = self.cuts.get(key)
        if cut is None:
            cut = onchip.cut_name(sum(k[0] == key[0] for k in self.cuts))
            self.cuts[key] = cut
            add_node(self.graph, "output", (a,), name=cut, span=self._span())
        node = self.halves.get((key[0], cut, half))
        if node is None:
            node = add_node(self.graph, "input", name=onchip.half_name(cut, half),
                            span=self._span())
            self.halves[(key[0], cut, half)] = node
        return node

    def output(self, name: str, item: Known | int, pos: ast.Pos, label: str) -> None:
        self.statement(label, pos)
        node = self.const(item) if isinstance(item, Known) else item
        add_node(self.graph, "output", (node,), name=name, span=self._span())


def lower_blocks(program: ast.Program, diags: Diagnostics, *,
                 defines: Mapping[str, float] | None = None, fold: bool = True,
                 machine: Machine = APAC) -> BlockProgram | None:
    """The block program of a program with runtime blocks (apacc/frontend/runtime.py), or
    of a plain program (one set-point block, no state); None when `diags` has an error."""
    from apacc.frontend.runtime import BlockEmitter, RuntimeElaborator, has_runtime_blocks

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


def lower(program: ast.Program, diags: Diagnostics, *,
          defines: Mapping[str, float] | None = None, fold: bool = True) -> nx.DiGraph:
    """The program's IR graph; problems go to `diags` (the graph is meaningless if any is
    an error)."""
    emitter = IREmitter(diags.file, fold)
    Elaborator(diags, emitter, Defines.parse(defines)).run(program)
    return emitter.graph
