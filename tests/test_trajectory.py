"""Tests for rotorlab.scenario.trajectory: closed forms per kind, minimum-snap optimality, yaw, rejection."""

from __future__ import annotations

import math
import tomllib

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import BaseModel, ValidationError

from rotorlab.config import validate
from rotorlab.errors import InputError
from rotorlab.scenario.trajectory import TrajectoryField, parse_trajectory
from rotorlab.scenario.trajectory.base import (
    FOLLOW_MIN_SPEED_M_S,
    TrajectorySample,
    YawFixed,
    YawFollow,
    YawRate,
)
from rotorlab.scenario.trajectory.minimum_snap import MinimumSnap
from rotorlab.scenario.trajectory.periodic import Circle, Lissajous
from rotorlab.scenario.trajectory.waypoints import Waypoints


def pts(*rows: tuple[float, ...]) -> list[dict[str, float]]:
    """Waypoint dicts from ``(t_s, x_m, y_m, z_m[, psi_deg])`` rows."""
    keys = ("t_s", "x_m", "y_m", "z_m", "psi_deg")
    return [dict(zip(keys, r, strict=False)) for r in rows]


POINTS = pts((0.0, 0.0, 0.0, 1.0), (1.0, 1.0, 2.0, 1.0), (3.0, -1.0, 0.5, 2.0), (3.5, 0.0, 0.0, 0.5))

#: one instance of every kind (and interpolation), with their knot times (empty: none)
KINDS = {
    "hold": (Waypoints(interpolation="hold", points=POINTS), [0.0, 1.0, 3.0, 3.5]),
    "linear": (Waypoints(interpolation="linear", points=POINTS), [0.0, 1.0, 3.0, 3.5]),
    "cubic": (Waypoints(interpolation="cubic", points=POINTS), [0.0, 1.0, 3.0, 3.5]),
    "circle": (Circle(centre_m=(1, 2, 3), radius_m=1.5, period_s=4.0, start_s=0.5, ramp_s=2.0), [0.5, 2.5]),
    "circle-noramp": (Circle(centre_m=(0, 0, 1), radius_m=0.7, period_s=3.0, direction="cw"), [0.0]),
    "lissajous": (
        Lissajous(
            centre_m=(0, 0, 1.5),
            amplitude_m=(1.0, 0.5, 0.2),
            frequency_hz=(0.2, 0.4, 0.3),
            phase_deg=(0, 90, 30),
            ramp_s=1.0,
        ),
        [0.0, 1.0],
    ),
    "minimum-snap": (MinimumSnap(points=POINTS), [0.0, 1.0, 3.0, 3.5]),
}


def away_from(knots: list[float], t: np.ndarray, gap: float) -> np.ndarray:
    """The times of ``t`` at least ``gap`` away from every knot."""
    keep = np.ones(t.shape, dtype=bool)
    for k in knots:
        keep &= np.abs(t - k) > gap
    return t[keep]


# ---------------------------------------------------------------- the sample, every kind


@pytest.mark.parametrize("name", list(KINDS))
def test_sample_shapes_and_dtypes(name: str) -> None:
    traj, _ = KINDS[name]
    t = np.linspace(-1.0, 5.0, 37)
    s = traj.sample(t)
    assert isinstance(s, TrajectorySample)
    assert s.pos_w.shape == s.vel_w.shape == s.acc_w.shape == (37, 3)
    assert s.yaw.shape == s.yaw_rate.shape == (37,)
    for a in (s.t_s, s.pos_w, s.vel_w, s.acc_w, s.yaw, s.yaw_rate):
        assert a.dtype == np.float64
        assert np.all(np.isfinite(a))
    one = traj.sample(2.2)
    assert one.pos_w.shape == (1, 3)
    np.testing.assert_allclose(one.pos_w[0], traj.sample(np.array([2.2])).pos_w[0], rtol=0, atol=0)


@pytest.mark.parametrize("name", list(KINDS))
def test_vel_acc_match_numerical_differentiation(name: str) -> None:
    traj, knots = KINDS[name]
    h = 1e-5
    t = away_from(knots, np.random.default_rng(1).uniform(-0.5, 4.0, 200), 10 * h)
    s, sp, sm = traj.sample(t), traj.sample(t + h), traj.sample(t - h)
    vel_fd = (sp.pos_w - sm.pos_w) / (2 * h)
    acc_fd = (sp.vel_w - sm.vel_w) / (2 * h)
    scale_v = max(1.0, np.abs(s.vel_w).max())
    scale_a = max(1.0, np.abs(s.acc_w).max())
    np.testing.assert_allclose(s.vel_w, vel_fd, rtol=0, atol=1e-6 * scale_v)
    np.testing.assert_allclose(s.acc_w, acc_fd, rtol=0, atol=1e-6 * scale_a)


