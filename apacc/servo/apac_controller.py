"""The simulated APAC as a servo controller: a compiled servo program run tick by tick in a
simulation session (docs/servo.md, "The servo program in the loop").

`ApacController(image)` is a controller in the sense of apacc/servo/closed_loop.py.  At
every tick it sends the simulated chip what the real one would receive, and returns what it
writes:

- at the first tick of a segment (a new set point), the host's words for the segment
  (`SetpointState.host_words`: the cubic's a, b, c, d per joint, docs/servo.md, "What the
  host sends"), in the order the program reads them;
- at every tick, the encoders: the measured q_i and qd_i rounded to float32 words (the
  encoders reach the APAC directly, not through the host), in the program's read order;
- then the session runs until the program waits for the next tick's words; the OB words
  written meanwhile are the torques, returned as float64.

The program's read and write orders are a `ServoLayout`, built from the per-block names of
a compiled block program's I/O map (`ServoLayout.from_image`, docs/blocks.md, "Emission
and the host") or given directly for a hand-written program.  The machine
time of each tick, from one wait for input to the next, is measured by the simulator
(`apacc.sim.session.Session.cycles`): `tick_cycles`, and `cycles_per_tick`, the worst tick
(a set point's first tick also runs the once-per-set-point setup), which
`run_closed_loop` copies into its result.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from apacc import arith
from apacc.backend.blockmap import BlockMap
from apacc.backend.image import Image
from apacc.errors import ApaccError
from apacc.machine import APAC, Machine
from apacc.servo.controllers import SetpointState
from apacc.servo.trajectory import WORDS_PER_JOINT
from apacc.sim.session import Session

COEFFICIENT_SCHEMES = (("a0", "a1", "a2", "a3"), ("a", "b", "c", "d"))
POSITION, RATE, TORQUE = "q", "qd", "tau"
ELEMENT = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)\[([1-9][0-9]*)\]\Z")  # NAME[i], i from 1


@dataclass(frozen=True)
class ServoLayout:
    """What each IB word of a servo program is and what each OB word it writes is.

    setpoint -- per set point, in read order: the index of each word in the host's words
                of the segment (joint-major a, b, c, d: index 4 (i - 1) + k)
    tick     -- per tick, in read order: (quantity, joint) with quantity "q" or "qd" and
                the joint 0-based
    outputs  -- per tick, in write order: the joint (0-based) of each torque word
    ticks    -- ticks per set point the program runs (its `repeat N`); None: not known
    """

    setpoint: tuple[int, ...]
    tick: tuple[tuple[str, int], ...]
    outputs: tuple[int, ...]
    ticks: int | None = None

    def __post_init__(self) -> None:
        joints = len(self.outputs)
        if sorted(self.outputs) != list(range(joints)):
            raise ApaccError(f"servo layout: the torque words {self.outputs} are not one per "
                             f"joint")
        if sorted(self.setpoint) != list(range(WORDS_PER_JOINT * joints)):
            raise ApaccError(f"servo layout: the set-point words must be the host's "
                             f"{WORDS_PER_JOINT * joints} words, each once")
        expected = sorted((kind, j) for kind in (POSITION, RATE) for j in range(joints))
        if sorted(self.tick) != expected:
            raise ApaccError("servo layout: the tick words must be q and qd of every joint, "
                             "each once")

    @property
    def joints(self) -> int:
        return len(self.outputs)

    @classmethod
    def standard(cls, joints: int = 6) -> ServoLayout:
        """The host's order: set-point words as sent, q[1..n] then qd[1..n], tau[1..n]."""
        return cls(
            setpoint=tuple(range(WORDS_PER_JOINT * joints)),
            tick=tuple((kind, j) for kind in (POSITION, RATE) for j in range(joints)),
            outputs=tuple(range(joints)),
        )

    @classmethod
    def from_names(cls, setpoint: Sequence[str], tick: Sequence[str], outputs: Sequence[str],
                   ticks: int | None = None) -> ServoLayout:
        """The layout of a program whose I/O names are `setpoint` (the coefficients of
        joint i's cubic a + b n + c n^2 + d n^3: `a0[i]` .. `a3[i]`, or `a[i]` .. `d[i]`),
        `tick` (`q[i]`, `qd[i]`) and `outputs` (`tau[i]`), each in the program's read or
        write order."""
        bases = {m.group(1) for name in setpoint if (m := ELEMENT.match(name))}
        scheme = next((names for names in COEFFICIENT_SCHEMES if bases <= set(names)),
                      COEFFICIENT_SCHEMES[0])
        where = {name: k for k, name in enumerate(scheme)}
        return cls(
            setpoint=tuple(WORDS_PER_JOINT * (j - 1) + where[base]
                           for base, j in _elements(setpoint, set(where), "set-point input")),
            tick=tuple((base, j - 1) for base, j in _elements(tick, {POSITION, RATE},
                                                              "tick input")),
            outputs=tuple(j - 1 for _, j in _elements(outputs, {TORQUE}, "output")),
            ticks=ticks,
        )

    @classmethod
    def from_image(cls, image: Image) -> ServoLayout:
        """The layout of a compiled block program, from the per-block names of its I/O map
        (`apacc.backend.blockmap.BlockMap`): the set-point block reads the coefficients and
        writes nothing; the tick block reads the encoders and writes the torques."""
        bmap = BlockMap.from_image(image)
        if not bmap.ticks:
            raise ApaccError("servo program: it has no tick block ('repeat N:' inside "
                             "'every setpoint:')")
        if bmap.setpoint_outputs:
            raise ApaccError(f"servo program: its set-point block writes "
                             f"{', '.join(bmap.setpoint_outputs)}; only ticks write torques")
        return cls.from_names(bmap.setpoint_inputs, bmap.tick_inputs, bmap.tick_outputs,
                              bmap.ticks)


