"""I/O columns (issue 15): a CSV or an input dict may carry every declared input; the ones the
compiled program does not read are ignored with a note; any other name is an error with a
did-you-mean hint (apacc/iocolumns.py, docs/container.md "declared_inputs")."""

import warnings
from pathlib import Path

import numpy as np
import pytest

import apacc
from apacc.cli import main
from apacc.iocolumns import declared_inputs, select_columns
from apacc.verify import sample_inputs


@pytest.fixture(scope="module")
def program(example):
    return apacc.compile(example)


@pytest.fixture(scope="module")
def declared(program):
    return program.image.metadata["declared_inputs"]


def _csv(path, names, values):
    path.write_text(",".join(names) + "\n"
                    + "".join(",".join(repr(float(values[n][k])) for n in names) + "\n"
                              for k in range(len(values[names[0]]))))


def test_the_example_declares_42_inputs_and_reads_40(program, declared):
    assert len(declared) == 42 and len(program.image.inputs) == 40
    assert sorted(set(declared) - set(program.image.inputs)) == ["c[1]", "s[1]"]
    assert declared_inputs(program.image.metadata, program.image.inputs) == tuple(declared)


def test_a_csv_with_every_declared_input_simulates_the_example(program, declared, tmp_path,
                                                                capsys):
    path = tmp_path / "ne.bin"
    program.save(path)
    values = sample_inputs(declared, 4, seed=5)
    full, read = tmp_path / "all.csv", tmp_path / "read.csv"
    _csv(full, declared, values)
    _csv(read, list(program.image.inputs), values)
    out_full, out_read = tmp_path / "tau_all.csv", tmp_path / "tau_read.csv"
    assert main(["sim", str(path), "--inputs", str(full), "--outputs", str(out_full)]) == 0
    err = capsys.readouterr().err
    note = [line for line in err.splitlines() if "note:" in line]
    assert note == [f"{full}: note: ignoring columns 'c[1]', 's[1]': declared in the source, "
                    "but the compiled program does not read them (they are optimised away)"]
    assert main(["sim", str(path), "--inputs", str(read), "--outputs", str(out_read)]) == 0
    assert "note:" not in capsys.readouterr().err
    assert out_full.read_text() == out_read.read_text()


def test_a_misspelt_column_still_fails_with_a_hint(program, declared, tmp_path, capsys):
    path = tmp_path / "ne.bin"
    program.save(path)
    header = ["qd_d[3x]" if n == "qd_d[3]" else n for n in declared]
    bad = tmp_path / "bad.csv"
    bad.write_text(",".join(header) + "\n" + ",".join("0.5" for _ in header) + "\n")
    assert main(["sim", str(path), "--inputs", str(bad)]) == 1
    err = capsys.readouterr().err
    first = err.splitlines()[0]
    assert "error: column 'qd_d[3x]' is not an input of the program" in first
    assert "did you mean 'qd_d[3]'?" in err
    assert "missing input column 'qd_d[3]'" in err


def test_compile_stats_list_the_dropped_inputs(example, tmp_path, capsys):
    assert main(["compile", str(example), "-o", str(tmp_path / "ne.bin"), "--stats"]) == 0
    out = capsys.readouterr().out
    assert ("inputs        40 read per set point; not read (no output depends on them; a CSV "
            "may still carry them): c[1], s[1]") in out
    assert "(list scheduler, optimal)" in out  # 292 cycles, its bound


def test_compile_stats_say_when_the_list_schedule_is_not_proven_optimal(tmp_path, capsys):
    source = Path(__file__).resolve().parents[2] / "examples/capacity/stanford_none_chip.apl"
    assert main(["compile", str(source), "-o", str(tmp_path / "s.bin"), "--stats"]) == 0
    assert "(list scheduler, not proven optimal)" in capsys.readouterr().out  # 294, bound 287


def test_the_notebook_api_takes_every_declared_input(program, declared):
    values = sample_inputs(declared, 3, seed=2)
    note = r"apacc.simulate: note: ignoring inputs 'c\[1\]', 's\[1\]'"
    with pytest.warns(UserWarning, match=note):
        every = apacc.simulate(program, values)
    read = {n: values[n] for n in program.image.inputs}
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        only = apacc.simulate(program, read)
    for name in program.image.outputs:
        np.testing.assert_array_equal(every.outputs[name], only.outputs[name])
    with pytest.raises(KeyError, match=r"key 'qd\[l\]' is not an input.*did you mean 'qd\[\d\]'"):
        apacc.simulate(program, {**values, "qd[l]": values["qd[1]"]})
    missing = dict(read)
    del missing["q[3]"]
    with pytest.raises(KeyError, match=r"missing input 'q\[3\]'"):
        apacc.simulate(program, missing)


@pytest.mark.parametrize(("header", "problems"), [
    (["a", "b"], []),
    (["b", "x", "a"], []),  # x is declared, not read: ignored
    (["a"], ["missing input column 'b'"]),
    (["a", "b", "a"], ["column 'a' appears twice"]),
    (["a", "b", "x", "x"], ["column 'x' appears twice"]),
    (["a", "b", "bb"], ["column 'bb' is not an input of the program"]),
])
def test_select_columns(header, problems):
    columns = select_columns(header, ["a", "b"], ["a", "x", "b"])
    assert [p.message for p in columns.problems] == problems
    if not problems:
        assert [header[i] for i in columns.order] == ["a", "b"]
        assert columns.ignored == tuple(n for n in header if n == "x")


def test_without_declared_inputs_nothing_is_ignored():
    columns = select_columns(["a", "b", "x"], ["a", "b"])
    assert [p.message for p in columns.problems] == ["column 'x' is not an input of the program"]
    assert declared_inputs({}, ["a", "b"]) == ("a", "b")
    assert declared_inputs({"declared_inputs": [1, 2]}, ["a"]) == ("a",)
