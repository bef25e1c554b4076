"""Streamed constants (docs/scheduling.md, "Streamed constants"; issue 11): a plain program
whose pinned constants crowd the register budget reads some of them from IB with every set
point, the host inserting their words; the results are those of the all-pinned program."""

from __future__ import annotations

import numpy as np
import pytest

from apacc.backend.container import pack, unpack
from apacc.backend.disasm import disassemble
from apacc.backend.image import Image, streamed_constants, with_streamed
from apacc.cli import main
from apacc.compiler import Options, compile_text
from apacc.errors import ApaccError, ScheduleError
from apacc.sched.program import stream_constants, stream_order
from apacc.sim import simulate
from apacc.verify import verify_program

# twelve distinct constants, each read once or twice, for a budget of 8 to 12 registers
SOURCE = """input x[1..4]
output y, u
y = 1.5*x[1] + 2.5*x[2] + 3.5*x[3] + 4.5*x[4] + 5.5*x[1]*x[2] + 6.5*x[3]*x[4]
u = 7.5*x[1] + 8.5*x[2] + 9.5*x[3] + 10.5*x[4] + 11.5*x[1]*x[3] + 12.5*x[2]*x[4]
"""


@pytest.fixture(scope="module")
def pinned():
    return compile_text(SOURCE, "c.apl")


@pytest.fixture(scope="module")
def streamed():
    return compile_text(SOURCE, "c.apl", Options(registers=10))


def test_the_roomy_budget_streams_nothing(pinned):
    assert pinned.stats["constants_streamed"] == 0
    assert pinned.stats["constants_pinned"] == pinned.stats["constants"] == 12
    assert "streamed" not in pinned.image.metadata


def test_a_budget_the_pinned_constants_fill_compiles_by_streaming(streamed):
    """Before: `register budget 10 cannot be met` (12 pinned constants)."""
    s = streamed.stats
    assert s["constants_streamed"] > 0
    assert s["constants_pinned"] + s["constants_streamed"] == s["constants"] == 12
    assert s["registers_used"] <= 10
    # the streamed words are IB reads of the body: they add to the type-2 words
    assert len(streamed.image.inputs) == 4
    assert len(streamed_constants(streamed.image)) == s["constants_streamed"]


def test_streamed_and_pinned_programs_write_the_same_words(pinned, streamed):
    rng = np.random.default_rng(11)
    inputs = {f"x[{i}]": rng.uniform(-2, 2, 20) for i in range(1, 5)}
    a = simulate(pinned.image, inputs=np.stack([inputs[n] for n in pinned.image.inputs], 1))
    b = simulate(streamed.image,
                 inputs=np.stack([inputs[n] for n in streamed.image.inputs], 1))
    assert a.outputs is not None and b.outputs is not None
    order = [streamed.image.outputs.index(n) for n in pinned.image.outputs]
    assert np.array_equal(a.outputs, b.outputs[:, order])


def test_a_streamed_program_verifies_bit_exactly(streamed):
    result = verify_program(streamed, samples=50)
    assert result.ok


def test_eight_registers_stream_every_constant():
    c = compile_text(SOURCE, "c.apl", Options(registers=8))
    assert c.stats["constants_pinned"] == 0 and c.stats["constants_streamed"] == 12
    assert c.stats["registers_used"] <= 8


def test_the_container_keeps_the_streamed_words(streamed):
    image = unpack(pack(streamed.image))
    assert streamed_constants(image) == streamed_constants(streamed.image)
    text = disassemble(image)
    assert "; streamed constants (IB word position: value): " in text


def test_with_streamed_puts_each_word_in_its_place():
    image = Image(pm=(0,), inputs=("a", "b"),
                  metadata={"streamed": [{"position": 2, "word": 7, "name": "const:k"},
                                         {"position": 0, "word": 9, "name": "const:j"}]})
    rows = with_streamed(image, np.array([[1, 2], [3, 4]], dtype=np.uint32))
    assert rows.tolist() == [[9, 1, 7, 2], [9, 3, 7, 4]]
    plain = Image(pm=(0,), inputs=("a",))
    assert with_streamed(plain, np.array([[5]], dtype=np.uint32)).tolist() == [[5]]


