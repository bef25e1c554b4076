"""Semantic analysis: names, types, single assignment, unrolling (language.md).

`Elaborator` walks the program once, in source order, the way the machine will run it:
`for` loops are unrolled, `def`s are inlined at each call, indices and loop bounds are
evaluated at compile time, and each expression is evaluated to a typed `Value` whose
scalars are compile-time `Known`s or run-time IR nodes made through an `Emitter`
(apacc/frontend/lower.py).  Type checking happens on these values, so a type error names
the concrete types and an index error the concrete index.

Checked here: undefined names (with the nearest spelling), type mismatches, indices out
of their declared range, assignment to an input, const, parameter or loop variable, an
element or local assigned twice, an element read before it is assigned, outputs never
assigned, wrong argument counts, recursion, unknown or ill-typed `-D` defines; warnings
for inputs, consts, locals, families and functions never used (only for a file without
errors: after an error some uses go unseen).  Every problem is reported, at most one
error per source position (an error inside a loop body is reported once, not once per
iteration), and evaluation goes on with a `Poison` value that raises nothing more.
Names and scopes are apacc/frontend/symbols.py; the run-time operations go through
apacc/frontend/emitter.py.
"""

from __future__ import annotations

from apacc.diagnostics import Diagnostics
from apacc.frontend import algebra, ast, consteval, pretty
from apacc.frontend.algebra import SCALAR, TypeMismatch, Value
from apacc.frontend.consteval import ConstError, Known
from apacc.frontend.crosses import CrossProducts
from apacc.frontend.defines import Defines
from apacc.frontend.emitter import Emitter, Folding
from apacc.frontend.symbols import (
    KIND,
    POISON,
    FamilyRef,
    Poison,
    Scope,
    Symbol,
    a_kind,
    nearest,
    plural,
)

# Guards against runaway unrolling (a typo such as 1..100000000), not machine limits.
MAX_RANGE = 10_000
MAX_STEPS = 50_000
MAX_INLINE_DEPTH = 64

COMPILE_TIME = ("sin", "cos", "sqrt")
UNUSED_INPUT_HINT = ("the compiled program does not read it; a CSV or input dict may still "
                     "carry it (ignored, with a note)")
ON_CHIP = {"chip_sin": "s", "chip_cos": "c"}
"""sin and cos of run-time values by the chip's op sequence (apacc/ir/onchip.py)."""
ALGEBRA = {"transpose": 1, "cross": 2, "dot": 2, "vec3": 3, "mat3": 9, "diag": 3}
BUILTIN_VALUES = ("pi", "z")
BUILTINS = (*COMPILE_TIME, *ON_CHIP, *ALGEBRA, *BUILTIN_VALUES)


class Quiet(Exception):
    """Unwinds an expression whose error is already reported (or that read a Poison)."""


class TooLarge(Exception):
    """The program unrolls past MAX_STEPS statements; reported, then elaboration stops."""


