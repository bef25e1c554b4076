"""Block programs: the runtime structure of a program with state and loops, one ordinary IR
graph per straight-line block (docs/blocks.md).

A `BlockProgram` runs as

    prologue:   load every constant and every state's initial value, once
    setpoint:   the set-point block, once per set point
    tick:       the tick block, `repeat` times per set point (optional)
    ...         back to the set-point block

Inside a block graph (apacc/ir/graph.py, unchanged) a state is two reserved names:

    input  "state:x"  -- the value of state x when the block starts
    output "state:x"  -- its value from the end of the block on

so every update of a block lands at its end and every read sees the value at block entry
(a parallel assignment), and every pass runs unchanged on every block: a state read is an
unknown value, an update a result that must be kept.  The other inputs are the words read
from IB in that block, the other outputs those written to OB; cuts for on-chip sin/cos
(apacc/ir/onchip.py) are the third kind of reserved name.  A program without runtime
blocks is a block program with one set-point block and no state.

`evaluate_blocks` runs the block graphs in sequence over a stream of set points and ticks,
threading the state, in APAC arithmetic (bit for bit what the chip computes: cuts spliced,
`apacc.ir.evaluate.evaluate_apac` per block) or in float64 (`evaluate_float64` per block,
each cut by the same sin/cos method in float64, `apacc.servo.sincos.sincos_float64`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace

import networkx as nx
import numpy as np

from apacc import arith
from apacc.errors import ApaccError
from apacc.ir import graph as ir
from apacc.ir import onchip
from apacc.ir.evaluate import evaluate_apac, evaluate_float64
from apacc.ir.passes import DEFAULT_PIPELINE, run_pipeline
from apacc.machine import APAC, Machine
from apacc.servo.sincos import sincos_apac, sincos_float64

STATE_PREFIX = "state:"
HOLD_PREFIX = "hold:"
SETPOINT, TICK = "setpoint", "tick"
ARITHMETICS = ("apac", "float64")


def state_name(state: str) -> str:
    """The input/output node name of a state inside a block graph."""
    return STATE_PREFIX + state


def is_state(name: str | None) -> bool:
    return name is not None and name.startswith(STATE_PREFIX)


def state_of(name: str) -> str:
    """The state a reserved node name refers to: "state:p[1]" -> "p[1]"."""
    return name[len(STATE_PREFIX):]


def is_transfer(name: str | None) -> bool:
    """Does an input/output node name an IB/OB word (not a state, not a cut)?"""
    return not is_state(name) and not onchip.is_cut(name)


@dataclass(frozen=True)
class StateVar:
    """One state register.  `init` is the value the prologue loads (rounded to float32 by
    the host); None for a hold, a set-point value the tick block reads, written by the
    set-point block before any read (docs/blocks.md, "Holds")."""

    name: str
    init: float | None


@dataclass(frozen=True)
class Block:
    """One straight-line block: its IR graph and how often it runs per set point."""

    name: str
    graph: nx.DiGraph
    repeat: int = 1

    def inputs(self) -> list[str]:
        """IB words the block reads, in input-node order."""
        return _names(self.graph, "input")

    def outputs(self) -> list[str]:
        """OB words the block writes, in output-node order."""
        return _names(self.graph, "output")

    def state_reads(self) -> dict[str, int]:
        """State -> its input node in this block."""
        return _states(self.graph, "input")

    def state_updates(self) -> dict[str, int]:
        """State -> the output node holding its new value."""
        return _states(self.graph, "output")


def _names(g: nx.DiGraph, kind: str) -> list[str]:
    return [g.nodes[n]["name"] for n in ir.nodes_of(g, kind) if is_transfer(g.nodes[n]["name"])]


def _states(g: nx.DiGraph, kind: str) -> dict[str, int]:
    return {state_of(g.nodes[n]["name"]): n for n in ir.nodes_of(g, kind)
            if is_state(g.nodes[n]["name"])}


@dataclass(frozen=True)
class BlockProgram:
    """States in register order, then the set-point block and the optional tick block."""

    states: tuple[StateVar, ...]
    blocks: tuple[Block, ...]

    def __post_init__(self):
        names = [b.name for b in self.blocks]
        if names not in ([SETPOINT], [SETPOINT, TICK]):
            raise ValueError(f"blocks must be (setpoint[, tick]), not {names}")
        known = {s.name for s in self.states}
        for b in self.blocks:
            ir.check(b.graph)
            stray = (set(b.state_reads()) | set(b.state_updates())) - known
            if stray:
                raise ValueError(f"block {b.name}: undeclared states {sorted(stray)}")

    @property
    def setpoint(self) -> Block:
        return self.blocks[0]

    @property
    def tick(self) -> Block | None:
        return self.blocks[1] if len(self.blocks) > 1 else None

    @property
    def ticks(self) -> int:
        """Tick blocks per set point (0 without a tick block)."""
        return self.tick.repeat if self.tick else 0

    def map_graphs(self, f: Callable[[Block], nx.DiGraph]) -> BlockProgram:
        """The same program with each block's graph replaced by f(block)."""
        return replace(self, blocks=tuple(replace(b, graph=f(b)) for b in self.blocks))

    def spliced(self) -> BlockProgram:
        """Every on-chip cut replaced by its op sequence (apacc.ir.onchip.splice)."""
        return self.map_graphs(lambda b: onchip.splice(b.graph))


