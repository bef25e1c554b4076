"""The sign logic of the passes, in one place: seeing a value through its negations
(`strip_negs`, `sole_path`), what a sign choice costs (`score`) and choosing which sign
each value is computed in (`Polarity`, `choose_signs`) (docs/ir.md, "negation").

Every add and mul v may compute p_v * value(v) with p_v = +1 or -1; a reader then wants
its operand in some sign, and whenever the sign it wants is not the one computed, the
operand's negation must exist: one neg (one MU multiply), shared by every reader that
wants it, except for a constant, whose negation is just another constant.  A mul whose
sign comes out wrong may take the flip on either operand.  The cost of an assignment is
the number of values whose negation must exist.  `backward` chooses signs from the
outputs back to the inputs, `improve` then descends by flips (of one p_v, of a value and
the readers whose sign follows it, of the operand a mul flips) while the cost drops, in
node order, so the result is deterministic; `solve_exact` asks CP-SAT for the optimum.
`materialise` builds the graph of a choice.
"""

from __future__ import annotations

from collections import defaultdict

import networkx as nx

from apacc.ir import graph as ir
from apacc.ir.passes.lib.rewrite import copy_leaf, fresh_graph, is_const, remove_dead, use_count
from apacc.ir.passes.lib.sat import Model


def strip_negs(g: nx.DiGraph, n: int, sign: int = 1) -> tuple[int, int]:
    """(x, s) with n = s * x and x not a neg."""
    while ir.op(g, n) == "neg":
        n, sign = ir.args(g, n)[0], -sign
    return n, sign


def sole_path(g: nx.DiGraph, n: int) -> bool:
    """True when n and every node under it reached through negs, down to the first
    non-neg, have one use each: the value behind n is seen only through n."""
    while True:
        if use_count(g, n) != 1:
            return False
        if ir.op(g, n) != "neg":
            return True
        n = ir.args(g, n)[0]


def score(g: nx.DiGraph) -> tuple[int, int, int]:
    """What the sign passes minimise: MU ops, then AU ops, then negations."""
    c = ir.op_counts(g)
    return c["mul_ops"], c["add_ops"], c["neg_ops"]


def choose_signs(g: nx.DiGraph, exact_time: float = 0.0) -> nx.DiGraph:
    """g with the sign of every value chosen anew (`Polarity` below): backward
    from the outputs, then local descent, then, with `exact_time` > 0 and a negation still
    needed, CP-SAT (not even imported when the descent needs none)."""
    p = Polarity(g)
    p.backward()
    p.backward(first=False)
    p.improve()
    if exact_time > 0 and p.cost() > 0:  # no choice needs fewer than none
        p.solve_exact(exact_time)
    return p.materialise()


