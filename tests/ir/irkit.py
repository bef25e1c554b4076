"""Shared builders for the IR tests: a small graph builder, a hypothesis DAG strategy and a
cancellation-aware comparison."""

from __future__ import annotations

import networkx as nx
import numpy as np
from hypothesis import strategies as st

from apacc.ir import graph as ir
from apacc.ir.evaluate import evaluate_float64


class Builder:
    """Builds an IR graph: `b.inp("x")`, `b.mul(x, b.const(2.0))`, `b.out("y", v)`."""

    def __init__(self) -> None:
        self.g = ir.new_graph()

    def inp(self, name: str) -> int:
        return ir.add_node(self.g, "input", name=name)

    def const(self, value: float, opaque: bool = False, name: str | None = None) -> int:
        return ir.add_node(self.g, "const", value=value, opaque=opaque, name=name)

    def add(self, a: int, b: int) -> int:
        return ir.add_node(self.g, "add", (a, b))

    def sub(self, a: int, b: int) -> int:
        return self.add(a, self.neg(b))

    def mul(self, a: int, b: int) -> int:
        return ir.add_node(self.g, "mul", (a, b))

    def neg(self, a: int) -> int:
        return ir.add_node(self.g, "neg", (a,))

    def out(self, name: str, a: int) -> int:
        return ir.add_node(self.g, "output", (a,), name=name)


SPECIAL_CONSTS = (0.0, 1.0, -1.0, 2.0, -2.0, 0.5, 3.0)
INPUTS = 4


@st.composite
def random_dags(draw, max_ops: int = 40, opaque_only: bool = False) -> nx.DiGraph:
    """A random IR DAG over inputs x0..x3: consts (0, 1, -1, 2 among them, some opaque),
    add/mul/neg over earlier nodes (mostly recent ones, so chains grow deep as in the N-E
    recursion), and one to four outputs."""
    b = Builder()
    pool = [b.inp(f"x{i}") for i in range(INPUTS)]
    for k in range(draw(st.integers(1, 5))):
        value = draw(st.sampled_from(SPECIAL_CONSTS) | st.floats(-3, 3).filter(
            lambda v: abs(v) > 1e-3))  # well scaled: no float32 denormals, no overflow
        opaque = opaque_only or draw(st.booleans())
        pool.append(b.const(value, opaque, f"p{k}" if opaque else None))
    for _ in range(draw(st.integers(1, max_ops))):
        kind = draw(st.sampled_from(("add", "add", "sub", "mul", "mul", "neg")))
        anywhere = st.integers(0, len(pool) - 1).map(pool.__getitem__)
        recent = st.integers(max(0, len(pool) - 6), len(pool) - 1).map(pool.__getitem__)
        a = draw(recent | anywhere)
        if kind == "neg":
            pool.append(b.neg(a))
        else:
            pool.append(getattr(b, kind)(a, draw(anywhere | recent)))
    computed = [n for n in pool if ir.op(b.g, n) != "input"]
    chosen = draw(st.lists(st.sampled_from(computed), min_size=1, max_size=4, unique=True))
    for i, n in enumerate(chosen):
        b.out(f"y{i}", n)
    return b.g


def sample_inputs(rows: int = 16, seed: int = 0) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    return {f"x{i}": rng.uniform(-2, 2, rows) for i in range(INPUTS)}


def term_magnitudes(g: nx.DiGraph, inputs: dict) -> dict[str, np.ndarray]:
    """Per output, the expression evaluated on |inputs| and |consts| with negations dropped:
    the sum of the magnitudes of its terms, which bounds the rounding error of any
    reordering and keeps a relative test meaningful under cancellation."""
    value: dict[int, np.ndarray] = {}
    out = {}
    for n in ir.topological(g):
        d = g.nodes[n]
        a = [value[x] for x in d["args"]]
        if d["op"] == "input":
            value[n] = np.abs(np.asarray(inputs[d["name"]], dtype=np.float64))
        elif d["op"] == "const":
            value[n] = np.float64(abs(d["value"]))
        elif d["op"] == "add":
            value[n] = a[0] + a[1]
        elif d["op"] == "mul":
            value[n] = a[0] * a[1]
        elif d["op"] == "neg":
            value[n] = a[0]
        else:
            out[d["name"]] = a[0]
    return out


def assert_same_values(before: nx.DiGraph, after: nx.DiGraph, rel: float = 1e-12,
                       inputs: dict | None = None) -> None:
    """`after` computes what `before` computes, to `rel` times the term magnitudes."""
    inputs = sample_inputs() if inputs is None else inputs
    want = evaluate_float64(before, inputs)
    got = evaluate_float64(after, inputs)
    scale = term_magnitudes(before, inputs)
    assert sorted(got) == sorted(want)
    for name in want:
        err = np.abs(got[name] - want[name])
        bound = rel * (scale[name] + np.finfo(np.float64).tiny)
        assert np.all(err <= bound), (name, got[name], want[name])
