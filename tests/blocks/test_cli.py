"""The commands on block programs: `apacc compile` writes a loadable `.bin`, `apacc sim`
runs it, the IR views print every block."""

from __future__ import annotations

import json

from blockkit import SERVO_MIN

from apacc.backend.container import load
from apacc.cli import main


def test_compile_and_simulate_the_servo_example(tmp_path, capsys):
    out = tmp_path / "servo.bin"
    stats = tmp_path / "stats.json"
    assert main(["compile", str(SERVO_MIN), "-o", str(out), "--stats",
                 "--stats-json", str(stats)]) == 0
    text = capsys.readouterr().out
    assert "cycles per set point" in text
    image = load(out)
    assert [b["name"] for b in image.metadata["blocks"]] == ["setpoint", "tick"]
    figures = json.loads(stats.read_text())
    assert figures["cycles_per_setpoint"] == figures["schedule_cycles"]
    assert main(["sim", str(out), "--setpoints", "3"]) == 0


def test_ir_views_print_every_block(capsys):
    assert main(["compile", str(SERVO_MIN), "--emit", "ir"]) == 0
    text = capsys.readouterr().out
    assert "; block setpoint: once per set point" in text
    assert "; block tick: 4 times per set point" in text
    assert 'input "state:qt[1]"' in text and 'output "sincos:0"' in text
    assert main(["compile", str(SERVO_MIN), "--emit", "lowered-ir"]) == 0
    assert main(["compile", str(SERVO_MIN), "--emit", "asm"]) == 0
    assert "loop L" in capsys.readouterr().out


def test_block_program_errors_are_diagnostics(tmp_path, capsys):
    src = tmp_path / "bad.apl"
    src.write_text("state x = 0\nx := 1\nevery setpoint:\n    input a\n    x := a\n")
    assert main(["compile", str(src)]) == 1
    assert "bad.apl:2:1: error: ':=' updates a state inside a runtime block" in \
        capsys.readouterr().err


def test_notebook_api_compiles_and_simulates_block_programs():
    import apacc

    program = apacc.compile(str(SERVO_MIN))
    assert program.stats["cycles_per_setpoint"] == program.stats["schedule_cycles"]
    assert set(program.schedule.cycle) <= set(program.graph.nodes)
    result = apacc.simulate(program, None)
    assert result.report["setpoints"] == 100
    assert result.outputs["tau[1]@4"].shape == (100,)
