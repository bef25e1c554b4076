"""Batch mode: many independent host streams of one program at once (docs/simulator.md,
"Batch mode").

For a program whose control flow does not depend on data (no branch on the add flags),
every sample of the same stream length takes the same path through the PM, cycle for
cycle: the FIFO levels, the PCS, the LC and every fault other than arithmetic overflow are
the same for all samples.  So the run is split in two:

1. One *control pass* with the reference engine, whose registers hold value ids instead of
   words: each add or multiply it issues is recorded as a node (operation, operand ids),
   each IB word is a leaf (an init word or a column of the samples), each OB word the id it
   sends.  Faults found here are the same for every sample.  The recorded dataflow depends
   only on the program and the stream length, so it is kept for later batches.
2. The *data pass* evaluates the recorded dataflow over the batch axis, level by level
   (level = longest operand chain from the leaves), all the adds of a level in one numpy
   call on a (nodes x samples) block, then all the multiplies: `apacc.arith.au_add_f64` /
   `mu_mul_f64` on float64 values (or the word functions with `ieee`).  Slots of the value
   table are reused once a value's last reader has run, and the batch is cut into chunks so
   the table stays within `_TABLE_BYTES`.

Any arithmetic overflow stops the data pass; the faulting sample is then re-run with
`simulate`, whose MachineFault (naming the sample) is raised, so faults too are exactly
those of the default mode.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable
from functools import partial

import numpy as np

from apacc import arith
from apacc.backend.image import Image
from apacc.errors import ApaccError, ArithmeticOverflow, MachineFault
from apacc.machine import APAC, Machine
from apacc.sim.host import Host
from apacc.sim.program import DecodedProgram
from apacc.sim.reference import ReferenceEngine
from apacc.sim.run import simulate
from apacc.sim.state import MachineState

_TABLE_BYTES = 64 << 20
_BLOCK = 16384  # elements per numpy call: temporaries stay small (heap, cache)
_CHUNK = 2048  # samples per pass over the dataflow
_DATAFLOW_CACHE = 16
_DATAFLOWS: OrderedDict = OrderedDict()
_ADD, _MUL = 0, 1


class _Recorder:
    """The control pass's arithmetic: node ids instead of words."""

    def __init__(self, leaves: int):
        self.next_id = leaves
        self.kind: list[int] = []
        self.a: list[int] = []
        self.b: list[int] = []

    def op(self, kind: int):
        def record(a: int, b: int) -> int:
            self.kind.append(kind)
            self.a.append(a)
            self.b.append(b)
            self.next_id += 1
            return self.next_id - 1

        return record