@pytest.mark.parametrize("name", ["hold", "linear", "cubic", "minimum-snap"])
def test_waypoint_kinds_hold_end_points_outside(name: str) -> None:
    traj, _ = KINDS[name]
    s = traj.sample(np.array([-10.0, -1e-9, 3.5, 3.5 + 1e-9, 100.0]))
    np.testing.assert_array_equal(s.pos_w, [[0, 0, 1], [0, 0, 1], [0, 0, 0.5], [0, 0, 0.5], [0, 0, 0.5]])
    np.testing.assert_array_equal(s.vel_w, np.zeros((5, 3)))
    np.testing.assert_array_equal(s.acc_w, np.zeros((5, 3)))


# ---------------------------------------------------------------- waypoints


def test_hold_steps_at_and_between_knots() -> None:
    traj = Waypoints(interpolation="hold", points=POINTS)
    t = np.array([0.0, 0.5, np.nextafter(1.0, 0.0), 1.0, 2.9, 3.0, 3.4, 3.5])
    s = traj.sample(t)
    expected = [
        [0, 0, 1],
        [0, 0, 1],
        [0, 0, 1],
        [1, 2, 1],
        [1, 2, 1],
        [-1, 0.5, 2],
        [-1, 0.5, 2],
        [0, 0, 0.5],
    ]
    np.testing.assert_array_equal(s.pos_w, expected)
    assert not s.vel_w.any() and not s.acc_w.any()


def test_linear_at_and_between_knots() -> None:
    traj = Waypoints(interpolation="linear", points=POINTS)
    s = traj.sample(np.array([0.0, 0.25, 1.0, 2.0, 3.0, 3.25, 3.5]))
    np.testing.assert_allclose(
        s.pos_w,
        [[0, 0, 1], [0.25, 0.5, 1], [1, 2, 1], [0, 1.25, 1.5], [-1, 0.5, 2], [-0.5, 0.25, 1.25], [0, 0, 0.5]],
        rtol=0,
        atol=1e-15,
    )
    # piecewise-constant velocity, the segment starting at a knot owns it; zero at the end
    np.testing.assert_allclose(
        s.vel_w,
        [[1, 2, 0], [1, 2, 0], [-1, -0.75, 0.5], [-1, -0.75, 0.5], [2, -1, -3], [2, -1, -3], [0, 0, 0]],
        rtol=0,
        atol=1e-15,
    )
    assert not s.acc_w.any()


def test_single_point_is_a_constant() -> None:
    for interp in ("hold", "linear"):
        s = Waypoints(interpolation=interp, points=pts((2.0, 1.0, 2.0, 3.0))).sample(
            np.array([0.0, 2.0, 5.0])
        )
        np.testing.assert_array_equal(s.pos_w, [[1, 2, 3]] * 3)
        assert not s.vel_w.any() and not s.acc_w.any()


def test_cubic_passes_knots_clamped_and_c2() -> None:
    traj = Waypoints(interpolation="cubic", points=POINTS)
    knots = np.array([0.0, 1.0, 3.0, 3.5])
    s = traj.sample(knots)
    np.testing.assert_allclose(s.pos_w, [[0, 0, 1], [1, 2, 1], [-1, 0.5, 2], [0, 0, 0.5]], atol=1e-12)
    np.testing.assert_allclose(traj.sample(np.array([0.0, np.nextafter(3.5, 0)])).vel_w, 0.0, atol=1e-9)
    eps = 1e-9
    left, right = traj.sample(knots[1:3] - eps), traj.sample(knots[1:3] + eps)
    np.testing.assert_allclose(left.vel_w, right.vel_w, atol=1e-6)
    np.testing.assert_allclose(left.acc_w, right.acc_w, atol=1e-6)


# ---------------------------------------------------------------- circle


