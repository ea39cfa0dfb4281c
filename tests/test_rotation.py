"""The attitude convention (docs/model.md section 1): R = Rz(psi) Ry(theta) Rx(phi), z up."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from rotorlab.rotation import (
    enu_flu_to_ned_frd_matrix,
    euler_rate_matrix,
    euler_rate_matrix_inverse,
    euler_to_quaternion,
    euler_to_rotation,
    quaternion_rate,
    quaternion_to_euler,
    quaternion_to_rotation,
    rotation_to_euler,
)

angle = st.floats(-math.pi, math.pi)
# away from gimbal lock: |theta| < 89 deg
pitch = st.floats(-math.radians(89.0), math.radians(89.0))
quat = st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4).filter(
    lambda q: np.linalg.norm(q) > 1e-3
)


def _rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _hat(w):
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


@settings(max_examples=200, deadline=None)
@given(angle, angle, angle)
def test_euler_rotation_is_zyx_product_and_orthonormal(phi, theta, psi):
    R = euler_to_rotation(phi, theta, psi)
    np.testing.assert_allclose(R, _rz(psi) @ _ry(theta) @ _rx(phi), atol=1e-14)
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-14)
    assert abs(np.linalg.det(R) - 1.0) < 1e-13


@settings(max_examples=200, deadline=None)
@given(quat)
def test_quaternion_rotation_orthonormal(q):
    R = quaternion_to_rotation(np.array(q))
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-13)
    assert abs(np.linalg.det(R) - 1.0) < 1e-13
    # q and -q are the same rotation; R rotates by 2 acos(q0) about (q1, q2, q3)
    np.testing.assert_allclose(quaternion_to_rotation(-np.array(q)), R, atol=1e-14)
    qn = np.array(q) / np.linalg.norm(q)
    axis = qn[1:]
    if np.linalg.norm(axis) > 1e-6:
        np.testing.assert_allclose(R @ axis, axis, atol=1e-12)
        assert math.isclose(np.trace(R), 1.0 + 2.0 * math.cos(2.0 * math.acos(np.clip(qn[0], -1, 1))),
                            abs_tol=1e-12)


@settings(max_examples=200, deadline=None)
@given(angle, pitch, angle)
def test_euler_quaternion_round_trip(phi, theta, psi):
    q = euler_to_quaternion(phi, theta, psi)
    assert abs(np.linalg.norm(q) - 1.0) < 1e-14
    assert q[0] >= 0.0
    e = quaternion_to_euler(q)
    # compare as rotations (angles at +-pi are the same); and as angles where unambiguous
    np.testing.assert_allclose(euler_to_rotation(*e), euler_to_rotation(phi, theta, psi), atol=1e-12)
    wrap = lambda a: (a + math.pi) % (2 * math.pi) - math.pi  # noqa: E731
    for got, want in zip(e, (phi, theta, psi), strict=True):
        assert abs(wrap(got - want)) < 1e-9 / max(1e-3, math.cos(theta))
    e2 = rotation_to_euler(euler_to_rotation(phi, theta, psi))
    np.testing.assert_allclose(euler_to_rotation(*e2), euler_to_rotation(phi, theta, psi), atol=1e-12)


@settings(max_examples=200, deadline=None)
@given(angle, pitch, angle)
def test_rotation_from_quaternion_equals_rotation_from_euler(phi, theta, psi):
    q = euler_to_quaternion(phi, theta, psi)
    np.testing.assert_allclose(quaternion_to_rotation(q), euler_to_rotation(phi, theta, psi), atol=1e-14)


@settings(max_examples=200, deadline=None)
@given(angle, pitch)
def test_euler_rate_matrix_and_its_inverse(phi, theta):
    T = euler_rate_matrix(phi, theta)
    W = euler_rate_matrix_inverse(phi, theta)
    scale = 1.0 / math.cos(theta) ** 2
    np.testing.assert_allclose(T @ W, np.eye(3), atol=1e-13 * scale)
    np.testing.assert_allclose(W @ T, np.eye(3), atol=1e-13 * scale)
    # lecture eq 7 written out
    sf, cf, tt, ct = math.sin(phi), math.cos(phi), math.tan(theta), math.cos(theta)
    np.testing.assert_allclose(T, [[1, sf * tt, cf * tt], [0, cf, -sf], [0, sf / ct, cf / ct]],
                               atol=1e-12 * scale)


@settings(max_examples=100, deadline=None)
@given(angle, pitch, angle, st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3))
def test_euler_rates_are_the_body_rates_kinematics(phi, theta, psi, w):
    """R_dot = R [omega_b]x when Theta_dot = T(Theta) omega_b (checked by finite difference)."""
    w = np.array(w)
    e = np.array([phi, theta, psi])
    ed = euler_rate_matrix(phi, theta) @ w
    h = 1e-6 * math.cos(theta)
    Rd = (euler_to_rotation(*(e + h * ed)) - euler_to_rotation(*(e - h * ed))) / (2 * h)
    R = euler_to_rotation(*e)
    np.testing.assert_allclose(Rd, R @ _hat(w), atol=1e-6 * (1 + np.abs(w).max()) / math.cos(theta) ** 2)


@settings(max_examples=100, deadline=None)
@given(quat, st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3))
def test_quaternion_rate_is_the_body_rates_kinematics(q, w):
    """q_dot = q (x) [0, omega_b] / 2 gives R_dot = R [omega_b]x and keeps |q| (q_dot . q = 0)."""
    q = np.array(q) / np.linalg.norm(q)
    w = np.array(w)
    qd = quaternion_rate(q, w)
    assert abs(qd @ q) < 1e-14
    h = 1e-6
    Rd = (quaternion_to_rotation(q + h * qd) - quaternion_to_rotation(q - h * qd)) / (2 * h)
    np.testing.assert_allclose(Rd, quaternion_to_rotation(q) @ _hat(w), atol=1e-7 * (1 + np.abs(w).max()))


def test_rotation_signs_of_the_convention():
    """Right-handed about z-up axes: +phi lifts the left side, +theta dips the nose, +psi turns left."""
    R = euler_to_rotation(0.1, 0.0, 0.0)
    assert R[2, 1] > 0  # body y (left) gains a +z world component
    R = euler_to_rotation(0.0, 0.1, 0.0)
    assert R[2, 0] < 0  # positive pitch puts the nose (body x) down in a z-up world
    R = euler_to_rotation(0.0, 0.0, 0.1)
    assert R[1, 0] > 0  # positive yaw turns the nose toward +y (left, West)


def test_enu_flu_to_ned_frd_is_an_involution_and_a_reflection_pair():
    M = enu_flu_to_ned_frd_matrix()
    np.testing.assert_array_equal(M @ M, np.eye(3))
    assert np.linalg.det(M) == 1.0  # two flips: still a proper rotation (pi about x)
    np.testing.assert_allclose(M, _rx(math.pi), atol=1e-15)
