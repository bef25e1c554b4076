"""Evaluate an IR graph over a batch of input rows (docs/ir.md, "Evaluators").

Two evaluators of the same graph:

- `evaluate_float64` -- the reference: every node in float64 numpy, const values as
  float64 whether opaque or not.  Passes must not change these numbers beyond rounding.
- `evaluate_apac` -- what the machine computes, bit for bit, using only apacc/arith.py:
  inputs and constants become float32 words by `arith.words` (round to nearest, as the
  host sends them), add is `arith.au_add`, mul is `arith.mu_mul`, and a neg is
  `arith.mu_mul(x, words(-1.0))` (the APAC has no negate; the lower-neg pass makes that
  multiply explicit, so a graph evaluates the same before and after it).  The simulator
  must reproduce these words exactly.

Both take `inputs`, a mapping from input name to a scalar or a 1-D array; all arrays have
one common length (the batch), scalars are repeated along it, and with scalars only the
batch has length 1.  Names the graph does not read are ignored (a CSV may carry more
columns); a name the graph reads but `inputs` lacks is an `ApaccError`.  Both return
output name -> 1-D array of the batch length, in output-node id order.  Either takes a
graph or its `Plan` (the graph flattened once, for a block evaluated at every tick).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

import networkx as nx
import numpy as np
from numpy.typing import ArrayLike

from apacc import arith
from apacc.errors import ApaccError
from apacc.ir import graph as ir


@dataclass(frozen=True)
class Plan:
    """A graph flattened for evaluation: its nodes in `ir.topological` order, each as
    (op, argument indices into that order, input or output name, const value), and after
    each the earlier values no later node reads (freed as it runs)."""

    steps: tuple[tuple[str, tuple[int, ...], str, float], ...]
    frees: tuple[tuple[int, ...], ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]


def plan(g: nx.DiGraph) -> Plan:
    """The evaluation plan of g (its inputs and outputs in node id order).  Only what an
    output reads is evaluated: like the machine, which never runs a dead op, a dead node
    cannot overflow."""
    live: set[int] = set()
    stack = ir.outputs(g)
    while stack:
        n = stack.pop()
        if n not in live:
            live.add(n)
            stack.extend(ir.args(g, n))
    order = [n for n in ir.topological(g) if n in live]
    index = {n: i for i, n in enumerate(order)}
    last: dict[int, int] = {}
    steps = []
    for i, n in enumerate(order):
        d = g.nodes[n]
        args = tuple(index[x] for x in d["args"])
        for a in args:
            last[a] = i
        steps.append((d["op"], args, d.get("name") or "", d.get("value", 0.0)))
    frees: list[list[int]] = [[] for _ in order]
    for a, i in last.items():
        frees[i].append(a)
    return Plan(tuple(steps), tuple(tuple(f) for f in frees),
                tuple(g.nodes[n]["name"] for n in ir.inputs(g)),
                tuple(g.nodes[n]["name"] for n in sorted(ir.outputs(g))))


def evaluate_float64(g: nx.DiGraph | Plan,
                     inputs: Mapping[str, ArrayLike]) -> dict[str, np.ndarray]:
    """Output name -> float64 values of the graph for each input row."""
    p = g if isinstance(g, Plan) else plan(g)
    rows = _batch(p, inputs)
    size = _size(rows)
    return _run(
        p,
        leaf_input=lambda name: np.broadcast_to(rows[name].astype(np.float64), (size,)),
        leaf_const=lambda value: np.full(size, value, dtype=np.float64),
        add=np.add,
        mul=np.multiply,
        neg=np.negative,
    )


def evaluate_apac(
    g: nx.DiGraph | Plan, inputs: Mapping[str, ArrayLike], ieee: bool = False
) -> dict[str, np.ndarray]:
    """Output name -> uint32 result words of the graph in APAC arithmetic for each input row.

    `ieee=True` uses numpy float32 round-to-nearest in place of the APAC's truncation
    (arith's `ieee` mode), for comparing the two.  Overflow raises `ArithmeticOverflow`
    with the first offending row as its index."""
    p = g if isinstance(g, Plan) else plan(g)
    rows = _batch(p, inputs)
    size = _size(rows)
    minus_one = arith.words(-1.0)
    return _run(
        p,
        leaf_input=lambda name: np.broadcast_to(arith.words(rows[name]), (size,)),
        leaf_const=lambda value: np.broadcast_to(arith.words(value), (size,)),
        add=lambda a, b: arith.au_add(a, b, ieee),
        mul=lambda a, b: arith.mu_mul(a, b, ieee),
        neg=lambda a: arith.mu_mul(a, minus_one, ieee),
    )


def _batch(p: Plan, inputs: Mapping[str, ArrayLike]) -> dict[str, np.ndarray]:
    """The graph's input names -> their values as numpy arrays, checked."""
    rows: dict[str, np.ndarray] = {}
    missing = []
    for name in p.inputs:
        if name not in inputs:
            missing.append(name)
            continue
        value = np.asarray(inputs[name], dtype=np.float64)
        if value.ndim > 1:
            raise ApaccError(f"input {name!r}: expected a scalar or a 1-D array, "
                             f"got shape {value.shape}")
        rows[name] = value
    if missing:
        raise ApaccError(f"missing input value for {', '.join(repr(m) for m in missing)}")
    return rows


def _size(rows: Mapping[str, np.ndarray]) -> int:
    lengths = sorted({len(v) for v in rows.values() if v.ndim == 1})
    if len(lengths) > 1:
        raise ApaccError(f"input arrays differ in length: {', '.join(map(str, lengths))}")
    return lengths[0] if lengths else 1


def _run(
    p: Plan,
    *,
    leaf_input: Callable[[str], np.ndarray],
    leaf_const: Callable[[float], np.ndarray],
    add: Callable[[np.ndarray, np.ndarray], np.ndarray],
    mul: Callable[[np.ndarray, np.ndarray], np.ndarray],
    neg: Callable[[np.ndarray], np.ndarray],
) -> dict[str, np.ndarray]:
    """Evaluate every step in order; drop a value once its last reader ran."""
    value: dict[int, np.ndarray] = {}
    results: dict[str, np.ndarray] = {}
    for i, ((kind, a, name, const), frees) in enumerate(zip(p.steps, p.frees, strict=True)):
        if kind == "input":
            value[i] = leaf_input(name)
        elif kind == "const":
            value[i] = leaf_const(const)
        elif kind == "add":
            value[i] = add(value[a[0]], value[a[1]])
        elif kind == "mul":
            value[i] = mul(value[a[0]], value[a[1]])
        elif kind == "neg":
            value[i] = neg(value[a[0]])
        else:
            results[name] = np.array(value[a[0]])
        for x in frees:
            del value[x]
    return {name: results[name] for name in p.outputs}