def test_circle_closed_form_radius_speed_and_ramp() -> None:
    c = Circle(centre_m=(1, 2, 3), radius_m=1.5, period_s=4.0, start_s=0.5, phase_deg=30, ramp_s=2.0)
    t = np.linspace(-1.0, 12.0, 2001)
    s = c.sample(t)
    rel = s.pos_w - np.array([1, 2, 3])
    np.testing.assert_allclose(np.hypot(rel[:, 0], rel[:, 1]), 1.5, rtol=1e-14)
    np.testing.assert_allclose(rel[:, 2], 0.0, atol=0)
    speed = np.linalg.norm(s.vel_w, axis=1)
    after = t >= 2.5
    np.testing.assert_allclose(speed[after], 2 * math.pi * 1.5 / 4.0, rtol=1e-12)
    assert c.speed_m_s == pytest.approx(2 * math.pi * 1.5 / 4.0)
    # during the ramp the speed is v (3u^2 - 2u^3), rising from 0; before start it is 0
    u = (t - 0.5) / 2.0
    ramp = (u >= 0) & (u < 1)
    np.testing.assert_allclose(speed[ramp], c.speed_m_s * (3 * u[ramp] ** 2 - 2 * u[ramp] ** 3), atol=1e-12)
    assert np.all(np.diff(speed[ramp]) >= 0)
    assert not s.vel_w[t < 0.5].any() and not s.acc_w[t < 0.5].any()
    # the start point is at the phase angle; after the ramp the circle is delayed by ramp/2
    start = [1 + 1.5 * math.cos(math.pi / 6), 2 + 1.5 * math.sin(math.pi / 6), 3]
    np.testing.assert_allclose(s.pos_w[t <= 0.5], np.broadcast_to(start, (int((t <= 0.5).sum()), 3)))
    theta = math.pi / 6 + 2 * math.pi / 4.0 * (t[after] - 0.5 - 1.0)
    np.testing.assert_allclose(rel[after, 0], 1.5 * np.cos(theta), atol=1e-12)
    np.testing.assert_allclose(rel[after, 1], 1.5 * np.sin(theta), atol=1e-12)
    # centripetal acceleration v^2 / r after the ramp, pointing at the centre
    np.testing.assert_allclose(s.acc_w[after], -rel[after] * (c.speed_m_s**2 / 1.5**2), atol=1e-12)


def test_circle_ramp_is_smooth_at_both_ends() -> None:
    c = Circle(centre_m=(0, 0, 1), radius_m=2.0, period_s=5.0, start_s=1.0, ramp_s=3.0)
    for knot in (1.0, 4.0):
        left, right = c.sample(np.array([knot - 1e-9])), c.sample(np.array([knot + 1e-9]))
        np.testing.assert_allclose(left.vel_w, right.vel_w, atol=1e-8)
        np.testing.assert_allclose(left.acc_w, right.acc_w, atol=1e-8)


def test_circle_without_ramp_and_direction() -> None:
    t = np.linspace(0.0, 3.0, 301)
    ccw = Circle(centre_m=(0, 0, 1), radius_m=0.5, period_s=3.0).sample(t)
    cw = Circle(centre_m=(0, 0, 1), radius_m=0.5, period_s=3.0, direction="cw").sample(t)
    np.testing.assert_allclose(np.linalg.norm(ccw.vel_w, axis=1), 2 * math.pi * 0.5 / 3.0, rtol=1e-12)
    lz_ccw = ccw.pos_w[:, 0] * ccw.vel_w[:, 1] - ccw.pos_w[:, 1] * ccw.vel_w[:, 0]
    lz_cw = cw.pos_w[:, 0] * cw.vel_w[:, 1] - cw.pos_w[:, 1] * cw.vel_w[:, 0]
    assert np.all(lz_ccw > 0) and np.all(lz_cw < 0)
    np.testing.assert_allclose(cw.pos_w[:, 1], -ccw.pos_w[:, 1], atol=1e-15)  # mirror images
    np.testing.assert_allclose(ccw.pos_w[0], [0.5, 0, 1])
    np.testing.assert_allclose(ccw.pos_w[-1], [0.5, 0, 1], atol=1e-12)  # one lap per period


# ---------------------------------------------------------------- lissajous


def test_lissajous_closed_form() -> None:
    liss = Lissajous(
        centre_m=(1, -1, 2), amplitude_m=(2.0, 1.0, 0.5), frequency_hz=(0.1, 0.2, 0.5), phase_deg=(0, 45, 90),
        start_s=1.0,
    )  # fmt: skip
    t = np.linspace(1.0, 20.0, 500)
    s = liss.sample(t)
    w = 2 * np.pi * np.array([0.1, 0.2, 0.5])
    arg = w * (t[:, None] - 1.0) + np.radians([0, 45, 90])
    a = np.array([2.0, 1.0, 0.5])
    np.testing.assert_allclose(s.pos_w, np.array([1, -1, 2]) + a * np.sin(arg), atol=1e-12)
    np.testing.assert_allclose(s.vel_w, a * w * np.cos(arg), atol=1e-12)
    np.testing.assert_allclose(s.acc_w, -a * w**2 * np.sin(arg), atol=1e-12)
    before = liss.sample(np.array([-5.0, 0.99]))
    np.testing.assert_allclose(before.pos_w, [s.pos_w[0], s.pos_w[0]])
    assert not before.vel_w.any() and not before.acc_w.any()


def test_figure_eight_is_lissajous_one_to_two() -> None:
    f = 0.25
    eight = Lissajous(centre_m=(0, 0, 1), amplitude_m=(2.0, 1.0, 0.0), frequency_hz=(f, 2 * f, 1.0))
    t = np.linspace(0.0, 1 / f, 4001)
    p = eight.sample(t).pos_w
    np.testing.assert_allclose(p[-1], p[0], atol=1e-12)  # closes after 1/f
    # passes the centre twice per lap (t = 0 and t = 1 / (2 f)), and y = x/2 sqrt(...) shape
    np.testing.assert_allclose(
        eight.sample(np.array([0.0, 0.5 / f])).pos_w, [[0, 0, 1], [0, 0, 1]], atol=1e-12
    )
    x, y = p[:, 0] / 2.0, p[:, 1]
    np.testing.assert_allclose(y**2, 4 * x**2 * (1 - x**2), atol=1e-12)  # sin(2a) = 2 sin a cos a
    assert np.ptp(p[:, 2]) == 0.0


