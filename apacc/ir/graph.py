"""The dataflow IR: a networkx DiGraph of scalar operations (docs/ir.md).

Nodes are ints.  Every node has the attributes

    op    -- "input" | "const" | "add" | "mul" | "neg" | "output"
    args  -- tuple of operand node ids, in order (authoritative; x + x is args (x, x))
    name  -- input/output: the scalar's name, e.g. "q[1]", "tau[6]";
             const: the constant's source name ("m[2]", "Kp") or None for a literal
    value -- const only: the value as a Python float
    opaque -- const only: True when passes must not use the value (`--no-fold`: a robot
             parameter kept as an opaque constant register); False otherwise
    span  -- `Span` of the source text the node came from, or None

and there is an edge u -> v exactly when u is among v's args.  Arity: input and const
take 0 args, neg and output 1, add and mul 2.  `g.graph["next_id"]` is the next free id,
so ids grow in creation order, which every pass keeps as its tie-break: the same source
always gives the same graph.  The scheduler sees graphs without "neg" (the last pass
lowers each to a multiply by the constant -1).
"""

from __future__ import annotations

import heapq
from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass

import networkx as nx

OPS = ("input", "const", "add", "mul", "neg", "output")
ARITY = {"input": 0, "const": 0, "add": 2, "mul": 2, "neg": 1, "output": 1}
COMMUTATIVE = frozenset({"add", "mul"})


@dataclass(frozen=True)
class Span:
    """Where a node came from: 1-based line and column of the start and end of the text,
    and `label`, the source statement (or equation) it belongs to, for listings and plots."""

    file: str
    line: int
    col: int
    end_line: int
    end_col: int
    label: str = ""

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.col}"


def new_graph() -> nx.DiGraph:
    """An empty IR graph."""
    g: nx.DiGraph = nx.DiGraph()
    g.graph["next_id"] = 0
    return g


def add_node(
    g: nx.DiGraph,
    op: str,
    args: Iterable[int] = (),
    *,
    name: str | None = None,
    value: float | None = None,
    span: Span | None = None,
    opaque: bool = False,
) -> int:
    """Add one node and its operand edges; return its id."""
    args = tuple(args)
    if op not in ARITY:
        raise ValueError(f"unknown op {op!r}")
    if len(args) != ARITY[op]:
        raise ValueError(f"{op} takes {ARITY[op]} operands, got {len(args)}")
    if (op == "const") != (value is not None):
        raise ValueError("a const node, and only a const node, has a value")
    succ, pred = g.__dict__["_succ"], g.__dict__["_pred"]
    missing = [a for a in args if a not in succ]
    if missing:
        raise ValueError(f"operand {missing[0]} is not a node of the graph")
    n = g.graph["next_id"]
    g.graph["next_id"] = n + 1
    # what g.add_node and g.add_edge do, without their per-call checks (the passes create
    # nodes by the ten thousand): the same dicts in the same insertion order
    succ[n], pred[n] = {}, {}
    g.__dict__["_node"][n] = {"op": op, "args": args, "name": name,
                              "value": None if value is None else float(value),
                              "span": span, "opaque": opaque}
    for a in args:
        edge = succ[a].get(n) or {}
        succ[a][n] = pred[n][a] = edge
    _changed(g)
    return n


def _changed(g: nx.DiGraph) -> None:
    """Drop networkx's cached views of g, as its own mutators do."""
    cache = g.__dict__.get("__networkx_cache__")
    if cache:
        cache.clear()


# The accessors below read networkx's node and successor dicts (`_node`, `_succ`, the
# dicts behind `g.nodes` and `g.successors`) directly: the passes call them millions of
# times on a large program, and the views cost several times the dict lookup.  They are
# read through `g.__dict__` because networkx's type stubs leave these attributes out.


def data(g: nx.DiGraph, n: int) -> dict:
    """Node n's attribute dict (what `g.nodes[n]` gives, without building the view)."""
    return g.__dict__["_node"][n]


def op(g: nx.DiGraph, n: int) -> str:
    return g.__dict__["_node"][n]["op"]


def args(g: nx.DiGraph, n: int) -> tuple[int, ...]:
    return g.__dict__["_node"][n]["args"]


def users(g: nx.DiGraph, n: int) -> list[int]:
    """Nodes that read n, in id order."""
    return sorted(g.__dict__["_succ"][n])


