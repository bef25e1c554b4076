"""The Robot model: the PUMA 560 table of issue 4, validation of bad parameters, value semantics."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from apacc.dynamics import Robot, puma560
from apacc.errors import ApaccError


def test_puma560_is_the_issue_table(puma):
    assert puma.n == 6
    assert puma.g == 9.81
    np.testing.assert_array_equal(puma.a, [0, 0.4318, 0.0203, 0, 0, 0])
    np.testing.assert_array_equal(
        puma.alpha, [math.pi / 2, 0, -math.pi / 2, math.pi / 2, -math.pi / 2, 0]
    )
    np.testing.assert_array_equal(puma.d, [0.67183, 0, 0.15005, 0.4318, 0, 0])
    np.testing.assert_array_equal(puma.m, [0, 17.4, 4.8, 0.82, 0.34, 0.09])
    np.testing.assert_array_equal(
        puma.rbar,
        [
            [0, 0, 0],
            [-0.3638, 0.006, 0.2275],
            [-0.0203, -0.0141, 0.070],
            [0, 0.019, 0],
            [0, 0, 0],
            [0, 0, 0.032],
        ],
    )
    diagonals = [
        [0, 0.35, 0],
        [0.13, 0.524, 0.539],
        [0.066, 0.086, 0.0125],
        [1.8e-3, 1.3e-3, 1.8e-3],
        [0.3e-3, 0.4e-3, 0.3e-3],
        [0.15e-3, 0.15e-3, 0.04e-3],
    ]
    for inertia, diagonal in zip(puma.inertia, diagonals, strict=True):
        np.testing.assert_array_equal(inertia, np.diag(diagonal))


def _fields(**changes):
    fields = dict(
        a=[0.0, 1.0],
        alpha=[0.0, 0.0],
        d=[0.0, 0.0],
        m=[1.0, 1.0],
        rbar=np.zeros((2, 3)),
        inertia=np.array([np.eye(3), np.eye(3)]),
    )
    fields.update(changes)
    return fields


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        (dict(alpha=[0.0]), r"robot: alpha has shape \(1,\), expected \(2,\)"),
        (dict(rbar=np.zeros((2, 2))), r"robot: rbar has shape \(2, 2\), expected \(2, 3\)"),
        (dict(inertia=np.zeros((2, 3))), r"robot: inertia has shape"),
        (dict(m=[1.0, -1.0]), "robot: a link mass is negative"),
        (dict(d=[0.0, math.nan]), "robot: d has a value that is not finite"),
        (
            dict(inertia=np.array([np.eye(3), [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]])),
            "robot: an inertia tensor is not symmetric",
        ),
        (dict(a=[]), "robot: a must be a non-empty vector"),
        (dict(g=math.inf), "robot: g is not finite"),
    ],
)
def test_bad_parameters_are_apacc_errors(changes, message):
    with pytest.raises(ApaccError, match=message):
        Robot(**_fields(**changes))


def test_arrays_are_read_only_float_copies():
    lengths = [0.0, 1.0]
    robot = Robot(**_fields(a=lengths))
    lengths[1] = 5.0
    assert robot.a[1] == 1.0
    assert robot.a.dtype == np.float64
    with pytest.raises(ValueError):
        robot.m[0] = 2.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        robot.g = 0.0


def test_equality_and_hash_compare_values(puma):
    twin = puma560()
    assert twin == puma and hash(twin) == hash(puma)
    weightless = dataclasses.replace(puma, g=0.0)
    assert weightless != puma
    assert weightless.g == 0.0 and weightless.n == 6
    assert len({puma, twin, weightless}) == 2