def _elements(names: Sequence[str], bases: set[str], what: str) -> list[tuple[str, int]]:
    out = []
    for name in names:
        m = ELEMENT.match(name)
        if m is None or m.group(1) not in bases:
            raise ApaccError(f"servo layout: {what} {name!r} is not one of "
                             f"{', '.join(sorted(f'{b}[i]' for b in bases))}")
        out.append((m.group(1), int(m.group(2))))
    return out


class ChipController:
    """What both controllers on the simulated chip share: a simulation session on `image`
    that has read its init stream and waits for the first set point, one tick's exchange of
    words, and the ticks' machine time (`timing`).  `what` names the program in errors;
    `every_tick_a_setpoint`: the program takes a set point every tick (a torque program),
    so its worst set-point tick and worst other tick are both its worst tick."""

    every_tick_a_setpoint = False

    def __init__(self, image: Image, machine: Machine, refresh: bool, label: str, what: str):
        self.what = what
        self.machine = machine
        self.label = label
        self.session = Session(image, machine, refresh)
        if self.session.run_until_input() or not self.session.waiting:
            raise ApaccError(f"{what}: it must read its constants and then wait for the "
                             "first set point, writing nothing")
        self.tick_cycles: list[int] = []
        self.segment_starts: list[bool] = []

    def _exchange(self, tick: int, words: list[int], outputs: Sequence[int],
                  new_segment: bool) -> np.ndarray:
        """Feed one tick's `words` and run to the next wait for input: the torques written,
        float64, by joint (`outputs`: the joint of each word in write order)."""
        start = self.session.cycles
        self.session.feed(words)
        written = self.session.run_until_input()
        if not self.session.waiting:
            raise ApaccError(f"{self.what} halted at tick {tick}")
        if len(written) != len(outputs):
            raise ApaccError(f"{self.what} wrote {len(written)} words at tick {tick}; a "
                             f"tick writes {len(outputs)} torques")
        self.tick_cycles.append(self.session.cycles - start)
        self.segment_starts.append(new_segment)
        tau = np.empty(len(outputs))
        tau[list(outputs)] = arith.values(np.asarray(written, dtype=np.uint32))
        return tau

    @property
    def cycles_per_tick(self) -> int | None:
        """M-cycles of the longest tick so far (refresh included; None before a tick)."""
        return max(self.tick_cycles) if self.tick_cycles else None

    def timing(self) -> dict:
        """The ticks' machine time: worst tick, worst first tick of a set point, worst
        other tick, mean (M-cycles), the worst in microseconds at the machine's cycle."""
        cycles = np.asarray(self.tick_cycles, dtype=np.int64)
        first = np.asarray(self.segment_starts, dtype=bool)

        def worst(mask) -> int | None:
            return int(cycles[mask].max()) if mask.any() else None

        longest = worst(np.ones_like(first))
        split = not self.every_tick_a_setpoint
        return {
            "cycles_per_tick": longest,
            "cycles_per_setpoint_tick": worst(first) if split else longest,
            "cycles_per_plain_tick": worst(~first) if split else longest,
            "mean_cycles_per_tick": float(cycles.mean()) if cycles.size else None,
            "us_per_tick": None if longest is None else longest * self.machine.cycle_us,
        }


class ApacController(ChipController):
    """A compiled servo program on the simulated APAC, as a closed-loop controller.

    image   -- the servo program (`Image`): its init stream is fed at once; it must then
               wait for a set point's words
    layout  -- its read and write orders (default: `ServoLayout.from_image` for a compiled
               block program, else `ServoLayout.standard()`)
    refresh -- PM refresh on (the machine as built) or off (the paper's figures)
    label   -- the name in reports (the paper's controller: "computed_torque")"""

    def __init__(self, image: Image, layout: ServoLayout | None = None,
                 machine: Machine = APAC, refresh: bool = True,
                 label: str = "computed_torque"):
        if layout is None:
            layout = (ServoLayout.from_image(image) if image.metadata.get("blocks")
                      else ServoLayout.standard())
        self.layout = layout
        self._setpoint_order = np.array(layout.setpoint, dtype=np.intp)
        self._tick_order = np.array([j if kind == POSITION else layout.joints + j
                                     for kind, j in layout.tick], dtype=np.intp)
        super().__init__(image, machine, refresh, label, "servo program")
        self._in_segment = 0  # ticks run in the current segment

    def __call__(self, tick: int, q, qd, setpoint: SetpointState) -> np.ndarray:
        layout = self.layout
        self._check_segment(setpoint)
        words: list[int] = []
        if setpoint.new_segment:
            sent = np.asarray(setpoint.host_words, dtype=np.uint32)
            words = sent[self._setpoint_order].tolist()
        measured = arith.words(np.concatenate((np.asarray(q, dtype=np.float64),
                                               np.asarray(qd, dtype=np.float64))))
        if measured.size != 2 * layout.joints:
            raise ApaccError(f"servo program: tick {tick} measured {measured.size} values; "
                             f"the program reads q and qd of {layout.joints} joints")
        words += measured[self._tick_order].tolist()  # q then qd, in the program's order
        return self._exchange(tick, words, layout.outputs, setpoint.new_segment)

    def _check_segment(self, setpoint: SetpointState) -> None:
        """A program with a known tick count must get segments of exactly that many."""
        ticks = self.layout.ticks
        if ticks is not None:
            early = setpoint.new_segment and self._in_segment not in (0, ticks)
            if early or setpoint.tick_in_segment >= ticks:
                raise ApaccError(f"servo program runs {ticks} ticks per set point; the "
                                 f"trajectory's segments have a different number")
        self._in_segment = 1 if setpoint.new_segment else self._in_segment + 1
