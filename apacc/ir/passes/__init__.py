"""The IR passes and the pipeline that runs them (docs/ir.md, "Passes").

Each pass is a small frozen dataclass: `name`, a docstring stating its rule, option fields,
and `apply(g, machine) -> graph`, which may mutate g and returns a graph that passes
`apacc.ir.graph.check`.  `PASSES` maps names to classes; `DEFAULT_PIPELINE` is the order
`apacc compile` runs them in, documented in docs/ir.md; `simplify` is a group that runs
the algebraic passes again and again until a round changes no operation count.  A
pipeline is a sequence of pass specs, `name` or `name{option=value,...}` (the fields of
the pass's dataclass): `apacc compile --pipeline 'simplify{rounds=2},signs{time_limit=0}'`.
"""

from __future__ import annotations

import dataclasses
import re
import textwrap
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import networkx as nx

from apacc.errors import ApaccError
from apacc.ir import graph as ir
from apacc.ir.passes.balance import TreeHeightReduction
from apacc.ir.passes.cse import CommonSubexpressions
from apacc.ir.passes.dce import DeadCodeElimination
from apacc.ir.passes.difference import DifferenceFromSum
from apacc.ir.passes.distribute import Distribute
from apacc.ir.passes.double import DoubleToAdd
from apacc.ir.passes.factor import FactorCommonTerms
from apacc.ir.passes.fold import ConstantFold
from apacc.ir.passes.gauss import GaussRotations
from apacc.ir.passes.identities import AlgebraicIdentities
from apacc.ir.passes.lower_neg import LowerNeg
from apacc.ir.passes.negation import NegationElimination
from apacc.ir.passes.reassociate import ReassociateConstants
from apacc.ir.passes.signs import ExactSigns
from apacc.ir.passes.undouble import AddToMul
from apacc.machine import APAC, Machine

Stats = list[tuple[str, dict[str, int]]]

SIMPLIFY_PASSES = ("fold", "identities", "cse", "reassociate", "factor", "distribute",
                   "negation", "cse", "dce")


@dataclass(frozen=True)
class Simplify:
    """Runs `passes` in order, round after round, until a round leaves every operation
    count as it was (at most `rounds` rounds): one pass's rewrite opens work for another
    (folding exposes identities, factoring exposes constants to fold).  Three rounds is
    the measured best on examples/ne_dynamics.apl: 252 multiplies (a fourth round trades
    one back for an add, and costs time)."""

    name: ClassVar[str] = "simplify"
    passes: tuple[str, ...] = SIMPLIFY_PASSES
    rounds: int = 3

    def apply(self, g: nx.DiGraph, machine, options: Mapping | None = None,
              record: Callable[[str, nx.DiGraph], None] | None = None) -> nx.DiGraph:
        members = [make_pass(p, options) for p in self.passes]
        for r in range(1, self.rounds + 1):
            before = ir.op_counts(g)
            for p in members:
                g = _checked(p, g, machine)
                if record is not None:
                    record(p.name if r == 1 else f"{p.name}#{r}", g)
            if ir.op_counts(g) == before:
                break
        return g


PASSES: dict[str, type] = {
    cls.name: cls
    for cls in (ConstantFold, AlgebraicIdentities, CommonSubexpressions,
                ReassociateConstants, FactorCommonTerms, Distribute, NegationElimination,
                DeadCodeElimination, Simplify, ExactSigns, DoubleToAdd, TreeHeightReduction,
                LowerNeg, GaussRotations, AddToMul, DifferenceFromSum)
}

DEFAULT_PIPELINE: tuple[str, ...] = ("simplify", "signs", "gauss", "negation", "double",
                                     "difference", "undouble", "balance", "dce",
                                     "lower-neg")


_SPEC = re.compile(r"\s*([a-z][a-z0-9-]*)\s*(?:\{([^{}]*)\})?\s*")


def split_pipeline(text: str) -> tuple[str, ...]:
    """`--pipeline` text -> pass specs: commas outside braces separate them, so
    "simplify{rounds=2},signs{time_limit=0}" is two specs."""
    specs, depth, start = [], 0, 0
    for i, ch in enumerate(text + ","):
        depth += {"{": 1, "}": -1}.get(ch, 0)
        if ch == "," and depth == 0:
            specs.append(text[start:i].strip())
            start = i + 1
    if depth:
        raise ApaccError(f"bad pipeline {text!r}: unbalanced braces")
    for spec in specs:
        parse_spec(spec)
    return tuple(specs)


