"""The minimum-snap path through timed points: piecewise 7th-order polynomials, one sparse solve."""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
import scipy.sparse
import scipy.sparse.linalg
from pydantic import PrivateAttr, field_validator, model_validator

from .base import TrajectoryBase, as_grid
from .waypoints import Waypoint, check_points, point_arrays, read_only

_DEGREE = 7
_NCOEF = _DEGREE + 1


def _falling(k: int, n: int) -> float:
    """``k! / (k - n)!`` (zero for ``n > k``)."""
    return float(math.perm(k, n)) if n <= k else 0.0


def _minimum_snap_coefficients(times: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Power-basis coefficients ``(M, 8, D)`` of the minimum-snap path through ``values``.

    Segment ``i`` is ``p_i(s) = sum_k c[i, k] s^k`` in the normalised time
    ``s = (t - t_i) / T_i``, ``T_i = t_(i+1) - t_i``. The minimiser of
    ``sum_i integral (d^4 p / dt^4)^2 dt`` over piecewise polynomials through the points,
    C3 at the interior knots and with zero velocity, acceleration and jerk at the two ends,
    satisfies (first variation, four integrations by parts) ``p^(8) = 0`` on every segment,
    i.e. degree 7, and the natural conditions: continuity of the 4th, 5th and 6th
    derivatives at the interior knots. Positions (2 M), end conditions (6) and C1..C6 at
    the M - 1 interior knots are 8 M linear equations in the 8 M coefficients: their
    unique solution is the optimum (the cost is strictly convex on the feasible set), so it
    is found by one sparse solve (rows equilibrated, one step of iterative refinement).
    """
    m = times.shape[0] - 1
    dur = np.diff(times)
    rows: list[int] = []
    cols: list[int] = []
    vals: list[float] = []
    rhs = np.zeros((_NCOEF * m, values.shape[1]))
    r = 0

    def put(row: int, entries: list[tuple[int, float]]) -> None:
        scale = max(abs(v) for _, v in entries)
        for col, v in entries:
            rows.append(row)
            cols.append(col)
            vals.append(v / scale)

    for i in range(m):  # p_i(0) = x_i, p_i(1) = x_(i+1)
        put(r, [(_NCOEF * i, 1.0)])
        rhs[r] = values[i]
        put(r + 1, [(_NCOEF * i + k, 1.0) for k in range(_NCOEF)])
        rhs[r + 1] = values[i + 1]
        r += 2
    for n in (1, 2, 3):  # rest at both ends
        put(r, [(n, 1.0)])
        put(r + 1, [(_NCOEF * (m - 1) + k, _falling(k, n)) for k in range(n, _NCOEF)])
        r += 2
    for i in range(m - 1):  # C1..C6 at the interior knot t_(i+1), scaled by sqrt(T_i T_(i+1))^n
        g = dur[i + 1] / dur[i]
        for n in range(1, _DEGREE):
            left = g ** (0.5 * n)
            entries = [(_NCOEF * i + k, left * _falling(k, n)) for k in range(n, _NCOEF)]
            entries.append((_NCOEF * (i + 1) + n, -math.factorial(n) / left))
            put(r, entries)
            r += 1
    a = scipy.sparse.csc_matrix((vals, (rows, cols)), shape=(_NCOEF * m, _NCOEF * m))
    # The row scales are folded into the matrix only, the right-hand sides are 0 or
    # positions with unit coefficient rows, so they need no scaling.
    lu = scipy.sparse.linalg.splu(a)
    x = lu.solve(rhs)
    x = x + lu.solve(rhs - a @ x)
    return x.reshape(m, _NCOEF, values.shape[1])


class MinimumSnap(TrajectoryBase):
    """Piecewise 7th-order polynomials through timed points, minimising the integral of snap^2.

    Each axis (and ``psi_deg``, when the points give it) is solved independently: the path
    passes through every point at its ``t_s``, starts and ends with zero velocity,
    acceleration and jerk, and has continuous derivatives up to the 6th at interior points
    (see :func:`_minimum_snap_coefficients` for the closed form). At least 2 points.
    Outside ``[t_first, t_last)`` the end points are held with zero derivatives.

    Accuracy: the points are met to ~1e-12 m for segment durations within a factor of
    ~15 of their neighbours; very uneven durations (a 0.01 s segment next to a 10 s one)
    with large moves make the path itself stiff (huge higher derivatives, overshoot) and
    the power-basis coefficients large, and the error grows towards ~1e-7 m.
    """

    kind: Literal["minimum-snap"] = "minimum-snap"
    points: tuple[Waypoint, ...]

    _times: np.ndarray = PrivateAttr()
    _values: np.ndarray = PrivateAttr()
    _has_psi: bool = PrivateAttr(default=False)
    _coef: np.ndarray = PrivateAttr()

    @field_validator("points")
    @classmethod
    def _valid_points(cls, points: tuple[Waypoint, ...]) -> tuple[Waypoint, ...]:
        return check_points(points, 2, "minimum-snap")

    @model_validator(mode="after")
    def _prepare(self) -> MinimumSnap:
        times, values, has_psi = point_arrays(self.points)
        with np.errstate(all="ignore"):
            coef = _minimum_snap_coefficients(times, values)
        if not np.all(np.isfinite(coef)):
            raise ValueError("points: the minimum-snap system has no finite solution (t_s too close?)")
        self._times, self._values, self._has_psi = read_only(times), read_only(values), has_psi
        self._coef = read_only(coef)
        return self

    @property
    def times_s(self) -> np.ndarray:
        """Knot times in s, shape ``(N,)``."""
        return self._times

    @property
    def durations_s(self) -> np.ndarray:
        """Segment durations ``T_i`` in s, shape ``(N - 1,)``."""
        return np.diff(self._times)

    @property
    def coefficients(self) -> np.ndarray:
        """``(N - 1, 8, D)``: ``c[i, k, j]`` of ``s^k``, ``s = (t - t_i) / T_i``, column j.

        Columns are x, y, z (m) and, when the points give ``psi_deg``, psi (rad). The
        n-th time derivative on segment i is ``T_i^-n d^n/ds^n``. Read-only.
        """
        return self._coef

    def derivative(self, t_s: np.ndarray, order: int = 0) -> np.ndarray:
        """The ``order``-th time derivative (0..7) at ``t_s``, shape ``(K, D)``.

        Outside ``[t_first, t_last)`` it is the held end point (order 0) or zero.
        """
        if not 0 <= order <= _DEGREE:
            raise ValueError(f"order must be in 0..{_DEGREE}, got {order!r}")
        t = as_grid(t_s)
        times, coef = self._times, self._coef
        m = coef.shape[0]
        i = np.clip(np.searchsorted(times, t, side="right") - 1, 0, m - 1)
        dur = times[i + 1] - times[i]
        s = np.clip((t - times[i]) / dur, 0.0, 1.0)
        ks = np.arange(order, _NCOEF)
        weights = np.array([_falling(int(k), order) for k in ks])
        basis = weights * s[:, None] ** (ks - order)  # (K, 8 - order)
        out = np.einsum("kc,kcd->kd", basis, coef[i, order:, :]) / dur[:, None] ** order
        before, after = t < times[0], t >= times[-1]
        if order == 0:
            out = np.where(before[:, None], self._values[0], out)
            out = np.where(after[:, None], self._values[-1], out)
        else:
            out = np.where((before | after)[:, None], 0.0, out)
        return out

    def _span(self) -> tuple[float, float]:
        return float(self._times[0]), float(self._times[-1])

    def _motion(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return tuple(self.derivative(t, n)[:, :3] for n in range(3))  # type: ignore[return-value]

    def _point_yaw(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        if not self._has_psi:
            return None
        return self.derivative(t, 0)[:, 3], self.derivative(t, 1)[:, 3]
