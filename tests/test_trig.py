"""The kernel's vectorisable sin and cos against the C library's."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from rotorlab.dynamics.trig import (
    MAX_ACCURATE_RAD,
    SMALL_ANGLE_RAD,
    asin_array,
    atan2_array,
    rotate_trig_array,
    sincos,
    sincos_array,
    sincos_small_array,
)


def test_within_one_rounding_of_the_c_library():
    """1e6 angles over [-1e4, 1e4] rad: within 2.3e-16 absolute (one rounding at |x| ~ 1)."""
    x = np.random.default_rng(1).uniform(-1e4, 1e4, 1_000_000)
    s, c = np.empty_like(x), np.empty_like(x)
    sincos_array(x, s, c)
    assert np.max(np.abs(s - np.sin(x))) <= 2.3e-16
    assert np.max(np.abs(c - np.cos(x))) <= 2.3e-16


def test_large_angles_lose_only_a_few_bits():
    x = np.random.default_rng(2).uniform(-MAX_ACCURATE_RAD, MAX_ACCURATE_RAD, 1_000_000)
    s, c = np.empty_like(x), np.empty_like(x)
    sincos_array(x, s, c)
    assert np.max(np.abs(s - np.sin(x))) <= 3e-15
    assert np.max(np.abs(c - np.cos(x))) <= 3e-15


@given(st.floats(-1e4, 1e4, allow_nan=False))
def test_every_quadrant_and_pythagoras(angle):
    s, c = np.empty(1), np.empty(1)
    sincos_array(np.array([angle]), s, c)
    assert abs(s[0] - np.sin(angle)) <= 4e-16
    assert abs(c[0] - np.cos(angle)) <= 4e-16
    assert abs(s[0] ** 2 + c[0] ** 2 - 1.0) <= 1e-15


def test_complex_arguments_take_numpy():
    """Complex-step differentiation: the derivative of sin at x is cos x, exactly."""
    x = 0.7
    s, c = sincos(complex(x, 1e-30))
    assert s.imag / 1e-30 == np.cos(x)
    assert c.imag / 1e-30 == -np.sin(x)


def test_atan2_within_two_units_in_the_last_place():
    """1e6 pairs of each scale: within 2 ulp of the C library's atan2 (asin within 2 ulp too)."""
    rng = np.random.default_rng(3)
    for scale in (1.0, 1e-9, 1e9):
        y = rng.normal(size=1_000_000) * scale
        x = rng.normal(size=1_000_000)
        out = np.empty_like(x)
        atan2_array(y, x, out)
        ref = np.arctan2(y, x)
        assert np.max(np.abs(out - ref) / np.spacing(np.abs(ref))) <= 2.0
    s = rng.uniform(-1.0, 1.0, 1_000_000)
    out = np.empty_like(s)
    asin_array(s, out)
    ref = np.arcsin(s)
    assert np.max(np.abs(out - ref) / np.spacing(np.abs(ref))) <= 2.0


def test_atan2_signed_zeros_axes_and_nan_as_the_c_library():
    y = np.array([0.0, -0.0, 0.0, -0.0, 1.0, -1.0, 0.0, -0.0, 3.0, -3.0, 2.0, np.nan, 1.0])
    x = np.array([0.0, 0.0, -0.0, -0.0, 0.0, -0.0, -1.0, -1.0, -3.0, -3.0, 1e-300, 1.0, np.nan])
    out = np.empty_like(x)
    atan2_array(y, x, out)
    ref = np.arctan2(y, x)
    np.testing.assert_array_equal(np.signbit(out), np.signbit(ref))
    np.testing.assert_allclose(out, ref, rtol=3e-16, atol=0.0)
    s = np.array([1.0, -1.0, 0.0, -0.0, 1.0 - 2.0**-53, 1.5])
    out = np.empty_like(s)
    asin_array(s, out)
    with np.errstate(invalid="ignore"):  # arcsin(1.5) is NaN in both
        np.testing.assert_allclose(out, np.arcsin(s), rtol=3e-16, atol=0.0)


@given(st.floats(-1e6, 1e6, allow_nan=False), st.floats(-1e6, 1e6, allow_nan=False))
def test_atan2_is_the_angle_of_the_point(y, x):
    out = np.empty(1)
    atan2_array(np.array([y]), np.array([x]), out)
    ref = np.arctan2(y, x)
    assert abs(out[0] - ref) <= 2.0 * np.spacing(abs(ref)) or out[0] == ref


def test_small_angles_without_reduction_within_one_rounding():
    """sincos_small on 1e6 angles over [-pi/4, pi/4]: sin d within 1 ulp of the C library's,
    cos d - 1 within 3 ulp of -2 sin(d / 2)^2 (which has no cancellation)."""
    d = np.random.default_rng(4).uniform(-SMALL_ANGLE_RAD, SMALL_ANGLE_RAD, 1_000_000)
    s, cm1 = np.empty_like(d), np.empty_like(d)
    sincos_small_array(d, s, cm1)
    assert np.max(np.abs(s - np.sin(d)) / np.spacing(np.abs(np.sin(d)))) <= 1.0
    reference = -2.0 * np.sin(0.5 * d) ** 2
    assert np.max(np.abs(cm1 - reference) / np.spacing(np.abs(reference))) <= 3.0


def test_angle_addition_within_a_rounding_or_two_of_the_exact_sum():
    """rotate_trig(sin a, cos a, d) against sin and cos of a + d taken exactly (the rounded
    sum and its rounding error e, sin(s + e) = sin s + e cos s to far below a rounding), for
    a up to 1e4 rad and every increment up to SMALL_ANGLE_RAD: within 4e-16."""
    rng = np.random.default_rng(5)
    d = rng.uniform(-SMALL_ANGLE_RAD, SMALL_ANGLE_RAD, 1_000_000)
    for scale in (1.0, 4.0, 1e4):
        a = rng.uniform(-scale, scale, d.size)
        s, c = np.empty_like(a), np.empty_like(a)
        rotate_trig_array(np.sin(a), np.cos(a), d, s, c)
        total = a + d
        e = (a - total) + d
        assert np.max(np.abs(s - (np.sin(total) + e * np.cos(total)))) <= 4e-16
        assert np.max(np.abs(c - (np.cos(total) - e * np.sin(total)))) <= 4e-16