def optimise(program: BlockProgram, machine: Machine = APAC,
             pipeline=DEFAULT_PIPELINE) -> tuple[BlockProgram, dict[str, list]]:
    """Run the pass pipeline (`apacc.ir.passes.run_pipeline`) on every block graph (cuts
    still in place); return the optimised program and, per block name, the pipeline's
    op-count rows."""
    stats = {}

    def run(b: Block) -> nx.DiGraph:
        g, rows = run_pipeline(b.graph, machine, pipeline)
        stats[b.name] = rows
        return g

    return program.map_graphs(run), stats


@dataclass
class BlockRun:
    """What a block program produced over K set points of N ticks each.

    setpoint -- set-point block output name -> (K,) array
    tick     -- tick block output name -> (K, N) array
    states   -- state name -> its value after the last set point
    In APAC arithmetic every array holds uint32 result words, in float64 the values."""

    setpoint: dict[str, np.ndarray]
    tick: dict[str, np.ndarray]
    states: dict[str, np.ndarray]


def evaluate_blocks(program: BlockProgram, setpoint_inputs: Mapping[str, np.ndarray],
                    tick_inputs: Mapping[str, np.ndarray] | None = None,
                    arithmetic: str = "apac", setpoints: int | None = None,
                    trace: list | None = None) -> BlockRun:
    """Run `program` (cuts in place or spliced) over a stream of set points.

    setpoint_inputs -- set-point block input name -> (K,) values, one per set point
    tick_inputs     -- tick block input name -> (K, N) values (N = program.ticks)
    arithmetic      -- "apac" (the chip, bit for bit) or "float64" (the reference)
    setpoints       -- K; by default taken from the arrays (needed when there are none)
    trace           -- a list: gets (block name, k, tick n or None, states at block entry)
                       before every block run
    Inputs are values; each is sent rounded to float32 as the host does.  Every input may
    carry trailing axes of the same shape (e.g. (K, B) and (K, N, B) for B independent
    streams); the results carry them too.  A missing or misshapen input is an
    ApaccError."""
    if arithmetic not in ARITHMETICS:
        raise ApaccError(f"unknown arithmetic {arithmetic!r} (known: {', '.join(ARITHMETICS)})")
    step = _stepper(arithmetic)
    setpoints = _setpoint_count(program, setpoint_inputs, tick_inputs or {}, setpoints)
    batch = _batch_shape(program, setpoint_inputs, tick_inputs or {})
    state = {s.name: _initial(s, arithmetic) for s in program.states}
    ready = {b.name: onchip.prepare(b.graph) for b in program.blocks}
    outs: dict[str, dict[str, list]] = {b.name: {n: [] for n in b.outputs()}
                                        for b in program.blocks}
    for k in range(setpoints):
        given = {name: _column(setpoint_inputs, name, program.setpoint.name)[k]
                 for name in program.setpoint.inputs()}
        if trace is not None:
            trace.append((SETPOINT, k, None, dict(state)))
        _run_block(program.setpoint, ready[SETPOINT], given, state, step, outs[SETPOINT],
                   batch)
        tick = program.tick
        rows: dict[str, list] = {n: [] for n in (tick.outputs() if tick else ())}
        for n in range(program.ticks):
            assert tick is not None  # ticks > 0: the program has a tick block
            given = {name: _column(tick_inputs or {}, name, TICK)[k, n]
                     for name in tick.inputs()}
            if trace is not None:
                trace.append((TICK, k, n, dict(state)))
            _run_block(tick, ready[TICK], given, state, step, rows, batch)
        for name, values in rows.items():
            outs[TICK][name].append(values)
    tick_shape = (setpoints, program.ticks)
    return BlockRun(
        setpoint={n: _result(v, arithmetic, (setpoints,)) for n, v in outs[SETPOINT].items()},
        tick={n: _result(v, arithmetic, tick_shape) for n, v in outs.get(TICK, {}).items()},
        states={n: _result(v, arithmetic, ()) for n, v in state.items()},
    )


