"""The contents of a `.bin` program container (docs/container.md).

`apacc.backend.container` turns an `Image` into bytes and back; the assembler and the
compiler produce one; the simulator consumes one.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from apacc.errors import ApaccError


@dataclass(frozen=True)
class Image:
    """A loadable APAC program.

    pm       -- program memory words (50-bit ints), address 0 first
    init     -- raw 32-bit words the host feeds into IB before any set-point input
                (for compiled programs: the constants, in prologue order)
    inputs   -- I/O map: names of the words the program reads from IB per set point, in
                read order; empty for hand-written programs
    outputs  -- names of the words it writes to OB per set point, in write order
    metadata -- JSON-able dict: producer and version, source hash, stats
    """

    pm: tuple[int, ...]
    init: tuple[int, ...] = ()
    inputs: tuple[str, ...] = ()
    outputs: tuple[str, ...] = ()
    metadata: dict = field(default_factory=dict)


def streamed_constants(image: Image) -> tuple[tuple[int, int], ...]:
    """(position among a set point's IB words, raw word) of each constant the host sends
    with every set point, in position order (docs/container.md, "streamed"): constants a
    crowded program reads from IB instead of keeping a register for them."""
    entries = image.metadata.get("streamed", [])
    total = len(image.inputs) + (len(entries) if isinstance(entries, list) else 0)
    try:
        out = sorted((int(e["position"]), int(e["word"])) for e in entries)
    except (KeyError, TypeError, ValueError):
        raise ApaccError("the image's metadata 'streamed' is malformed") from None
    positions = [p for p, _ in out]
    if (len(set(positions)) != len(out) or any(not 0 <= p < total for p in positions)
            or any(not 0 <= w < 1 << 32 for _, w in out)):
        raise ApaccError("the image's metadata 'streamed' is malformed")
    return tuple(out)


def with_streamed(image: Image, words):
    """Rows of set-point words in I/O-map order, (K, len(image.inputs)), with the streamed
    constants put in their places: (K, len(image.inputs) + streamed) uint32, what the host
    sends.  The identity (as uint32) for a program that streams none."""
    import numpy as np

    streamed = streamed_constants(image)
    if not streamed:
        return np.asarray(words, dtype=np.uint32)
    words = np.asarray(words, dtype=np.uint32).reshape(-1, len(image.inputs))
    out = np.zeros((len(words), len(image.inputs) + len(streamed)), dtype=np.uint32)
    fixed = [p for p, _ in streamed]
    out[:, fixed] = [w for _, w in streamed]
    out[:, sorted(set(range(out.shape[1])) - set(fixed))] = words
    return out
