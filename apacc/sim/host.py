"""The host: the minicomputer on the other side of IB and OB (docs/simulator.md, "Host model").

The host holds one stream of 32-bit words (the image's init stream, then the set-point input
words) and, at the start of every M-cycle (frozen ones too: it runs on its own clock), moves
words into the IB tail and out of the OB head.  With `rate=None` it keeps the IB topped up
whenever there is room and drains the OB at once; with a rate R it moves at most R words
each way per cycle on average (R = 0.25: a word every 4th cycle), never saving up more than
max(R, 1) words of credit while a FIFO is full or empty.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from apacc.errors import ApaccError
from apacc.sim.state import MachineState


class Host:
    def __init__(self, stream: Sequence[int], rate: float | None = None):
        if rate is not None and not rate > 0:
            raise ApaccError(f"host rate must be a positive number of words per cycle, "
                             f"not {rate}")
        self.stream = list(stream)
        self.rate = rate
        self.sent = 0
        self.received: list[int] = []
        self._in_credit = 0.0
        self._out_credit = 0.0

    @property
    def exhausted(self) -> bool:
        """True once every word of the stream is in the IB (or consumed)."""
        return self.sent == len(self.stream)

    def act(self, state: MachineState) -> None:
        """The host's part of one M-cycle: fill IB, drain OB."""
        ib, ob = state.ib, state.ob
        room = state.machine.ib_depth - len(ib)
        left = len(self.stream) - self.sent
        if self.rate is None:
            n_in, n_out = min(room, left), len(ob)
        else:
            cap = max(self.rate, 1.0)
            self._in_credit = min(self._in_credit + self.rate, cap)
            self._out_credit = min(self._out_credit + self.rate, cap)
            n_in = min(int(self._in_credit), room, left)
            n_out = min(int(self._out_credit), len(ob))
            self._in_credit -= n_in
            self._out_credit -= n_out
        if n_in:
            ib.extend(self.stream[self.sent:self.sent + n_in])
            self.sent += n_in
        for _ in range(n_out):
            self.received.append(ob.popleft())

    def quiet_cycles(self, state: MachineState, most: int) -> int:
        """Take the host's part of the next M-cycles, up to `most`, for as long as it moves
        no word (only the credits accrue, exactly as `act` accrues them, one float add a
        cycle), and return how many there were.  The engine runs through a stall with it
        in one step."""
        room = state.machine.ib_depth - len(state.ib)
        can_in, can_out = room > 0 and self.sent < len(self.stream), len(state.ob) > 0
        if self.rate is None:
            return 0 if can_in or can_out else most
        rate, cap = self.rate, max(self.rate, 1.0)
        # from any credit, a FIFO that can move a word does so within 1/rate + 1 cycles,
        # and one that cannot has reached its cap by then
        n = min(most, math.ceil(1.0 / rate) + 2)
        credits = [np.minimum(np.add.accumulate(np.concatenate(([c], np.full(n, rate))))[1:],
                             cap) for c in (self._in_credit, self._out_credit)]
        moves = np.zeros(n, dtype=bool)
        for movable, after in zip((can_in, can_out), credits, strict=True):
            if movable:
                moves |= after >= 1.0
        k = int(np.argmax(moves)) if moves.any() else most
        if k:
            last = min(k, n) - 1
            self._in_credit, self._out_credit = (float(after[last]) for after in credits)
        return k
