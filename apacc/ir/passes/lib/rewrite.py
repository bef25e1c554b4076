"""What the passes share: hash-consed node creation, use counts, cost counting and dead-code
removal (docs/ir.md, "Passes").

A `Rewriter` creates nodes in an existing graph but first looks for an equal node already
there (same op, same operands up to commutation, or a const with bit-identical value and
the same opacity and, when opaque, the same name), so rewrites never duplicate work.  It
remembers what it created, so a rewrite that does not pay can be rolled back.
"""

from __future__ import annotations

from collections.abc import Iterable

import networkx as nx

from apacc.ir import graph as ir

KEPT = frozenset({"input", "output"})


def use_count(g: nx.DiGraph, n: int) -> int:
    """How many operand slots read n (x + x reads x twice over one edge), counted up to 2:
    the passes only ask "once, or more?", and an input read by thousands of nodes must not
    cost thousands of steps per question."""
    count = 0
    nodes = g.__dict__["_node"]
    for u in g.__dict__["_succ"][n]:
        count += nodes[u]["args"].count(n)
        if count >= 2:
            return 2
    return count


def known(g: nx.DiGraph, n: int) -> float | None:
    """The value of n if it is a const whose value passes may use, else None."""
    d = g.__dict__["_node"][n]
    return d["value"] if d["op"] == "const" and not d["opaque"] else None


def is_const(g: nx.DiGraph, n: int) -> bool:
    return g.__dict__["_node"][n]["op"] == "const"


def const_key(value: float, opaque: bool, name: str | None) -> tuple:
    """Two consts are one register when this key is equal (-0.0 is 0.0)."""
    return (float(value + 0.0).hex(), opaque, name if opaque else None)


def negated_name(name: str | None) -> str | None:
    """The source name of a sign-flipped constant: m[2] -> -m[2] -> m[2]."""
    if name is None:
        return None
    return name[1:] if name.startswith("-") else "-" + name


def cost(g: nx.DiGraph, nodes: Iterable[int], neg_weight: float = 1.0) -> tuple[float, int]:
    """(MU ops, AU ops) of some nodes.  A neg is one MU multiply; an algebra pass that
    leaves signs to the negation pass after it charges them `neg_weight` instead."""
    mu = 0.0
    au = 0
    data = g.__dict__["_node"]
    for n in nodes:
        kind = data[n]["op"]
        mu += 1.0 if kind == "mul" else neg_weight if kind == "neg" else 0.0
        au += kind == "add"
    return mu, au