def simulate_batch(image: Image, input_words, machine: Machine = APAC, ieee: bool = False,
                   refresh: bool = True, max_cycles: int | None = None) -> np.ndarray:
    """OB words of every sample: (batch x n_ob_words) uint32.

    input_words -- (batch x n) raw 32-bit words: each sample's set-point words, which the
                   host sends after the image's init stream; the run is one pass until the
                   program halts or waits on IB with its stream exhausted.
    Bit-identical to `simulate(image, ib_words=row)` for every row; raises ApaccError for a
    program that branches on the add flags, MachineFault for a fault of any sample."""
    words = np.asarray(input_words)
    if words.ndim != 2 or words.dtype.kind not in "ui":
        raise ApaccError("input words must be a 2-d array of raw 32-bit words "
                         "(batch x words per sample)")
    if words.size and (words.min() < 0 or words.max() >= 1 << 32):
        raise ApaccError("input words must be 32-bit words")
    words = words.astype(np.uint32)
    program = DecodedProgram(image)
    flagged = program.data_dependent_branches()
    if flagged:
        pc = flagged[0]
        raise ApaccError(f"batch mode needs control flow that does not depend on data: pc {pc} "
                         f"[{program.describe(pc)}] branches on the add flags; "
                         "run it with simulate instead")
    batch, per_sample = words.shape
    try:
        dataflow = _control_pass(program, image, per_sample, machine, refresh, max_cycles)
    except MachineFault:
        if batch:
            _raise_fault_of(image, words, 0, machine, ieee, refresh, max_cycles)
        raise
    init = np.asarray(image.init, dtype=np.uint32)
    out = np.empty((batch, len(dataflow.outputs)), dtype=np.uint32)
    chunk = max(1, min(batch, _CHUNK, _TABLE_BYTES // (8 * max(1, dataflow.slots))))
    for start in range(0, batch, chunk):
        rows = slice(start, min(batch, start + chunk))
        try:
            out[rows] = dataflow.evaluate(init, words[rows], ieee)
        except ArithmeticOverflow as e:
            sample = start + e.index
            _raise_fault_of(image, words, sample, machine, ieee, refresh, max_cycles)
    return out


def _control_pass(program: DecodedProgram, image: Image, per_sample: int, machine: Machine,
                  refresh: bool, max_cycles: int | None) -> _Dataflow:
    """The recorded dataflow of one run with `per_sample` set-point words; kept for later
    batches of the same program and stream length (it does not depend on the data)."""
    key = (image.pm, image.init, per_sample, machine, refresh, max_cycles)
    dataflow = _DATAFLOWS.get(key)
    if dataflow is not None:
        _DATAFLOWS.move_to_end(key)
        return dataflow
    n_init = len(image.init)
    recorder = _Recorder(n_init + per_sample)
    host = Host(list(range(n_init + per_sample)))
    engine = ReferenceEngine(program, machine, host, refresh=refresh, max_cycles=max_cycles)
    engine.add, engine.mul = recorder.op(_ADD), recorder.op(_MUL)
    engine.run(MachineState.reset(machine))
    dataflow = _DATAFLOWS[key] = _Dataflow(recorder, n_init, per_sample, host.received)
    if len(_DATAFLOWS) > _DATAFLOW_CACHE:
        _DATAFLOWS.popitem(last=False)
    return dataflow


def _raise_fault_of(image, words, sample, machine, ieee, refresh, max_cycles):
    try:
        simulate(image, ib_words=words[sample].tolist(), machine=machine, ieee=ieee,
                 refresh=refresh, max_cycles=max_cycles)
    except MachineFault as e:
        raise MachineFault(f"sample {sample}: {e.message}") from None
    raise AssertionError(f"batch mode found a fault in sample {sample} that simulate does not")


class _Dataflow:
    """The recorded nodes, levelled, with value-table slots assigned."""

    def __init__(self, rec: _Recorder, n_init: int, per_sample: int, outputs: list[int]):
        self.n_init = n_init
        self.leaves = n_init + per_sample
        self.outputs = np.asarray(outputs, dtype=np.int64)
        kind = np.asarray(rec.kind, dtype=np.int8)
        a = np.asarray(rec.a, dtype=np.int64)
        b = np.asarray(rec.b, dtype=np.int64)
        n_ops = len(kind)
        level = np.zeros(self.leaves + n_ops, dtype=np.int64)
        for i, (x, y) in enumerate(zip(rec.a, rec.b, strict=True)):
            level[self.leaves + i] = 1 + max(level[x], level[y])
        last_use = level.copy()
        np.maximum.at(last_use, a, level[self.leaves:])
        np.maximum.at(last_use, b, level[self.leaves:])
        used_leaf = np.zeros(self.leaves, dtype=bool)
        used_leaf[a[a < self.leaves]] = True
        used_leaf[b[b < self.leaves]] = True
        self.used_leaves = np.flatnonzero(used_leaf)
        depth = int(np.max(level)) if len(level) else 0
        slot = np.full(self.leaves + n_ops, -1, dtype=np.int64)
        order = np.argsort(level[self.leaves:], kind="stable") + self.leaves
        defs_at = np.searchsorted(level[order], np.arange(depth + 2))
        by_last = np.argsort(last_use, kind="stable")
        frees_at = np.searchsorted(last_use[by_last], np.arange(depth + 2))
        free: list[int] = []
        slots = 0
        for leaf in self.used_leaves:
            slot[leaf] = slots
            slots += 1
        self.levels = []
        for lv in range(1, depth + 1):
            for v in by_last[frees_at[lv - 1]:frees_at[lv]]:
                if slot[v] >= 0:
                    free.append(int(slot[v]))
            ids = order[defs_at[lv]:defs_at[lv + 1]]
            for v in ids:
                if free:
                    slot[v] = free.pop()
                else:
                    slot[v] = slots
                    slots += 1
            ops = ids - self.leaves
            groups = []
            for k in (_ADD, _MUL):
                sel = ops[kind[ops] == k]
                if len(sel):
                    groups.append((k, slot[a[sel]], slot[b[sel]], slot[sel + self.leaves]))
            self.levels.append((lv, groups))
        self.slots = slots
        self.slot = slot
        self.level = level
        self.out_level = level[self.outputs] if len(self.outputs) else np.zeros(0, np.int64)

    def evaluate(self, init: np.ndarray, words: np.ndarray, ieee: bool) -> np.ndarray:
        """OB words for the samples `words` (rows)."""
        n = len(words)
        dtype = np.uint32 if ieee else np.float64
        table = np.empty((self.slots, n), dtype=dtype)
        for leaf in self.used_leaves.tolist():
            column = init[leaf] if leaf < self.n_init else words[:, leaf - self.n_init]
            table[self.slot[leaf]] = column if ieee else arith.values(column)
        out = np.empty((n, len(self.outputs)), dtype=np.uint32)
        for k, v in enumerate(self.outputs.tolist()):
            if v < self.leaves:
                out[:, k] = init[v] if v < self.n_init else words[:, v - self.n_init]
        computed = [(k, v) for k, v in enumerate(self.outputs.tolist()) if v >= self.leaves]
        by_level: dict[int, list] = {}
        for k, v in computed:
            by_level.setdefault(int(self.level[v]), []).append((k, v))
        step = max(1, _BLOCK // max(1, n))
        for lv, groups in self.levels:
            for kind, sa, sb, sd in groups:
                fn: Callable[[np.ndarray, np.ndarray], np.ndarray]
                if ieee:
                    fn = partial(arith.au_add if kind == _ADD else arith.mu_mul, ieee=True)
                else:
                    fn = arith.au_add_f64 if kind == _ADD else arith.mu_mul_f64
                for i in range(0, len(sa), step):
                    part = slice(i, i + step)
                    try:
                        table[sd[part]] = fn(table[sa[part]], table[sb[part]])
                    except ArithmeticOverflow as e:
                        raise ArithmeticOverflow(e.message, e.index % n) from None
            for k, v in by_level.get(lv, ()):
                row = table[self.slot[v]]
                out[:, k] = row if ieee else arith.f64_words(row)
        return out
