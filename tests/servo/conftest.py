"""Shared fixtures of the servo tests: the PUMA 560 and short pieces of the default motion."""

from __future__ import annotations

import pytest

from apacc.dynamics import puma560
from apacc.servo.trajectory import Trajectory, default_trajectory


@pytest.fixture(scope="session")
def robot():
    return puma560()


@pytest.fixture(scope="session")
def default():
    return default_trajectory()


@pytest.fixture(scope="session")
def moving(default):
    """Two set-point periods (56 ticks) in the middle of the first move, at full speed."""
    return Trajectory(q=default.q[20:23], qd=default.qd[20:23], name="moving")