class Polarity:
    """The sign problem of a graph g: for each reader, its operands (negs stripped, with
    the sign of the edge), the current choice, and how many readers want each value's
    negation.  `flip` holds every node's p_v (0 for the nodes not in `flippable`, the adds
    and muls); `_bits` the operands with their edge signs as 0/1, for the hot loops."""

    def __init__(self, g: nx.DiGraph) -> None:
        self.g = g
        data = g.__dict__["_node"]
        self.nodes = [n for n in ir.topological(g) if data[n]["op"] != "neg"]
        self.kind = {n: data[n]["op"] for n in self.nodes}
        self.constant = {n for n in self.nodes if self.kind[n] == "const"}
        self.flippable = {n: None for n in self.nodes if self.kind[n] in ("add", "mul")}
        self.flip = dict.fromkeys(self.nodes, 0)
        self.operands = {n: [strip_negs(g, a) for a in ir.args(g, n)] for n in self.nodes}
        self._bits = {n: tuple((a, int(s < 0)) for a, s in ops)
                      for n, ops in self.operands.items()}
        self._touched: dict[tuple[int, ...], list[int]] = {}
        self._regions: dict[int, list[int]] = {}
        self._deps: dict[tuple[int, ...], tuple[int, ...]] = {}
        self.readers: dict[int, list[int]] = defaultdict(list)
        for n in self.nodes:
            for a, _ in self.operands[n]:
                readers = self.readers[a]
                if not readers or readers[-1] != n:  # n reads a once or twice, in a row
                    readers.append(n)
        self.choice = {n: self._default_choice(n) for n in self.nodes if self.kind[n] == "mul"}
        self.wants: dict[int, int] = defaultdict(int)  # value -> readers wanting -value
        self.recount()

    def recount(self) -> None:
        self.wants.clear()
        self.wants.update(self._wanted(self.nodes))

    def _default_choice(self, n: int) -> int:
        """A mul takes a wrong sign on its constant operand, if it has one (free)."""
        (a, _), (b, _) = self.operands[n]
        return 1 if b in self.constant and a not in self.constant else 0

    def _slots(self, n: int) -> list[int]:
        """The operand positions whose value reader n wants negated under the choice: of
        an add or an output (whose p is 0), each operand a read with edge sign s where
        p_n xor p_a xor s; of a mul, the chosen one if p_n xor p_a xor p_b xor s_a xor s_b."""
        flip = self.flip
        pn = flip[n]
        if n in self.choice:
            (a, sa), (b, sb) = self._bits[n]
            return [self.choice[n]] if pn ^ flip[a] ^ flip[b] ^ sa ^ sb else []
        return [i for i, (a, s) in enumerate(self._bits[n]) if pn ^ flip[a] ^ s]

    def _wanted(self, readers: list[int]) -> dict[int, int]:
        """Value -> how many slots of `readers` want it negated (`_slots`, counted)."""
        count: dict[int, int] = {}
        flip, choice, bits = self.flip, self.choice, self._bits
        for r in readers:
            pr = flip[r]
            if r in choice:
                (a, sa), (b, sb) = ops = bits[r]
                if pr ^ flip[a] ^ flip[b] ^ sa ^ sb:
                    a = ops[choice[r]][0]
                    count[a] = count.get(a, 0) + 1
                continue
            for a, s in bits[r]:
                if pr ^ flip[a] ^ s:
                    count[a] = count.get(a, 0) + 1
        return count

    def cost(self) -> int:
        """How many values (constants aside) some reader wants negated."""
        return sum(1 for a, k in self.wants.items() if k > 0 and a not in self.constant)

    def _attempt(self, tag: str, nodes: list[int], change) -> bool:
        """Apply change() (it flips something of `nodes`, the `tag` says what); keep it if
        the cost drops, else undo it.  Only the readers of `nodes` and they themselves
        change slots, so only their operands' wants move: counted before and after the
        change, the cost over the operands whose count moved is compared without touching
        `wants` unless kept.  The outcome depends only on the flips and choices of those
        readers and operands and on the operands' wants: an attempt that failed is not
        made again (it would fail again) until a kept change has moved one of them."""
        key = tuple(nodes)
        touched = self._touched.get(key)
        if touched is None:
            readers, operands = self.readers, self.operands
            touched = self._touched[key] = list(dict.fromkeys(
                r for n in nodes for r in (n, *readers.get(n, ()))))
            self._deps[key] = tuple({*touched, *(a for r in touched for a, _ in operands[r])})
        failed = self._failed.get((tag, key))
        if failed is not None:
            stamp = self._stamp
            if failed == self._kept or all(stamp.get(x, 0) <= failed for x in self._deps[key]):
                return False
        before = self._wanted(touched)
        change()
        after = self._wanted(touched)
        wants, constant = self.wants, self.constant
        moved = []
        gain = 0
        for a in before.keys() | after.keys():
            step = after.get(a, 0) - before.get(a, 0)
            if step:
                moved.append((a, step))
                if a not in constant:
                    w = wants[a]
                    gain += (w > 0) - (w + step > 0)
        if gain > 0:
            self._kept += 1
            stamp = self._stamp
            for a, step in moved:
                wants[a] += step
                stamp[a] = self._kept
            for n in nodes:
                stamp[n] = self._kept
            return True
        change()  # every change is its own inverse
        self._failed[tag, key] = self._kept
        return False

    def _flip_all(self, nodes: list[int]):
        def change() -> None:
            for n in nodes:
                self.flip[n] ^= 1
        return change

    def _swap_choice(self, n: int):
        def change() -> None:
            self.choice[n] ^= 1
        return change

    def _region(self, v: int) -> list[int]:
        """v and the readers whose sign follows it for free: a mul reading a flipped node
        flips too, and so does an add all of whose non-constant operands flipped.  It
        depends on the graph only, so it is kept per v."""
        if v in self._regions:
            return self._regions[v]
        region = self._regions[v] = [v]
        inside = {v}
        for n in region:
            for u in self.readers.get(n, []):
                if u in inside or u not in self.flippable:
                    continue
                ops = [a for a, _ in self.operands[u] if a not in self.constant]
                if self.kind[u] == "mul" or all(a in inside for a in ops):
                    inside.add(u)
                    region.append(u)
        return region

    def backward(self, first: bool = True) -> None:
        """Choose signs from the outputs back: each value takes the sign most of its
        readers want (an add reader its own sign times the edge's, an output the edge's,
        a mul reader whatever keeps its sign right given its other operand, once that is
        chosen: in the `first` sweep, only if it comes later in topological order)."""
        decided = set()
        for v in reversed(self.nodes):
            decided.add(v)
            if v not in self.flippable:
                continue
            wish = [0, 0]
            for u in self.readers.get(v, []):
                kind = self.kind[u]
                ops = self.operands[u]
                if kind in ("add", "output"):
                    pu = self.flip[u] if kind == "add" else 0
                    wish[pu ^ 1] += sum(1 for a, s in ops if a == v and s < 0)
                    wish[pu] += sum(1 for a, s in ops if a == v and s > 0)
                elif kind == "mul":
                    (a, sa), (b, sb) = ops
                    other = b if a == v else a
                    if a == b or other in self.constant or (first and other not in decided):
                        continue
                    wish[self.flip[u] ^ self.flip[other] ^ (sa < 0) ^ (sb < 0)] += 1
            self.flip[v] = 1 if wish[1] > wish[0] else 0
        self.recount()

    def improve(self, rounds: int = 20) -> None:
        """Local descent: in node order, flip one value, or it with the region whose sign
        follows it, or which operand a mul flips, whenever that lowers the cost."""
        self._kept = 0  # kept changes so far
        self._stamp: dict[int, int] = {}  # node -> the kept change that last moved it
        self._failed: dict[tuple, int] = {}  # attempt -> kept changes when it last failed
        for _ in range(rounds):
            changed = False
            for n in self.nodes:
                if n in self.flippable:
                    changed |= (self._attempt("flip", [n], self._flip_all([n]))
                                or self._attempt("flip", region := self._region(n),
                                                 self._flip_all(region)))
                if n in self.choice:
                    changed |= self._attempt("choice", [n], self._swap_choice(n))
            if not changed:
                return

    def materialise(self) -> nx.DiGraph:
        """The graph computing the same outputs with the chosen signs."""
        g = self.g
        h, rw = fresh_graph(g)
        new: dict[int, int] = {}
        negated: dict[int, int] = {}

        def signed(a: int, want_negative: bool) -> int:
            if not want_negative:
                return new[a]
            if is_const(h, new[a]):
                return rw.negated_const(new[a])
            if a not in negated:
                negated[a] = rw.neg(new[a], ir.data(g, a)["span"])
            return negated[a]

        for n in self.nodes:
            d = ir.data(g, n)
            kind = d["op"]
            if kind in ("input", "const"):
                new[n] = copy_leaf(rw, d)
            else:
                flipped = self._slots(n)
                args = [signed(a, i in flipped) for i, (a, _) in enumerate(self.operands[n])]
                if kind == "output":
                    ir.add_node(h, "output", args, name=d["name"], span=d["span"])
                else:
                    new[n] = rw.make(kind, args, d["span"])
        remove_dead(h)
        return h

    def solve_exact(self, time_limit: float, seed: int = 0, lean: bool = True) -> bool:
        """Improve the choice with CP-SAT: booleans p_v and need_a, for every add slot
        need_a >= p_v xor p_a xor s (linearised), for every output slot
        need_a >= p_a xor s, for every mul p_v + p_a + p_b + s = 2k + t and
        need_a + need_b >= t (constants need nothing), minimising the sum of need_a.  The
        current choice is the hint, so the result is never worse.  One worker, a fixed
        seed and a deterministic time limit make it reproducible; the model is built on
        OR-Tools' core (`apacc.ir.passes.lib.sat`; `lean` False: on `cp_model`, the same
        proto).  Returns whether the cost dropped."""
        model, p, need = self.exact_model(lean)
        values = model.solve([*p.values(), *need.values()], seed=seed, time_limit=time_limit)
        if values is None:
            return False
        value = dict(zip([*(("p", n) for n in p), *(("need", n) for n in need)], values,
                         strict=True))
        before = self.cost()
        old_flip, old_choice = dict(self.flip), dict(self.choice)
        for n in p:
            self.flip[n] = value["p", n]
        for n in self.choice:
            for i, (a, _) in enumerate(self.operands[n]):
                if a in need and value["need", a]:
                    self.choice[n] = i
        self.recount()
        if self.cost() < before:
            return True
        self.flip, self.choice = old_flip, old_choice
        self.recount()
        return False

    def exact_model(self, lean: bool = True) -> tuple[Model, dict, dict]:
        """The CP-SAT model `solve_exact` solves, hinted with the current choice, and its
        variables p_v and need_a (dicts by node)."""
        g = self.g
        model = Model(lean)
        p = {n: model.bool_var(f"p{n}") for n in self.flippable}
        need = {n: model.bool_var(f"need{n}") for n in self.nodes
                if ir.op(g, n) in ("add", "mul", "input")}

        def sign(n: int):
            return p.get(n, 0)

        for v in self.nodes:
            kind = ir.op(g, v)
            ops = self.operands[v]
            if kind in ("add", "output"):
                pv = sign(v) if kind == "add" else 0
                for a, s in ops:
                    if a not in need:
                        continue
                    if s > 0:
                        model.add(need[a] >= pv - sign(a))
                        model.add(need[a] >= sign(a) - pv)
                    else:
                        model.add(need[a] >= 1 - pv - sign(a))
                        model.add(need[a] >= pv + sign(a) - 1)
            elif kind == "mul" and all(a in need for a, _ in ops):
                t = model.bool_var(f"t{v}")
                k = model.int_var(0, 2, f"k{v}")
                parity = sum(1 for _, s in ops if s < 0) % 2
                model.add(sign(v) + sum(sign(a) for a, _ in ops) + parity == 2 * k + t)
                model.add(sum(need[a] for a, _ in ops) >= t)
        model.minimize(sum(need.values()))
        for n, var in p.items():
            model.hint(var, self.flip[n])
        return model, p, need
