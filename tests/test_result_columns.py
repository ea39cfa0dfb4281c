"""The derived columns of a result (Canal's result16.csv holds them): world velocities and
Euler rates, computed for all rows at once, are the textbook matrices' products row by row."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from rotorlab.output.result import Result
from rotorlab.rotation import euler_rate_matrix, euler_to_rotation


def _rows(n: int, seed: int, max_pitch: float = 1.4):
    rng = np.random.default_rng(seed)
    euler = np.column_stack(
        [rng.uniform(-np.pi, np.pi, n), rng.uniform(-max_pitch, max_pitch, n), rng.uniform(-np.pi, np.pi, n)]
    )
    v_b, w_b = rng.normal(size=(n, 3)) * 5, rng.normal(size=(n, 3)) * 3
    return SimpleNamespace(euler=euler, velocity_b=v_b, rates_b=w_b, t=np.arange(n))


@pytest.mark.parametrize("seed", range(4))
def test_world_velocity_is_r_v_b_row_by_row(seed):
    r = _rows(500, seed)
    expect = np.array([euler_to_rotation(*e) @ v for e, v in zip(r.euler, r.velocity_b, strict=True)])
    np.testing.assert_allclose(Result.velocity_w.fget(r), expect, rtol=1e-13, atol=1e-13)


@pytest.mark.parametrize("seed", range(4))
def test_euler_rates_are_t_omega_b_row_by_row(seed):
    r = _rows(500, seed)
    expect = np.array([euler_rate_matrix(e[0], e[1]) @ w for e, w in zip(r.euler, r.rates_b, strict=True)])
    np.testing.assert_allclose(Result.euler_rates.fget(r), expect, rtol=1e-12, atol=1e-12)


def test_euler_rates_of_a_roll_rate_alone_level_flight_are_the_roll_rate():
    r = SimpleNamespace(euler=np.zeros((1, 3)), rates_b=np.array([[0.7, 0.0, 0.0]]), t=np.arange(1))
    np.testing.assert_array_equal(Result.euler_rates.fget(r), [[0.7, 0.0, 0.0]])
