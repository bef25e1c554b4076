"""`apacc compile` on the example and on bad input: outputs, stats, determinism, errors."""

import json

import pytest

from apacc.backend.container import load
from apacc.cli import main


def test_compile_writes_a_loadable_program_and_stats(example, tmp_path, capsys):
    out, stats, listing = tmp_path / "ne.bin", tmp_path / "s.json", tmp_path / "ne.s"
    assert main(["compile", str(example), "-o", str(out), "--stats", "--stats-json",
                 str(stats), "--asm", str(listing)]) == 0
    text = capsys.readouterr().out
    assert "cycles per set point" in text and "lower bound" in text
    s = json.loads(stats.read_text())
    for key in ("mul_ops", "add_ops", "constants", "inputs", "outputs", "schedule_cycles",
                "lower_bound", "registers_used", "pm_words", "scheduler", "solver_status",
                "gap"):
        assert key in s, key
    assert s["lower_bound"] <= s["schedule_cycles"] <= 500
    image = load(out)
    assert sorted(image.outputs) == sorted(f"tau[{i}]" for i in range(1, 7))
    assert len(image.pm) == s["pm_words"] <= 1024
    assert "eq8" in listing.read_text()  # each word annotated with its source equation


# A program whose list schedule (35 cycles) is one above its bound and which CP-SAT
# schedules in 34 and proves optimal well within its limit, so its result cannot depend on
# how loaded the machine is.  (On the N-E example a 5 s CP-SAT search is cut by the wall
# clock when the machine is busy, and a search the clock cut need not reproduce:
# docs/scheduling.md, "CP-SAT model".)
SMALL = """input x0, x1, x2, x3, x4
output y, v
t0 = x3 * x3 * x2
t1 = t0 * x0 * x0
t2 = t1 + x4 * x4
t3 = t0 + x1 * x4
t4 = t1 * x0 * x2
t5 = t2 * t3 * x4
t6 = t3 + t0 * t0
t7 = t2 + t3 * x1
y = t7 + t6
v = t5 * t4
"""


@pytest.mark.slow
@pytest.mark.parametrize("scheduler", ["list", "cpsat"])
def test_same_source_and_options_give_identical_bytes(example, tmp_path, scheduler):
    source = example
    if scheduler == "cpsat":
        source = tmp_path / "small.apl"
        source.write_text(SMALL)
    paths = [tmp_path / "a.bin", tmp_path / "b.bin"]
    stats = tmp_path / "s.json"
    for p in paths:
        assert main(["compile", str(source), "-o", str(p), "--scheduler", scheduler,
                     "--time-limit", "5", "--stats-json", str(stats)]) == 0
    assert paths[0].read_bytes() == paths[1].read_bytes()
    if scheduler == "cpsat":
        s = json.loads(stats.read_text())
        assert (s["schedule_cycles"], s["solver_status"]) == (34, "optimal")


def test_emit_ir_and_passes(example, capsys):
    assert main(["compile", str(example), "--emit", "ir"]) == 0
    ir_text = capsys.readouterr().out
    assert 'output "tau[1]"' in ir_text or "tau[1]" in ir_text
    assert main(["compile", "--passes"]) == 0
    assert "fold" in capsys.readouterr().out


@pytest.mark.slow
def test_no_fold_meets_table_1(example, tmp_path, capsys):
    stats = tmp_path / "s.json"
    assert main(["compile", str(example), "--no-fold", "--stats-json", str(stats),
                 "-o", str(tmp_path / "nf.bin")]) == 0
    s = json.loads(stats.read_text())
    assert s["mul_ops"] <= 119 * 6 - 24 and s["add_ops"] <= 107 * 6 - 21


def test_bad_source_is_one_diagnostic_and_no_output(tmp_path, capsys):
    src = tmp_path / "bad.apl"
    src.write_text("input x\noutput y\ny = x * undefined_name\n")
    out = tmp_path / "bad.bin"
    assert main(["compile", str(src), "-o", str(out)]) == 1
    err = capsys.readouterr().err
    assert f"{src}:3:9: error:" in err and "Traceback" not in err
    assert not out.exists()


def test_missing_source_and_bad_define(example, tmp_path, capsys):
    assert main(["compile", str(tmp_path / "nope.apl")]) == 1
    assert "nope.apl" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:
        main(["compile", str(example), "-D", "Kp"])
    assert e.value.code == 2


def test_tiny_register_budget_is_a_clear_error_or_a_valid_program(example, tmp_path, capsys):
    out = tmp_path / "tiny.bin"
    code = main(["compile", str(example), "--registers", "8", "-o", str(out)])
    err = capsys.readouterr().err
    assert code == 1 and "register" in err and not out.exists()
