"""The simulated APAC as a closed-loop controller (apacc/servo/apac_controller.py), driven by
a hand-written servo-shaped program (tests/servo/servo_asm.py: on-chip interpolation and a
joint PD law, so the float64 `JointPD` is its reference).

Measured on 84 ticks of full-speed motion (three set points): the on-chip PD's torques are
bit-identical to its op lists in APAC arithmetic on the same encoder words, its maximum
tracking error is within 1e-6 rad of the float64 PD's (3.56e-2 rad), and with refresh off a
plain tick takes exactly the 97 words of the tick body."""

from __future__ import annotations

import numpy as np
import pytest
from servo_asm import reference_torques, servo_pd_program

from apacc import arith
from apacc.backend.asm import assemble
from apacc.backend.image import Image
from apacc.errors import ApaccError
from apacc.machine import APAC
from apacc.servo.apac_controller import ApacController, ServoLayout
from apacc.servo.closed_loop import run_closed_loop
from apacc.servo.controllers import JointPD, SetpointState
from apacc.servo.trajectory import Trajectory
from apacc.sim import simulate

TICK_BODY_WORDS = 12 + 7 * 6 + 6 * 6 + 6 + 1  # reads, PD, table update, writes, loop
SETUP_WORDS = 24 + 12 * 6 + 1  # reads, difference tables, lc = N


@pytest.fixture(scope="module")
def piece(default):
    """Three set points of full-speed motion (84 ticks)."""
    return Trajectory(q=default.q[20:24], qd=default.qd[20:24], name="piece")


@pytest.fixture(scope="module")
def pd(robot):
    return JointPD(robot)


@pytest.fixture(scope="module")
def program(pd, piece):
    return servo_pd_program(pd.kp, pd.kv, piece.tick, piece.ticks_per_segment)[0]


@pytest.fixture(scope="module", params=[True, False], ids=["refresh", "no-refresh"])
def loop(request, robot, piece, program):
    controller = ApacController(program, refresh=request.param, label="apac_pd")
    return controller, run_closed_loop(piece, controller, robot)


def test_torques_are_the_programs_op_lists_in_apac_arithmetic(loop, piece, pd):
    controller, result = loop
    q_words = arith.words(result.q_actual.ravel()).reshape(result.q_actual.shape)
    qd_words = arith.words(result.qd_actual.ravel()).reshape(result.qd_actual.shape)
    expected = reference_torques(pd.kp, pd.kv, piece.tick, piece.host_word_table(), q_words,
                                 qd_words, piece.ticks_per_segment)
    np.testing.assert_array_equal(result.tau, arith.values(expected))


def test_session_equals_one_run_of_the_whole_stream(loop, program):
    controller, _ = loop
    session = controller.session
    whole = simulate(program, ib_words=session.fed_words, refresh=session.refresh)
    assert whole.ob_words == session.ob_words
    assert whole.counters == session.counters and whole.total_cycles == session.cycles


def test_tracks_like_the_float64_pd(loop, robot, piece, pd):
    _, result = loop
    reference = run_closed_loop(piece, pd, robot)
    assert result.label == "apac_pd"
    assert abs(result.max_error - reference.max_error) < 1e-6
    np.testing.assert_allclose(result.tau, reference.tau, rtol=1e-4, atol=1e-4)


def test_cycle_accounting_per_tick(loop, piece):
    controller, result = loop
    cycles = np.asarray(controller.tick_cycles)
    per = piece.ticks_per_segment
    assert cycles.size == piece.ticks and result.cycles_per_tick == cycles.max()
    assert cycles.sum() == controller.session.cycles - cycles_of_prologue(controller)
    first = np.arange(piece.ticks) % per == 0
    last = np.arange(piece.ticks) % per == per - 1
    timing = controller.timing()
    assert timing["cycles_per_tick"] == timing["cycles_per_setpoint_tick"] == cycles.max()
    assert timing["us_per_tick"] == cycles.max() * APAC.cycle_us
    if controller.session.refresh:
        # every 16th M-cycle is stolen: a tick meets 6 or 7 refresh cycles
        plain = cycles[~first & ~last]
        assert set(plain.tolist()) <= {TICK_BODY_WORDS + 6, TICK_BODY_WORDS + 7}
    else:
        assert set(cycles[first].tolist()) == {SETUP_WORDS + TICK_BODY_WORDS}
        assert set(cycles[last].tolist()) == {TICK_BODY_WORDS + 1}  # goto top
        assert set(cycles[~first & ~last].tolist()) == {TICK_BODY_WORDS}
        assert timing["cycles_per_plain_tick"] == TICK_BODY_WORDS + 1


def cycles_of_prologue(controller) -> int:
    """M-cycles before the first set point: one IB read per init word (refresh aside)."""
    words = len(controller.session.image.init)
    stolen = words // (APAC.refresh_period - 1) if controller.session.refresh else 0
    return words + stolen