def _stepper(arithmetic: str):
    """(cut graph, inputs as float64 values) -> outputs, in the chosen arithmetic."""
    if arithmetic == "float64":
        return lambda g, given: onchip.evaluate_cut(g, given, evaluate_float64,
                                                    sincos_float64)

    def apac(g: onchip.CutGraph, given) -> dict[str, np.ndarray]:
        out = onchip.evaluate_cut(g, given, evaluate_apac, _sincos_words)
        return {name: arith.values(words) for name, words in out.items()}

    return apac


def _sincos_words(argument_words: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The chip's sin/cos of result words, as values (the evaluator's inputs are values)."""
    c, s = sincos_apac(argument_words)
    return arith.values(c), arith.values(s)


def _run_block(block: Block, ready: onchip.CutGraph, given: dict, state: dict, step,
               outs: dict[str, list], batch: tuple[int, ...]) -> None:
    reads = block.state_reads()
    inputs = {**given, **{state_name(s): state[s] for s in reads}}
    result = step(ready, inputs)
    for name, values in result.items():
        if is_state(name):
            continue
        outs[name].append(_squeeze(values, batch))
    for s in block.state_updates():
        state[s] = _squeeze(result[state_name(s)], batch)


def _squeeze(values, batch: tuple[int, ...]):
    """An evaluator's result for one run: a scalar without a batch, else a `batch` array."""
    a = np.asarray(values, dtype=np.float64)
    if not batch:
        return float(a.reshape(-1)[0])
    return np.broadcast_to(a if a.shape == batch else a.reshape(-1)[0], batch).copy()


def _initial(s: StateVar, arithmetic: str) -> float:
    """A state's value before the first set point, as the prologue loads it."""
    init = 0.0 if s.init is None else s.init
    if arithmetic == "float64":
        return init
    return float(arith.values(arith.words(init))[0])


def _result(values, arithmetic: str, shape: tuple[int, ...]) -> np.ndarray:
    """Values (exact float32 numbers in APAC arithmetic) as an array of `shape` (and the
    inputs' trailing axes): result words, or float64 values in float64."""
    a = np.array(values, dtype=np.float64)
    if not a.size:
        a = a.reshape(shape)
    if arithmetic == "float64":
        return a
    return arith.words(a.ravel()).reshape(a.shape) if a.size else np.zeros(a.shape, np.uint32)


def _setpoint_count(program: BlockProgram, setpoint_inputs, tick_inputs,
                    setpoints: int | None) -> int:
    """K, checked against every input's shape."""
    counts = set() if setpoints is None else {setpoints}
    for name in program.setpoint.inputs():
        counts.add(len(_column(setpoint_inputs, name, SETPOINT)))
    if program.tick:
        for name in program.tick.inputs():
            a = _column(tick_inputs, name, TICK)
            if a.ndim < 2 or a.shape[1] != program.ticks:
                raise ApaccError(f"tick input {name!r} must have shape (set points, "
                                 f"{program.ticks}), not {a.shape}")
            counts.add(a.shape[0])
    if len(counts) > 1:
        raise ApaccError(f"inputs cover different numbers of set points: {sorted(counts)}")
    if not counts:
        raise ApaccError("the program reads no inputs: give the number of set points")
    return counts.pop()


def _batch_shape(program: BlockProgram, setpoint_inputs, tick_inputs) -> tuple[int, ...]:
    """The trailing axes the inputs share beyond (K,) and (K, N): () for single streams."""
    shapes = {_column(setpoint_inputs, n, SETPOINT).shape[1:] for n in program.setpoint.inputs()}
    if program.tick:
        shapes |= {_column(tick_inputs, n, TICK).shape[2:] for n in program.tick.inputs()}
    if len(shapes) > 1:
        raise ApaccError(f"inputs have different batch shapes: {sorted(shapes)}")
    return shapes.pop() if shapes else ()


def _column(inputs: Mapping[str, np.ndarray], name: str, block: str) -> np.ndarray:
    if name not in inputs:
        raise ApaccError(f"missing {block} input {name!r}")
    return np.asarray(inputs[name], dtype=np.float64)