class Elaborator:
    """One walk over a program: checks it and feeds its run-time operations to `emit`."""

    def __init__(self, diags: Diagnostics, emit: Emitter, defines: Defines):
        self.diags = diags
        self.emit = emit
        self.scalars = Folding(emit)
        self.crosses = CrossProducts(self.scalars)
        self.defines = defines
        self.globals = Scope(None)
        self.calls: list[tuple[ast.Def, ast.Pos]] = []
        self.reported: set[tuple[str, int, int]] = set()
        self.unused: list[tuple[ast.Pos, str, str]] = []  # warnings, kept until the end
        self.steps = 0
        self.order: list[Symbol] = []  # top-level declarations, in source order

    # ---- reporting -------------------------------------------------------------------

    def error(self, pos: ast.Pos, message: str, hint: str = "") -> None:
        self._report("error", pos, message, hint)

    def warning(self, pos: ast.Pos, message: str, hint: str = "") -> None:
        self._report("warning", pos, message, hint)

    def _report(self, severity: str, pos: ast.Pos, message: str, hint: str) -> None:
        if (severity, pos.line, pos.col) in self.reported and pos.line:
            return
        self.reported.add((severity, pos.line, pos.col))
        if self.calls:
            d, at = self.calls[-1]
            context = f"in {d.name}(...) called at line {at.line}, column {at.col}"
            hint = f"{hint}; {context}" if hint else context
        add = self.diags.error if severity == "error" else self.diags.warning
        add(message, pos.line, pos.col, hint=hint, width=self._width(pos))

    def _width(self, pos: ast.Pos) -> int:
        """Carets under the text; to the end of its first line if it spans several."""
        if pos.end_line == pos.line:
            return max(1, pos.end_col - pos.col)
        lines = self.diags.text.splitlines()
        first = lines[pos.line - 1] if 0 < pos.line <= len(lines) else ""
        return max(1, len(first.split("#", 1)[0].rstrip()) - pos.col + 1)

    # ---- program ---------------------------------------------------------------------

    def run(self, program: ast.Module) -> None:
        self.crosses.enable(program)
        try:
            self.block(program.body, self.globals)
        except TooLarge:
            return
        self._leftover_defines()
        self._check_outputs()
        self._warn_unused(self.globals)
        if not self.diags.errors:
            for pos, message, hint in self.unused:
                self.warning(pos, message, hint)
            self._emit_outputs()

    def block(self, body: tuple[ast.Stmt, ...], scope: Scope) -> None:
        for s in body:
            self.steps += 1
            if self.steps > MAX_STEPS:
                self.diags.error(f"the program unrolls to more than {MAX_STEPS} statements",
                                 s.pos.line, s.pos.col, width=self._width(s.pos))
                raise TooLarge
            self.stmt(s, scope)

    def stmt(self, s: ast.Stmt, scope: Scope) -> None:
        match s:
            case ast.ConstDecl():
                self.const_decl(s, scope)
            case ast.InputDecl():
                self.input_decl(s, scope)
            case ast.OutputDecl():
                self.output_decl(s, scope)
            case ast.FamilyDecl():
                self.family_decl(s, scope)
            case ast.Assign():
                self.assign(s, scope)
            case ast.For():
                self.for_loop(s, scope)
            case ast.Def():
                self.def_stmt(s, scope)
            case ast.Return():
                self.error(s.pos, "'return' outside a function")

    # ---- declarations ----------------------------------------------------------------

    def declare(self, scope: Scope, sym: Symbol) -> bool:
        """Add `sym` to `scope` unless the name is taken; report if it is."""
        if sym.name in BUILTINS:
            self.error(sym.pos, f"'{sym.name}' is a built-in name and cannot be redefined")
            return False
        old = scope.clash(sym.name)
        if old is not None:
            self.error(sym.pos, f"'{sym.name}' is already defined",
                       hint=f"the {KIND[old.kind]} '{old.name}' is declared at line {old.pos.line}")
            return False
        scope.symbols[sym.name] = sym
        if scope.top:
            self.order.append(sym)
        return True

    def _top_level(self, s: ast.Stmt, scope: Scope, what: str) -> bool:
        if not scope.top:
            self.error(s.pos, f"{what} belong at the top level, outside loops and functions")
        return scope.top

    def family_range(self, sym: Symbol, r: ast.Range, scope: Scope) -> None:
        """Give `sym` the declared range, or mark it broken after reporting why not."""
        sym.range = self.decl_range(r, scope)
        if r.cols is not None:
            if sym.kind != "const":
                self.error(r.pos, f"only a const family has two index ranges; {sym.name} is "
                           f"{a_kind(sym.kind)}", hint=f"give it one range: {sym.name}[lo..hi]")
                sym.range = None
            else:
                sym.cols = self.decl_range(ast.Range(*r.cols, pos=r.pos), scope)
                if sym.cols is None:
                    sym.range = None
                elif sym.range is not None and (sym.range[1] - sym.range[0] + 1) * (
                        sym.cols[1] - sym.cols[0] + 1) > MAX_RANGE:
                    self.error(r.pos, f"{sym.name} has more than {MAX_RANGE} elements")
                    sym.range = None
        if sym.range is None:
            sym.range, sym.broken = (0, -1), True

    def decl_range(self, r: ast.Range, scope: Scope) -> tuple[int, int] | None:
        lo, hi = self.integer(r.lo, scope), self.integer(r.hi, scope)
        if lo is None or hi is None:
            return None
        if lo > hi:
            self.error(r.pos, f"the range {lo}..{hi} is empty", hint="write lo..hi with lo <= hi")
            return None
        if hi - lo + 1 > MAX_RANGE:
            self.error(r.pos, f"the range {lo}..{hi} has more than {MAX_RANGE} elements")
            return None
        return lo, hi

    def define_error(self, s: ast.ConstDecl, message: str, hint: str = "") -> None:
        """A bad -D, reported at its declaration (never merged with another report there)."""
        self.diags.error(message, s.pos.line, s.pos.col, hint=hint, width=self._width(s.pos))

    def const_decl(self, s: ast.ConstDecl, scope: Scope) -> None:
        if not self._top_level(s, scope, "const declarations"):
            return
        sym = Symbol(s.name, "const", s.pos)
        overrides = self.defines.take(s.name)
        if s.range is None:
            v = self.const_value(s.value, s.name)
            if v is None:
                sym.value = POISON
            else:
                sym.type, sym.value = v.type, self.named_value(s.name, v)
                for d in overrides:
                    if d.index is not None:
                        self.define_error(s, f"{d}: {s.name} is not a family")
                    elif v.type != SCALAR:
                        self.define_error(s, f"{d}: {s.name} is a {v.type}; -D sets scalars only")
                    else:
                        sym.value = algebra.scalar(consteval.named(d.value, s.name))
            self.declare(scope, sym)
            return
        self.family_range(sym, s.range, scope)
        if sym.broken:
            self.declare(scope, sym)
            return
        if sym.cols is not None:
            self.const_table(s, sym, overrides)
            self.declare(scope, sym)
            return
        assert sym.range is not None  # family_range set it (not broken)
        lo, hi = sym.range
        if not isinstance(s.value, ast.Tuple):
            self.error(s.value.pos, f"const {s.name}[{lo}..{hi}] takes a list of values",
                       hint="write the values in parentheses: (v1, v2, ...)")
            items: tuple[ast.Expr, ...] = ()
        else:
            items = s.value.items
            if len(items) != hi - lo + 1:
                self.error(s.value.pos, f"const {s.name}[{lo}..{hi}] has {hi - lo + 1} "
                           f"elements but {len(items)} values are given")
        for k, item in zip(range(lo, hi + 1), items, strict=False):
            v = self.const_value(item, f"{s.name}[{k}]")
            if v is None:
                sym.elements[k] = POISON
                continue
            if sym.type is None:
                sym.type = v.type
            elif v.type != sym.type:
                self.error(item.pos, f"{s.name}[{k}] is a {v.type} but {s.name}[{lo}] is a "
                           f"{sym.type}", hint="all elements of a family have one type")
                sym.elements[k] = POISON
                continue
            sym.elements[k] = self.named_value(f"{s.name}[{k}]", v)
        for k in range(lo, hi + 1):
            sym.elements.setdefault(k, POISON)
        for d in overrides:
            if d.index is None:
                example = f"-D {s.name}[{lo}]={pretty.number(d.value)}"
                self.define_error(s, f"{d}: {s.name} is a family {sym.declared()}",
                                  hint=f"define one element, e.g. {example}")
            elif not lo <= d.index <= hi:
                self.define_error(s, f"{d}: index {d.index} is out of range for {sym.declared()}")
            elif sym.type != SCALAR:
                self.define_error(s, f"{d}: {s.name}[{d.index}] is a {sym.type}; "
                           "-D sets scalars only")
            else:
                name = f"{s.name}[{d.index}]"
                sym.elements[d.index] = algebra.scalar(consteval.named(d.value, name))
        self.declare(scope, sym)

    def const_table(self, s: ast.ConstDecl, sym: Symbol, overrides) -> None:
        """The elements of a 2-D const family `K[1..n, 1..m] = ((row 1), ..., (row n))`,
        keyed (i, j) and named `K[i, j]`; every element has the type of the first."""
        assert sym.range is not None and sym.cols is not None  # a 2-D family
        (lo, hi), (lo2, hi2) = sym.range, sym.cols
        shape = f"{s.name}[{lo}..{hi}, {lo2}..{hi2}]"
        rows: tuple = ()
        if not isinstance(s.value, ast.Tuple):
            self.error(s.value.pos, f"const {shape} takes a list of rows",
                       hint="write ((K11, K12, ...), (K21, ...), ...), one row per first index")
        else:
            rows = s.value.items
            if len(rows) != hi - lo + 1:
                self.error(s.value.pos, f"const {shape} has {hi - lo + 1} rows but "
                           f"{len(rows)} are given")
        for i, row in zip(range(lo, hi + 1), rows, strict=False):
            if not isinstance(row, ast.Tuple) or len(row.items) != hi2 - lo2 + 1:
                got = f"{len(row.items)} values" if isinstance(row, ast.Tuple) else "one value"
                self.error(row.pos, f"row {i} of const {shape} needs {hi2 - lo2 + 1} values "
                           f"in parentheses, got {got}")
                continue
            for j, item in zip(range(lo2, hi2 + 1), row.items, strict=True):
                name = f"{s.name}[{i}, {j}]"
                v = self.const_value(item, name)
                if v is None:
                    sym.elements[(i, j)] = POISON
                elif sym.type not in (None, v.type):
                    self.error(item.pos, f"{name} is a {v.type} but {s.name}[{lo}, {lo2}] is "
                               f"a {sym.type}", hint="all elements of a family have one type")
                    sym.elements[(i, j)] = POISON
                else:
                    sym.type = v.type
                    sym.elements[(i, j)] = self.named_value(name, v)
        for k in sym.keys():
            sym.elements.setdefault(k, POISON)
        for d in overrides:
            self.define_error(s, f"{d}: {s.name} is a 2-D family; -D sets scalar consts and "
                              "elements of 1-D families")

    def const_value(self, e: ast.Expr, name: str) -> Value | None:
        v = self.expr(e, self.globals)
        if isinstance(v, FamilyRef):
            self.error(e.pos, f"{v.symbol.name} is a family; a const takes one element of it")
            return None
        if isinstance(v, Poison):
            return None
        if not v.known:
            self.error(e.pos, f"the value of const {name} is not known at compile time",
                       hint="it reads run-time values; bind a local instead: name = ...")
            return None
        return v

    @staticmethod
    def named_value(name: str, v: Value) -> Value:
        """A const's value as Knowns named after it (`rbar[2].x`)."""
        return Value(v.type, tuple(
            item if not isinstance(item, Known) or item.structural
            else consteval.named(item.value, algebra.component_name(name, v.type, j))
            for j, item in enumerate(v.items)))

    def input_decl(self, s: ast.InputDecl, scope: Scope) -> None:
        if not self._top_level(s, scope, "input declarations"):
            return
        for item in s.items:
            sym = Symbol(item.name, "input", item.pos, type=SCALAR)
            if item.range is not None:
                self.family_range(sym, item.range, scope)
            if not self.declare(scope, sym):
                continue
            self.emit.statement(f"input {sym.declared()}", item.pos)
            with self.emit.at(item.pos):
                for k in sym.keys():
                    node = algebra.scalar(self.emit.input(sym.element_name(k)))
                    if k is None:
                        sym.value = node
                    else:
                        sym.elements[k] = node

    def output_decl(self, s: ast.OutputDecl, scope: Scope) -> None:
        if not self._top_level(s, scope, "output declarations"):
            return
        for item in s.items:
            sym = Symbol(item.name, "output", item.pos, type=SCALAR)
            if item.range is not None:
                self.family_range(sym, item.range, scope)
            self.declare(scope, sym)

    def family_decl(self, s: ast.FamilyDecl, scope: Scope) -> None:
        for item in s.items:
            if item.range is None:
                self.error(item.pos, f"'{s.type} {item.name}' needs an index range",
                           hint=f"declare a family as {s.type} {item.name}[1..6]; "
                                f"a single local is bound by {item.name} = ...")
                continue
            sym = Symbol(item.name, "family", item.pos, type=s.type)
            self.family_range(sym, item.range, scope)
            self.declare(scope, sym)

    def def_stmt(self, s: ast.Def, scope: Scope) -> None:
        if not self._top_level(s, scope, "functions"):
            return
        for k, stmt in enumerate(s.body):
            last = k == len(s.body) - 1
            if isinstance(stmt, ast.Return) != last:
                self.error(stmt.pos, f"the body of {s.name} must end with 'return EXPR'" if last
                           else "'return' must be the last statement of a function")
        seen: set[str] = set()
        for p in s.params:
            if p in seen:
                self.error(s.pos, f"parameter '{p}' of {s.name} appears twice")
            if p in BUILTINS:
                self.error(s.pos, f"'{p}' is a built-in name and cannot be a parameter")
            seen.add(p)
        self.declare(scope, Symbol(s.name, "function", s.pos, definition=s))

    # ---- assignment ------------------------------------------------------------------

    def target(self, s: ast.Assign | ast.Update, scope: Scope,
               op: str) -> tuple[list[int | None] | None, str, str]:
        """(the index values, the target as messages show it, the statement's label) of an
        assignment or update written with `op`; the label starts the emitter's statement."""
        keys = None if s.indices is None else [self.integer(i, scope) for i in s.indices]
        shown = pretty.target(s)
        if keys is not None and None not in keys:
            shown = f"{s.name}[{', '.join(str(k) for k in keys)}]"
        label = s.tag or f"{shown} {op} ..."
        if not self.calls:
            self.emit.statement(label, s.pos)
        return keys, shown, label

    def assign(self, s: ast.Assign, scope: Scope) -> None:
        keys, _, label = self.target(s, scope, "=")
        v = self.expr(s.value, scope)
        if isinstance(v, FamilyRef):
            assert v.symbol.range is not None  # a FamilyRef names a family
            self.error(s.value.pos, f"{v.symbol.name} is a family and cannot be assigned whole",
                       hint=f"assign one element, e.g. {v.symbol.name}[{v.symbol.range[0]}]")
            v = POISON
        sym = scope.lookup(s.name)
        if keys is None:  # no indices
            self._assign_name(s, scope, sym, v, label)
        else:
            self._assign_element(s, scope, sym, keys, v, label)

    def _assign_name(self, s: ast.Assign, scope: Scope, sym: Symbol | None,
                     v: Value | Poison, label: str) -> None:
        if sym is not None and sym.kind == "output" and not sym.family:
            self._store(s, sym, None, v, label)
            return
        if sym is None or scope.clash(s.name) is None:
            local = Symbol(s.name, "local", s.pos, value=v)
            local.where[None] = s.pos
            if isinstance(v, Value):
                local.type = v.type
            self.declare(scope, local)
            return
        self._cannot_assign(s, sym, s.name)

    def _assign_element(self, s: ast.Assign, scope: Scope, sym: Symbol | None,
                        keys: list[int | None],
                        v: Value | Poison, label: str) -> None:
        if sym is None:
            kind = v.type if isinstance(v, Value) else SCALAR
            self.error(s.pos, f"'{s.name}' is not declared",
                       hint=nearest(s.name, self.globals.visible())
                       or f"declare the family first, e.g. {kind} {s.name}[1..6]")
            return
        if sym.broken:
            return
        if sym.kind not in ("family", "output") or not sym.family:
            element = (sym.element_name(keys[0]) if sym.family and len(keys) == 1
                       and keys[0] is not None else None)
            self._cannot_assign(s, sym, pretty.target(s), element)
            return
        if self.calls and scope.clash(s.name) is None:
            self.error(s.pos, f"a function cannot assign to {sym.name}, declared outside it",
                       hint="return the value and assign it at the call")
            return
        if len(keys) != 1:
            self.error(s.pos, f"{sym.name} takes one index, got {len(keys)}")
            return
        k = keys[0]
        if k is None or s.indices is None:
            return
        if not self._in_range(sym, k, s.indices[0].pos):
            return
        self._store(s, sym, k, v, label)

    def _store(self, s: ast.Assign, sym: Symbol, k: int | None, v: Value | Poison,
               label: str) -> None:
        name = sym.element_name(k)
        if k in sym.where:
            self.error(s.pos, f"{name} is assigned twice",
                       hint=f"first assigned at line {sym.where[k].line}; "
                            "every element is assigned once")
            return
        if isinstance(v, Value) and v.type != sym.type:
            self.error(s.value.pos, f"{name} is a {sym.type} but the value is a {v.type}")
            v = POISON
        sym.where[k] = s.pos
        sym.labels[k] = label
        if k is None:
            sym.value = v
        else:
            sym.elements[k] = v

    def _cannot_assign(self, s: ast.Assign, sym: Symbol, shown: str,
                       element: str | None = None) -> None:
        """`shown` is the target as written; `element` the element it names here (the index
        evaluated, e.g. `mass[2]` for `mass[k]` in a loop), which is what -D takes."""
        override = element or shown
        hints = {
            "const": f"a const is fixed at compile time; override it with -D {override}=VALUE"
                     + (" (one -D per element)" if element and element != shown else ""),
            "input": "inputs are read from IB at every set point",
            "param": "parameters are read-only",
            "loop": "the loop variable counts by itself",
            "function": "",
            "state": f"update a state with {shown} := ... inside a runtime block",
        }
        if sym.kind in hints:
            self.error(s.pos, f"cannot assign to {KIND[sym.kind]} {shown}", hint=hints[sym.kind])
        elif sym.range is not None:
            self.error(s.pos, f"{sym.name} is a family; assign one element",
                       hint=f"e.g. {sym.name}[{sym.range[0]}] = ...")
        elif s.indices is not None:
            self.error(s.pos, f"{sym.name} is not a family and cannot be indexed")
        else:
            self.error(s.pos, f"{sym.name} is assigned twice",
                       hint=f"first assigned at line {sym.pos.line}; a local is assigned once, "
                            "so use a new name or a family")

    def for_loop(self, s: ast.For, scope: Scope) -> None:
        lo, hi = self.integer(s.lo, scope), self.integer(s.hi, scope)
        if lo is None or hi is None:
            return
        if abs(hi - lo) + 1 > MAX_RANGE:
            self.error(s.pos, f"the loop {lo}..{hi} has more than {MAX_RANGE} iterations")
            return
        if s.var in BUILTINS or scope.clash(s.var) is not None:
            self.declare(Scope(scope), Symbol(s.var, "loop", s.pos))
            return
        step = 1 if hi >= lo else -1
        for i in range(lo, hi + step, step):
            inner = Scope(scope)
            loop = Symbol(s.var, "loop", s.pos, value=algebra.scalar(consteval.literal(i)))
            inner.symbols[s.var] = loop
            self.block(s.body, inner)
            self._warn_unused(inner)

    # ---- expressions -----------------------------------------------------------------

    def expr(self, e: ast.Expr, scope: Scope) -> Value | FamilyRef | Poison:
        """Evaluate e; report its errors; POISON if it has one."""
        with self.emit.at(e.pos):
            try:
                return self._expr(e, scope)
            except TypeMismatch as m:
                self.error(e.pos, m.message, m.hint)
            except ConstError as m:
                self.error(e.pos, str(m))
            except Quiet:
                pass
        return POISON

    def values(self, scope: Scope, *exprs: ast.Expr) -> list[Value]:
        """Evaluate every operand (so each reports its errors), then Quiet if one failed."""
        out = [self.expr(e, scope) for e in exprs]
        ok = True
        for e, v in zip(exprs, out, strict=True):
            if isinstance(v, FamilyRef):
                sym = v.symbol
                assert sym.range is not None  # a FamilyRef names a family
                self.error(e.pos, f"{sym.name} is a family {sym.declared()}; index it",
                           hint=f"e.g. {sym.name}[{sym.range[0]}]")
            ok = ok and isinstance(v, Value)
        if not ok:
            raise Quiet
        return [v for v in out if isinstance(v, Value)]  # all of them

    def integer(self, e: ast.Expr, scope: Scope) -> int | None:
        """A compile-time integer (index, bound), or None after reporting why not."""
        v = self.expr(e, scope)
        if isinstance(v, Poison):
            return None
        if isinstance(v, FamilyRef) or v.type != SCALAR:
            kind = "family" if isinstance(v, FamilyRef) else v.type
            self.error(e.pos, f"an index must be a scalar, not a {kind}")
            return None
        item = v.items[0]
        if not isinstance(item, Known):
            self.error(e.pos, "an index must be known at compile time",
                       hint=f"'{pretty.expr(e)}' is computed at run time; "
                            "loops and indices are unrolled by the compiler")
            return None
        try:
            return consteval.as_index(item)
        except ConstError as m:
            self.error(e.pos, str(m))
            return None

    def _expr(self, e: ast.Expr, scope: Scope) -> Value | FamilyRef:
        s = self.scalars
        match e:
            case ast.Number(value):
                return algebra.scalar(consteval.literal(value))
            case ast.Name(name):
                return self.name(e, name, scope)
            case ast.Binary(op, left, right):
                x, y = self.values(scope, left, right)
                if op == "+":
                    return self.crosses.add(x, y, left, right)
                ops = {"-": algebra.sub, "*": algebra.mul, "/": algebra.div}
                return ops[op](s, x, y)
            case ast.Neg(operand):
                (x,) = self.values(scope, operand)
                return algebra.neg(s, x)
            case ast.Call():
                return self.call(e, scope)
            case ast.Index(base, indices):
                return self.index(e, base, indices, scope)
            case ast.Member(base, name):
                (x,) = self.values(scope, base)
                return algebra.member(x, name)
            case ast.Sum():
                return self.sum_over(e, scope)
            case ast.Tuple():
                raise TypeMismatch("a parenthesised list is only the value of a const family",
                                   "write vec3(a, b, c) for a vector")
        raise TypeError(f"not an expression: {e!r}")

    def name(self, e: ast.Name, name: str, scope: Scope) -> Value | FamilyRef:
        sym = scope.lookup(name)
        if sym is None:
            if name == "pi":
                return algebra.scalar(consteval.pi())
            if name == "z":
                return algebra.unit_z()
            if name in BUILTINS:
                raise TypeMismatch(f"{name} is a function; call it as {name}(...)")
            self.error(e.pos, f"undefined name '{name}'",
                       hint=nearest(name, scope.visible() + list(BUILTIN_VALUES)))
            raise Quiet
        if sym.kind == "function":
            raise TypeMismatch(f"{name} is a function; call it as {name}(...)")
        if sym.broken:
            raise Quiet
        if sym.family:
            return FamilyRef(sym)
        if sym.kind == "output" and None not in sym.where:
            raise TypeMismatch(f"output {name} is read before it is assigned")
        sym.used.add(None)
        if isinstance(sym.value, Poison | None):
            raise Quiet
        return sym.value

    def index(self, e: ast.Index, base: ast.Expr, indices: tuple[ast.Expr, ...],
              scope: Scope) -> Value:
        b = self.expr(base, scope)
        found = [self.integer(i, scope) for i in indices]
        keys = [k for k in found if k is not None]
        if isinstance(b, Poison) or len(keys) < len(found):
            raise Quiet
        if isinstance(b, FamilyRef):
            return self.element(b.symbol, keys, indices, e)
        if len(keys) == 1:
            if b.type == SCALAR:
                raise TypeMismatch(f"'{pretty.expr(base)}' is a scalar and cannot be indexed")
            return algebra.component(b, keys[0])
        if len(keys) == 2:
            return algebra.entry(b, *keys)
        raise TypeMismatch(f"a {b.type} takes one or two indices, got {len(keys)}")

    def _in_range(self, sym: Symbol, k: int, pos: ast.Pos) -> bool:
        assert sym.range is not None  # indexed: a family
        lo, hi = sym.range
        if lo <= k <= hi:
            return True
        self.error(pos, f"index {k} is out of range for {sym.declared()}",
                   hint=f"{sym.name} is declared at line {sym.pos.line}")
        return False

    def element(self, sym: Symbol, keys: list[int], indices: tuple[ast.Expr, ...],
                e: ast.Index) -> Value:
        if sym.cols is not None:
            return self.table_element(sym, keys, indices)
        if len(keys) != 1:
            raise TypeMismatch(f"{sym.name} takes one index, got {len(keys)}")
        k = keys[0]
        if not self._in_range(sym, k, indices[0].pos):
            raise Quiet
        if k not in sym.elements:
            raise TypeMismatch(f"{sym.name}[{k}] is read before it is assigned",
                               f"{sym.name} is declared at line {sym.pos.line}; "
                               "assign each element before reading it")
        sym.used.add(k)
        v = sym.elements[k]
        if isinstance(v, Poison):
            raise Quiet
        return v

    def table_element(self, sym: Symbol, keys: list[int],
                      indices: tuple[ast.Expr, ...]) -> Value:
        """`K[i, j]` of a 2-D const family."""
        assert sym.range is not None and sym.cols is not None  # a 2-D family
        if len(keys) != 2:
            raise TypeMismatch(f"{sym.name} is a 2-D family {sym.declared()} and takes two "
                               f"indices, got {len(keys)}",
                               f"e.g. {sym.name}[{sym.range[0]}, {sym.cols[0]}]")
        for k, (lo, hi), index in zip(keys, (sym.range, sym.cols), indices, strict=True):
            if not lo <= k <= hi:
                self.error(index.pos, f"index {k} is out of range for {sym.declared()}",
                           hint=f"{sym.name} is declared at line {sym.pos.line}")
                raise Quiet
        i, j = keys
        sym.used.add((i, j))
        v = sym.elements[(i, j)]
        if isinstance(v, Poison):
            raise Quiet
        return v

    def sum_over(self, e: ast.Sum, scope: Scope) -> Value:
        """`sum(s in lo..hi: body)`: the body's values for s = lo..hi added in that order
        (unrolled at compile time, as `for` is)."""
        lo, hi = self.integer(e.lo, scope), self.integer(e.hi, scope)
        if lo is None or hi is None:
            raise Quiet
        if lo > hi:
            self.error(e.pos, f"the sum over {e.var} in {lo}..{hi} is empty",
                       hint="write lo..hi with lo <= hi")
            raise Quiet
        if hi - lo + 1 > MAX_RANGE:
            self.error(e.pos, f"the sum over {lo}..{hi} has more than {MAX_RANGE} terms")
            raise Quiet
        if e.var in BUILTINS or scope.clash(e.var) is not None:
            self.declare(Scope(scope), Symbol(e.var, "loop", e.pos))
            raise Quiet
        total: Value | None = None
        for i in range(lo, hi + 1):
            self.steps += 1
            if self.steps > MAX_STEPS:
                self.diags.error(f"the program unrolls to more than {MAX_STEPS} statements "
                                 "and sum terms", e.pos.line, e.pos.col, width=self._width(e.pos))
                raise TooLarge
            inner = Scope(scope)
            inner.symbols[e.var] = Symbol(e.var, "loop", e.pos,
                                          value=algebra.scalar(consteval.literal(i)))
            (term,) = self.values(inner, e.body)
            total = term if total is None else algebra.add(self.scalars, total, term)
        assert total is not None  # lo <= hi: one term at least
        return total

    def call(self, e: ast.Call, scope: Scope) -> Value:
        sym = scope.lookup(e.func)
        if sym is not None and sym.kind == "function":
            return self.inline(sym, e, scope)
        if sym is not None:
            raise TypeMismatch(f"{e.func} is {a_kind(sym.kind)}, not a function")
        if e.func in COMPILE_TIME:
            self._arity(e, e.func, 1)
            (x,) = self.values(scope, *e.args)
            if x.type != SCALAR or not isinstance(x.items[0], Known):
                on_chip = {"sin": "chip_sin", "cos": "chip_cos"}.get(e.func)
                raise TypeMismatch(
                    f"{e.func} needs a scalar known at compile time",
                    f"for a run-time value use {on_chip}({pretty.expr(e.args[0])}), computed on "
                    "the chip "
                    "(language.md, 'On-chip sin and cos'), or supply it as an input (the "
                    "host's table look-up, like c[i] and s[i])" if on_chip else
                    f"the APAC only adds and multiplies: supply {e.func} of a run-time value "
                    "as an input, computed by the host")
            return algebra.scalar(consteval.call(e.func, x.items[0]))
        if e.func in ON_CHIP:
            return self.on_chip(e, scope)
        if e.func in ALGEBRA:
            self._arity(e, e.func, ALGEBRA[e.func])
            args = self.values(scope, *e.args)
            if e.func == "cross":
                return self.crosses.cross(*args)
            if e.func == "dot":
                return algebra.dot(self.scalars, *args)
            return getattr(algebra, e.func)(*args)
        functions = [n for n in scope.visible()
                     if (found := scope.lookup(n)) is not None and found.kind == "function"]
        self.error(e.pos, f"undefined function '{e.func}'",
                   hint=nearest(e.func, functions + list(COMPILE_TIME) + list(ALGEBRA)))
        raise Quiet

    def on_chip(self, e: ast.Call, scope: Scope) -> Value:
        """chip_sin(x), chip_cos(x): exact at compile time for a known x, else the chip's
        op sequence (a cut the passes cannot see through, apacc/ir/onchip.py)."""
        self._arity(e, e.func, 1)
        (x,) = self.values(scope, *e.args)
        if x.type != SCALAR:
            raise TypeMismatch(f"{e.func} takes a scalar, not a {x.type}")
        item = x.items[0]
        if isinstance(item, Known):
            return algebra.scalar(consteval.call(e.func.removeprefix("chip_"), item))
        return algebra.scalar(self.emit.sincos(item, ON_CHIP[e.func]))

    def _arity(self, e: ast.Call, name: str, n: int, hint: str = "") -> None:
        if len(e.args) != n:
            raise TypeMismatch(f"{name} takes {n} argument{'s' if n != 1 else ''}, "
                               f"got {len(e.args)}", hint)

    def inline(self, sym: Symbol, e: ast.Call, scope: Scope) -> Value:
        """Evaluate a call of a `def` by evaluating its body with the arguments bound."""
        d = sym.definition
        assert d is not None  # a function symbol carries its def
        sym.used.add(None)
        self._arity(e, d.name, len(d.params),
                    hint=f"def {d.name}({', '.join(d.params)}) is at line {d.pos.line}")
        if any(f is d for f, _ in self.calls):
            raise TypeMismatch(f"{d.name} calls itself",
                               "functions are inlined at each call and cannot recurse")
        if len(self.calls) >= MAX_INLINE_DEPTH:
            raise TypeMismatch(f"calls nest more than {MAX_INLINE_DEPTH} deep")
        args = [self.expr(a, scope) for a in e.args]
        if any(isinstance(a, Poison) for a in args):
            raise Quiet
        if not d.body or not isinstance(d.body[-1], ast.Return):
            raise Quiet
        inner = Scope(self.globals, function=True)
        for p, a in zip(d.params, args, strict=True):
            inner.symbols.setdefault(p, Symbol(p, "param", d.pos, value=a, used={None}))
        self.calls.append((d, e.pos))
        try:
            self.block(d.body[:-1], inner)
            result = self.expr(d.body[-1].value, inner)
            self._warn_unused(inner)
        finally:
            self.calls.pop()
        if isinstance(result, FamilyRef):
            raise TypeMismatch(f"{d.name} returns the family {result.symbol.name}; "
                               "return one element")
        if isinstance(result, Poison):
            raise Quiet
        return result

    # ---- the end of the program ------------------------------------------------------

    def _leftover_defines(self) -> None:
        for message in self.defines.malformed:
            self.diags.error(message)
        consts = [s.name for s in self.order if s.kind == "const"]
        for d in self.defines.unused():
            sym = self.globals.lookup(d.name)
            if sym is not None:
                self.diags.error(f"{d}: {d.name} is {a_kind(sym.kind)}, not a const")
            else:
                self.diags.error(f"{d}: no const named '{d.name}'", hint=nearest(d.name, consts))

    def _check_outputs(self) -> None:
        for sym in self.order:
            if sym.kind != "output" or sym.broken:
                continue
            missing = [k for k in sym.keys() if k not in sym.where]
            if not missing:
                continue
            if len(missing) == len(sym.keys()):
                self.error(sym.pos, f"output {sym.declared()} is never assigned")
            else:
                names = [sym.element_name(k) for k in missing]
                self.error(sym.pos, plural(names, "output", "outputs") + " "
                           + ("is" if len(names) == 1 else "are") + " never assigned")

    def _warn_unused(self, scope: Scope) -> None:
        for sym in scope.symbols.values():
            if sym.kind in ("output", "param", "loop") or sym.used or sym.broken:
                if sym.kind == "input" and sym.family:
                    self._warn_unused_elements(sym)
                continue
            what = KIND[sym.kind]
            hint = UNUSED_INPUT_HINT if sym.kind == "input" else ""
            self.unused.append((sym.pos, f"{what} {sym.declared()} is never used", hint))

    def _warn_unused_elements(self, sym: Symbol) -> None:
        names = [sym.element_name(k) for k in sym.keys() if k not in sym.used]
        if names:
            verb = "is" if len(names) == 1 else "are"
            self.unused.append((sym.pos, f"{plural(names, 'input', 'inputs')} {verb} never used",
                                UNUSED_INPUT_HINT))

    def _emit_outputs(self) -> None:
        for sym in self.order:
            if sym.kind != "output":
                continue
            for k in sym.keys():
                v = sym.value if k is None else sym.elements[k]
                assert isinstance(v, Value)  # no errors: every output element has a value
                self.emit.output(sym.element_name(k), v.items[0], sym.where[k], sym.labels[k])
