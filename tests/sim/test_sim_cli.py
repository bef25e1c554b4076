"""`apacc sim` end to end: files in, files out, exit codes (docs/simulator.md, "Command line")."""

import json

import numpy as np
import pytest
from simhelpers import asm

from apacc import arith
from apacc.backend.container import save
from apacc.cli import main
from apacc.sim import simulate

DOT3 = open("examples/dot3.s").read()


@pytest.fixture
def dot3_bin(tmp_path):
    path = tmp_path / "dot3.bin"
    save(asm(DOT3), path)
    return path


def bin_of(tmp_path, text, name="p.bin", **replace):
    import dataclasses

    path = tmp_path / name
    save(dataclasses.replace(asm(text), **replace), path)
    return path


def test_ib_words_in_ob_words_out_report_and_json(tmp_path, dot3_bin, capsys):
    ib = tmp_path / "in.txt"
    ib.write_text("1\n2\n3\n4\n5\n6  ; first set point\n1.5 0x3fc00000\n2\n2\n2\n2\n0x40000000\n")
    ob, js = tmp_path / "ob.txt", tmp_path / "r.json"
    assert main(["sim", str(dot3_bin), "--ib-words", str(ib), "--ob-words", str(ob),
                 "--report", "--json", str(js)]) == 0
    out, err = capsys.readouterr()
    assert err == "host stream exhausted: program waits on IB at cycle 44\n"
    assert "per set point (steady state)" in out and "250.00" in out
    assert ob.read_text() == "44 0x42300000\n11 0x41300000\n"
    report = json.loads(js.read_text())
    for key in ("total_cycles", "setpoints", "cycles_per_setpoint", "us_per_setpoint",
                "au_utilization", "mu_utilization", "mflops", "stall_cycles", "refresh_cycles"):
        assert key in report
    assert report["total_cycles"] == 44 and report["paper"]["mflops"] == 2.93


@pytest.mark.parametrize(("program", "message"), [
    ("""
        .data 1.0, 2.0, 3.0
                r1 = ib
                r2 = ib
                r3 = r1 + r2 | r4 = r1 * r2
                nop
                nop
                nop
                r9 = ib
    """, "fault: bus conflict at cycle 6, pc 6 [r9 = ib]"),
    ("""
        .data 1.0
                r1 = ib
                r3 = r1 + r1 | r3 = r1 * r1
                nop
                nop
                nop
                nop
    """, "fault: double write at cycle 5, pc 5 [nop]: r3 is written twice"),
    ("        r3 = r1 + r2\n", "fault: undefined register read at cycle 0, pc 0"),
])
def test_faults_exit_3_with_their_message(tmp_path, capsys, program, message):
    assert main(["sim", str(bin_of(tmp_path, program))]) == 3
    out, err = capsys.readouterr()
    assert err.startswith(message) and err.count("\n") == 1 and out == ""


def test_max_cycles_and_no_refresh(tmp_path, capsys):
    path = bin_of(tmp_path, "L:      goto L\n")
    assert main(["sim", str(path), "--max-cycles", "50", "--no-refresh"]) == 3
    assert "max cycles at cycle 50" in capsys.readouterr().err


def test_halt_is_said_plainly(tmp_path, capsys):
    assert main(["sim", str(bin_of(tmp_path, "        nop\n        halt\n"))]) == 0
    assert capsys.readouterr().err == "program halted after 2 cycles\n"


IO = dict(inputs=("a", "b[1]"), outputs=("s",))
ADD = """
        top:    r1 = ib
                r2 = ib
                r3 = r1 + r2
                nop
                nop
                nop
                nop
                ob = r3 | goto top
"""


def test_inputs_csv_in_any_column_order_and_outputs_csv_round_trip(tmp_path, capsys):
    path = bin_of(tmp_path, ADD, **IO)
    csv, out = tmp_path / "in.csv", tmp_path / "out.csv"
    csv.write_text("b[1], a\n2.5,1\n0.1,0.2\n-3,1e-3\n")
    assert main(["sim", str(path), "--inputs", str(csv), "--outputs", str(out)]) == 0
    lines = out.read_text().splitlines()
    assert lines[0] == "s"
    got = np.array([np.float32(v) for v in lines[1:]], dtype=np.float32)
    want = arith.values(arith.au_add(arith.words([1, 0.2, 1e-3]), arith.words([2.5, 0.1, -3])))
    np.testing.assert_array_equal(got, want.astype(np.float32))


@pytest.mark.parametrize(("text", "message"), [
    ("a\n1\n", "in.csv:1:1: error: missing input column 'b[1]'"),
    ("a,b[1],c\n1,2,3\n", "in.csv:1:8: error: column 'c' is not an input of the program"),
    ("a,a,b[1]\n1,2,3\n", "in.csv:1:3: error: column 'a' appears twice"),
    ("a,b[1]\n1,x\n", "in.csv:2:3: error: 'x' is not a finite float32 number"),
    ("a,b[1]\n1,nan\n", "in.csv:2:3: error: 'nan' is not a finite float32 number"),
    ("a,b[1]\n1,1e39\n", "in.csv:2:3: error: '1e39' is not a finite float32 number"),
    ("a,b[1]\n1\n", "in.csv:2:1: error: row has 1 values; the header names 2"),
    ("a,b[1]\n", "in.csv:1:1: error: no set-point rows after the header"),
])
def test_bad_inputs_csv_is_rejected_before_the_run(tmp_path, capsys, text, message):
    path = bin_of(tmp_path, ADD, **IO)
    csv = tmp_path / "in.csv"
    csv.write_text(text)
    assert main(["sim", str(path), "--inputs", str(csv)]) == 1
    err = capsys.readouterr().err
    assert err.split("\n")[0].endswith(message), err


