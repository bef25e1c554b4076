"""Robot descriptions: the TOML format, its one-line errors and the built-ins
(docs/robots.md)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from apacc.dynamics import lagrange_euler, puma560, rne
from apacc.errors import ApaccError
from apacc.robots import Description, builtin_names, load_description, parse_description
from apacc.robots.description import float3

MINIMAL = """
name = "one"
[[link]]
mass = 1.0
com = [0.1, 0.0, 0.0]
inertia = [0.01, 0.02, 0.03]
"""


def test_the_builtins_are_there_and_cite_their_source():
    assert builtin_names() == ["panda", "puma560", "stanford"]
    for name in builtin_names():
        description = load_description(name)
        assert description.source and description.title
        assert description.n == (7 if name == "panda" else 6)


def test_puma560_description_is_the_example_model():
    description = load_description("puma560")
    q = np.random.default_rng(1).uniform(-3, 3, (50, 6))
    bare = description.robot(friction=False, armature=False)
    np.testing.assert_array_equal(rne(bare, q, q, q), rne(puma560(), q, q, q))
    assert description.has_friction and description.has_armature


def test_stanford_joint_3_slides_and_panda_is_modified_dh():
    assert load_description("stanford").joints == "RRPRRR"
    panda = load_description("panda")
    assert panda.convention == "modified" and panda.joints == "R" * 7
    assert panda.limits("tau_max").tolist() == [87.0] * 4 + [12.0] * 3


@pytest.mark.parametrize("name", ["puma560", "stanford", "panda"])
@pytest.mark.parametrize("terms", [(False, False), (True, True)])
def test_each_builtin_rne_equals_lagrange_euler(name, terms):
    robot = load_description(name).robot(*terms)
    rng = np.random.default_rng(7)
    q, qd, qdd = (rng.uniform(-2, 2, (200, robot.n)) for _ in range(3))
    expected = lagrange_euler(robot, q, qd, qdd)
    scale = np.max(np.abs(expected), axis=1, keepdims=True)
    assert np.all(np.abs(rne(robot, q, qd, qdd) - expected) <= 1e-10 * scale)


def test_round_trip_through_the_metadata_form():
    for name in builtin_names():
        description = load_description(name)
        again = Description.from_dict(description.to_dict())
        assert again == dataclasses.replace(description, origin=again.origin)


def test_payload_and_chain_form():
    text = MINIMAL + "[payload]\nmass = 2.0\ncom = [0.0, 0.0, 0.1]\n"
    described = parse_description(text, "p.toml")
    assert described.robot().m[0] == pytest.approx(3.0)
    assert described.robot(payload=False).m[0] == pytest.approx(1.0)
    chain = parse_description('convention = "chain"\n' + MINIMAL.replace(
        "mass = 1.0", "mass = 1.0\nxyz = [0, 0, 0.5]\nrpy = [0.1, 0.2, 0.3]\naxis = [0, 1, 1]"),
        "c.toml").robot()
    np.testing.assert_allclose(np.linalg.norm(chain.axis[0]), 1.0)


@pytest.mark.parametrize("text, message", [
    ("name = \n", r"c\.toml:1:8: error: "),
    ("[[link]]\nmass = -1\n", r"c\.toml: error: link\[1\]\.mass: must be >= 0"),
    ("[[link]]\nmass = 1\nmas = 2\n", r"link\[1\]\.mas: unknown field"),
    ("[[link]]\n", r"link\[1\]\.mass: is missing"),
    ("x = 1\n", r"^c\.toml: error: x: unknown field"),
    ("convention = 'dh'\n[[link]]\nmass = 1\n", r"convention: must be one of"),
    ("[[link]]\nmass = 1\njoint = 'ball'\n", r"link\[1\]\.joint: must be revolute or "),
    ("[[link]]\nmass = 1\ncom = [1, 2]\n", r"link\[1\]\.com: must be 3 finite numbers"),
    ("[[link]]\nmass = 1\ninertia = [1, 2, 3, 0.5, 9, 0]\n", r"negative principal moment"),
    ("[[link]]\nmass = 1\nalpha = 'pie/2'\n", r"alpha: an angle is a number \(rad\) or k\*pi/m"),
    ("[[link]]\nmass = 1\nq_min = 2\nq_max = 1\n", r"link\[1\]\.q_min: is above q_max"),
    ("[[link]]\nmass = 1\nxyz = [0, 0, 0]\n", r"link\[1\]\.xyz: unknown field"),
    ("", r"link: an arm needs at least one \[\[link\]\] table"),
])
def test_bad_descriptions_are_one_line_errors(text, message):
    with pytest.raises(ApaccError, match=message) as caught:
        parse_description(text, "c.toml")
    assert "\n" not in caught.value.message


def test_missing_file_names_the_builtins(tmp_path):
    with pytest.raises(ApaccError, match="built-ins: panda, puma560, stanford"):
        load_description(str(tmp_path / "nope.toml"))


def test_float3_gives_three_python_floats():
    point = float3(np.array([1, 2.5, -3], dtype=np.float32))
    assert point == (1.0, 2.5, -3.0)
    assert all(type(x) is float for x in point)
    with pytest.raises(ValueError):
        float3([1.0, 2.0])