def set_args(g: nx.DiGraph, n: int, new_args: Iterable[int]) -> None:
    """Replace n's operands, keeping the edges in step."""
    new_args = tuple(new_args)
    if len(new_args) != ARITY[op(g, n)]:
        raise ValueError(f"{op(g, n)} takes {ARITY[op(g, n)]} operands")
    succ, pred = g.__dict__["_succ"], g.__dict__["_pred"]
    missing = [a for a in new_args if a not in succ]
    if missing:
        raise ValueError(f"operand {missing[0]} is not a node of the graph")
    for a in set(args(g, n)) - set(new_args):
        del succ[a][n], pred[n][a]
    for a in new_args:
        if n not in succ[a]:
            succ[a][n] = pred[n][a] = {}
    g.__dict__["_node"][n]["args"] = new_args
    _changed(g)


def replace_uses(g: nx.DiGraph, old: int, new: int) -> None:
    """Make every reader of `old` read `new` instead (old itself stays)."""
    for u in users(g, old):
        set_args(g, u, (new if a == old else a for a in args(g, u)))


def nodes_of(g: nx.DiGraph, kind: str) -> list[int]:
    """All nodes of one op, in id order."""
    return sorted(n for n, d in g.__dict__["_node"].items() if d["op"] == kind)


def inputs(g: nx.DiGraph) -> list[int]:
    return nodes_of(g, "input")


def outputs(g: nx.DiGraph) -> list[int]:
    return nodes_of(g, "output")


def constants(g: nx.DiGraph) -> list[int]:
    return nodes_of(g, "const")


def topological(g: nx.DiGraph) -> list[int]:
    """Nodes in a deterministic topological order (smallest id first among ready nodes:
    the order of `nx.lexicographical_topological_sort`, by Kahn's algorithm on a heap of
    ready ids).  ValueError on a cycle.  When every operand has a smaller id than its
    reader (a graph built in order, as a rebuilding pass leaves it), that order is the ids
    sorted: the smallest node left is always ready."""
    if _ascending(g):
        return sorted(g.__dict__["_node"])
    pred, succ = g.__dict__["_pred"], g.__dict__["_succ"]
    waiting = {n: len(p) for n, p in pred.items() if p}
    ready = [n for n, p in pred.items() if not p]
    heapq.heapify(ready)
    order = []
    while ready:
        n = heapq.heappop(ready)
        order.append(n)
        for u in succ[n]:
            left = waiting[u] - 1
            if left:
                waiting[u] = left
            else:
                del waiting[u]
                heapq.heappush(ready, u)
    if waiting:
        raise ValueError("the graph has a cycle")
    return order


def op_counts(g: nx.DiGraph) -> dict[str, int]:
    """The counts `--stats` prints. A neg costs one MU multiply, so `mul_ops` includes it."""
    c = Counter(d["op"] for d in g.__dict__["_node"].values())
    return {
        "mul_ops": c["mul"] + c["neg"],
        "add_ops": c["add"],
        "neg_ops": c["neg"],
        "constants": c["const"],
        "inputs": c["input"],
        "outputs": c["output"],
    }


def check(g: nx.DiGraph) -> None:
    """Raise ValueError unless g is a well-formed IR graph (arity, edges mirror args, DAG,
    outputs are sinks, output names unique)."""
    pred, succ = g.__dict__["_pred"], g.__dict__["_succ"]
    names = set()
    for n, d in g.__dict__["_node"].items():
        kind, operands = d["op"], d["args"]
        if kind not in ARITY or len(operands) != ARITY[kind]:
            raise ValueError(f"node {n}: bad op or arity")
        edges = pred[n]
        if len(edges) != len(set(operands)) or any(a not in edges for a in operands):
            raise ValueError(f"node {n}: edges do not match args")
        if kind == "output":
            if succ[n]:
                raise ValueError(f"node {n}: an output is read")
            if d["name"] in names:
                raise ValueError("two outputs share a name")
            names.add(d["name"])
    topological(g)  # ValueError on a cycle (nothing to do for an ascending graph)


def _ascending(g: nx.DiGraph) -> bool:
    """True when every node's operands have smaller ids (then g has no cycle)."""
    return all(a < n for n, d in g.__dict__["_node"].items() for a in d["args"])
