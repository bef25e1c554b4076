"""The closed loop: computed torque against the PUMA's PD, reports (docs/servo.md).

Measured on the 56-tick `moving` piece (full speed, first move of the default motion, both
starting exactly on it): computed torque 3.7e-5 rad, PD 1.9e-2 rad max error, a ratio of 508;
on the whole default motion (bench/servo_bench.py) 2.9e-4 rad against 4.0e-1 rad, about
1400."""

from __future__ import annotations

import json

import numpy as np
import pytest

from apacc.errors import ApaccError
from apacc.servo.closed_loop import (
    format_loop_table,
    loop_report,
    run_closed_loop,
    run_closed_loops,
)
from apacc.servo.controllers import KP, KV, ComputedTorque, JointPD
from apacc.servo.trajectory import Trajectory


@pytest.fixture(scope="module")
def ct_run(robot, moving):
    return run_closed_loop(moving, ComputedTorque(robot), robot)


@pytest.fixture(scope="module")
def pd_run(robot, moving):
    return run_closed_loop(moving, JointPD(robot), robot)


def test_computed_torque_tracks_far_better_than_pd(ct_run, pd_run):
    assert ct_run.max_error < 5e-5
    assert pd_run.max_error > 0.01
    assert pd_run.max_error / ct_run.max_error > 300
    assert np.all(ct_run.max_error_per_joint < pd_run.max_error_per_joint)
    assert np.all(ct_run.rms_error_per_joint <= ct_run.max_error_per_joint)


def test_result_arrays(ct_run, moving):
    assert ct_run.label == "computed_torque" and ct_run.trajectory == "moving"
    assert ct_run.q_actual.shape == (moving.ticks, 6) and ct_run.tau.shape == (moving.ticks, 6)
    np.testing.assert_array_equal(ct_run.q_actual[0], moving.q[0])  # exact initial state
    np.testing.assert_allclose(ct_run.time, np.arange(moving.ticks) * 1e-3)
    np.testing.assert_array_equal(ct_run.q_desired, moving.desired(np.arange(moving.ticks))[0])


def test_computed_torque_holds_a_rest_pose_exactly(robot, default):
    rest = Trajectory(q=default.q[:2], qd=default.qd[:2], name="rest")
    ct = run_closed_loop(rest, ComputedTorque(robot), robot, step=1e-3)
    pd = run_closed_loop(rest, JointPD(robot), robot, step=1e-3)
    assert ct.max_error < 1e-13
    assert pd.max_error > 1e-3  # no gravity compensation: the PD arm sags


def test_computed_torque_error_is_integration_accurate_and_first_order_in_the_tick(
    robot, moving, ct_run
):
    # integration: a 1 ms RK4 step gives the same run to 1e-11 rad
    coarse = run_closed_loop(moving, ComputedTorque(robot), robot, step=1e-3)
    assert np.max(np.abs(coarse.q_actual - ct_run.q_actual)) < 1e-11
    # what is left is the zero-order hold of the torque: halving the tick halves it
    fine = Trajectory(q=moving.q, qd=moving.qd, tick=0.5e-3)
    half = run_closed_loop(fine, ComputedTorque(robot), robot, step=0.5e-3)
    assert 1.9 < ct_run.max_error / half.max_error < 2.1


def test_pd_gains_are_critically_damped_at_nominal_inertia(robot):
    pd = JointPD(robot, natural_frequency=12.0)
    np.testing.assert_allclose(pd.kv**2, 4.0 * pd.kp * (pd.kp / 144.0))
    assert KV**2 == 4.0 * KP


def test_json_report(ct_run, pd_run):
    report = json.loads(ct_run.to_json(pd_run))
    assert report["cycles_per_tick"] is None
    assert report["max_error_computed_torque"] == ct_run.max_error
    assert report["max_error_pd"] == pd_run.max_error
    assert report["error_ratio_pd_to_computed_torque"] == pd_run.max_error / ct_run.max_error
    assert len(report["rms_error_pd"]) == 6 and report["ticks"] == 56 and report["tick"] == 1e-3
    assert ct_run.to_json(pd_run) == ct_run.to_json(pd_run)  # deterministic text
    with pytest.raises(ApaccError, match="distinct labels"):
        loop_report((ct_run, ct_run))


def test_table(ct_run, pd_run):
    lines = format_loop_table((ct_run, pd_run)).splitlines()
    assert lines[0].split() == ["controller"] + [
        w for i in range(1, 7) for w in ("joint", str(i))
    ] + ["all"]
    assert [line.split()[:2] for line in lines[1:]] == [
        ["computed_torque", "max"],
        ["computed_torque", "rms"],
        ["pd", "max"],
        ["pd", "rms"],
    ]
    assert float(lines[1].split()[-1]) == pytest.approx(ct_run.max_error, rel=1e-3)


