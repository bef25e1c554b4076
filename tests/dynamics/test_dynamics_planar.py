"""A two-link planar arm against its textbook closed form (a third, hand-derived check).

Spong, Hutchinson and Vidyasagar, "Robot Modeling and Control" (2006), Sec. 7.4.1: links of
length l_i with centre of mass lc_i from joint i, mass m_i and moment of inertia I_i about the
centre of mass (axis normal to the plane), q_1 from the x axis, gravity along -y:

  d11 = m1 lc1^2 + m2 (l1^2 + lc2^2 + 2 l1 lc2 cos q2) + I1 + I2
  d12 = d21 = m2 (lc2^2 + l1 lc2 cos q2) + I2,      d22 = m2 lc2^2 + I2
  h   = -m2 l1 lc2 sin q2
  tau1 = d11 qdd1 + d12 qdd2 + 2 h qd1 qd2 + h qd2^2 + phi1
  tau2 = d21 qdd1 + d22 qdd2 - h qd1^2 + phi2
  phi1 = (m1 lc1 + m2 l1) g cos q1 + m2 lc2 g cos(q1 + q2),   phi2 = m2 lc2 g cos(q1 + q2)

In standard DH (a_i = l_i, alpha_i = d_i = 0) frame i sits at the far end of link i, so the
centre of mass is rbar_i = (lc_i - l_i, 0, 0); gravity along -y is the base acceleration
(0, g, 0).
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from apacc.dynamics import Robot, lagrange_euler, mass_matrix, mass_matrix_le, rne

positive = st.floats(0.1, 3.0)
angle = st.floats(-np.pi, np.pi)
rate = st.floats(-5.0, 5.0)


def planar_arm(l1, l2, lc1, lc2, m1, m2, i1, i2) -> Robot:
    # Inertia about axes other than z cannot act in planar motion: give them arbitrary values.
    return Robot(
        a=[l1, l2],
        alpha=[0.0, 0.0],
        d=[0.0, 0.0],
        m=[m1, m2],
        rbar=[(lc1 - l1, 0.0, 0.0), (lc2 - l2, 0.0, 0.0)],
        inertia=[np.diag([0.7, 0.3, i1]), np.diag([0.2, 0.9, i2])],
        name="planar 2R",
    )


def textbook(params, g, q, qd, qdd):
    l1, _, lc1, lc2, m1, m2, i1, i2 = params
    d11 = m1 * lc1**2 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * np.cos(q[1])) + i1 + i2
    d12 = m2 * (lc2**2 + l1 * lc2 * np.cos(q[1])) + i2
    d22 = m2 * lc2**2 + i2
    h = -m2 * l1 * lc2 * np.sin(q[1])
    phi1 = (m1 * lc1 + m2 * l1) * g * np.cos(q[0]) + m2 * lc2 * g * np.cos(q[0] + q[1])
    phi2 = m2 * lc2 * g * np.cos(q[0] + q[1])
    tau1 = d11 * qdd[0] + d12 * qdd[1] + 2 * h * qd[0] * qd[1] + h * qd[1] ** 2 + phi1
    tau2 = d12 * qdd[0] + d22 * qdd[1] - h * qd[0] ** 2 + phi2
    return np.array([[d11, d12], [d12, d22]]), np.array([tau1, tau2])


@settings(max_examples=60, deadline=None)
@given(
    params=st.tuples(*[positive] * 8),
    g=st.floats(0.0, 20.0),
    q=st.tuples(angle, angle),
    qd=st.tuples(rate, rate),
    qdd=st.tuples(rate, rate),
)
def test_two_link_arm_matches_closed_form(params, g, q, qd, qdd):
    robot = planar_arm(*params)
    d_expected, tau_expected = textbook(params, g, q, qd, qdd)
    scale = max(1.0, float(np.max(np.abs(tau_expected))))
    for formulation in (rne, lagrange_euler):
        tau = formulation(robot, q, qd, qdd, gravity=[0.0, g, 0.0])
        np.testing.assert_allclose(tau, tau_expected, rtol=0, atol=1e-12 * scale)
    for mass in (mass_matrix, mass_matrix_le):
        np.testing.assert_allclose(mass(robot, q), d_expected, rtol=1e-12, atol=1e-14)


def test_gravity_along_base_z_does_not_load_a_horizontal_arm():
    robot = planar_arm(1.0, 0.8, 0.5, 0.4, 2.0, 1.5, 0.1, 0.05)
    assert np.allclose(rne(robot, [0.3, -1.2], [0.0, 0.0], [0.0, 0.0]), 0.0, atol=1e-15)
