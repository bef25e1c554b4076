"""On-chip functions in the IR: sin and cos of a run-time value (docs/blocks.md, "On-chip
sin and cos"; the method is docs/servo.md, "sin and cos on the chip").

`chip_sin(x)` and `chip_cos(x)` of a run-time x are not add/multiply expressions the
passes may rewrite: the range reduction of `apacc.servo.sincos.SINCOS` rounds with
magic-number adds that only work in the APAC's truncating arithmetic, and a pass that
folds, reassociates or balances them (all valid in float64) breaks it.  So the frontend
lowers them to a *cut* the passes cannot see through:

    output "sincos:K"   (x)         -- the argument leaves the graph
    input  "sincos:K:c", "sincos:K:s" -- cos x and sin x come back as unknown values

one cut per argument node.  The passes run on the cut graph; then `splice` replaces each
cut by the op sequence `SINCOS` itself (its constants ordinary const nodes, its ops add and
mul nodes), after every pass, so what is scheduled and what `evaluate_apac` runs are
exactly the chip's ops.  An unread half (only cos wanted) is removed with what only it
needed.

`evaluate_cut` evaluates a cut graph with any evaluator and any sin/cos: the cut inputs
are filled from the cut outputs, round after round, one round per level of nesting.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

import networkx as nx
import numpy as np
from numpy.typing import ArrayLike

from apacc.ir import graph as ir
from apacc.ir.evaluate import Plan, plan
from apacc.ir.passes.lib.rewrite import Rewriter, remove_dead
from apacc.servo.sincos import SINCOS

CUT_PREFIX = "sincos:"
HALVES = ("c", "s")
"""The cut inputs of one argument: cos and sin, the outputs of `SINCOS` in that order."""


def cut_name(k: int) -> str:
    """The output node carrying the argument of cut k."""
    return f"{CUT_PREFIX}{k}"


def half_name(cut: str, half: str) -> str:
    """The input node bringing back cos ("c") or sin ("s") of the cut named `cut`."""
    return f"{cut}:{half}"


def is_cut(name: str | None) -> bool:
    return name is not None and name.startswith(CUT_PREFIX)


def cuts(g: nx.DiGraph) -> dict[str, tuple[int, dict[str, int]]]:
    """Cut output name -> (its output node, half -> input node) for every cut of g."""
    found: dict[str, tuple[int, dict[str, int]]] = {}
    halves: dict[str, dict[str, int]] = {}
    for n in ir.inputs(g):
        name = g.nodes[n]["name"]
        if is_cut(name):
            base, _, half = name.rpartition(":")
            halves.setdefault(base, {})[half] = n
    for n in ir.outputs(g):
        name = g.nodes[n]["name"]
        if is_cut(name):
            found[name] = (n, halves.get(name, {}))
    return found


def splice(g: nx.DiGraph) -> nx.DiGraph:
    """A copy of g with every cut replaced by the ops of `SINCOS` (see the module
    docstring); cuts with the same argument node share one sequence."""
    h = g.copy()
    rw = Rewriter(h)
    done: dict[int, dict[str, int]] = {}
    for _, (out, halves) in sorted(cuts(h).items()):
        (arg,) = ir.args(h, out)
        span = h.nodes[out]["span"]
        results = done.get(arg)
        if results is None:
            results = _instantiate(rw, arg, span)
            done[arg] = results
        h.remove_node(out)
        for half, n in halves.items():
            ir.replace_uses(h, n, results[half])
            h.remove_node(n)
    remove_dead(h)
    ir.check(h)
    return h


def _instantiate(rw: Rewriter, arg: int, span: ir.Span | None) -> dict[str, int]:
    """Add SINCOS's ops reading `arg` (each op a new node, so nothing merges with the
    program's own ops; constants shared with equal ones already there); return its
    outputs' nodes by name."""
    env = {SINCOS.inputs[0]: arg}

    def operand(x: str | float) -> int:
        return env[x] if isinstance(x, str) else rw.const(x, span=span)

    for op in SINCOS.ops:
        env[op.out] = ir.add_node(rw.g, op.kind, (operand(op.a), operand(op.b)), span=span)
    return {name: env[name] for name in SINCOS.outputs}


Evaluator = Callable[[Plan, Mapping[str, ArrayLike]], dict[str, np.ndarray]]
SinCos = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]


@dataclass(frozen=True)
class CutGraph:
    """A cut graph made ready to evaluate again and again (a block at every tick): its
    evaluation plan, each cut's output name with the names of the halves it brings back,
    and how many rounds the cuts need (one per level of nesting, plus one)."""

    plan: Plan
    cuts: tuple[tuple[str, tuple[tuple[str, str], ...]], ...]
    rounds: int


def prepare(g: nx.DiGraph) -> CutGraph:
    """g as a `CutGraph`."""
    table = cuts(g)
    halves = tuple((name, tuple((half, half_name(name, half)) for half in HALVES
                                if half in table[name][1]))
                   for name in table)
    return CutGraph(plan(g), halves, _nesting(g, table) + 1)


def evaluate_cut(g: nx.DiGraph | CutGraph, inputs: Mapping[str, np.ndarray],
                 evaluate: Evaluator, sincos: SinCos,
                 fill: float = 0.0) -> dict[str, np.ndarray]:
    """Outputs of cut graph g by `evaluate`, with `sincos(argument) -> (cos, sin)` standing
    in for each cut; the cut outputs are left out of the result.  `fill` is what the cut
    inputs hold before their first round."""
    cg = g if isinstance(g, CutGraph) else prepare(g)
    given: dict[str, ArrayLike] = dict(inputs)  # the cut inputs start as `fill`
    for _, halves in cg.cuts:
        for _, name in halves:
            given[name] = fill
    for _ in range(cg.rounds):
        out = evaluate(cg.plan, given)
        for name, halves in cg.cuts:
            c, s = sincos(out[name])
            values = dict(zip(HALVES, (c, s), strict=True))
            for half, half_input in halves:
                given[half_input] = values[half]
    return {k: v for k, v in evaluate(cg.plan, given).items() if not is_cut(k)}


def _nesting(g: nx.DiGraph, table: dict) -> int:
    """How many cuts deep the deepest cut argument is (0: no cut reads a cut)."""
    half_nodes = {n: name for name, (_, halves) in table.items() for n in halves.values()}
    depth: dict[str, int] = {}

    def level(name: str) -> int:
        if name not in depth:
            out = table[name][0]
            above = {half_nodes[a] for a in nx.ancestors(g, out) if a in half_nodes}
            depth[name] = 1 + max((level(c) for c in above), default=-1)
        return depth[name]

    return max((level(name) for name in table), default=0)