# ---------------------------------------------------------------- minimum snap, helpers


def falling(k: int, n: int) -> float:
    return float(math.perm(k, n)) if n <= k else 0.0


def deriv_row(T: float, s: float, n: int) -> np.ndarray:
    """Row vector: n-th physical time derivative at normalised time s of sum c_k s^k."""
    return np.array([falling(k, n) * s ** (k - n) if k >= n else 0.0 for k in range(8)]) / T**n


def constraints(durations: np.ndarray, values: np.ndarray, continuity: int) -> tuple[np.ndarray, np.ndarray]:
    """Equality constraints A c = b of the minimum-snap QP, built independently of the module."""
    m = len(durations)
    rows, rhs = [], []

    def row(entries: dict[int, np.ndarray]) -> np.ndarray:
        r = np.zeros(8 * m)
        for i, v in entries.items():
            r[8 * i : 8 * i + 8] += v
        return r

    for i, T in enumerate(durations):
        rows += [row({i: deriv_row(T, 0.0, 0)}), row({i: deriv_row(T, 1.0, 0)})]
        rhs += [values[i], values[i + 1]]
    for n in (1, 2, 3):
        rows += [row({0: deriv_row(durations[0], 0.0, n)}), row({m - 1: deriv_row(durations[-1], 1.0, n)})]
        rhs += [0.0, 0.0]
    for i in range(m - 1):
        for n in range(1, continuity + 1):
            rows.append(
                row({i: deriv_row(durations[i], 1.0, n), i + 1: -deriv_row(durations[i + 1], 0.0, n)})
            )
            rhs.append(0.0)
    return np.array(rows), np.array(rhs)


def snap_hessian(durations: np.ndarray) -> np.ndarray:
    """Q with cost = c^T Q c = sum_i integral over segment i of (d^4 p / dt^4)^2 dt."""
    qs = np.zeros((8, 8))
    for k in range(4, 8):
        for j in range(4, 8):
            qs[k, j] = falling(k, 4) * falling(j, 4) / (k + j - 7)
    return scipy.linalg.block_diag(*[qs / T**7 for T in durations])


def snap_cost(durations: np.ndarray, c: np.ndarray) -> float:
    return float(c @ snap_hessian(durations) @ c)


def continuity_errors(traj: MinimumSnap, max_order: int = 6) -> list[float]:
    """Per order n, max |left - right| at interior knots relative to the largest |n-th derivative|."""
    c, T = traj.coefficients, traj.durations_s
    out = []
    for n in range(max_order + 1):
        left = np.array([deriv_row(T[i], 1.0, n) @ c[i] for i in range(len(T) - 1)])
        right = np.array([deriv_row(T[i + 1], 0.0, n) @ c[i + 1] for i in range(len(T) - 1)])
        scale = max(1.0, np.abs(left).max(initial=0.0), np.abs(right).max(initial=0.0))
        out.append(float(np.abs(left - right).max(initial=0.0) / scale))
    return out


# ---------------------------------------------------------------- minimum snap


def test_min_snap_two_points_is_the_rest_to_rest_septic() -> None:
    traj = MinimumSnap(points=pts((1.0, 0.0, 2.0, 1.0), (3.0, 4.0, -2.0, 1.0)))
    t = np.linspace(1.0, 3.0, 101)
    s = (t - 1.0) / 2.0
    shape = 35 * s**4 - 84 * s**5 + 70 * s**6 - 20 * s**7
    expected = np.array([0, 2, 1]) + np.array([4, -4, 0]) * shape[:, None]
    np.testing.assert_allclose(traj.sample(t).pos_w, expected, atol=1e-12)


def test_min_snap_interpolates_and_rests_at_the_ends() -> None:
    traj = MinimumSnap(points=POINTS)
    s = traj.sample(np.array([0.0, 1.0, 3.0, 3.5]))
    np.testing.assert_allclose(s.pos_w, [[0, 0, 1], [1, 2, 1], [-1, 0.5, 2], [0, 0, 0.5]], rtol=0, atol=1e-9)
    c, T = traj.coefficients, traj.durations_s
    for n in (1, 2, 3):  # exact end limits from the coefficients
        np.testing.assert_allclose(deriv_row(T[0], 0.0, n) @ c[0], 0.0, atol=1e-9)
        np.testing.assert_allclose(deriv_row(T[-1], 1.0, n) @ c[-1], 0.0, atol=1e-9)
    np.testing.assert_allclose(traj.derivative(np.array([0.0]), 3), 0.0, atol=1e-9)