def test_layout_from_names_follows_the_programs_read_order():
    layout = ServoLayout.from_names(
        [f"a{k}[{j}]" for j in (2, 1, 3, 4, 5, 6) for k in (3, 0, 1, 2)],
        [f"{kind}[{j}]" for j in range(6, 0, -1) for kind in ("qd", "q")],
        [f"tau[{j}]" for j in range(6, 0, -1)])
    assert layout.setpoint[:8] == (7, 4, 5, 6, 3, 0, 1, 2)
    assert layout.tick[:3] == (("qd", 5), ("q", 5), ("qd", 4))
    assert layout.outputs == (5, 4, 3, 2, 1, 0)
    assert ServoLayout.standard().tick[6] == ("qd", 0)


@pytest.mark.parametrize("setpoint, tick, outputs, message", [
    (["a0[1]"], ["q[1]", "qd[1]"], ["tau[1]", "tau[1]"], "not one per joint"),
    ([f"a{k}[1]" for k in (0, 1, 2, 2)], ["q[1]", "qd[1]"], ["tau[1]"], "each once"),
    ([f"a{k}[1]" for k in range(4)], ["q[1]", "q[1]"], ["tau[1]"], "q and qd"),
    ([f"a{k}[1]" for k in range(4)], ["q[1]", "v[1]"], ["tau[1]"], r"'v\[1\]' is not one of"),
    ([f"a{k}[1]" for k in range(4)], ["q[1]", "qd[1]"], ["tau"], "'tau' is not one of"),
])
def test_bad_layouts(setpoint, tick, outputs, message):
    with pytest.raises(ApaccError, match=message):
        ServoLayout.from_names(setpoint, tick, outputs)


def _one_joint_program(writes: int):
    """Reads a segment (4 words) and one tick (q, qd) per segment, writes `writes` words."""
    text = "top: r0 = ib\n r1 = ib\n r2 = ib\n r3 = ib\n r4 = ib\n r5 = ib\n"
    text += "".join(" ob = r4\n" for _ in range(writes)) + " goto top\n"
    return assemble(text, "one.s")


def test_a_program_writing_the_wrong_number_of_torques_is_reported(robot, piece):
    one = Trajectory(q=piece.q[:2, :1], qd=piece.qd[:2, :1], setpoint_period=0.001)
    controller = ApacController(_one_joint_program(1), ServoLayout.standard(1))
    tau = controller(0, np.array([0.25]), np.array([0.0]), _state(one))
    assert tau.tolist() == [0.25] and controller.cycles_per_tick == 8  # 6 reads, ob, goto
    bad = ApacController(_one_joint_program(2), ServoLayout.standard(1))
    with pytest.raises(ApaccError, match="wrote 2 words at tick 0; a tick writes 1 torques"):
        bad(0, np.array([0.25]), np.array([0.0]), _state(one))
    with pytest.raises(ApaccError, match="tick 0 measured 3 values; the program reads q and qd "
                                         "of 1 joints"):
        controller(0, np.array([0.25, 0.5]), np.array([0.0]), _state(one))


def test_a_program_must_wait_for_the_first_set_point():
    with pytest.raises(ApaccError, match="wait for the first set point"):
        ApacController(assemble("r0 = ib\nob = r0\nhalt\n.data 1.0\n", "x.s"),
                       ServoLayout.standard(1))


def _state(trajectory):
    z = np.zeros(trajectory.joints)
    return SetpointState(0, 0, 0, trajectory.host_words(0), z, z, z)


def test_layout_of_the_a_b_c_d_naming():
    layout = ServoLayout.from_names([f"{c}[{j}]" for c in "dcba" for j in (1, 2)],
                                    ["q[1]", "q[2]", "qd[2]", "qd[1]"], ["tau[2]", "tau[1]"],
                                    ticks=4)
    assert layout.setpoint == (3, 7, 2, 6, 1, 5, 0, 4) and layout.ticks == 4


def _block_image(blocks, inputs, outputs):
    return Image(pm=(0,), inputs=inputs, outputs=outputs, metadata={"blocks": blocks})


def test_layout_from_image_needs_a_tick_block_that_alone_writes():
    no_tick = _block_image([{"inputs": ["x"], "outputs": ["y"], "repeat": 1}], ("x",), ("y",))
    with pytest.raises(ApaccError, match="no tick block"):
        ServoLayout.from_image(no_tick)
    writes = _block_image([{"inputs": ["x"], "outputs": ["y"], "repeat": 1},
                           {"inputs": ["q[1]"], "outputs": ["tau[1]"], "repeat": 1}],
                          ("x", "q[1]@1"), ("y", "tau[1]@1"))
    with pytest.raises(ApaccError, match="its set-point block writes y"):
        ServoLayout.from_image(writes)


def test_a_trajectory_with_other_ticks_per_set_point_is_refused(program):
    layout = ServoLayout(**{**ServoLayout.standard().__dict__, "ticks": 28})
    controller = ApacController(program, layout)
    z = np.zeros(6)
    words = np.zeros(24, dtype=np.uint32)
    for n in range(14):
        controller(n, z, z, SetpointState(n, 0, n, words, z, z, z))
    with pytest.raises(ApaccError, match="runs 28 ticks per set point"):
        controller(14, z, z, SetpointState(14, 1, 0, words, z, z, z))