class Rewriter:
    """Hash-consed node creation in `g`; `created` lists the new nodes in creation order."""

    def __init__(self, g: nx.DiGraph) -> None:
        self.g = g
        self.created: list[int] = []
        self._consts: dict[tuple, int] = {}
        for n in ir.constants(g):
            d = ir.data(g, n)
            self._consts.setdefault(const_key(d["value"], d["opaque"], d["name"]), n)

    def const(self, value: float, *, opaque: bool = False, name: str | None = None,
              span: ir.Span | None = None) -> int:
        key = const_key(value, opaque, name)
        n = self._consts.get(key)
        if n is None or n not in self.g:
            n = ir.add_node(self.g, "const", value=value + 0.0, opaque=opaque,
                            name=name, span=span)
            self.created.append(n)
            self._consts[key] = n
        return n

    def negated_const(self, n: int) -> int:
        """The const -v of const n: flipping a sign uses no knowledge of the value, so this
        is allowed for opaque constants too (the host sends -v)."""
        d = ir.data(self.g, n)
        return self.const(-d["value"], opaque=d["opaque"], name=negated_name(d["name"]),
                          span=d["span"])

    def partner(self, n: int) -> int | None:
        """The existing const holding -v of opaque const n named "-x" (that is, x), if any:
        factoring then sees m[2] and -m[2] as one factor with a sign."""
        d = ir.data(self.g, n)
        if d["op"] != "const" or not d["opaque"] or not (d["name"] or "").startswith("-"):
            return None
        m = self._consts.get(const_key(-d["value"], True, negated_name(d["name"])))
        return m if m is not None and m in self.g else None

    def find(self, kind: str, args: tuple[int, ...]) -> int | None:
        """An existing node computing `kind` of `args` (commutation allowed), or None."""
        # Such a node reads every arg: look among the nodes that read them all (a value
        # read by thousands of nodes would make a scan of its readers quadratic): the
        # readers of one arg that the other's readers include; the match with the lowest
        # id wins.
        nodes, succ = self.g.__dict__["_node"], self.g.__dict__["_succ"]
        readers = succ[args[0]]
        other = None
        if len(args) > 1 and args[1] != args[0]:
            other = succ[args[1]]
            if len(other) < len(readers):
                readers, other = other, readers
        flipped = args[::-1] if kind in ir.COMMUTATIVE else args
        found = None
        for u in readers:
            if (found is not None and u > found) or (other is not None and u not in other):
                continue
            d = nodes[u]
            if d["op"] == kind and (d["args"] == args or d["args"] == flipped):
                found = u
        return found

    def make(self, kind: str, args: Iterable[int], span: ir.Span | None = None) -> int:
        args = tuple(args)
        n = self.find(kind, args)
        if n is None:
            n = ir.add_node(self.g, kind, args, span=span)
            self.created.append(n)
        return n

    def add(self, a: int, b: int, span: ir.Span | None = None) -> int:
        return self.make("add", (a, b), span)

    def mul(self, a: int, b: int, span: ir.Span | None = None) -> int:
        return self.make("mul", (a, b), span)

    def neg(self, a: int, span: ir.Span | None = None) -> int:
        if is_const(self.g, a):
            return self.negated_const(a)
        if ir.op(self.g, a) == "neg":
            return ir.args(self.g, a)[0]
        return self.make("neg", (a,), span)

    def chain(self, kind: str, parts: list[int], span: ir.Span | None = None) -> int:
        """parts combined left to right by `kind` (the balance pass reshapes chains)."""
        acc = parts[0]
        for p in parts[1:]:
            acc = self.make(kind, (acc, p), span)
        return acc


def fresh_graph(g: nx.DiGraph) -> tuple[nx.DiGraph, Rewriter]:
    """An empty graph with g's attributes (its id counter aside), for a pass that
    rebuilds g node by node, and a Rewriter on it."""
    h = ir.new_graph()
    h.graph.update({k: v for k, v in g.graph.items() if k != "next_id"})
    return h, Rewriter(h)


def copy_leaf(rw: Rewriter, d: dict) -> int:
    """The copy in rw's graph of the input or const whose attributes are d."""
    if d["op"] == "input":
        return ir.add_node(rw.g, "input", name=d["name"], span=d["span"])
    return rw.const(d["value"], opaque=d["opaque"], name=d["name"], span=d["span"])


def dead_from(g: nx.DiGraph, roots: Iterable[int]) -> list[int]:
    """The nodes that are dead once nothing reads `roots`: each root without readers
    (inputs and outputs excepted) and, recursively, operands only dead nodes read."""
    nodes, succ = g.__dict__["_node"], g.__dict__["_succ"]
    readers: dict[int, int] = {}
    dead: list[int] = []
    stack = [r for r in roots if r in nodes]
    seen = set()
    while stack:
        n = stack.pop()
        if n in seen:
            continue
        d = nodes[n]
        if d["op"] in KEPT:
            continue
        left = readers.get(n)
        if left is None:
            left = readers[n] = len(succ[n])
        if left > 0:
            continue
        seen.add(n)
        dead.append(n)
        args = d["args"]
        for i, a in enumerate(args):
            if a in args[:i]:  # x + x: one edge
                continue
            left = readers.get(a)
            readers[a] = (len(succ[a]) if left is None else left) - 1
            stack.append(a)
    return dead


def remove_dead(g: nx.DiGraph, roots: Iterable[int] | None = None) -> int:
    """Remove the nodes `dead_from(roots)` (all unread nodes when roots is None); return
    how many were removed."""
    if roots is None:
        succ = g.__dict__["_succ"]
        roots = [n for n in g.__dict__["_node"] if not succ[n]]
    dead = dead_from(g, roots)
    g.remove_nodes_from(dead)
    return len(dead)


