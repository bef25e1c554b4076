"""Loop conditions (apacc/servo/conditions.py, docs/servo.md "Conditions"): the plant that
differs from the model, quantised and noisy encoders, the one-tick delay, and `apacc loop`
for any description."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from apacc.cli import main
from apacc.dynamics import mass_matrix, rne
from apacc.errors import ApaccError
from apacc.robots import load_description
from apacc.servo import run_closed_loop
from apacc.servo.conditions import Conditions, Encoder, plant_model
from apacc.servo.trajectory import Trajectory, robot_trajectory


def test_plant_model_scales_masses_and_adds_the_payload():
    puma = load_description("puma560")
    nominal = puma.robot(friction=False, armature=False)
    heavier = plant_model(puma, 1.1, friction=False, armature=False)
    q = np.random.default_rng(0).uniform(-2, 2, (10, 6))
    np.testing.assert_allclose(mass_matrix(heavier, q), 1.1 * mass_matrix(nominal, q),
                               rtol=1e-12, atol=1e-14)
    loaded = plant_model(puma, 1.0, 2.0, (0, 0, 0.1), friction=False, armature=False)
    assert loaded.m[5] == pytest.approx(2.09)
    rough = plant_model(puma, friction=True, armature=False)
    qd = np.ones(6)
    np.testing.assert_allclose(rne(rough, q[0], qd, 0 * qd) - rne(nominal, q[0], qd, 0 * qd),
                               puma.column("viscous") + puma.column("coulomb"), rtol=1e-12)
    with pytest.raises(ApaccError, match="mass scale must be > 0"):
        plant_model(puma, 0.0)


def test_encoder_quantises_to_its_resolution_and_noise_is_seeded():
    encoder = Encoder(bits=16)
    q, qd = encoder.read(np.array([0.1, -1.0]), np.array([0.5, 0.5]))
    step = 2 * math.pi / 2**16
    assert np.all(np.abs(q - np.array([0.1, -1.0])) <= step / 2)
    np.testing.assert_allclose(q / step, np.round(q / step), atol=1e-9)
    assert qd.tolist() == [0.5, 0.5]
    noisy = [Encoder(noise=1e-3, seed=4).read(np.zeros(3), np.zeros(3))[0] for _ in range(2)]
    np.testing.assert_array_equal(noisy[0], noisy[1])
    assert np.any(noisy[0] != 0)
    with pytest.raises(ApaccError, match="bits must be 2 .. 52"):
        Encoder(bits=1)


def test_one_tick_delay_holds_the_previous_torque():
    description = load_description("stanford")
    robot = description.robot(friction=False, armature=False)
    trajectory = robot_trajectory(description)
    short = Trajectory(q=trajectory.q[:2], qd=trajectory.qd[:2], name="short")
    commands = []

    def controller(tick, q, qd, setpoint):
        tau = np.full(6, float(tick))
        commands.append(tau)
        return tau

    late = run_closed_loop(short, controller, robot, delay_ticks=1)
    assert late.tau[0].tolist() == [0.0] * 6 and late.tau[5].tolist() == [4.0] * 6


def test_conditions_describe_themselves():
    assert Conditions().describe() == "perfect model"
    text = Conditions(1.1, 2.0, True, 16).describe()
    assert text == "plant masses x1.1, unknown 2 kg payload, friction in the plant, 16-bit encoders"


def test_apacc_loop_runs_any_description_under_conditions(tmp_path, capsys):
    out = tmp_path / "loop.json"
    code = main(["loop", "--robot", "panda", "--ticks", "28", "--mass-scale", "1.1",
                 "--payload", "1", "--plant-friction", "--encoder-bits", "16",
                 "--delay-ticks", "1", "--saturate", "--json", str(out)])
    assert code == 0
    report = json.loads(out.read_text())
    assert report["robot"] == "panda" and report["ticks"] == 28
    assert report["conditions"].startswith("plant masses x1.1")
    assert report["torque_limit"] == [87.0] * 4 + [12.0] * 3
    assert report["error_ratio_pd_to_computed_torque"] > 0
    assert "PD / computed torque" in capsys.readouterr().out


def test_apacc_loop_rejects_a_plant_of_another_size(capsys):
    assert main(["loop", "--robot", "puma560", "--plant", "panda", "--ticks", "28"]) == 1
    assert "7 joints; the model has 6" in capsys.readouterr().err


def test_a_plant_that_diverges_is_one_clear_error(tmp_path, capsys):
    """The PUMA's wrist with Coulomb friction and no armature is too stiff for the 1 ms
    step: its state left float32 within a few ticks, and the loop ended in a machine
    fault with a numpy RuntimeWarning; now it is one line naming the tick, exit 1."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        code = main(["loop", "--ticks", "56", "--plant-friction"])
    err = capsys.readouterr().err
    assert code == 1
    assert "closed loop: the plant's state is beyond float32 at tick" in err
    assert "Traceback" not in err and "fault" not in err
