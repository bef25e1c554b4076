"""One test per class of hostile input of issue 14: each gets its documented exit code and
a clear one-line (or capped) error; a few run the real CLI in a subprocess under a 1 GiB
address-space limit and a timeout, which is the bound the issue states."""

from __future__ import annotations

import os
import resource
import stat
import subprocess
import sys

import pytest

from apacc.cli import main
from apacc.fileio import MAX_INPUT_BYTES

OK = "input a\noutput y\ny = a * 2\n"


def _limited():
    resource.setrlimit(resource.RLIMIT_AS, (1 << 30, 1 << 30))


def cli_bounded(*argv: str, cwd, timeout: float = 60.0) -> subprocess.CompletedProcess:
    """The CLI in a subprocess with 1 GiB of address space."""
    return subprocess.run([sys.executable, "-m", "apacc.cli", *argv], cwd=cwd,
                          preexec_fn=_limited, capture_output=True, text=True,
                          errors="replace", timeout=timeout)


def run(capsys, *argv: str) -> tuple[int, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    return code, err


# ---- decoding ----------------------------------------------------------------------------


def test_latin1_source_is_a_located_error(tmp_path, capsys):
    src = tmp_path / "x.apl"
    src.write_bytes(b"# caf\xe9\n" + OK.encode())
    assert run(capsys, "compile", str(src)) == (
        1, f"{src}:1:6: error: not UTF-8 text (byte 0xe9)\n")


def test_lone_surrogate_in_a_csv_is_located(tmp_path, capsys):
    binary = tmp_path / "p.bin"
    (tmp_path / "p.apl").write_text(OK)
    assert main(["compile", str(tmp_path / "p.apl"), "-o", str(binary)]) == 0
    csv = tmp_path / "in.csv"
    csv.write_bytes(b"a\n1\n2\xed\xa0\x80\n")
    code, err = run(capsys, "sim", str(binary), "--inputs", str(csv))
    assert code == 1 and err == f"{csv}:3:2: error: not UTF-8 text (byte 0xed)\n"


def test_bom_and_crlf_are_accepted(tmp_path, capsys):
    src = tmp_path / "x.apl"
    src.write_bytes(b"\xef\xbb\xbf" + OK.replace("\n", "\r\n").encode())
    assert run(capsys, "compile", str(src), "-o", str(tmp_path / "x.bin"))[0] == 0


@pytest.mark.parametrize("argv", [["compile", "/dev/zero"], ["asm", "/dev/zero"],
                                  ["disasm", "/dev/zero"], ["sim", "/dev/zero"]])
def test_special_files_are_refused_before_reading(argv, tmp_path):
    p = cli_bounded(*argv, cwd=tmp_path, timeout=30)
    assert p.returncode == 1
    assert p.stderr == "/dev/zero: error: is not a regular file (a device, FIFO or socket); " \
                       "apacc reads only regular files\n"


def test_fifo_and_directory_are_refused(tmp_path, capsys):
    fifo = tmp_path / "f.apl"
    os.mkfifo(fifo)
    assert run(capsys, "compile", str(fifo))[0] == 1  # would block forever if opened
    assert "is a directory" in run(capsys, "asm", str(tmp_path))[1]


def test_a_file_over_the_size_limit_is_refused(tmp_path, capsys):
    big = tmp_path / "big.s"
    with open(big, "wb") as f:
        f.truncate(MAX_INPUT_BYTES + 1)  # sparse: no disk used
    code, err = run(capsys, "asm", str(big))
    assert code == 1 and "over the 64 MiB input limit" in err


# ---- nesting, error caps ----------------------------------------------------------------


def test_deep_nesting_is_a_located_error_in_bounded_memory(tmp_path):
    (tmp_path / "neg.apl").write_text("input a\noutput y\ny = " + "-" * 5000 + "a\n")
    (tmp_path / "sum.apl").write_text("input a\noutput y\ny = " + "+".join(["a"] * 3000)
                                      + "\n")
    for name in ("neg.apl", "sum.apl"):
        p = cli_bounded("compile", name, cwd=tmp_path)
        assert p.returncode == 1, p.stderr
        assert "error: expression nested more than 1000 levels deep" in p.stderr
        assert p.stderr.startswith(f"{name}:3:")


def test_a_sum_of_251_terms_compiles(tmp_path, capsys):
    src = tmp_path / "s.apl"
    src.write_text("input a\noutput y\ny = " + "+".join(["a"] * 251) + "\n")
    assert run(capsys, "compile", str(src))[0] == 0


def test_a_line_of_bars_gives_twenty_errors_and_a_count(tmp_path):
    (tmp_path / "bars.s").write_text("|" * 9_000 + "\n")
    p = cli_bounded("asm", "bars.s", cwd=tmp_path)
    assert p.returncode == 1
    assert p.stderr.count("error: empty part") == 20
    assert p.stderr.rstrip().endswith("... and 8981 more errors")


def test_a_huge_assembly_line_is_refused_before_it_is_split(tmp_path):
    """A 16 MiB line of bars took 24 s and hit the 1 GiB limit while being split into
    tokens; a line over MAX_LINE characters is now one located error."""
    from apacc.backend.asm import MAX_LINE

    (tmp_path / "bars.s").write_text("halt\n" + "|" * (16 << 20) + "\n")
    p = cli_bounded("asm", "bars.s", cwd=tmp_path, timeout=20)
    assert p.returncode == 1
    assert p.stderr.splitlines()[0] == (f"bars.s:2:1: error: line of more than {MAX_LINE} "
                                        "characters (docs/isa.md, 'Limits')")
    assert len(p.stderr) < 1000  # one error, its excerpt cut short


def test_many_bad_lines_stop_after_twenty(tmp_path, capsys):
    src = tmp_path / "bad.s"
    src.write_text("bogus line\n" * 200_000)
    code, err = run(capsys, "asm", str(src))
    assert code == 1 and err.count(": error:") == 20
    assert err.rstrip().endswith(f"... stopped after the first 20 errors ({src}, line 22)")


def test_csv_with_many_bad_rows_stops_after_twenty(tmp_path, capsys):
    (tmp_path / "p.apl").write_text(OK)
    binary = tmp_path / "p.bin"
    assert main(["compile", str(tmp_path / "p.apl"), "-o", str(binary)]) == 0
    csv = tmp_path / "in.csv"
    csv.write_text("a\n" + "x\n" * 100_000)
    code, err = run(capsys, "sim", str(binary), "--inputs", str(csv))
    assert code == 1 and err.count(": error:") == 20 and "stopped after the first 20" in err


# ---- numbers -----------------------------------------------------------------------------


@pytest.mark.parametrize("line", ["r" + "9" * 5000 + " = ib", "lc = " + "9" * 5000,
                                  "goto " + "9" * 5000, ".word " + "9" * 5000,
                                  "r1 = r" + "1" * 5000 + " + r2"])
def test_integer_fields_of_thousands_of_digits(tmp_path, capsys, line):
    src = tmp_path / "n.s"
    src.write_text(line + "\n")
    code, err = run(capsys, "asm", str(src))
    assert code == 1 and err.startswith(f"{src}:1:") and "characters)" in err
    assert len(err.splitlines()[0]) < 200


def test_a_5000_digit_integer_in_container_metadata(tmp_path, capsys):
    from apacc.backend.asm import assemble
    from apacc.backend.container import pack

    image = assemble("halt\n", "h.s")
    data = bytearray(pack(image))
    binary = tmp_path / "m.bin"
    from dataclasses import replace

    big = replace(image, metadata={"n": 1})
    raw = pack(big).replace(b'"n":1', b'"n":' + b"9" * 5000)
    import struct
    import zlib

    body = bytearray(raw[:-4])
    struct.pack_into("<I", body, 22, struct.unpack_from("<I", body, 22)[0] + 4999)
    binary.write_bytes(bytes(body) + struct.pack("<I", zlib.crc32(body)))
    assert data  # the unmodified container packs
    code, err = run(capsys, "disasm", str(binary))
    assert (code, err) == (1, f"{binary}: error: metadata holds an integer of 5000 digits\n")


@pytest.mark.parametrize("source, message", [
    ("const x = 1e400\ny = a * x", "too large even for float64"),
    ("y = a * 1e400", "too large even for float64"),
    ("y = a * 1e39", "does not fit in the APAC's float32"),
    ("y = a * (1e38*1e38)", "does not fit in the APAC's float32"),
])
def test_literal_and_const_overflow(tmp_path, capsys, source, message):
    src = tmp_path / "o.apl"
    src.write_text("input a\noutput y\n" + source + "\n")
    code, err = run(capsys, "compile", str(src))
    assert code == 1 and message in err and err.startswith(f"{src}:3:")


@pytest.mark.parametrize("argv", [
    ["sim", "p.bin", "--setpoints", str(10**9)], ["sim", "p.bin", "--seed", "-1"],
    ["verify", "p.apl", "--samples", str(10**8)],
    ["compile", "p.apl", "-D", "a[" + "9" * 50 + "]=1"],
    ["compile", "p.apl", "--time-limit", "-5"], ["compile", "p.apl", "--time-limit", "nan"],
    ["loop", "--torque-limit", "1,x"], ["compile", "p.apl", "-o", ""],
    ["sim", "p.bin", "--host-rate", "1e-9"],
])
def test_bad_option_values_are_usage_errors(capsys, argv):
    with pytest.raises(SystemExit) as e:
        main(argv)
    assert e.value.code == 2
    assert "Traceback" not in capsys.readouterr().err


def test_a_torque_limit_list_of_the_wrong_length_is_a_usage_error(capsys):
    # the joint count comes from the robot, so the length is checked once it is loaded,
    # before anything is compiled: still exit 2 with one line
    assert main(["loop", "--torque-limit", "1,2"]) == 2
    err = capsys.readouterr().err
    assert "--torque-limit takes one number or 6" in err and "Traceback" not in err


# ---- early rejection ---------------------------------------------------------------------


@pytest.mark.parametrize("source", ["", "# only a comment\n\n   \n", "input a\nx = a * 2\n"])
def test_programs_that_compute_nothing_are_refused(tmp_path, capsys, source):
    src = tmp_path / "e.apl"
    src.write_text(source)
    code, err = run(capsys, "compile", str(src), "-o", str(tmp_path / "e.bin"))
    assert code == 1 and f"{src}: error: the program has no outputs" in err
    assert not (tmp_path / "e.bin").exists()


def test_5000_outputs_are_refused_before_the_passes(tmp_path):
    (tmp_path / "o.apl").write_text("input a\noutput y[1..5000]\nfor i in 1..5000:\n"
                                    "    y[i] = a * i\n")
    p = cli_bounded("compile", "o.apl", cwd=tmp_path, timeout=60)
    assert p.returncode == 1
    assert "o.apl: error: the program has 5000 outputs; each needs its own OB word" in p.stderr


def test_a_program_over_the_pm_lower_bound_is_refused(tmp_path, capsys):
    src = tmp_path / "p.apl"
    src.write_text("input a\n" + "".join(f"output y{i}\ny{i} = a * {i + 2}\n"
                                         for i in range(600)))
    code, err = run(capsys, "compile", str(src))
    assert code == 1 and "the program needs at least 119" in err and "PM holds 1024" in err


# ---- simulation --------------------------------------------------------------------------


def test_a_program_that_never_stops_faults_at_the_default_limit(tmp_path, capsys):
    src = tmp_path / "f.s"
    src.write_text("top: goto top\n")
    assert main(["asm", str(src), "-o", str(tmp_path / "f.bin")]) == 0
    code, err = run(capsys, "sim", str(tmp_path / "f.bin"), "--max-cycles", "3000")
    assert code == 3 and "raise it with --max-cycles N" in err
    from apacc.cli import build_parser
    from apacc.commands.sim import DEFAULT_MAX_CYCLES

    args = build_parser().parse_args(["sim", "x.bin"])
    assert args.max_cycles == DEFAULT_MAX_CYCLES


def test_vcd_is_written_as_the_run_goes(tmp_path, capsys, monkeypatch):
    """The dump never sits in memory whole: the writer holds no list of lines."""
    from apacc.sim import vcd

    src = tmp_path / "f.s"
    src.write_text("top: goto top\n")
    assert main(["asm", str(src), "-o", str(tmp_path / "f.bin")]) == 0
    code, _ = run(capsys, "sim", str(tmp_path / "f.bin"), "--max-cycles", "500", "--vcd",
                  str(tmp_path / "f.vcd"))
    assert code == 3 and (tmp_path / "f.vcd").read_text().endswith("\n#250000\n")
    assert not hasattr(vcd.VcdWriter, "lines")


# ---- outputs -----------------------------------------------------------------------------


@pytest.fixture
def program(tmp_path):
    src = tmp_path / "p.apl"
    src.write_text(OK)
    assert main(["compile", str(src), "-o", str(tmp_path / "p.bin")]) == 0
    return src, tmp_path / "p.bin"


@pytest.mark.parametrize("option", ["-o", "--asm", "--stats-json"])
def test_compile_never_overwrites_its_source(program, capsys, option):
    src, _ = program
    before = src.read_bytes()
    code, err = run(capsys, "compile", str(src), option, str(src))
    assert code == 1 and "this output is also an input" in err
    assert src.read_bytes() == before


def test_an_output_linking_to_the_source_is_refused(program, capsys):
    src, _ = program
    link = src.parent / "link.bin"
    link.symlink_to(src)
    assert run(capsys, "compile", str(src), "-o", str(link))[0] == 1
    hard = src.parent / "hard.bin"
    os.link(src, hard)
    assert run(capsys, "compile", str(src), "-o", str(hard))[0] == 1
    assert src.read_text() == OK


@pytest.mark.parametrize("option", ["--json", "--vcd", "--ob-words", "--outputs"])
def test_sim_never_overwrites_its_program(program, capsys, option):
    _, binary = program
    before = binary.read_bytes()
    assert run(capsys, "sim", str(binary), option, str(binary))[0] == 1
    assert binary.read_bytes() == before


def test_sim_outputs_onto_the_inputs_csv_and_two_equal_outputs(program, capsys):
    _, binary = program
    csv = binary.parent / "in.csv"
    csv.write_text("a\n1\n2\n")
    assert run(capsys, "sim", str(binary), "--inputs", str(csv), "--outputs", str(csv))[0] == 1
    assert csv.read_text() == "a\n1\n2\n"
    out = binary.parent / "o.txt"
    code, err = run(capsys, "sim", str(binary), "--json", str(out), "--ob-words", str(out))
    assert code == 1 and "given as two different outputs" in err and not out.exists()


def test_a_failing_command_writes_no_output(program, capsys):
    src, _ = program
    out = src.parent / "a.bin"
    assert run(capsys, "compile", str(src), "-o", str(out), "--asm", "/nonexistent/x.s")[0] == 1
    assert not out.exists() and sorted(os.listdir(src.parent)) == ["p.apl", "p.bin"]


def test_read_only_output_is_refused_and_modes_follow_the_umask(program, capsys):
    src, _ = program
    ro = src.parent / "ro.bin"
    ro.write_bytes(b"keep")
    ro.chmod(0o444)
    assert run(capsys, "compile", str(src), "-o", str(ro))[0] == 1
    assert ro.read_bytes() == b"keep"
    old = os.umask(0o022)
    try:
        new = src.parent / "new.bin"
        assert main(["compile", str(src), "-o", str(new)]) == 0
        assert stat.S_IMODE(new.stat().st_mode) == 0o644
        kept = src.parent / "kept.bin"
        kept.write_bytes(b"x")
        kept.chmod(0o640)
        assert main(["compile", str(src), "-o", str(kept)]) == 0
        assert stat.S_IMODE(kept.stat().st_mode) == 0o640
    finally:
        os.umask(old)


def test_closed_pipe_is_quiet(program, tmp_path):
    _, binary = program
    p = subprocess.run(f"{sys.executable} -m apacc.cli sim {binary} --trace | head -1",
                       shell=True, capture_output=True, text=True, timeout=120,
                       executable="/bin/bash")
    assert p.stderr == "" or "Broken pipe" not in p.stderr
    assert "Traceback" not in p.stderr and "error" not in p.stderr


def test_ctrl_c_is_one_line_and_130(monkeypatch, capsys):
    import apacc.commands.disasm as disasm

    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(disasm, "run", interrupted)
    assert main(["disasm", "x.bin"]) == 130
    assert capsys.readouterr().err == "apacc: interrupted\n"


def test_container_names_with_a_newline_are_refused(tmp_path, capsys):
    import zlib
    from dataclasses import replace

    from apacc.backend.asm import assemble
    from apacc.backend.container import pack

    image = replace(assemble("halt\n", "h.s"), inputs=("aXhalt",), outputs=("y",))
    body = pack(image)[:-4].replace(b"aXhalt", b"a\nhalt")  # pack refuses such a name
    binary = tmp_path / "n.bin"
    binary.write_bytes(body + zlib.crc32(body).to_bytes(4, "little"))
    code, err = run(capsys, "disasm", str(binary))
    assert code == 1 and "holds a blank or control character" in err


def test_a_bin_whose_tick_block_repeats_10_12_times_is_a_located_error(tmp_path, capsys):
    """It allocated 5.6 GB once; then it was refused, but without the file's name."""
    from dataclasses import replace

    from apacc.backend.asm import assemble
    from apacc.backend.container import pack

    blocks = [{"inputs": [], "outputs": [], "repeat": 1},
              {"inputs": ["q[1]"], "outputs": ["tau[1]"], "repeat": 10**12}]
    image = replace(assemble("halt\n", "h.s"), metadata={"blocks": blocks})
    binary = tmp_path / "r.bin"
    binary.write_bytes(pack(image))
    code, err = run(capsys, "loop", str(binary), "--ticks", "2")
    assert code == 1
    assert err == (f"{binary}: error: the image's metadata 'blocks' repeats the tick block "
                   "1000000000000 times; the loop counter allows 0..65536\n")


def test_a_chain_longer_than_the_pm_is_refused_before_scheduling(tmp_path, capsys):
    """600 dependent multiply-adds need 5993 cycles (5987 by the chain bound): refused at
    admission by its longest chain, not after the list scheduler has laid them all out."""
    src = tmp_path / "c.apl"
    src.write_text("input x, y\noutput w\na0 = x\n"
                   + "".join(f"a{k} = a{k - 1} * y + x\n" for k in range(1, 600)) + "w = a599\n")
    code, err = run(capsys, "compile", str(src))
    assert code == 1
    assert err == (f"{src}: error: the program needs at least 5987 words (its longest chain "
                   "of dependent adds and multiplies takes 5987 cycles); the PM holds 1024\n")