def test_min_snap_continuous_up_to_the_sixth_derivative() -> None:
    traj = MinimumSnap(points=POINTS)
    errors = continuity_errors(traj, 6)
    assert max(errors) < 1e-6, errors
    # the 7th derivative does jump (the solution is not one global polynomial)
    c, T = traj.coefficients, traj.durations_s
    jump = deriv_row(T[0], 1.0, 7) @ c[0] - deriv_row(T[1], 0.0, 7) @ c[1]
    assert np.abs(jump).max() > 1.0


def test_min_snap_derivative_matches_finite_differences_up_to_snap() -> None:
    traj = MinimumSnap(points=POINTS)
    t = away_from([0.0, 1.0, 3.0, 3.5], np.linspace(0.05, 3.45, 50), 1e-3)
    h = 1e-4
    for n in range(1, 5):
        fd = (traj.derivative(t + h, n - 1) - traj.derivative(t - h, n - 1)) / (2 * h)
        exact = traj.derivative(t, n)
        np.testing.assert_allclose(exact, fd, rtol=0, atol=1e-5 * np.abs(exact).max())
    with pytest.raises(ValueError, match="order"):
        traj.derivative(t, 8)


@pytest.mark.parametrize("continuity", [3, 4])
def test_min_snap_is_the_constrained_optimum(continuity: int) -> None:
    """KKT solution of the QP agrees; random feasible perturbations (null space) cost more.

    The QP is posed with C3 (or C4) continuity only: the C5/C6 continuity of the module's
    solution must then come out of the optimisation, not be imposed.
    """
    traj = MinimumSnap(points=POINTS)
    T = traj.durations_s
    rng = np.random.default_rng(7)
    for axis in range(3):
        values = np.array([[p["x_m"], p["y_m"], p["z_m"]][axis] for p in POINTS])
        A, b = constraints(T, values, continuity)
        c_star = traj.coefficients[:, :, axis].reshape(-1)
        np.testing.assert_allclose(A @ c_star, b, atol=1e-9)  # feasible
        Q = snap_hessian(T)
        n_c, n_x = A.shape
        kkt = np.block([[2 * Q, A.T], [A, np.zeros((n_c, n_c))]])
        sol = np.linalg.solve(kkt, np.concatenate([np.zeros(n_x), b]))
        np.testing.assert_allclose(sol[:n_x], c_star, rtol=0, atol=1e-7 * np.abs(c_star).max())
        N = scipy.linalg.null_space(A)
        assert N.shape[1] == (6 - continuity) * (len(T) - 1)  # 8M unknowns, 2M + 6 + c(M-1) rows
        grad = 2 * Q @ c_star
        assert np.abs(N.T @ grad).max() <= 1e-8 * np.abs(grad).max()  # stationary on the feasible set
        j_star = snap_cost(T, c_star)
        for _ in range(50):
            z = rng.normal(size=N.shape[1]) * 10.0 ** rng.uniform(-4, 0)
            c = c_star + N @ z
            np.testing.assert_allclose(A @ c, b, atol=1e-8)
            assert snap_cost(T, c) > j_star


def test_min_snap_beats_stop_and_go() -> None:
    """A feasible competitor: rest-to-rest septics stopping at every waypoint (C3, all zero)."""
    traj = MinimumSnap(points=POINTS)
    T = traj.durations_s
    septic = np.array([0, 0, 0, 0, 35, -84, 70, -20], dtype=float)
    for axis in range(3):
        values = np.array([[p["x_m"], p["y_m"], p["z_m"]][axis] for p in POINTS])
        c_stop = np.concatenate(
            [values[i] * np.eye(8)[0] + (values[i + 1] - values[i]) * septic for i in range(len(T))]
        )
        A, b = constraints(T, values, 3)
        np.testing.assert_allclose(A @ c_stop, b, atol=1e-9)
        assert snap_cost(T, traj.coefficients[:, :, axis].reshape(-1)) < snap_cost(T, c_stop)


def test_min_snap_cost_matches_quadrature() -> None:
    """The Hessian used above is right: compare with Gauss-Legendre of derivative(t, 4)^2."""
    traj = MinimumSnap(points=POINTS)
    x, w = np.polynomial.legendre.leggauss(8)
    total = np.zeros(3)
    for t0, t1 in zip(traj.times_s[:-1], traj.times_s[1:], strict=True):
        tq = 0.5 * (t1 - t0) * x + 0.5 * (t1 + t0)
        total += 0.5 * (t1 - t0) * (w[:, None] * traj.derivative(tq, 4) ** 2).sum(axis=0)
    for axis in range(3):
        c = traj.coefficients[:, :, axis].reshape(-1)
        assert snap_cost(traj.durations_s, c) == pytest.approx(total[axis], rel=1e-10)


