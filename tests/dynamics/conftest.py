"""Shared fixtures for the reference-dynamics tests: the PUMA 560, random arms, random states."""

from __future__ import annotations

import numpy as np
import pytest

from apacc.dynamics import Robot, puma560


def random_robot(seed: int, n: int | None = None) -> Robot:
    """A physically valid random all-revolute arm: any DH geometry, positive masses, full
    (non-diagonal) inertia tensors whose principal moments satisfy the triangle inequality."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 8)) if n is None else n
    inertia = []
    for _ in range(n):
        second_moments = rng.uniform(0.01, 0.5, 3)
        principal = second_moments.sum() - second_moments
        axes, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        inertia.append(axes @ np.diag(principal) @ axes.T)
    return Robot(
        a=rng.uniform(-1.0, 1.0, n),
        alpha=rng.uniform(-np.pi, np.pi, n),
        d=rng.uniform(-1.0, 1.0, n),
        m=rng.uniform(0.1, 5.0, n),
        rbar=rng.uniform(-0.5, 0.5, (n, 3)),
        inertia=np.array(inertia),
        g=float(rng.uniform(1.0, 20.0)),
        name=f"random-{seed}",
    )


def random_states(seed: int, n: int, count: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """count random (q, qd, qdd) rows: q in [-pi, pi], qd in [-3, 3], qdd in [-10, 10]."""
    rng = np.random.default_rng(seed)
    return (
        rng.uniform(-np.pi, np.pi, (count, n)),
        rng.uniform(-3.0, 3.0, (count, n)),
        rng.uniform(-10.0, 10.0, (count, n)),
    )


@pytest.fixture(scope="session")
def puma() -> Robot:
    return puma560()


@pytest.fixture(scope="session")
def make_robot():
    return random_robot


@pytest.fixture(scope="session")
def make_states():
    return random_states
