"""The contents of a `.bin` program container (docs/container.md).

`apacc.backend.container` turns an `Image` into bytes and back; the assembler and the
compiler produce one; the simulator consumes one.
"""

from __future__ import annotations

from dataclasses import dataclass, field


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
