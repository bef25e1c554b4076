"""Runtime blocks: state, `every setpoint:` and `repeat N:` (language.md, "State and
runtime blocks"; docs/blocks.md).

A program with a `state` declaration, an `every`, a `repeat` or a `:=` is elaborated by
`RuntimeElaborator`, the ordinary semantic walk (apacc/frontend/semantics.py) plus:

- `state x = init`, `state p[1..6] = init`: scalars in fixed registers, each with a
  compile-time initial value (one for all elements, or a list);
- `every setpoint:` (once, at the top level): the set-point block, whose statements
  before its last one run once per set point; its last statement may be `repeat N:`, the
  tick block, run N times (a compile-time integer, 1 .. `Machine.lc_max`) per set point;
- inputs and outputs declared inside the block that reads or writes them;
- `x := expr` inside a block: x's value from the end of the block on.  Every read in the
  block sees the value at block entry, and a block updates each state at most once.

Each block is one IR graph (`BlockEmitter.switch`); a state read is an input node named
"state:x" (made once per block), an update an output node of that name, emitted at the
end of the block.  A run-time value of the set-point block that the tick block reads (an
input, a local) becomes a *hold*: a hidden state "hold:NAME" the set-point block writes
and the tick block reads.
"""

from __future__ import annotations

from dataclasses import fields, is_dataclass
from typing import get_args

import networkx as nx

from apacc.frontend import algebra, ast
from apacc.frontend.algebra import SCALAR, TypeMismatch, Value
from apacc.frontend.consteval import Known
from apacc.frontend.ir_emitter import IREmitter
from apacc.frontend.pretty import number
from apacc.frontend.semantics import Elaborator, Quiet, TooLarge
from apacc.frontend.symbols import POISON, FamilyRef, Poison, Scope, Symbol, nearest
from apacc.ir import graph as ir
from apacc.ir.blocks import HOLD_PREFIX, SETPOINT, TICK, StateVar, state_name
from apacc.ir.graph import add_node, new_graph
from apacc.machine import Machine

RUNTIME_STATEMENTS = (ast.StateDecl, ast.Update, ast.Every, ast.Repeat)
BLOCK_WORDS = {SETPOINT: "'every setpoint:'", TICK: "'repeat N:'"}


def has_runtime_blocks(program: ast.Module) -> bool:
    """Does the program use state or runtime blocks anywhere?"""
    return any(isinstance(n, RUNTIME_STATEMENTS) for n in _nodes(program))


def _nodes(node):
    """Every AST node under `node`, itself included, but for expressions (no statement
    is ever inside one): a walk with an explicit stack, in no particular order, linear
    in the statements, not in the source's every subexpression."""
    stack = [node]
    while stack:
        node = stack.pop()
        yield node
        for f in fields(node):
            value = getattr(node, f.name)
            for item in value if isinstance(value, tuple) else (value,):
                if is_dataclass(item) and not isinstance(item, _NOT_WALKED):
                    stack.append(item)


_NOT_WALKED = (ast.Pos, *get_args(ast.Expr))


class BlockEmitter(IREmitter):
    """An `IREmitter` with one graph per block; `switch` chooses where nodes go."""

    def __init__(self, filename: str, fold: bool):
        super().__init__(filename, fold)
        self.graphs: dict[str, nx.DiGraph] = {}

    def switch(self, block: str) -> None:
        self.graph = self.graphs.setdefault(block, new_graph())
        self.consts = {}

    def output_into(self, block: str, name: str, node: int) -> None:
        """An output node in another block's graph (a hold's write)."""
        add_node(self.graphs[block], "output", (node,), name=name, span=self._span())


