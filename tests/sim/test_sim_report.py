"""The report's definitions (docs/simulator.md, "Report") on examples/dot3.s, whose numbers
follow from its text: a 21-word loop with 2 adds and 3 multiplies per set point."""

import dataclasses

import numpy as np
import pytest
from simhelpers import asm

from apacc import arith
from apacc.machine import PAPER
from apacc.sim import simulate
from apacc.sim.report import format_report, make_report

DOT3 = asm(open("examples/dot3.s").read())
DOT3_IO = dataclasses.replace(DOT3, inputs=("a1", "b1", "a2", "b2", "a3", "b3"),
                              outputs=("d",))


def test_dot3_computes_dot_products(engine):
    rng = np.random.default_rng(5)
    x = rng.uniform(-4, 4, (50, 6)).astype(np.float32)
    r = simulate(DOT3_IO, inputs=x, engine=engine)
    w = arith.words(x.ravel()).reshape(x.shape)
    p1, p2, p3 = (arith.mu_mul(w[:, k], w[:, k + 1]) for k in (0, 2, 4))
    want = arith.au_add(arith.au_add(p1, p2), p3)
    np.testing.assert_array_equal(r.outputs[:, 0], want)
    np.testing.assert_array_equal(r.output_values[:, 0], arith.values(want).astype(np.float32))
    assert r.setpoints == 50 and r.end == "host exhausted"


def test_steady_state_per_set_point(engine):
    r = simulate(DOT3_IO, setpoints=31, engine=engine)
    rep = make_report(r)
    assert rep["setpoints"] == 31
    assert rep["cycles_per_setpoint_no_refresh"] == 21.0  # the body is 21 words
    assert rep["us_per_setpoint_no_refresh"] == 10.5
    # refresh steals 1 in 16 cycles: 30 set points of 21 active cycles take 630 * 16 / 15
    assert rep["cycles_per_setpoint"] == 672 / 30
    assert rep["steady_utilization_no_refresh"] == pytest.approx((2 + 3) / (2 * 21))
    assert rep["steady_mflops_no_refresh"] == pytest.approx(5 / (21 * 0.5))
    b = r.boundaries
    assert b[0].cycle == 22 and b[1].cycle - b[0].cycle in (21, 22)


def test_whole_run_figures(engine):
    r = simulate(DOT3_IO, setpoints=4, refresh=False, engine=engine)
    rep = make_report(r)
    k = r.counters
    assert rep["total_cycles"] == 84 and (k.type1, k.type2) == (16, 68)
    assert rep["au_utilization"] == 8 / 84 and rep["mu_utilization"] == 12 / 84
    assert rep["mflops"] == 20 / (84 * 0.5)
    assert rep["stall_cycles"] == rep["refresh_cycles"] == 0


def test_one_and_no_set_points():
    one = make_report(simulate(DOT3_IO, setpoints=1))
    assert one["setpoints"] == 1 and one["cycles_per_setpoint"] == 22  # up to its last output
    none = make_report(simulate(DOT3_IO, setpoints=0))
    assert none["setpoints"] == 0 and none["cycles_per_setpoint"] is None
    assert "-" in format_report(none)


def test_paper_figures_are_beside_the_run():
    rep = make_report(simulate(DOT3_IO, setpoints=3))
    assert rep["paper"]["us_per_setpoint"] == PAPER.us_per_torque == 250.0
    assert rep["paper"]["utilization"] == 0.73 and rep["paper"]["mflops"] == 2.93
    text = format_report(rep)
    assert "250.00" in text and "73.00 %" in text and "2.93" in text
    assert text.splitlines()[0] == f"APAC simulation: {simulate(DOT3_IO, setpoints=3).message}"
