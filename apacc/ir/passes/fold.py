"""Constant folding and propagation (docs/ir.md, "fold")."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import ClassVar

import networkx as nx

from apacc.ir import graph as ir
from apacc.ir.passes.lib.rewrite import Rewriter, known, remove_dead

_EVAL: dict[str, Callable[..., float]] = {
    "add": lambda a, b: a + b, "mul": lambda a, b: a * b, "neg": lambda a: -a}


@dataclass(frozen=True)
class ConstantFold:
    """An add, mul or neg whose operands are all non-opaque consts becomes one const
    holding the float64 result; its readers then see a const, so folding propagates in
    one sweep.  Opaque consts are never folded, and a result that is not finite is left
    for the machine (it would overflow there too)."""

    name: ClassVar[str] = "fold"

    def apply(self, g: nx.DiGraph, machine) -> nx.DiGraph:
        rw = Rewriter(g)
        for n in ir.topological(g):
            kind = ir.op(g, n)
            if kind not in _EVAL:
                continue
            values = [known(g, a) for a in ir.args(g, n)]
            if any(v is None for v in values):
                continue
            result = _EVAL[kind](*values)
            if not math.isfinite(result):
                continue
            ir.replace_uses(g, n, rw.const(result, span=ir.data(g, n)["span"]))
        remove_dead(g)
        return g
