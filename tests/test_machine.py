"""The default machine holds the paper's numbers (docs/isa.md, "Machine parameters")."""

import dataclasses

import pytest

from apacc.machine import APAC, Machine


def test_paper_timing():
    assert APAC.cycle_ns == 500
    assert APAC.au_latency == APAC.mu_latency == 5  # "round trip ... takes five M-cycles"
    assert APAC.au_write_offset == APAC.mu_write_offset == 4
    assert APAC.peak_mflops == pytest.approx(4.0)


def test_paper_sizes():
    assert (APAC.registers, APAC.pm_words, APAC.pcs_depth, APAC.ib_depth, APAC.ob_depth) == (
        256, 1024, 4, 32, 32)
    assert APAC.lc_max == 65535
    assert APAC.refresh_period == 16


def test_machine_is_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        APAC.registers = 8  # type: ignore[misc]
    assert Machine(registers=8).registers == 8
