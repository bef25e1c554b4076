"""The host's view of a block program: which words go into IB and come out of OB, in
order, for a stream of set points and ticks (docs/container.md, "Block programs").

A block program's image (apacc/backend/emit.py) names, in its I/O map, the words of
one whole set point -- the set-point block's, then each tick's as `NAME@n` -- and, in its
metadata `blocks`, each block's own names in order and the repeat count.  `BlockMap` reads
that back from any image (a single-block image is one set-point block), so

    rows = bmap.input_rows(setpoint_inputs, tick_inputs)     # (K, len(image.inputs))
    run = apacc.sim.simulate(image, inputs=rows)
    setpoint_out, tick_out = bmap.split_outputs(run.outputs)

and `bmap.ib_words(...)` is the same stream flat.  In a closed loop
(`apacc.sim.session.Session`) the host feeds `bmap.setpoint_words(...)` once per set point
and `bmap.tick_words(...)` every tick, and `bmap.name_outputs(words)` names what one tick
wrote.  Inputs are mappings from a block's input name to values: (K,) for the set-point
block, (K, N) for the tick block; single values for one run.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from apacc import arith
from apacc.backend.image import Image
from apacc.errors import ApaccError
from apacc.machine import APAC


@dataclass(frozen=True)
class BlockMap:
    """The I/O map of a block program, block by block."""

    setpoint_inputs: tuple[str, ...]
    setpoint_outputs: tuple[str, ...]
    tick_inputs: tuple[str, ...] = ()
    tick_outputs: tuple[str, ...] = ()
    ticks: int = 0

    @classmethod
    def from_image(cls, image: Image) -> BlockMap:
        """The map of an image: from its metadata `blocks`, or, without them, one
        set-point block reading and writing the I/O map as it is."""
        blocks = image.metadata.get("blocks")
        if not blocks:
            return cls(tuple(image.inputs), tuple(image.outputs))
        try:
            setpoint = blocks[0]
            tick: dict[str, Any] = (blocks[1] if len(blocks) > 1  # JSON from the container
                                    else {"inputs": [], "outputs": [], "repeat": 0})
            bmap = cls(tuple(setpoint["inputs"]), tuple(setpoint["outputs"]),
                       tuple(tick["inputs"]), tuple(tick["outputs"]), int(tick["repeat"]))
        except (KeyError, TypeError, IndexError, ValueError):
            raise ApaccError("the image's metadata 'blocks' is malformed") from None
        if not 0 <= bmap.ticks <= APAC.lc_max + 1:  # the LC counts the ticks
            raise ApaccError(f"the image's metadata 'blocks' repeats the tick block "
                             f"{bmap.ticks} times; the loop counter allows 0..{APAC.lc_max + 1}")
        if bmap.io_inputs() != tuple(image.inputs) or bmap.io_outputs() != tuple(image.outputs):
            raise ApaccError("the image's metadata 'blocks' does not match its I/O map")
        return bmap

    def io_inputs(self) -> tuple[str, ...]:
        """The I/O map's input names for this map: one whole set point."""
        return self.setpoint_inputs + tuple(
            f"{name}@{n}" for n in range(1, self.ticks + 1) for name in self.tick_inputs)

    def io_outputs(self) -> tuple[str, ...]:
        return self.setpoint_outputs + tuple(
            f"{name}@{n}" for n in range(1, self.ticks + 1) for name in self.tick_outputs)

    def input_rows(self, setpoint_inputs: Mapping[str, np.ndarray],
                   tick_inputs: Mapping[str, np.ndarray] | None = None) -> np.ndarray:
        """(K, len(io_inputs)) float64 values, one row per set point, in I/O-map order:
        what `apacc.sim.simulate(image, inputs=...)` takes."""
        tick_inputs = tick_inputs or {}
        columns = [_values(setpoint_inputs, name, 1) for name in self.setpoint_inputs]
        ticks = [_values(tick_inputs, name, 2) for name in self.tick_inputs]
        for name, a in zip(self.tick_inputs, ticks, strict=True):
            if a.shape[1] != self.ticks:
                raise ApaccError(f"tick input {name!r} must have {self.ticks} ticks per set "
                                 f"point, not {a.shape[1]}")
        for n in range(self.ticks):
            columns += [a[:, n] for a in ticks]
        counts = {len(c) for c in columns}
        if len(counts) > 1:
            raise ApaccError(f"inputs cover different numbers of set points: {sorted(counts)}")
        if not columns:
            raise ApaccError("the program reads no inputs")
        return np.stack(columns, axis=1)

    def ib_words(self, setpoint_inputs: Mapping[str, np.ndarray],
                 tick_inputs: Mapping[str, np.ndarray] | None = None) -> list[int]:
        """The host's set-point words after the init stream, flat, rounded to float32."""
        rows = self.input_rows(setpoint_inputs, tick_inputs)
        return [int(w) for w in arith.words(rows.ravel())] if rows.size else []

    def setpoint_words(self, values: Mapping[str, float]) -> list[int]:
        """The IB words of one run of the set-point block, from its input values."""
        return _words(self.setpoint_inputs, values, "set-point")

    def tick_words(self, values: Mapping[str, float]) -> list[int]:
        """The IB words of one tick, from the tick block's input values."""
        return _words(self.tick_inputs, values, "tick")

    def name_outputs(self, words, block: str = "tick") -> dict[str, int]:
        """The OB words of one run of a block ("setpoint" or "tick"), by output name."""
        names = self.tick_outputs if block == "tick" else self.setpoint_outputs
        if len(words) != len(names):
            raise ApaccError(f"the {block} block writes {len(names)} words, not {len(words)}")
        return dict(zip(names, (int(w) for w in words), strict=True))

    def split_outputs(self, outputs: np.ndarray) -> tuple[dict[str, np.ndarray],
                                                         dict[str, np.ndarray]]:
        """(K, len(io_outputs)) OB words or values of complete set points ->
        (set-point output -> (K,), tick output -> (K, N))."""
        outputs = np.asarray(outputs)
        width = len(self.setpoint_outputs) + self.ticks * len(self.tick_outputs)
        if outputs.ndim != 2 or outputs.shape[1] != width:
            raise ApaccError(f"outputs must have shape (set points, {width}), not "
                             f"{outputs.shape}")
        setpoint = {name: outputs[:, j] for j, name in enumerate(self.setpoint_outputs)}
        start = len(self.setpoint_outputs)
        per_tick = outputs[:, start:].reshape(len(outputs), self.ticks, len(self.tick_outputs))
        tick = {name: per_tick[:, :, j] for j, name in enumerate(self.tick_outputs)}
        return setpoint, tick


def _words(names: tuple[str, ...], values: Mapping[str, float], block: str) -> list[int]:
    missing = [n for n in names if n not in values]
    if missing:
        raise ApaccError(f"missing {block} input {missing[0]!r}")
    return [int(arith.words(values[n])[0]) for n in names]


def _values(inputs: Mapping[str, np.ndarray], name: str, ndim: int) -> np.ndarray:
    if name not in inputs:
        raise ApaccError(f"missing input {name!r}")
    a = np.asarray(inputs[name], dtype=np.float64)
    if a.ndim != ndim:
        what = "(set points,)" if ndim == 1 else "(set points, ticks)"
        raise ApaccError(f"input {name!r} must have shape {what}, not {a.shape}")
    return a
