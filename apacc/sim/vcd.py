"""`--vcd FILE`: a Value Change Dump of the run (docs/simulator.md, "VCD").

Signals (module `apac`): pc, lc, ib_depth, ob_depth, the flags (flag_pos, flag_neg,
flag_zero), what the cycle was (active, stall, refresh), and one occupancy bit per pipeline
position of each unit (au_xfer, au_s1, ..., mu_wb).  One time step is one M-cycle,
`cycle_ns` nanoseconds.  The file is written at the end of the run, also after a fault (it
then ends at the faulting cycle), as the run goes: a change at a time through a buffered
stream (`apacc.fileio.open_output`, so a failed command leaves no file), never the whole
dump in memory.
"""

from __future__ import annotations

import io

from apacc import __version__, arith
from apacc.fileio import open_output
from apacc.machine import Machine
from apacc.sim.stages import occupancy, stage_names


class VcdWriter:
    def __init__(self, machine: Machine, target):
        self.machine = machine
        self.target = target
        m = machine
        self.signals = [("pc", m.pc_bits), ("lc", m.lc_bits),
                        ("ib_depth", m.ib_depth.bit_length()),
                        ("ob_depth", m.ob_depth.bit_length()),
                        ("flag_pos", 1), ("flag_neg", 1), ("flag_zero", 1),
                        ("active", 1), ("stall", 1), ("refresh", 1)]
        for unit in ("AU", "MU"):
            self.signals += [(f"{unit.lower()}_{name}", 1) for name in stage_names(m, unit)]
        self.codes = {name: _code(i) for i, (name, _) in enumerate(self.signals)}
        self.width = dict(self.signals)
        # per signal, in `signals` order: how a changed value is written
        self._formats = [(f"{{}}{self.codes[n]}" if w == 1 else f"b{{:b}} {self.codes[n]}")
                         for n, w in self.signals]
        self.last: list[int | None] = [None] * len(self.signals)
        if hasattr(target, "write"):
            self.out, self._owned = target, None
        else:
            self._owned = io.TextIOWrapper(io.BufferedWriter(open_output(target), 1 << 16),
                                           encoding="utf-8", newline="\n")
            self.out = self._owned
        self.out.write("\n".join(self._header()) + "\n")
        self.end_cycle = 0

    def _header(self) -> list[str]:
        ns = self.machine.cycle_ns
        unit = "1ns" if float(ns).is_integer() else "1ps"
        self.scale = int(ns) if unit == "1ns" else round(ns * 1000)
        out = [f"$version apacc {__version__} $end", f"$timescale {unit} $end",
               "$scope module apac $end"]
        out += [f"$var wire {w} {self.codes[n]} {n} $end" for n, w in self.signals]
        out += ["$upscope $end", "$enddefinitions $end"]
        return out

    def __call__(self, record) -> None:
        st = record.state
        pos, neg, zero = arith.flags(st.flags_word)
        kind = record.kind
        values = [record.pc, st.lc, len(st.ib), len(st.ob), pos, neg, zero,
                  kind in ("type1", "type2"), kind == "stall", kind == "refresh"]
        for unit in ("AU", "MU"):
            values += [op is not None for op in occupancy(record, unit)]
        last, changes = self.last, []
        for i, value in enumerate(values):
            value = int(value)
            if last[i] != value:
                last[i] = value
                changes.append(self._formats[i].format(value))
        if changes:
            self.out.write(f"#{record.cycle * self.scale}\n" + "\n".join(changes) + "\n")
        self.end_cycle = record.cycle + 1

    def close(self) -> None:
        self.out.write(f"#{self.end_cycle * self.scale}\n")
        if self._owned is not None:
            self._owned.close()


def _code(i: int) -> str:
    """Short VCD identifier from the printable characters '!' .. '~'."""
    chars = [chr(c) for c in range(33, 127)]
    out = ""
    while True:
        out = chars[i % len(chars)] + out
        i = i // len(chars) - 1
        if i < 0:
            return out