@st.composite
def random_waypoints(draw: st.DrawFn) -> list[dict[str, float]]:
    n = draw(st.integers(min_value=2, max_value=7))
    coord = st.floats(min_value=-10.0, max_value=10.0, allow_nan=False)
    durations = draw(st.lists(st.floats(min_value=0.2, max_value=3.0), min_size=n - 1, max_size=n - 1))
    t0 = draw(st.floats(min_value=-5.0, max_value=5.0))
    times = t0 + np.concatenate([[0.0], np.cumsum(durations)])
    return [{"t_s": float(t), "x_m": draw(coord), "y_m": draw(coord), "z_m": draw(coord)} for t in times]


@settings(max_examples=60, deadline=None)
@given(random_waypoints())
def test_min_snap_property_interpolates_random_waypoints(points: list[dict[str, float]]) -> None:
    traj = MinimumSnap(points=points)
    t = np.array([p["t_s"] for p in points])
    expected = np.array([[p["x_m"], p["y_m"], p["z_m"]] for p in points])
    np.testing.assert_allclose(traj.sample(t).pos_w, expected, rtol=0, atol=1e-9)
    # left limits at the knots too (the sample at t_i uses the segment starting there)
    c = traj.coefficients
    np.testing.assert_allclose(c[:, :, :3].sum(axis=1), expected[1:], rtol=0, atol=1e-9)
    assert max(continuity_errors(traj, 6)) < 1e-6
    ends = traj.derivative(np.array([t[0], np.nextafter(t[-1], -np.inf)]), 1)
    np.testing.assert_allclose(ends, 0.0, atol=1e-9 * max(1.0, np.abs(expected).max()))


# ---------------------------------------------------------------- yaw


def test_yaw_fixed_default_and_given() -> None:
    t = np.linspace(0.0, 5.0, 11)
    default = KINDS["circle"][0].sample(t)
    assert not default.yaw.any() and not default.yaw_rate.any()
    c = Circle(centre_m=(0, 0, 1), radius_m=1, period_s=2, yaw={"mode": "fixed", "psi_deg": 90})
    np.testing.assert_allclose(c.sample(t).yaw, math.pi / 2)
    assert isinstance(c.yaw, YawFixed)


def test_yaw_rate_mode() -> None:
    traj = Waypoints(points=POINTS, yaw={"mode": "rate", "psi_deg": 10, "rate_deg_s": 20})
    assert isinstance(traj.yaw, YawRate)
    s = traj.sample(np.array([-1.0, 0.0, 1.0, 3.5, 10.0]))
    np.testing.assert_allclose(s.yaw, np.radians([10, 10, 30, 80, 80]))
    np.testing.assert_allclose(s.yaw_rate, np.radians([0, 20, 20, 0, 0]))
    circ = Circle(
        centre_m=(0, 0, 1), radius_m=1, period_s=2, start_s=1, yaw={"mode": "rate", "rate_deg_s": -5}
    )
    s = circ.sample(np.array([0.0, 1.0, 101.0]))
    np.testing.assert_allclose(s.yaw, np.radians([0, 0, -500]))  # never ends, never wrapped
    np.testing.assert_allclose(s.yaw_rate, np.radians([0, -5, -5]))


@pytest.mark.parametrize("direction", ["ccw", "cw"])
def test_yaw_follow_on_a_circle(direction: str) -> None:
    sign = 1.0 if direction == "ccw" else -1.0
    c = Circle(centre_m=(0, 0, 1), radius_m=2.0, period_s=4.0, direction=direction, yaw={"mode": "follow"})
    assert isinstance(c.yaw, YawFollow)
    t = np.linspace(0.0, 12.0, 1201)  # three laps
    s = c.sample(t)
    theta = sign * 2 * np.pi / 4.0 * t
    np.testing.assert_allclose(s.yaw, theta + sign * np.pi / 2, atol=1e-12)  # tangent, unwrapped
    np.testing.assert_allclose(s.yaw_rate, sign * 2 * np.pi / 4.0, rtol=1e-12)
    assert np.abs(np.diff(s.yaw)).max() < 0.1


def test_yaw_follow_rate_is_the_derivative_of_the_unwrapped_heading() -> None:
    liss = Lissajous(
        centre_m=(0, 0, 1), amplitude_m=(2.0, 1.0, 0.0), frequency_hz=(0.25, 0.5, 1.0), ramp_s=1.0,
        yaw={"mode": "follow"},
    )  # fmt: skip
    t = np.linspace(0.0, 12.0, 120001)
    s = liss.sample(t)
    inner = slice(1, -1)
    fd = np.gradient(s.yaw, t)
    np.testing.assert_allclose(s.yaw_rate[inner], fd[inner], atol=1e-4 * np.abs(s.yaw_rate).max())
    assert np.abs(np.diff(s.yaw)).max() < 0.01  # continuous, several turns without jumps
    speed = np.hypot(s.vel_w[:, 0], s.vel_w[:, 1])
    np.testing.assert_allclose(np.cos(s.yaw) * speed, s.vel_w[:, 0], atol=1e-9)
    np.testing.assert_allclose(np.sin(s.yaw) * speed, s.vel_w[:, 1], atol=1e-9)


