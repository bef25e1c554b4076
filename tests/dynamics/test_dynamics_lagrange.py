"""Lagrange-Euler (Eqs. 1-2) against Newton-Euler (Eqs. 3-9), and the structure of D, H, G."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from apacc.dynamics import (
    coriolis_coefficients_le,
    coriolis_le,
    gravity_le,
    kinetic_energy,
    lagrange_euler,
    mass_matrix,
    mass_matrix_le,
    potential_energy,
    rne,
)

TOLERANCE = 1e-10
seeds = st.integers(0, 2**32 - 1)


def assert_close_to_scale(actual, expected, tolerance=TOLERANCE):
    """|actual - expected| <= tolerance * (largest |expected| of the same state), per state."""
    expected = np.atleast_2d(expected)
    scale = np.max(np.abs(expected), axis=-1, keepdims=True)
    error = np.abs(np.atleast_2d(actual) - expected)
    assert np.all(error <= tolerance * scale), float(np.max(error / scale))


def test_puma_rne_equals_lagrange_euler_on_1000_states(puma, make_states):
    q, qd, qdd = make_states(10, 6, 1000)
    assert_close_to_scale(lagrange_euler(puma, q, qd, qdd), rne(puma, q, qd, qdd))


def test_puma_terms_separately(puma, make_states):
    """Each of D qdd, H and G is matched by the rne call that isolates it."""
    q, qd, qdd = make_states(11, 6, 200)
    zero = np.zeros_like(q)
    d_qdd = np.einsum("zik,zk->zi", mass_matrix_le(puma, q), qdd)
    assert_close_to_scale(d_qdd, rne(puma, q, zero, qdd, gravity=0.0))
    assert_close_to_scale(coriolis_le(puma, q, qd), rne(puma, q, qd, zero, gravity=0.0))
    assert_close_to_scale(gravity_le(puma, q), rne(puma, q, zero, zero))


@settings(max_examples=40, deadline=None)
@given(seed=seeds)
def test_random_arms_rne_equals_lagrange_euler(make_robot, make_states, seed):
    robot = make_robot(seed)
    q, qd, qdd = make_states(seed, robot.n, 20)
    assert_close_to_scale(lagrange_euler(robot, q, qd, qdd), rne(robot, q, qd, qdd))
    tilted = np.random.default_rng(seed).normal(size=3) * 9.81
    assert_close_to_scale(
        lagrange_euler(robot, q, qd, qdd, gravity=tilted), rne(robot, q, qd, qdd, gravity=tilted)
    )


def test_mass_matrix_from_unit_vector_rne_calls(puma, make_states):
    """Column k of D is rne(q, 0, e_k) with gravity off, called here one unit vector at a time."""
    q, _, _ = make_states(12, 6, 100)
    columns = [rne(puma, q, np.zeros(6), np.eye(6)[k], gravity=0.0) for k in range(6)]
    from_rne = np.stack(columns, axis=-1)
    from_le = mass_matrix_le(puma, q)
    np.testing.assert_allclose(from_rne, from_le, rtol=0, atol=TOLERANCE * np.max(np.abs(from_le)))
    np.testing.assert_allclose(mass_matrix(puma, q), from_rne, rtol=0, atol=1e-14)


@settings(max_examples=25, deadline=None)
@given(seed=seeds)
def test_mass_matrix_is_symmetric_positive_definite(make_robot, make_states, seed):
    robot = make_robot(seed)
    q, _, _ = make_states(seed, robot.n, 10)
    d = mass_matrix_le(robot, q)
    np.testing.assert_allclose(d, np.swapaxes(d, 1, 2), rtol=0, atol=1e-13 * np.max(np.abs(d)))
    assert np.all(np.linalg.eigvalsh(d) > 0)
    np.testing.assert_allclose(mass_matrix(robot, q), d, rtol=0, atol=1e-10 * np.max(np.abs(d)))


def test_puma_mass_matrix_is_positive_definite(puma, make_states):
    q, _, _ = make_states(13, 6, 1000)
    assert np.all(np.linalg.eigvalsh(mass_matrix_le(puma, q)) > 0)


def _numerical_gradient(function, q, step=1e-6):
    """d function / d q_m by central differences: a list over m (test oracle only)."""
    gradient = []
    for m in range(q.shape[-1]):
        shift = np.zeros_like(q)
        shift[..., m] = step
        gradient.append((function(q + shift) - function(q - shift)) / (2 * step))
    return gradient


@settings(max_examples=15, deadline=None)
@given(seed=seeds)
def test_coriolis_coefficients_are_christoffel_symbols(make_robot, make_states, seed):
    """h_ikm = (dD_ik/dq_m + dD_im/dq_k - dD_km/dq_i) / 2, symmetric in k, m; h_iii = 0."""
    robot = make_robot(seed)
    q, _, _ = make_states(seed, robot.n, 3)
    h = coriolis_coefficients_le(robot, q)
    dd = np.stack(_numerical_gradient(lambda x: mass_matrix_le(robot, x), q), axis=-1)
    christoffel = 0.5 * (dd + np.swapaxes(dd, 2, 3) - np.transpose(dd, (0, 3, 1, 2)))
    scale = np.max(np.abs(mass_matrix_le(robot, q)))
    np.testing.assert_allclose(h, christoffel, rtol=0, atol=1e-7 * scale)
    np.testing.assert_allclose(h, np.swapaxes(h, 2, 3), rtol=0, atol=1e-14 * scale)
    diagonal = np.einsum("ziii->zi", h)
    np.testing.assert_allclose(diagonal, 0.0, rtol=0, atol=1e-14 * scale)


def test_coriolis_is_passive(puma, make_states):
    """qd^T H = qd^T Ddot qd / 2 (D - 2C skew): H does no work beyond the change of D."""
    q, qd, _ = make_states(14, 6, 20)
    dd = np.stack(_numerical_gradient(lambda x: mass_matrix_le(puma, x), q), axis=-1)
    d_dot = np.einsum("zikm,zm->zik", dd, qd)
    power = np.einsum("zi,zi->z", qd, coriolis_le(puma, q, qd))
    expected = 0.5 * np.einsum("zi,zik,zk->z", qd, d_dot, qd)
    np.testing.assert_allclose(power, expected, rtol=1e-7, atol=1e-9)


def test_gravity_is_the_gradient_of_potential_energy(puma, make_states):
    q, _, _ = make_states(15, 6, 50)
    gradient = np.stack(_numerical_gradient(lambda x: potential_energy(puma, x), q), axis=-1)
    np.testing.assert_allclose(gravity_le(puma, q), gradient, rtol=0, atol=1e-7)
    np.testing.assert_allclose(rne(puma, q, np.zeros(6), np.zeros(6)), gradient, atol=1e-7)


@settings(max_examples=20, deadline=None)
@given(seed=seeds)
def test_kinetic_energy_is_the_mass_matrix_quadratic_form(make_robot, make_states, seed):
    robot = make_robot(seed)
    q, qd, _ = make_states(seed, robot.n, 10)
    expected = 0.5 * np.einsum("zi,zik,zk->z", qd, mass_matrix(robot, q), qd)
    np.testing.assert_allclose(kinetic_energy(robot, q, qd), expected, rtol=1e-12)
    assert kinetic_energy(robot, q[0], qd[0]).shape == ()


def test_shapes_of_single_and_batched_calls(puma, make_states):
    q, qd, qdd = make_states(16, 6, 4)
    assert mass_matrix_le(puma, q[0]).shape == (6, 6)
    assert mass_matrix_le(puma, q).shape == (4, 6, 6)
    assert coriolis_coefficients_le(puma, q[0]).shape == (6, 6, 6)
    assert coriolis_le(puma, q, qd).shape == (4, 6)
    assert gravity_le(puma, q[1]).shape == (6,)
    assert lagrange_euler(puma, q[2], qd[2], qdd[2]).shape == (6,)
    assert potential_energy(puma, q).shape == (4,)