@pytest.mark.parametrize("entries", [
    [{"position": 5, "word": 1}], [{"position": 0, "word": -1}],
    [{"position": 0, "word": 1}, {"position": 0, "word": 2}], [{"word": 1}], "x",
])
def test_malformed_streamed_metadata_is_an_error(entries):
    image = Image(pm=(0,), inputs=("a",), metadata={"streamed": entries})
    with pytest.raises(ApaccError, match="metadata 'streamed' is malformed"):
        streamed_constants(image)


def test_stream_order_prefers_constants_read_close_together(pinned):
    g = pinned.graph
    order = stream_order(g, pinned.schedule.cycle)
    assert sorted(order) == sorted(n for n in g.nodes if g.nodes[n]["op"] == "const")
    h, names = stream_constants(g, order[:3])
    assert [h.nodes[c]["op"] for c in order[:3]] == ["input"] * 3
    assert all(name.startswith("const:") for name, _ in names)
    assert len({name for name, _ in names}) == 3


def test_a_program_that_cannot_fit_even_streaming_still_fails():
    with pytest.raises(ScheduleError, match="register budget"):
        compile_text(SOURCE, "c.apl", Options(registers=2))


def test_the_cli_simulates_a_csv_without_the_streamed_constants(tmp_path, capsys):
    src = tmp_path / "c.apl"
    src.write_text(SOURCE)
    binary = tmp_path / "c.bin"
    assert main(["compile", str(src), "-o", str(binary), "--registers", "10", "--stats"]) == 0
    assert "streamed through IB with every set point" in capsys.readouterr().out
    csv = tmp_path / "in.csv"
    csv.write_text("x[1],x[2],x[3],x[4]\n1,2,3,4\n")
    out = tmp_path / "out.csv"
    assert main(["sim", str(binary), "--inputs", str(csv), "--outputs", str(out)]) == 0
    assert out.read_text() == "y,u\n124.0,229.5\n"


def test_a_streamed_torque_program_drives_the_loop_like_the_pinned_one():
    """`apacc loop` with a torque program: the controller inserts the streamed words."""
    from apacc.servo.controllers import SetpointState
    from apacc.servo.program_controller import TorqueProgramController

    source = ("input q[1..1], qd[1..1]\noutput tau[1..1]\n"
              "tau[1] = 1.5*q[1] + 2.5*qd[1] + 3.5*q[1]*qd[1] + 4.5*q[1]*q[1] + 5.5*qd[1]*qd[1]"
              " + 6.5\n")
    pinned = compile_text(source, "t.apl")
    streamed = compile_text(source, "t.apl", Options(registers=5))
    assert pinned.stats["constants_streamed"] == 0 < streamed.stats["constants_streamed"]
    z = np.zeros(1)
    state = SetpointState(0, 0, 0, np.zeros(0, dtype=np.uint32), z, z, z)
    q, qd = np.array([0.25]), np.array([-0.5])
    torques = [TorqueProgramController(c.image, 1)(0, q, qd, state) for c in (pinned, streamed)]
    assert torques[0].tolist() == torques[1].tolist() != [0.0]


def test_cpsat_searches_once_on_the_streaming_the_wider_start_chose(monkeypatch):
    # The time limit is the whole call's: CP-SAT searched every streaming step in turn, each
    # with the whole limit (panda_full_host with --time-limit 10 took 45 s).  The steps are
    # now chosen by the list schedule and its wider start; the search runs once.
    from apacc.sched import cpsat

    calls = []
    search = cpsat.cpsat_schedule

    def counted(*args, **kwargs):
        if kwargs.get("searched", True):  # the chooser's calls stop at the wider start
            calls.append(kwargs.get("hint"))
        return search(*args, **kwargs)

    monkeypatch.setattr(cpsat, "cpsat_schedule", counted)
    compiled = compile_text(SOURCE, "c.apl", Options(registers=8, scheduler="cpsat",
                                                     time_limit=4))
    assert compiled.stats["constants_streamed"] > 0 and len(calls) == 1
    assert calls[0] is not None  # it starts from the chosen schedule