def test_yaw_follow_holds_when_slow() -> None:
    # moves +y, stops (hold 1..2 s), then moves -x, then stops for good
    traj = Waypoints(
        interpolation="linear",
        points=pts((0, 0, 0, 1), (1, 0, 1, 1), (2, 0, 1, 1), (3, -1, 1, 1)),
        yaw={"mode": "follow"},
    )
    t = np.array([-1.0, 0.5, 1.5, 2.5, 4.0])
    s = traj.sample(t)
    np.testing.assert_allclose(s.yaw, [np.pi / 2, np.pi / 2, np.pi / 2, np.pi, np.pi])
    assert not s.yaw_rate.any()
    # the grid order does not matter
    perm = np.array([3, 0, 4, 2, 1])
    np.testing.assert_allclose(traj.sample(t[perm]).yaw, s.yaw[perm])
    # below the speed threshold the heading is held, above it followed
    slow = Circle(
        centre_m=(0, 0, 1), radius_m=1.0, period_s=4.0, start_s=0, ramp_s=1.0, yaw={"mode": "follow"}
    )
    tt = np.linspace(0.0, 1.0, 10001)
    ss = slow.sample(tt)
    held = np.linalg.norm(ss.vel_w[:, :2], axis=1) < FOLLOW_MIN_SPEED_M_S
    assert held.any() and not held.all()
    first = np.argmin(held)
    np.testing.assert_allclose(ss.yaw[held], ss.yaw[first])
    assert not ss.yaw_rate[held].any()


def test_yaw_follow_without_motion_uses_psi_deg() -> None:
    traj = Waypoints(interpolation="hold", points=POINTS, yaw={"mode": "follow", "psi_deg": -45})
    s = traj.sample(np.linspace(-1, 5, 13))
    np.testing.assert_allclose(s.yaw, -math.pi / 4)
    assert not s.yaw_rate.any()


def test_waypoint_psi_overrides_yaw_with_the_same_interpolation() -> None:
    rows = pts((0, 0, 0, 1, 0), (1, 1, 0, 1, 90), (3, 1, 1, 1, 360))
    lin = Waypoints(interpolation="linear", points=rows, yaw={"mode": "follow"})
    s = lin.sample(np.array([0.0, 0.5, 1.0, 2.0, 3.0, 4.0]))
    np.testing.assert_allclose(s.yaw, np.radians([0, 45, 90, 225, 360, 360]))
    np.testing.assert_allclose(s.yaw_rate, np.radians([90, 90, 135, 135, 0, 0]))
    hold = Waypoints(interpolation="hold", points=rows).sample(np.array([0.5, 1.0, 2.9]))
    np.testing.assert_allclose(hold.yaw, np.radians([0, 90, 90]))
    cub = Waypoints(interpolation="cubic", points=rows).sample(np.array([0.0, 1.0, 3.0]))
    np.testing.assert_allclose(cub.yaw, np.radians([0, 90, 360]), atol=1e-12)
    assert cub.yaw_rate[0] == pytest.approx(0.0, abs=1e-12)
    snap = MinimumSnap(points=rows)
    ss = snap.sample(np.array([0.0, 1.0, 3.0]))
    np.testing.assert_allclose(ss.yaw, np.radians([0, 90, 360]), atol=1e-9)
    assert snap.coefficients.shape == (2, 8, 4)
    h = 1e-5
    tt = np.array([0.7, 2.2])
    fd = (snap.sample(tt + h).yaw - snap.sample(tt - h).yaw) / (2 * h)
    np.testing.assert_allclose(snap.sample(tt).yaw_rate, fd, rtol=1e-7)


# ---------------------------------------------------------------- parsing and rejection