def test_bad_ib_words_file(tmp_path, dot3_bin, capsys):
    ib = tmp_path / "in.txt"
    ib.write_text("1.5\nabc\n0x1ffffffff\ninf\n1 2\n")
    assert main(["sim", str(dot3_bin), "--ib-words", str(ib)]) == 1
    err = capsys.readouterr().err
    assert "in.txt:2:1: error: 'abc' is not a finite float32 value" in err
    assert "in.txt:3:1: error: 0x1ffffffff is not a 32-bit word" in err
    assert "in.txt:4:1: error: 'inf' is not a finite float32 value" in err
    assert "in.txt:5:3: error: expected one number, or a value and its hex word" in err


def test_default_inputs_are_seeded_and_reproducible(tmp_path, capsys):
    path = bin_of(tmp_path, ADD, **IO)
    a, b, c = (tmp_path / f"{n}.csv" for n in "abc")
    assert main(["sim", str(path), "--outputs", str(a), "--setpoints", "7"]) == 0
    assert main(["sim", str(path), "--outputs", str(b), "--setpoints", "7"]) == 0
    assert main(["sim", str(path), "--outputs", str(c), "--setpoints", "7", "--seed", "1"]) == 0
    assert a.read_text() == b.read_text() != c.read_text()
    assert len(a.read_text().splitlines()) == 8
    r = simulate(asm(ADD).__class__(**{**asm(ADD).__dict__, **IO}))
    assert r.setpoints == 100  # the default


def test_usage_errors(tmp_path, dot3_bin, capsys):
    assert main(["sim", str(dot3_bin), "--outputs", str(tmp_path / "o.csv")]) == 1
    assert "no I/O map" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:
        main(["sim", str(dot3_bin), "--host-rate", "0"])
    assert e.value.code == 2
    with pytest.raises(SystemExit) as e:
        main(["sim", str(dot3_bin), "--inputs", "a", "--ib-words", "b"])
    assert e.value.code == 2


def test_arith_ieee_switch(tmp_path, capsys):
    path = bin_of(tmp_path, """
                r1 = ib
                r2 = ib
                r3 = r1 + r2
                nop
                nop
                nop
                nop
                ob = r3
                halt
    """)
    ib = tmp_path / "in.txt"
    ib.write_text("1\n8.940696716308594e-08\n")  # 1 + 0.75 ulp
    obs = {}
    for mode in ("apac", "ieee"):
        out = tmp_path / f"{mode}.txt"
        assert main(["sim", str(path), "--ib-words", str(ib), "--ob-words", str(out),
                     "--arith", mode]) == 0
        obs[mode] = out.read_text()
    assert obs["apac"] == "1 0x3f800000\n"  # truncated
    assert obs["ieee"] == "1.00000012 0x3f800001\n"  # rounded to nearest


def test_host_rate_stalls_are_counted(tmp_path, dot3_bin, capsys):
    js, ib = tmp_path / "r.json", tmp_path / "in.txt"
    ib.write_text("1.5\n" * 60)
    assert main(["sim", str(dot3_bin), "--ib-words", str(ib), "--host-rate", "0.25",
                 "--json", str(js)]) == 0
    report = json.loads(js.read_text())
    assert report["stall_cycles"] > 0
    assert report["total_cycles"] == (report["type1_cycles"] + report["type2_cycles"]
                                      + report["stall_cycles"] + report["refresh_cycles"])


def test_trace_and_vcd(tmp_path, dot3_bin, capsys):
    ib = tmp_path / "in.txt"
    ib.write_text("1\n2\n3\n4\n5\n6\n")
    vcd = tmp_path / "run.vcd"
    assert main(["sim", str(dot3_bin), "--ib-words", str(ib), "--trace", "--vcd", str(vcd)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split()[:4] == ["cycle", "kind", "pc", "instruction"]
    assert len(lines) == 1 + 22
    assert lines[3].split()[:4] == ["2", "type1", "2", "r10"]
    assert "r14 = 44 (42300000) AU" in lines[21]
    assert lines[16].split()[:3] == ["15", "refresh", "15"]
    text = vcd.read_text()
    assert "$enddefinitions $end" in text and "$var wire 10 ! pc $end" in text
    assert text.rstrip().endswith("#11000")  # 22 cycles of 500 ns


def test_examples_dot3_through_asm_and_sim(tmp_path, capsys):
    binary, ob = tmp_path / "dot3.bin", tmp_path / "ob.txt"
    assert main(["asm", "examples/dot3.s", "-o", str(binary)]) == 0
    ib = tmp_path / "in.txt"
    ib.write_text("".join(f"{v}\n" for v in [1, 2, 3, 4, 5, 6, -1, 1, -2, 2, 0.5, 4]))
    assert main(["sim", str(binary), "--ib-words", str(ib), "--ob-words", str(ob)]) == 0
    assert ob.read_text() == "44 0x42300000\n-3 0xc0400000\n"
