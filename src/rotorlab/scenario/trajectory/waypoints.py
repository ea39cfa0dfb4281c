"""Timed points and their ``hold``, ``linear`` or ``cubic`` interpolation."""

from __future__ import annotations

from typing import Any, Literal

import numpy as np
from pydantic import PrivateAttr, field_validator, model_validator
from scipy.interpolate import CubicSpline

from ...units import deg_to_rad
from ..signals import FiniteFloat
from .base import SpecModel, TrajectoryBase


class Waypoint(SpecModel):
    """A point at time ``t_s`` (s): position ``x_m, y_m, z_m`` (m), optional yaw ``psi_deg``."""

    t_s: FiniteFloat
    x_m: FiniteFloat
    y_m: FiniteFloat
    z_m: FiniteFloat
    psi_deg: FiniteFloat | None = None


def check_points(points: tuple[Waypoint, ...], minimum: int, what: str) -> tuple[Waypoint, ...]:
    """Shared checks: enough points, strictly increasing t_s, psi_deg on all or none."""
    if len(points) < minimum:
        raise ValueError(f"{what} needs at least {minimum} points, got {len(points)}")
    for i in range(1, len(points)):
        if not points[i].t_s > points[i - 1].t_s:
            raise ValueError(
                "expected strictly increasing times, but point "
                f"{i} has t_s={points[i].t_s!r} after t_s={points[i - 1].t_s!r}"
            )
    with_psi = [p.psi_deg is not None for p in points]
    if any(with_psi) and not all(with_psi):
        missing = with_psi.index(False)
        raise ValueError(f"psi_deg must be given on every point or on none; point {missing} has none")
    return points


def point_arrays(points: tuple[Waypoint, ...]) -> tuple[np.ndarray, np.ndarray, bool]:
    """Times ``(N,)``, values ``(N, 3 or 4)`` (x, y, z [m], psi [rad]) and whether psi is there."""
    times = np.array([p.t_s for p in points], dtype=np.float64)
    has_psi = points[0].psi_deg is not None
    cols = [[p.x_m, p.y_m, p.z_m] + ([deg_to_rad(p.psi_deg)] if has_psi else []) for p in points]
    return times, np.array(cols, dtype=np.float64), has_psi


def read_only(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=np.float64)
    a.flags.writeable = False
    return a


class Waypoints(TrajectoryBase):
    """Timed points joined by ``hold``, ``linear`` or ``cubic`` interpolation.

    * ``hold``: each point's position applies from its ``t_s`` (inclusive) until the
      next point's; all derivatives zero.
    * ``linear``: straight lines; on ``[t_i, t_(i+1))`` the velocity is the constant
      ``(p_(i+1) - p_i) / (t_(i+1) - t_i)``; acceleration zero (the corner impulses are
      left out). Zero velocity before ``t_first`` and from ``t_last`` on.
    * ``cubic``: a C2 cubic spline with zero velocity at both ends (scipy ``CubicSpline``,
      ``bc_type="clamped"``); at least 2 points.

    Outside ``[t_first, t_last)`` the nearest end point is held with zero derivatives.
    """

    kind: Literal["waypoints"] = "waypoints"
    interpolation: Literal["hold", "linear", "cubic"] = "linear"
    points: tuple[Waypoint, ...]

    _times: np.ndarray = PrivateAttr()
    _values: np.ndarray = PrivateAttr()
    _has_psi: bool = PrivateAttr(default=False)
    _spline: Any = PrivateAttr(default=None)

    @field_validator("points")
    @classmethod
    def _valid_points(cls, points: tuple[Waypoint, ...]) -> tuple[Waypoint, ...]:
        return check_points(points, 1, "waypoints")

    @model_validator(mode="after")
    def _prepare(self) -> Waypoints:
        if self.interpolation == "cubic" and len(self.points) < 2:
            raise ValueError(f"points: cubic interpolation needs at least 2 points, got {len(self.points)}")
        times, values, has_psi = point_arrays(self.points)
        self._times, self._values, self._has_psi = read_only(times), read_only(values), has_psi
        if self.interpolation == "cubic":
            self._spline = CubicSpline(times, values, axis=0, bc_type="clamped")
        return self

    def _span(self) -> tuple[float, float]:
        return float(self._times[0]), float(self._times[-1])

    def _evaluate(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Value, first and second derivative of every column, each ``(K, D)``."""
        times, values = self._times, self._values
        n, d = values.shape
        inside = (t >= times[0]) & (t < times[-1])
        zero = np.zeros((t.shape[0], d))
        idx = np.clip(np.searchsorted(times, t, side="right") - 1, 0, n - 1)
        if self.interpolation == "hold" or n == 1:
            return values[idx], zero, zero.copy()
        if self.interpolation == "linear":
            i = np.minimum(idx, n - 2)
            t0, t1 = times[i], times[i + 1]
            w = ((np.clip(t, t0, t1) - t0) / (t1 - t0))[:, None]
            pos = (1.0 - w) * values[i] + w * values[i + 1]
            slope = (values[i + 1] - values[i]) / (t1 - t0)[:, None]
            return pos, np.where(inside[:, None], slope, 0.0), zero
        tc = np.clip(t, times[0], times[-1])
        pos = self._spline(tc)
        pos = np.where((t >= times[-1])[:, None], values[-1], pos)
        pos = np.where((t <= times[0])[:, None], values[0], pos)
        vel = np.where(inside[:, None], self._spline(tc, 1), 0.0)
        acc = np.where(inside[:, None], self._spline(tc, 2), 0.0)
        return pos, vel, acc

    def _motion(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        p, v, a = self._evaluate(t)
        return p[:, :3], v[:, :3], a[:, :3]

    def _point_yaw(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        if not self._has_psi:
            return None
        p, v, _ = self._evaluate(t)
        return p[:, 3], v[:, 3]