def test_parse_every_kind_from_toml() -> None:
    text = """
    [a]
    kind = "waypoints"
    interpolation = "cubic"
    points = [ { t_s = 0, x_m = 0, y_m = 0, z_m = 1 },
               { t_s = 2, x_m = 1, y_m = 0, z_m = 1, psi_deg = 0 } ]
    [b]
    kind = "circle"
    centre_m = [0, 0, 1]
    radius_m = 1
    period_s = 4
    ramp_s = 1
    direction = "cw"
    yaw = { mode = "follow" }
    [c]
    kind = "lissajous"
    centre_m = [0, 0, 1]
    amplitude_m = [1, 0.5, 0]
    frequency_hz = [0.2, 0.4, 1]
    phase_deg = [0, 0, 0]
    [d]
    kind = "minimum-snap"
    points = [ { t_s = 0, x_m = 0, y_m = 0, z_m = 1 }, { t_s = 2, x_m = 1, y_m = 0, z_m = 1 } ]
    yaw = { mode = "rate", rate_deg_s = 10 }
    """
    data = tomllib.loads(text)
    # the a-table mixes psi_deg: one point has it, the other not
    with pytest.raises(ValidationError, match="psi_deg"):
        parse_trajectory(data["a"])
    data["a"]["points"][1].pop("psi_deg")
    kinds = [parse_trajectory(data[k]) for k in "abcd"]
    assert [type(k) for k in kinds] == [Waypoints, Circle, Lissajous, MinimumSnap]
    assert kinds[1].direction == "cw" and isinstance(kinds[1].yaw, YawFollow)
    assert kinds[3].yaw == YawRate(rate_deg_s=10)

    class Holder(BaseModel):
        trajectory: TrajectoryField

    assert isinstance(Holder.model_validate({"trajectory": data["b"]}).trajectory, Circle)


def test_input_error_names_the_key() -> None:
    class Holder(BaseModel):
        trajectory: TrajectoryField

    data = {"trajectory": {"kind": "circle", "centre_m": [0, 0, 1], "radius_m": -1.0, "period_s": 2}}
    with pytest.raises(InputError, match=r"trajectory\.radius_m"):
        validate(Holder, data, "scenario.toml")


CIRCLE = {"kind": "circle", "centre_m": [0, 0, 1], "radius_m": 1.0, "period_s": 2.0}
LISS = {"kind": "lissajous", "centre_m": [0, 0, 1], "amplitude_m": [1, 1, 0], "frequency_hz": [0.1, 0.2, 0.3]}
SNAP = {"kind": "minimum-snap", "points": POINTS}


@pytest.mark.parametrize(
    ("data", "field"),
    [
        ({**CIRCLE, "radius_m": 0.0}, "radius_m"),
        ({**CIRCLE, "period_s": -2.0}, "period_s"),
        ({**CIRCLE, "radius_m": float("nan")}, "radius_m"),
        ({**CIRCLE, "centre_m": [0, float("inf"), 1]}, "centre_m"),
        ({**CIRCLE, "radius_m": True}, "radius_m"),
        ({**CIRCLE, "period_s": "2"}, "period_s"),
        ({**CIRCLE, "ramp_s": -1.0}, "ramp_s"),
        ({**CIRCLE, "direction": "up"}, "direction"),
        ({**CIRCLE, "radius": 1.0}, "radius"),
        ({**CIRCLE, "centre_m": [0, 0]}, "centre_m"),
        ({**CIRCLE, "yaw": {"mode": "spin"}}, "mode"),
        ({**CIRCLE, "yaw": {"mode": "rate"}}, "rate_deg_s"),
        ({**CIRCLE, "yaw": {"mode": "fixed", "psi_deg": float("nan")}}, "psi_deg"),
        ({**LISS, "frequency_hz": [0.1, 0.0, 0.3]}, "frequency_hz"),
        ({**LISS, "frequency_hz": [0.1, -0.2, 0.3]}, "frequency_hz"),
        ({**SNAP, "points": POINTS[:1]}, "points"),
        ({**SNAP, "points": [POINTS[0], POINTS[2], POINTS[1]]}, "t_s"),
        ({**SNAP, "points": [POINTS[0], POINTS[0]]}, "t_s"),
        ({**SNAP, "points": [{**POINTS[0], "z_m": float("nan")}, POINTS[1]]}, "z_m"),
        ({**SNAP, "points": [{**POINTS[0], "w_m": 1.0}, POINTS[1]]}, "w_m"),
        ({"kind": "waypoints", "interpolation": "cubic", "points": POINTS[:1]}, "points"),
        ({"kind": "waypoints", "interpolation": "quintic", "points": POINTS}, "interpolation"),
        ({"kind": "waypoints", "points": []}, "points"),
        ({"kind": "waypoints", "points": [{**POINTS[0], "psi_deg": 5.0}, POINTS[1]]}, "psi_deg"),
        ({"kind": "spiral"}, "kind"),
        ({"radius_m": 1.0}, "kind"),
    ],
)
def test_rejected_inputs(data: dict, field: str) -> None:
    with pytest.raises(ValidationError) as info:
        parse_trajectory(data)
    assert field in str(info.value)


def test_valid_edge_inputs_accepted() -> None:
    assert parse_trajectory({**CIRCLE, "radius_m": 1}).radius_m == 1.0  # ints are numbers
    assert parse_trajectory({"kind": "waypoints", "interpolation": "hold", "points": POINTS[:1]})
    assert parse_trajectory({**SNAP, "points": POINTS[:2]})
