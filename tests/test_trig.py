"""The kernel's vectorisable sin and cos against the C library's."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from rotorlab.dynamics.trig import MAX_ACCURATE_RAD, sincos, sincos_array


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