def replace_if(g: nx.DiGraph, rw: Rewriter, root: int, build, accept,
               weight=None, neg_weight: float = 1.0) -> tuple[bool, tuple[float, float]]:
    """Build a replacement for `root` with `build(rw) -> node`, make root's readers read
    it and compute delta = (MU, AU) cost of the nodes it created minus the cost of the
    nodes it made dead (a created node counted `weight(g, node)` times, default once; a
    neg `neg_weight`).
    Keep the change if `accept(delta)`, else undo it exactly.  Returns (kept, delta);
    a build that gives root back changes nothing and has delta (0, 0)."""
    t = Transaction(g, rw, neg_weight)
    new = build(rw)
    if new == root:
        t.undo()
        return False, (0.0, 0.0)
    t.replace(root, new)
    delta = t.delta(weight)
    if accept(delta):
        t.commit()
        return True, delta
    t.undo()
    return False, delta


def pays(delta: tuple[float, float]) -> bool:
    """Fewer MU operations, or as many and fewer AU operations."""
    return delta < (0, 0)


def measure(g: nx.DiGraph, rw: Rewriter, root: int, build, weight=None,
            neg_weight: float = 1.0) -> tuple[float, float]:
    """The delta `replace_if` would see; the graph is left exactly as it was."""
    return replace_if(g, rw, root, build, lambda d: False, weight, neg_weight)[1]


def _drop(g: nx.DiGraph, fresh: list[int]) -> None:
    """Remove nodes a failed rewrite created (nothing outside them reads them)."""
    g.remove_nodes_from(dead_from(g, fresh))
    succ = g.__dict__["_succ"]
    g.remove_nodes_from([n for n in fresh if n in succ and not succ[n]])


class Transaction:
    """Several root replacements judged together: `replace` each, then `delta()` is the
    (MU, AU) cost of the nodes created minus that of the nodes made dead, and `commit()`
    removes the dead or `undo()` restores the graph exactly."""

    def __init__(self, g: nx.DiGraph, rw: Rewriter, neg_weight: float = 1.0) -> None:
        self.g, self.rw, self.neg_weight = g, rw, neg_weight
        self.mark = len(rw.created)
        self.saved: list[tuple[int, tuple[int, ...]]] = []
        self.roots: list[int] = []

    def replace(self, root: int, new: int) -> None:
        if new != root:
            self.saved += [(u, ir.args(self.g, u)) for u in ir.users(self.g, root)]
            ir.replace_uses(self.g, root, new)
            self.roots.append(root)

    def _dead(self) -> list[int]:
        return dead_from(self.g, self.roots + self.rw.created[self.mark:])

    def delta(self, weight=None) -> tuple[float, float]:
        """(MU, AU) of the nodes created and still read, each counted `weight(g, node)`
        times (default once), minus that of the nodes made dead."""
        fresh = self.rw.created[self.mark:]
        dead = self._dead()
        dead_set, fresh_set = set(dead), set(fresh)
        mu = au = 0.0
        for n in fresh:
            if n not in dead_set and n in self.g:
                w = 1.0 if weight is None else weight(self.g, n)
                dm, da = cost(self.g, [n], self.neg_weight)
                mu, au = mu + w * dm, au + w * da
        lost = cost(self.g, (n for n in dead if n not in fresh_set), self.neg_weight)
        return mu - lost[0], au - lost[1]

    def commit(self) -> None:
        dead = set(self._dead())
        self.g.remove_nodes_from(dead)
        self.rw.created[self.mark:] = [n for n in self.rw.created[self.mark:]
                                       if n not in dead and n in self.g]

    def undo(self) -> None:
        for u, a in reversed(self.saved):
            ir.set_args(self.g, u, a)
        _drop(self.g, [n for n in self.rw.created[self.mark:] if n in self.g])
        del self.rw.created[self.mark:]
