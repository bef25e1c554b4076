"""Straight-line add/multiply programs: the exact op sequences the servo loop runs on the APAC.

The on-chip parts of the servo loop that are not the N-E dynamics (the difference-table setup
and the per-tick forward differencing of docs/servo.md, "Interpolation", and the sin/cos of
"sin and cos on the chip") are written once, as an `OpList`: a sequence of `out = a + b` and
`out = a * b`, the only two operations the AU and MU have (the paper, "Special Purpose
Processor Architecture").  An operand is the name of an input or of an earlier result, or a
float constant (a constant register the host loads once, rounded to the nearest float32 as it
sends every number: `apacc.arith.words`).  Names are single-assignment.

One definition serves three uses: `run_float64` evaluates it in float64 (the reference),
`run_apac` evaluates it bit for bit as the chip does, through `apacc.arith.au_add` and
`apacc.arith.mu_mul` on words (what the compiled servo program must reproduce), and
`counts` / `constants` say what it costs.  Both evaluators work elementwise on arrays of any
common shape.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np

from apacc import arith
from apacc.errors import ApaccError

Operand = str | float


@dataclass(frozen=True)
class Op:
    """One AU or MU operation: `out = a + b` (kind "add") or `out = a * b` (kind "mul")."""

    kind: str
    out: str
    a: Operand
    b: Operand

    def render(self) -> str:
        symbol = "+" if self.kind == "add" else "*"
        return f"{self.out} = {_render_operand(self.a)} {symbol} {_render_operand(self.b)}"


@dataclass(frozen=True)
class OpList:
    """A checked straight-line program: inputs, ops in issue order, outputs (all by name).

    `apac_only` marks a program whose meaning rests on the APAC's truncating adds (the
    magic-number rounding of apacc/servo/sincos.py); it has no float64 evaluation."""

    inputs: tuple[str, ...]
    ops: tuple[Op, ...]
    outputs: tuple[str, ...]
    apac_only: bool = False

    def __post_init__(self) -> None:
        defined = set(self.inputs)
        if len(defined) != len(self.inputs):
            raise ApaccError(f"oplist: repeated input name in {self.inputs}")
        for op in self.ops:
            if op.kind not in ("add", "mul"):
                raise ApaccError(f"oplist: unknown op kind {op.kind!r} in `{op.render()}`")
            for operand in (op.a, op.b):
                if isinstance(operand, str) and operand not in defined:
                    raise ApaccError(f"oplist: `{op.render()}` reads {operand!r} before it is set")
            if op.out in defined:
                raise ApaccError(f"oplist: `{op.render()}` assigns {op.out!r} a second time")
            defined.add(op.out)
        missing = [name for name in self.outputs if name not in defined]
        if missing:
            raise ApaccError(f"oplist: outputs never set: {', '.join(missing)}")

    def counts(self) -> dict[str, int]:
        """{"add": AU ops, "mul": MU ops}."""
        adds = sum(op.kind == "add" for op in self.ops)
        return {"add": adds, "mul": len(self.ops) - adds}

    def constants(self) -> tuple[float, ...]:
        """The distinct constant operands, in order of first use (one register each)."""
        seen: dict[float, None] = {}
        for op in self.ops:
            for operand in (op.a, op.b):
                if not isinstance(operand, str):
                    seen.setdefault(float(operand), None)
        return tuple(seen)

    def listing(self) -> str:
        """One line per op, in issue order."""
        return "\n".join(op.render() for op in self.ops)

    def run_float64(self, inputs: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
        """Output name -> float64 values, every op in float64."""
        if self.apac_only:
            raise ApaccError("oplist: this program relies on APAC truncation; run it with run_apac")
        env = {name: np.asarray(inputs[name], dtype=np.float64) for name in self._needed(inputs)}
        return self._run(env, np.float64, np.add, np.multiply)

    def run_apac(
        self, inputs: Mapping[str, np.ndarray], ieee: bool = False
    ) -> dict[str, np.ndarray]:
        """Output name -> uint32 result words in APAC arithmetic; `inputs` are uint32 words.

        `ieee=True` uses float32 round-to-nearest instead of the APAC's truncation
        (`apacc.arith`'s `ieee` mode)."""
        env = {name: np.asarray(inputs[name], dtype=np.uint32) for name in self._needed(inputs)}

        def const(value: float) -> np.ndarray:
            return arith.words(value)[0]

        def add(a, b):
            return _keep_shape(arith.au_add(a, b, ieee), a, b)

        def mul(a, b):
            return _keep_shape(arith.mu_mul(a, b, ieee), a, b)

        return self._run(env, const, add, mul)

    def _needed(self, inputs: Mapping[str, np.ndarray]) -> tuple[str, ...]:
        missing = [name for name in self.inputs if name not in inputs]
        if missing:
            raise ApaccError(f"oplist: missing inputs: {', '.join(missing)}")
        return self.inputs

    def _run(self, env: dict, const: Callable, add: Callable, mul: Callable) -> dict:
        for op in self.ops:
            a, b = (env[x] if isinstance(x, str) else const(x) for x in (op.a, op.b))
            env[op.out] = add(a, b) if op.kind == "add" else mul(a, b)
        return {name: env[name] for name in self.outputs}


@dataclass
class OpListBuilder:
    """Builds an `OpList` op by op; unnamed results get the names t1, t2, ..."""

    inputs: tuple[str, ...]
    ops: list[Op] = field(default_factory=list)

    def add(self, a: Operand, b: Operand, out: str | None = None) -> str:
        return self._emit("add", a, b, out)

    def mul(self, a: Operand, b: Operand, out: str | None = None) -> str:
        return self._emit("mul", a, b, out)

    def build(self, outputs: tuple[str, ...], apac_only: bool = False) -> OpList:
        return OpList(tuple(self.inputs), tuple(self.ops), tuple(outputs), apac_only)

    def _emit(self, kind: str, a: Operand, b: Operand, out: str | None) -> str:
        name = out if out is not None else f"t{len(self.ops) + 1}"
        self.ops.append(Op(kind, name, a, b))
        return name


def _render_operand(operand: Operand) -> str:
    return operand if isinstance(operand, str) else repr(float(operand))


def _keep_shape(result: np.ndarray, a, b) -> np.ndarray:
    """arith returns at least 1-D arrays; give back the broadcast shape of the operands."""
    return result.reshape(np.broadcast_shapes(np.shape(a), np.shape(b)))