class RuntimeElaborator(Elaborator):
    """The semantic walk of a program with runtime blocks (see the module docstring)."""

    emit: BlockEmitter

    def __init__(self, diags, emit: BlockEmitter, defines, machine: Machine):
        super().__init__(diags, emit, defines)
        self.machine = machine
        self.current: str | None = None  # the block being elaborated
        self.block_scope: Scope | None = None
        self.every_at: ast.Pos | None = None
        self.first_runtime: ast.Pos | None = None
        self.has_every = False
        self.repeat = 0
        self.states: list[StateVar] = []
        self.bound: dict[tuple[int, int | None], str | None] = {}
        self.reads: dict[tuple[str, str], int] = {}
        self.updates: dict[tuple[int, int | None], tuple] = {}
        self.block_outputs: list[Symbol] = []
        self.holds: dict[tuple[str, int], str] = {}

    # ---- the program -----------------------------------------------------------------

    def run(self, program: ast.Module) -> None:
        self.has_every = any(isinstance(n, ast.Every) for n in _nodes(program))
        try:
            self.block(program.body, self.globals)
        except TooLarge:
            return
        if not self.has_every:
            pos = self.first_runtime or ast.NOWHERE
            self.error(pos, "state and ':=' need the runtime block 'every setpoint:'",
                       hint="put what runs at every set point in 'every setpoint:', "
                            "with the ticks in 'repeat N:' inside it")
        self._leftover_defines()
        self._warn_unused(self.globals)
        if not self.diags.errors:
            for pos, message, hint in self.unused:
                self.warning(pos, message, hint)
            self._prune_holds()

    def _prune_holds(self) -> None:
        """Drop the holds nothing reads: a set-point value is held whole (all components
        of a vec3) when the tick block names it, but only the components it uses count."""
        tick = self.emit.graphs.get(TICK)
        unread = set()
        for (block, name), node in self.reads.items():
            if block == TICK and tick is not None and \
                    name.startswith(state_name(HOLD_PREFIX)) and not tick.out_degree(node):
                tick.remove_node(node)
                unread.add(name)
        setpoint = self.emit.graphs[SETPOINT]
        setpoint.remove_nodes_from([n for n in ir.outputs(setpoint)
                                    if setpoint.nodes[n]["name"] in unread])
        self.states = [s for s in self.states if state_name(s.name) not in unread]

    def stmt(self, s: ast.Stmt, scope: Scope) -> None:
        if isinstance(s, RUNTIME_STATEMENTS) and self.first_runtime is None:
            self.first_runtime = s.pos
        match s:
            case ast.StateDecl():
                self.state_decl(s, scope)
            case ast.Update():
                self.update(s, scope)
            case ast.Every():
                self.every(s, scope)
            case ast.Repeat():
                self._misplaced_repeat(s)
            case _:
                super().stmt(s, scope)

    def declare(self, scope: Scope, sym: Symbol) -> bool:
        ok = super().declare(scope, sym)
        if ok:
            self.bound[(id(sym), None)] = self.current
        return ok

    def _top_level(self, s: ast.Stmt, scope: Scope, what: str) -> bool:
        if what not in ("input declarations", "output declarations"):
            return super()._top_level(s, scope, what)
        if scope is self.block_scope or (scope.top and not self.has_every):
            return True  # without any 'every', the missing block is the one error
        kind = what.split()[0]
        if not scope.top:
            self.error(s.pos, f"{what} belong at the top of a runtime block, outside loops "
                       "and functions")
            return False
        self.error(s.pos, f"in a program with runtime blocks, {kind}s are declared in the "
                   "block that " + ("reads" if kind == "input" else "writes") + " them",
                   hint="move the declaration into 'every setpoint:' (once per set "
                        "point) or 'repeat N:' (every tick)")
        return True  # declared all the same, so its uses report nothing more

    # ---- blocks ----------------------------------------------------------------------

    def every(self, s: ast.Every, scope: Scope) -> None:
        if not scope.top:
            self.error(s.pos, "'every setpoint:' belongs at the top level, outside loops and "
                       "functions")
            return
        if self.every_at is not None:
            self.error(s.pos, "a program has one 'every setpoint:' block",
                       hint=f"the first is at line {self.every_at.line}")
            return
        self.every_at = s.pos
        if s.clock != "setpoint":
            self.error(s.pos, f"unknown runtime block 'every {s.clock}:'",
                       hint="the runtime block is 'every setpoint:'; ticks are "
                            "'repeat N:' inside it")
        repeats = [st for st in s.body if isinstance(st, ast.Repeat)]
        for extra in repeats[1:]:
            self.error(extra.pos, "a set point has one 'repeat' block",
                       hint=f"the first is at line {repeats[0].pos.line}")
        if repeats and s.body[-1] is not repeats[0]:
            after = s.body[s.body.index(repeats[0]) + 1]
            self.error(after.pos, "nothing may follow 'repeat' in 'every setpoint:'",
                       hint="the ticks end the set point; move this above 'repeat' or "
                            "into it")
        inner = Scope(scope)
        self._open(SETPOINT, inner)
        self.block(tuple(st for st in s.body if not isinstance(st, ast.Repeat)), inner)
        self._close()
        if repeats:
            self.tick_block(repeats[0], inner)
        self._warn_unused(inner)  # after the tick block, which may read the set point's
        self.current = None
        self.block_scope = None

    def tick_block(self, r: ast.Repeat, outer: Scope) -> None:
        self.repeat = self.repeat_count(r.count, outer) or 1
        inner = Scope(outer)
        self._open(TICK, inner)
        self.block(r.body, inner)
        self._close()
        self._warn_unused(inner)

    def repeat_count(self, e: ast.Expr, scope: Scope) -> int | None:
        """The count of `repeat N:`: a compile-time integer in 1 .. lc_max."""
        v = self.expr(e, scope)
        if isinstance(v, Poison):
            return None
        if isinstance(v, FamilyRef) or v.type != SCALAR or not isinstance(v.items[0], Known):
            self.error(e.pos, "the repeat count must be an integer known at compile time",
                       hint="e.g. const ticks = 28, then repeat ticks:")
            return None
        value = v.items[0].value
        lc_max = self.machine.lc_max
        if not value.is_integer() or not 1 <= value <= lc_max:
            self.error(e.pos, f"the repeat count must be a whole number from 1 to {lc_max}, "
                       f"not {number(value)}",
                       hint=f"the loop counter LC holds {self.machine.lc_bits} bits")
            return None
        return int(value)

    def _misplaced_repeat(self, s: ast.Repeat) -> None:
        if self.current == TICK:
            self.error(s.pos, "'repeat' blocks do not nest",
                       hint="unroll an inner loop with 'for i in 1..N:'")
        elif self.current == SETPOINT:
            self.error(s.pos, "'repeat' belongs directly in 'every setpoint:', outside "
                       "loops and functions")
        else:
            self.error(s.pos, "'repeat N:' belongs inside 'every setpoint:'",
                       hint="the ticks run once per set point: every setpoint: ... repeat N:")

    def _open(self, block: str, scope: Scope) -> None:
        self.current, self.block_scope = block, scope
        self.emit.switch(block)
        self.updates = {}
        self.block_outputs = []

    def _close(self) -> None:
        """The end of a block: outputs checked and written, updates landed."""
        assert self.current is not None  # the block _open began
        for sym in self.block_outputs:
            missing = [k for k in sym.keys() if k not in sym.where]
            if missing and not sym.broken:
                names = [sym.element_name(k) for k in missing]
                self.error(sym.pos, ("output " if len(names) == 1 else "outputs ")
                           + ", ".join(names) + (" is" if len(names) == 1 else " are")
                           + f" never assigned in {BLOCK_WORDS[self.current]}")
        if self.diags.errors:
            return
        for sym in self.block_outputs:
            for k in sym.keys():
                v = sym.value if k is None else sym.elements[k]
                assert isinstance(v, Value)  # no errors: every output element has a value
                self.emit.output(sym.element_name(k), v.items[0], sym.where[k], sym.labels[k])
        for sym, k, item, pos, label in self.updates.values():
            name = state_name(sym.element_name(k))
            if item == self.reads.get((self.current, name)):
                continue  # x := x
            self.emit.output(name, item, pos, label)

    def output_decl(self, s: ast.OutputDecl, scope: Scope) -> None:
        before = set(scope.symbols)
        super().output_decl(s, scope)
        self.block_outputs += [scope.symbols[i.name] for i in s.items
                               if i.name not in before and i.name in scope.symbols
                               and scope.symbols[i.name].kind == "output"]

    # ---- state -----------------------------------------------------------------------

    def state_decl(self, s: ast.StateDecl, scope: Scope) -> None:
        if not self._top_level(s, scope, "state declarations"):
            return
        sym = Symbol(s.name, "state", s.pos, type=SCALAR)
        if s.range is not None:
            self.family_range(sym, s.range, scope)
        if not self.declare(scope, sym) or sym.broken:
            return
        keys = sym.keys()
        if isinstance(s.value, ast.Tuple):
            items = s.value.items
            if sym.range is None or len(items) != len(keys):
                self.error(s.value.pos, f"state {sym.declared()} has {len(keys)} "
                           f"element{'s' if len(keys) != 1 else ''} but {len(items)} initial "
                           "values are given", hint="give one value for all, or one each")
                return
        else:
            items = (s.value,) * len(keys)
        for k, item in zip(keys, items, strict=True):
            init = self.initial_value(item, sym.element_name(k))
            self.states.append(StateVar(sym.element_name(k), 0.0 if init is None else init))

    def initial_value(self, e: ast.Expr, name: str) -> float | None:
        v = self.expr(e, self.globals)
        if isinstance(v, Poison):
            return None
        if isinstance(v, FamilyRef) or v.type != SCALAR:
            kind = "family" if isinstance(v, FamilyRef) else v.type
            self.error(e.pos, f"the initial value of state {name} must be a scalar, "
                       f"not a {kind}", hint="a state is a scalar register")
            return None
        item = v.items[0]  # the scalar's one item
        if not isinstance(item, Known):
            self.error(e.pos, f"the initial value of state {name} is not known at compile "
                       "time", hint="the prologue loads it once, before the first set point")
            return None
        return item.value

    def state_read(self, sym: Symbol, k: int | None) -> Value:
        """The value of a state element at the start of the current block."""
        name = sym.element_name(k)
        if self.current is None:
            raise TypeMismatch(f"state {name} is read outside a runtime block",
                               "states are read in 'every setpoint:' and 'repeat N:'")
        sym.used.add(k)
        return algebra.scalar(self._state_input(state_name(name)))

    def _state_input(self, name: str) -> int:
        assert self.current is not None  # states are read inside a block (state_read)
        key = (self.current, name)
        if key not in self.reads:
            self.reads[key] = self.emit.input(name)
        return self.reads[key]

    def name(self, e: ast.Name, name: str, scope: Scope):
        sym = scope.lookup(name)
        if sym is not None and sym.kind == "state" and not sym.family and not sym.broken:
            return self.state_read(sym, None)
        v = super().name(e, name, scope)
        return v if sym is None else self.carried(sym, None, v)

    def element(self, sym: Symbol, keys: list[int], indices, e: ast.Index) -> Value:
        if sym.kind == "state":
            if len(keys) != 1:
                raise TypeMismatch(f"{sym.name} takes one index, got {len(keys)}")
            if not self._in_range(sym, keys[0], indices[0].pos):
                raise Quiet
            return self.state_read(sym, keys[0])
        return self.carried(sym, keys[0], super().element(sym, keys, indices, e))

    def _store(self, s, sym: Symbol, k, v, label: str) -> None:
        self.bound[(id(sym), k)] = self.current
        super()._store(s, sym, k, v, label)

    # ---- holds: set-point values the tick block reads -----------------------------------

    def carried(self, sym: Symbol, k: int | None, v):
        """v as the current block sees it: run-time items of another block become holds."""
        if self.current is None or not isinstance(v, Value) or v.known:
            return v
        origin = self.bound.get((id(sym), k), self.bound.get((id(sym), None)))
        if origin is None or origin == self.current:
            return v
        base = sym.element_name(k)
        return Value(v.type, tuple(
            item if isinstance(item, Known)
            else self.hold(origin, algebra.component_name(base, v.type, j), item)
            for j, item in enumerate(v.items)))

    def hold(self, origin: str, name: str, node: int) -> int:
        key = (origin, node)
        if key not in self.holds:
            hold = HOLD_PREFIX + name
            self.holds[key] = hold
            self.states.append(StateVar(hold, None))
            self.emit.output_into(origin, state_name(hold), node)
        return self._state_input(state_name(self.holds[key]))

    # ---- updates ---------------------------------------------------------------------

    def update(self, s: ast.Update, scope: Scope) -> None:
        keys, shown, label = self.target(s, scope, ":=")
        v = self.expr(s.value, scope)
        if isinstance(v, FamilyRef):
            assert v.symbol.range is not None  # a FamilyRef names a family
            self.error(s.value.pos, f"{v.symbol.name} is a family and cannot be a state's "
                       "value", hint=f"update one element from one element, e.g. "
                                     f"{v.symbol.name}[{v.symbol.range[0]}]")
            v = POISON
        sym = scope.lookup(s.name)
        written = self._update_target(s, sym, keys, shown)
        if written is None or isinstance(v, Poison):
            return
        (key,) = written
        if v.type != SCALAR:
            self.error(s.value.pos, f"{shown} is a scalar state but the value is a {v.type}")
            return
        if (id(sym), key) in self.updates:
            first = self.updates[(id(sym), key)][3]
            self.error(s.pos, f"{shown} is updated twice in this block",
                       hint=f"first updated at line {first.line}; the updates of a block "
                            "land together at its end")
            return
        self.updates[(id(sym), key)] = (sym, key, v.items[0], s.pos, label)

    def _update_target(self, s: ast.Update, sym: Symbol | None, keys,
                       shown: str) -> tuple[int | None] | None:
        """(the element an update writes, None for a scalar state), or None after an
        error."""
        if sym is None:
            states = [n for n in self.globals.visible()
                      if (found := self.globals.lookup(n)) is not None and found.kind == "state"]
            self.error(s.pos, f"'{s.name}' is not declared",
                       hint=nearest(s.name, states) or f"declare it first: state {s.name} = 0")
            return None
        if sym.kind != "state":
            how = {"const": "a const is fixed at compile time",
                   "input": "inputs are read from IB",
                   "function": f"{s.name} is a function"}.get(
                sym.kind, f"bind a {sym.kind} with {shown} = ...")
            self.error(s.pos, f"':=' updates a state, and {s.name} is not one",
                       hint=f"{how}; declare a state with: state {s.name} = 0")
            return None
        if sym.broken:
            return None
        if self.current is None:
            self.error(s.pos, "':=' updates a state inside a runtime block",
                       hint="write it in 'every setpoint:' or 'repeat N:'")
            return None
        if self.calls:
            self.error(s.pos, f"a function cannot update the state {sym.name}",
                       hint="return the value and update the state at the call")
            return None
        if sym.family != (keys is not None):
            self.error(s.pos, f"{sym.name} is a state family; update one element" if sym.family
                       else f"{sym.name} is not a family and cannot be indexed",
                       hint=f"e.g. {sym.name}[{sym.range[0]}] := ..."
                       if sym.range is not None else "")
            return None
        if keys is None:
            return (None,)
        if len(keys) != 1:
            self.error(s.pos, f"{sym.name} takes one index, got {len(keys)}")
            return None
        if keys[0] is None or s.indices is None or \
                not self._in_range(sym, keys[0], s.indices[0].pos):
            return None
        return (keys[0],)
