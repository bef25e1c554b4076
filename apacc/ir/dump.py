"""Text and Graphviz dumps of an IR graph (docs/ir.md, "Text form").

`dump_text` (`apacc compile --emit ir`, golden tests) prints one line per node in the
deterministic topological order of `graph.topological`, so every operand is defined above
its readers:

    %12 = mul %3, %7                          ; ne_dynamics.apl:31:9  omega[2]

An input or output shows its name in quotes, a const its value as Python's shortest
round-trip repr, then `opaque` if passes may not use the value, then its source name in
parentheses.  The comment holds the node's source location and span label.

`read_text` is the inverse of `dump_text`, so pass tests can be text in, text out:
`dump_text(read_text(dump_text(g))) == dump_text(g)` (a span reads back with its start
only, the end set to the start).  Lines starting with `;` and blank lines are skipped.

`dump_dot` (`--emit dot`) is the same graph for Graphviz: inputs and outputs are boxes,
constants plain text (opaque ones dashed), add and mul circles labelled + and *.
"""

from __future__ import annotations

import re
from typing import TypedDict

import networkx as nx

from apacc.errors import ApaccError
from apacc.ir import graph as ir
from apacc.ir.blocks import SETPOINT, BlockProgram

_COMMENT_COLUMN = 42
_DOT_SYMBOL = {"add": "+", "mul": "*", "neg": "-"}


def node_text(g: nx.DiGraph, n: int) -> str:
    """The instruction part of n's line, e.g. `%4 = add %1, %2`."""
    d = g.nodes[n]
    if d["op"] == "input":
        body = f'input "{d["name"]}"'
    elif d["op"] == "const":
        body = f"const {d['value']!r}"
        if d["opaque"]:
            body += " opaque"
        if d["name"] is not None:
            body += f" ({d['name']})"
    elif d["op"] == "output":
        body = f'output "{d["name"]}" %{d["args"][0]}'
    else:
        body = f"{d['op']} " + ", ".join(f"%{a}" for a in d["args"])
    return f"%{n} = {body}"


def dump_text(g: nx.DiGraph) -> str:
    """The whole graph, one line per node, each ending in `; file:line:col  label`."""
    lines = []
    for n in ir.topological(g):
        text = node_text(g, n)
        span = g.nodes[n]["span"]
        if span is not None:
            where = f"; {span}" + (f"  {span.label}" if span.label else "")
            text = f"{text.ljust(_COMMENT_COLUMN - 1)} {where}"
        lines.append(text)
    return "\n".join(lines) + "\n"


def dump_dot(g: nx.DiGraph, title: str = "apacc_ir") -> str:
    """The graph in Graphviz DOT, nodes in topological order, edges sorted."""
    out = [f"digraph {_quote(title)} {{", "  rankdir=TB;", '  node [fontname="Helvetica"];']
    for n in ir.topological(g):
        d = g.nodes[n]
        attrs = _dot_attrs(d)
        if d["span"] is not None:
            attrs["tooltip"] = str(d["span"]) + (f" {d['span'].label}" if d["span"].label else "")
        out.append(f"  n{n} [" + ", ".join(f"{k}={_quote(v)}" for k, v in attrs.items()) + "];")
    for u, v in sorted(g.edges):
        out.append(f"  n{u} -> n{v};")
    out.append("}")
    return "\n".join(out) + "\n"


