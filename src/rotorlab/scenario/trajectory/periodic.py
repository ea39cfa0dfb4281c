"""Trajectories without end: a horizontal circle and a Lissajous figure, both with a smooth ramp."""

from __future__ import annotations

import math
from typing import Literal

import numpy as np

from ...units import deg_to_rad
from ..signals import FiniteFloat
from .base import NonNegativeFloat, PositiveFloat, PositiveVec3, TrajectoryBase, Vec3


def _ramped_time(t: np.ndarray, start_s: float, ramp_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The ramped time ``tau(t)`` and its first two derivatives (see :class:`Circle`)."""
    e = t - start_s
    if ramp_s == 0.0:
        on = e >= 0.0
        return np.where(on, e, 0.0), on.astype(np.float64), np.zeros_like(t)
    u = np.clip(e / ramp_s, 0.0, 1.0)
    after = e >= ramp_s
    tau = np.where(after, e - 0.5 * ramp_s, ramp_s * (u**3 - 0.5 * u**4))
    dtau = np.where(after, 1.0, u * u * (3.0 - 2.0 * u))
    ddtau = np.where(after | (e < 0.0), 0.0, 6.0 * u * (1.0 - u) / ramp_s)
    return tau, dtau, ddtau


class Circle(TrajectoryBase):
    """A horizontal circle of ``radius_m`` about ``centre_m``, one lap per ``period_s``.

    The angle from +x (counter-clockwise seen from above, z up) is
    ``theta(t) = phase + sigma * (2 pi / period_s) * tau(t)``, ``sigma = +1`` for
    ``direction = "ccw"`` and ``-1`` for ``"cw"``, and the position is
    ``centre_m + radius_m * (cos theta, sin theta, 0)``.

    ``tau`` is the ramped time since ``start_s``: with ``u = (t - start_s) / ramp_s``,
    ``dtau/dt = 3 u^2 - 2 u^3`` on ``0 <= u <= 1`` (so ``tau = ramp_s (u^3 - u^4 / 2)``),
    ``dtau/dt = 1`` after (``tau = t - start_s - ramp_s / 2``) and ``tau = 0`` before.
    The speed thus rises from 0 at ``start_s`` to ``2 pi radius_m / period_s`` at
    ``start_s + ramp_s`` with zero slope at both ends: velocity and acceleration are
    continuous, and after the ramp the motion is the plain circle delayed by ``ramp_s / 2``.
    With ``ramp_s = 0`` (default) ``tau = max(t - start_s, 0)`` and the speed jumps at
    ``start_s``. Before ``start_s`` the start point (angle ``phase``) is held.
    """

    kind: Literal["circle"] = "circle"
    centre_m: Vec3
    radius_m: PositiveFloat
    period_s: PositiveFloat
    start_s: FiniteFloat = 0.0
    phase_deg: FiniteFloat = 0.0
    direction: Literal["ccw", "cw"] = "ccw"
    ramp_s: NonNegativeFloat = 0.0

    @property
    def speed_m_s(self) -> float:
        """Speed after the ramp, ``2 pi radius_m / period_s``."""
        return 2.0 * math.pi * self.radius_m / self.period_s

    def _span(self) -> tuple[float, float]:
        return self.start_s, math.inf

    def _motion(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        tau, dtau, ddtau = _ramped_time(t, self.start_s, self.ramp_s)
        w = (1.0 if self.direction == "ccw" else -1.0) * 2.0 * math.pi / self.period_s
        theta = deg_to_rad(self.phase_deg) + w * tau
        dth, ddth = w * dtau, w * ddtau
        c, s = np.cos(theta), np.sin(theta)
        r = self.radius_m
        zero = np.zeros_like(t)
        centre = np.asarray(self.centre_m, dtype=np.float64)
        pos = centre + r * np.stack([c, s, zero], axis=-1)
        vel = r * dth[:, None] * np.stack([-s, c, zero], axis=-1)
        acc = r * np.stack([-s * ddth - c * dth**2, c * ddth - s * dth**2, zero], axis=-1)
        return pos, vel, acc


class Lissajous(TrajectoryBase):
    """``centre_m + amplitude_m * sin(2 pi frequency_hz tau(t) + phase)`` per axis.

    ``tau`` is the ramped time of :class:`Circle` (``start_s``, ``ramp_s``, default no
    ramp). A figure-eight is ``frequency_hz = [f, 2 f, fz]`` (ratio 1:2), e.g. with
    ``amplitude_m = [a, a / 2, 0]``. Before ``start_s`` the start point is held.
    """

    kind: Literal["lissajous"] = "lissajous"
    centre_m: Vec3
    amplitude_m: Vec3
    frequency_hz: PositiveVec3
    phase_deg: Vec3 = (0.0, 0.0, 0.0)
    start_s: FiniteFloat = 0.0
    ramp_s: NonNegativeFloat = 0.0

    def _span(self) -> tuple[float, float]:
        return self.start_s, math.inf

    def _motion(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        tau, dtau, ddtau = _ramped_time(t, self.start_s, self.ramp_s)
        w = 2.0 * math.pi * np.asarray(self.frequency_hz, dtype=np.float64)
        a = np.asarray(self.amplitude_m, dtype=np.float64)
        arg = w * tau[:, None] + deg_to_rad(np.asarray(self.phase_deg, dtype=np.float64))
        s, c = np.sin(arg), np.cos(arg)
        pos = np.asarray(self.centre_m, dtype=np.float64) + a * s
        vel = a * w * c * dtau[:, None]
        acc = a * (-s * (w * dtau[:, None]) ** 2 + c * w * ddtau[:, None])
        return pos, vel, acc
