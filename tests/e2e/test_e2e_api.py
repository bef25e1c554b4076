"""The notebook API: compile, load, simulate, plots, reprs, typed errors."""

import numpy as np
import pytest

import apacc
from apacc.errors import SourceError
from apacc.verify import sample_inputs


@pytest.fixture(scope="module")
def program(example):
    return apacc.compile(example)


def test_compile_gives_stats_schedule_and_listing(program):
    assert program.stats["schedule_cycles"] == program.schedule.length
    assert program.stats["mul_ops"] > 0
    assert "goto" in program.asm()
    assert "cycles per set point" in repr(program)
    assert "<table>" in program._repr_html_()


def test_save_load_simulate_round_trip(program, tmp_path):
    path = tmp_path / "ne.bin"
    program.save(path)
    loaded = apacc.load(path)
    assert loaded.image.pm == program.image.pm
    inputs = sample_inputs(program.image.inputs, 5, seed=2)
    a = apacc.simulate(program, inputs)
    b = apacc.simulate(loaded, inputs)
    for name in program.image.outputs:
        assert np.array_equal(a.outputs[name], b.outputs[name])
        assert a.outputs[name].shape == (5,)
    assert a.report["setpoints"] == 5
    assert "MFLOPS" in repr(a) and "<table>" in a._repr_html_()


def test_default_simulation_and_plots(program):
    pytest.importorskip("matplotlib").use("Agg")
    result = apacc.simulate(program, setpoints=10)
    assert result.report["setpoints"] == 10
    assert program.plot_schedule() is not None
    assert result.plot_utilization() is not None


@pytest.mark.slow
def test_source_text_and_errors_are_typed(example):
    text = example.read_text()
    from_text = apacc.compile(text).stats
    assert from_text == apacc.compile(example).stats | {
        k: v for k, v in from_text.items() if k == "source"}
    with pytest.raises(SourceError) as e:
        apacc.compile("input x\noutput y\ny = x * x * nope\n")
    assert "<string>:3:" in e.value.message
    with pytest.raises(TypeError):
        apacc.compile(example, shceduler="list")