def _dot_attrs(d: dict) -> dict[str, str]:
    kind = d["op"]
    if kind in ("input", "output"):
        return {"label": d["name"], "shape": "box",
                "style": "filled", "fillcolor": "lightblue" if kind == "input" else "gold"}
    if kind == "const":
        label = f"{d['value']:.6g}" if d["name"] is None else f"{d['name']}={d['value']:.6g}"
        return {"label": label, "shape": "plaintext"} | ({"style": "dashed", "shape": "box"}
                                                         if d["opaque"] else {})
    return {"label": _DOT_SYMBOL[kind], "shape": "circle"}


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def dump_program(program: BlockProgram, dot: bool = False) -> str:
    """Every block's graph as `dump_text` (or `dump_dot`), each under a comment naming the
    block, how often it runs and the states; a plain program (one block, no state) is
    its graph's dump alone."""
    if not program.states and program.tick is None:
        g = program.setpoint.graph
        return dump_dot(g) if dot else dump_text(g)
    states = ", ".join(s.name if s.init is None else f"{s.name} = {s.init!r}"
                       for s in program.states) or "none"
    mark = "//" if dot else ";"
    out = [f"{mark} states: {states}\n"]
    for b in program.blocks:
        runs = "once per set point" if b.name == SETPOINT else f"{b.repeat} times per set point"
        out.append(f"{mark} block {b.name}: {runs}\n")
        out.append(dump_dot(b.graph) if dot else dump_text(b.graph))
    return "".join(out)


_LINE = re.compile(r"%(\d+) = (\w+)(.*?)\s*(?:;\s*(\S+):(\d+):(\d+)(?:  (.*))?)?")
_CONST = re.compile(r" (\S+)( opaque)?(?: \((.*)\))?")
_NAMED = re.compile(r' "([^"]*)"(?: %(\d+))?')
_ARGS = re.compile(r" %(\d+)(?:, %(\d+))?")


def read_text(text: str, filename: str = "<ir>") -> nx.DiGraph:
    """The graph `dump_text` printed; ApaccError `file:line:col: error: ...` for a line
    that is not a node, an unknown op, a wrong operand count or an undefined operand."""
    g = ir.new_graph()
    for number, line in enumerate(text.splitlines(), 1):
        if not line.strip() or line.lstrip().startswith(";"):
            continue
        try:
            _read_node(g, line)
        except ValueError as e:
            raise ApaccError(f"{filename}:{number}:1: error: {e}") from None
    g.graph["next_id"] = max(g.nodes, default=-1) + 1
    ir.check(g)
    return g


class _Attrs(TypedDict):
    """A node's attributes as the dump writes them (docs/ir.md)."""

    op: str
    args: tuple[int, ...]
    name: str | None
    value: float | None
    span: ir.Span | None
    opaque: bool


def _read_node(g: nx.DiGraph, line: str) -> None:
    m = _LINE.fullmatch(line.rstrip())
    if not m:
        raise ValueError(f"expected `%N = op ...`, got {line.strip()!r}")
    n, op, rest = int(m.group(1)), m.group(2), m.group(3)
    if op not in ir.ARITY:
        raise ValueError(f"unknown op {op!r}")
    if n in g:
        raise ValueError(f"%{n} is defined twice")
    span = None
    if m.group(4):
        at = (int(m.group(5)), int(m.group(6)))
        span = ir.Span(m.group(4), *at, *at, m.group(7) or "")
    d: _Attrs = {"op": op, "args": (), "name": None, "value": None, "span": span,
                 "opaque": False}
    if op == "const":
        c = _CONST.fullmatch(rest)
        if not c:
            raise ValueError(f"expected `const VALUE [opaque] [(name)]`, got {rest.strip()!r}")
        d.update({"value": float(c.group(1)), "opaque": bool(c.group(2)), "name": c.group(3)})
    elif op in ("input", "output"):
        c = _NAMED.fullmatch(rest)
        if not c or (op == "output") != (c.group(2) is not None):
            raise ValueError(f"expected `{op} \"name\"" + (" %N`" if op == "output" else "`"))
        d.update({"name": c.group(1), "args": (int(c.group(2)),) if c.group(2) else ()})
    else:
        c = _ARGS.fullmatch(rest)
        d["args"] = tuple(int(a) for a in c.groups() if a is not None) if c else ()
    if len(d["args"]) != ir.ARITY[op]:
        raise ValueError(f"{op} takes {ir.ARITY[op]} operands")
    for a in d["args"]:
        if a not in g:
            raise ValueError(f"%{a} is used before it is defined")
    g.add_node(n, **d)
    for a in d["args"]:
        g.add_edge(a, n)
