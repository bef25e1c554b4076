"""Lower bounds on the loop-body length, and the timing facts schedulers share
(docs/scheduling.md, "Lower bounds").

Every number comes from the `Machine`: an add or a multiply issued in cycle t can be read
from t + latency (docs/isa.md, "Timing"), an IB read from t + `ib_latency`; constants sit
in their registers for the whole program and constrain nothing.

- **Resource bound** = type-2 words + type-1 words, where type-1 words >= the larger of
  the add and multiply counts (one AU and one MU issue per word), and type-2 words >=
  (IB reads) + (OB writes) - (pairs), at least one (the branch).  A pair is an IB read and
  an OB write sharing one word; an output can only share a word with an input it does not
  depend on (it is written after that input is read), so `pairs` is a maximum matching
  between outputs and the inputs each one does not depend on.
- **Critical-path bound** = the longest latency-weighted path from an IB read to an OB
  write, plus that last word: max over outputs of (earliest cycle + 1); an add or
  multiply needs its own type-1 word and the branch word after it, so max over them of
  (earliest cycle + 2) as well.
- **Head-tail bound** (energetic reasoning): the nodes S(a, b) whose earliest cycle is at
  least a and whose height (`heights`, with an unread add or multiply needing only its
  word and the branch) exceeds b all issue in [a, L - b), so L >= a + b + words(S(a, b)),
  words being max(adds, muls) + IB reads + OB writes of S; the maximum over every a and
  b with S non-empty, except a = b = 0 (all nodes: the resource bound, which knows about
  pairs).  It contains the critical-path bound (a single node) and shows where the
  ends of the body cannot be filled.
"""

from __future__ import annotations

import networkx as nx
import numpy as np

from apacc.errors import ScheduleError
from apacc.ir import graph as ir
from apacc.machine import APAC, TYPE1_OPS, Machine
from apacc.sched.schedule import Bounds

SCHEDULED_OPS = ("input", "add", "mul", "output")
VALUE_OPS = ("input", "add", "mul")


def earliest_cycles(g: nx.DiGraph, machine: Machine = APAC) -> dict[int, int]:
    """Earliest issue cycle of every scheduled node, ignoring resources (ASAP)."""
    est: dict[int, int] = {}
    for n in ir.topological(g):
        d = g.nodes[n]
        if d["op"] == "const":
            continue
        est[n] = max((est[a] + machine.latency(ir.op(g, a))
                      for a in d["args"] if a in est), default=0)
    return est


def require_schedulable(g: nx.DiGraph) -> None:
    """`ScheduleError` unless every node is an input, const, add, mul or output."""
    others = sorted({d["op"] for _, d in g.nodes(data=True)} - {"const", *SCHEDULED_OPS})
    if others:
        raise ScheduleError(f"cannot schedule {', '.join(others)} nodes (the lower-neg pass "
                            "turns each neg into a multiply by -1)")


def lower_bounds(g: nx.DiGraph, machine: Machine = APAC) -> Bounds:
    """The resource and critical-path bounds of the module docstring for graph `g`."""
    require_schedulable(g)
    counts = {kind: len(ir.nodes_of(g, kind)) for kind in SCHEDULED_OPS}
    pairs = sharable_pairs(g)
    type2 = max(1, counts["input"] + counts["output"] - pairs)
    resource = type2 + max(counts["add"], counts["mul"])
    est = earliest_cycles(g, machine)
    tail = {"input": 1, "output": 1, "add": 2, "mul": 2}
    critical = max((est[n] + tail[ir.op(g, n)] for n in est), default=1)
    return Bounds(resource=resource, critical_path=max(1, critical),
                  head_tail=head_tail_bound(g, est, heights(g, machine, in_body=False)))


def head_tail_bound(g: nx.DiGraph, est: dict[int, int], height: dict[int, int]) -> int:
    """The head-tail bound of the module docstring (0 for a graph without such sets).

    Only heads a equal to some node's earliest cycle and tails b one below some node's
    height need trying (between those, S(a, b) stays the same while a + b grows less);
    rows of heads are swept from the latest down, so memory stays one row."""
    if not est:
        return 0
    tails = sorted(set(height.values()))
    column = {h: j for j, h in enumerate(tails)}
    by_head: dict[int, list[int]] = {}
    for n, a in est.items():
        by_head.setdefault(a, []).append(n)
    kinds = {"add": 0, "mul": 1}
    running = np.zeros((3, len(tails)), dtype=np.int64)  # adds, muls, transfers by height
    tail = np.array(tails, dtype=np.int64) - 1
    best = 0
    for a in sorted(by_head, reverse=True):
        for n in by_head[a]:
            running[kinds.get(ir.op(g, n), 2), column[height[n]]] += 1
        adds, muls, moves = running[:, ::-1].cumsum(axis=1)[:, ::-1]  # height >= tails[j]
        value = np.where(adds + muls + moves > 0, a + tail + np.maximum(adds, muls) + moves, 0)
        if a == 0 and tails[0] == 1:
            value[0] = 0  # S(0, 0) is every node: the resource bound's case
        best = max(best, int(value.max()))
    return best


def sharable_pairs(g: nx.DiGraph) -> int:
    """Most (IB read, OB write) pairs that can share type-2 words: a maximum matching of
    outputs to inputs they do not depend on."""
    inputs = ir.inputs(g)
    bit = {n: 1 << i for i, n in enumerate(inputs)}
    depends: dict[int, int] = {}
    for n in ir.topological(g):
        depends[n] = bit.get(n, 0)
        for a in g.nodes[n]["args"]:
            depends[n] |= depends[a]
    free: nx.Graph = nx.Graph()
    for o in ir.outputs(g):
        for i in inputs:
            if not depends[o] & bit[i]:
                free.add_edge(("out", o), ("in", i))
    if not free.number_of_edges():
        return 0
    outs = {v for v in free if v[0] == "out"}
    return len(nx.bipartite.hopcroft_karp_matching(free, top_nodes=outs)) // 2


def heights(g: nx.DiGraph, machine: Machine = APAC, in_body: bool = True) -> dict[int, int]:
    """Cycles from a node's issue to the end of the body, at the least (docs/scheduling.md,
    "Heights"): an output needs its own word (1); any other node needs its latency and
    then the height of its tallest reader; an input nobody reads needs its word (1); an
    add or multiply nobody reads needs its word and the branch word (2), and with
    `in_body`, as in every schedule apacc's schedulers make, also writes its register
    inside the body that issued it (write offset + 1)."""
    h: dict[int, int] = {}
    for n in reversed(ir.topological(g)):
        kind = ir.op(g, n)
        if kind == "const":
            continue
        readers = ir.users(g, n)
        if readers:
            h[n] = machine.latency(kind) + max(h[u] for u in readers)
        elif kind in TYPE1_OPS:
            h[n] = machine.write_offset(kind) + 1 if in_body else 2
        else:
            h[n] = 1
    return h