def parse_spec(spec: str) -> tuple[str, dict[str, Any]]:
    """A pass spec `name` or `name{option=value,...}` -> (name, options), each value read
    as the type of the option's default (bool: true/false; a tuple of pass names: names
    joined by +).  ApaccError for an unknown pass or option or a bad value."""
    m = _SPEC.fullmatch(spec)
    if not m:
        raise ApaccError(f"bad pass spec {spec!r}: expected NAME or NAME{{option=value,...}}")
    name, body = m.group(1), m.group(2) or ""
    if name not in PASSES:
        raise ApaccError(f"unknown pass {name!r} (known: {', '.join(PASSES)})")
    defaults = {f.name: f.default for f in dataclasses.fields(PASSES[name])}
    options: dict[str, Any] = {}
    for item in filter(None, (part.strip() for part in body.split(","))):
        key, sep, value = (x.strip() for x in item.partition("="))
        if not sep or key not in defaults:
            raise ApaccError(f"pass {name!r} has no option {key!r}" + (
                f" (options: {', '.join(sorted(defaults))})" if defaults else ""))
        options[key] = _option_value(name, key, value, defaults[key])
    return name, options


def _option_value(name: str, key: str, text: str, default: Any) -> Any:
    try:
        if isinstance(default, bool):
            if text not in ("true", "false"):
                raise ValueError
            return text == "true"
        if isinstance(default, tuple):
            return tuple(x.strip() for x in text.split("+"))
        return type(default)(text)
    except ValueError:
        raise ApaccError(f"pass {name!r}: option {key} = {text!r} is not a "
                         f"{type(default).__name__}") from None


def make_pass(spec: str, options: Mapping[str, Mapping[str, Any]] | None = None):
    """An instance of the pass a spec names: its fields from `options[name]`, then from
    the spec's own `{option=value,...}`."""
    name, own = parse_spec(spec)
    fields = {**(options or {}).get(name, {}), **own}
    known = {f.name for f in dataclasses.fields(PASSES[name])}
    bad = sorted(set(fields) - known)
    if bad:
        raise ApaccError(f"pass {name!r} has no option {bad[0]!r}"
                         + (f" (options: {', '.join(sorted(known))})" if known else ""))
    return PASSES[name](**fields)


def run_pipeline(g: nx.DiGraph, machine: Machine = APAC,
                 pipeline: Sequence[str] = DEFAULT_PIPELINE,
                 options: Mapping[str, Mapping[str, Any]] | None = None
                 ) -> tuple[nx.DiGraph, Stats]:
    """Run the passes on a copy of g; return the final graph and the op counts before any
    pass (row "frontend") and after each pass application (a pass repeated by `simplify`
    is labelled name#round)."""
    for name in pipeline:
        make_pass(name, options)
    g = g.copy()
    ir.check(g)
    stats: Stats = [("frontend", ir.op_counts(g))]

    def record(label: str, h: nx.DiGraph) -> None:
        stats.append((label, ir.op_counts(h)))

    for spec in pipeline:
        p = make_pass(spec, options)
        if isinstance(p, Simplify):
            g = p.apply(g, machine, options, record)
        else:
            g = _checked(p, g, machine)
            record(p.name, g)
    return g, stats


def _checked(p, g: nx.DiGraph, machine) -> nx.DiGraph:
    g = p.apply(g, machine)
    ir.check(g)
    return g


def describe_passes() -> str:
    """What `apacc compile --passes` prints: every pass with its rule and options, then
    the default order."""
    out = []
    for name, cls in PASSES.items():
        fields = dataclasses.fields(cls)
        opts = ", ".join(f"{f.name}={f.default!r}" for f in fields)
        out.append(f"{name}" + (f"  [{opts}]" if opts else ""))
        rule = " ".join((cls.__doc__ or "").split())
        out.extend(textwrap.wrap(rule, 88, initial_indent="    ", subsequent_indent="    "))
    out.append("")
    out.append("default pipeline: " + " -> ".join(DEFAULT_PIPELINE))
    out.append("simplify repeats: " + " -> ".join(SIMPLIFY_PASSES))
    return "\n".join(out) + "\n"