class _Counting(ComputedTorque):
    """A stand-in for the simulated APAC: a label, a cycle count, and a record of calls."""

    label = "apac"
    cycles_per_tick = 1234

    def __init__(self, robot):
        super().__init__(robot)
        self.calls = []

    def __call__(self, tick, q, qd, setpoint):
        self.calls.append(
            (
                tick,
                setpoint.segment,
                setpoint.tick_in_segment,
                setpoint.new_segment,
                setpoint.host_words.size,
            )
        )
        return super().__call__(tick, q, qd, setpoint)


def test_controller_protocol_and_cycles(robot, moving):
    controller = _Counting(robot)
    result = run_closed_loop(moving, controller, robot, step=1e-3)
    assert result.label == "apac" and result.cycles_per_tick == 1234
    assert json.loads(result.to_json())["cycles_per_tick"] == 1234
    assert controller.calls[0] == (0, 0, 0, True, 24)
    assert controller.calls[28] == (28, 1, 0, True, 24)
    assert controller.calls[55] == (55, 1, 27, False, 24)
    assert run_closed_loop(moving, controller, robot, step=1e-3, label="x").label == "x"


def test_compute_delay_costs_accuracy(robot, moving, ct_run):
    late = run_closed_loop(moving, ComputedTorque(robot), robot, step=1e-3, compute_delay=0.5e-3)
    assert late.max_error > 1.5 * ct_run.max_error
    with pytest.raises(ApaccError, match="compute delay"):
        run_closed_loop(moving, ComputedTorque(robot), robot, compute_delay=1e-3)


def test_torque_limit(robot, moving):
    limit = np.array([10.0, 10.0, 5.0, 0.005, 0.005, 0.001])
    result = run_closed_loop(moving, JointPD(robot), robot, step=1e-3, torque_limit=limit)
    assert np.all(np.abs(result.tau) <= limit)
    assert np.any(np.abs(result.tau) == limit)


def test_bad_controller_output(robot, moving):
    with pytest.raises(ApaccError, match="expected 6 finite torques"):
        run_closed_loop(moving, lambda j, q, qd, s: np.zeros(5), robot)
    with pytest.raises(ApaccError, match="at tick 0"):
        run_closed_loop(moving, lambda j, q, qd, s: np.full(6, np.nan), robot)


def test_joint_count_must_match(robot):
    with pytest.raises(ApaccError, match="has 2 joints"):
        run_closed_loop(Trajectory(q=np.zeros((2, 2)), qd=np.zeros((2, 2))), JointPD(robot), robot)


def test_lockstep_runs_equal_the_runs_alone(robot, moving, ct_run, pd_run):
    """run_closed_loops shares one batched plant; each run is what it is alone."""
    ticks = []
    both = run_closed_loops(moving, (ComputedTorque(robot), JointPD(robot)), robot,
                            labels=(None, "joint_pd"), on_tick=lambda: ticks.append(1))
    assert [r.label for r in both] == ["computed_torque", "joint_pd"]
    assert len(ticks) == moving.ticks
    for lockstep, alone in zip(both, (ct_run, pd_run), strict=True):
        np.testing.assert_allclose(lockstep.q_actual, alone.q_actual, rtol=0, atol=1e-13)
        np.testing.assert_allclose(lockstep.qd_actual, alone.qd_actual, rtol=0, atol=1e-11)
        np.testing.assert_allclose(lockstep.tau, alone.tau, rtol=1e-12, atol=1e-12)


def test_lockstep_delays_and_encoders_per_run(robot, moving):
    """Delays act on every run; each run reads its own encoder."""
    from apacc.servo.conditions import Encoder

    piece = Trajectory(q=moving.q[:2], qd=moving.qd[:2], name="piece")
    for options in ({"delay_ticks": 1}, {"compute_delay": 3e-4}):
        encoders = (Encoder(bits=12, seed=1), None)
        both = run_closed_loops(piece, (JointPD(robot), JointPD(robot)), robot,
                                labels=("coarse", "exact"), encoders=encoders, **options)
        coarse = run_closed_loop(piece, JointPD(robot), robot, encoder=Encoder(bits=12, seed=1),
                                 **options)
        exact = run_closed_loop(piece, JointPD(robot), robot, **options)
        np.testing.assert_allclose(both[0].q_actual, coarse.q_actual, rtol=0, atol=1e-13)
        np.testing.assert_allclose(both[1].q_actual, exact.q_actual, rtol=0, atol=1e-13)
        assert np.max(np.abs(both[0].q_actual - both[1].q_actual)) > 1e-6


def test_lockstep_needs_a_label_and_an_encoder_per_controller(robot, moving):
    with pytest.raises(ApaccError, match="2 controllers need as many labels"):
        run_closed_loops(moving, (JointPD(robot), JointPD(robot)), robot, labels=("a",))
