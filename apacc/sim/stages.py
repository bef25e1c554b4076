"""Names of the pipeline positions an op passes through (docs/simulator.md, "Trace").

An op issued in cycle t is in position k in cycle t + k: the operand transfer, the unit's
stages, the write-back over the input bus (`Machine.transfer_cycles`, `au_stages` /
`mu_stages`, `writeback_cycles`).  On the APAC: xfer s1 s2 s3 wb.
"""

from __future__ import annotations

from apacc.machine import Machine


def stage_names(machine: Machine, unit: str) -> list[str]:
    stages = machine.au_stages if unit == "AU" else machine.mu_stages

    def numbered(name: str, n: int) -> list[str]:
        return [name] if n == 1 else [f"{name}{i + 1}" for i in range(n)]

    return (numbered("xfer", machine.transfer_cycles) + [f"s{i + 1}" for i in range(stages)]
            + numbered("wb", machine.writeback_cycles))


def occupancy(record, unit: str) -> list:
    """The op (InFlight or None) in each position during the cycle of `record`."""
    st = record.state
    line = st.au_line if unit == "AU" else st.mu_line
    landed = record.landed[0 if unit == "AU" else 1]
    if record.kind in ("refresh", "stall"):
        return [None] + list(line)  # frozen: nothing moves, nothing is issued
    return list(line) + [landed]
