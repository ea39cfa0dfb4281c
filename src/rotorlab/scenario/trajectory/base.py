"""What every trajectory kind shares: the sample, the field types, the yaw modes, the base.

:class:`TrajectoryBase` turns a kind's motion (position, velocity, acceleration on a time
grid) and its yaw mode into a :class:`TrajectorySample`; the kinds live in
:mod:`~rotorlab.scenario.trajectory.periodic`, :mod:`~rotorlab.scenario.trajectory.waypoints`
and :mod:`~rotorlab.scenario.trajectory.minimum_snap` (conventions: the package docstring).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Annotated, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ...units import deg_to_rad
from ..signals import FiniteFloat

#: Below this horizontal speed (m/s) the ``follow`` yaw mode holds its last heading.
FOLLOW_MIN_SPEED_M_S = 1e-3

#: A finite, strictly positive float (ints accepted; booleans, strings, NaN, inf not).
PositiveFloat = Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0.0)]
#: A finite float >= 0.
NonNegativeFloat = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0.0)]
Vec3 = tuple[FiniteFloat, FiniteFloat, FiniteFloat]
PositiveVec3 = tuple[PositiveFloat, PositiveFloat, PositiveFloat]


# ------------------------------------------------------------------ the sample


@dataclass(frozen=True, eq=False)
class TrajectorySample:
    """A reference sampled on a time grid of ``K`` instants (world frame, z up).

    Attributes:
        t_s: times in s, shape ``(K,)``.
        pos_w: position in m, shape ``(K, 3)``.
        vel_w: velocity in m/s, shape ``(K, 3)``.
        acc_w: acceleration in m/s^2, shape ``(K, 3)``.
        yaw: yaw angle psi about +z in rad (continuous, not wrapped), shape ``(K,)``.
        yaw_rate: d(yaw)/dt in rad/s, shape ``(K,)``.
    """

    t_s: np.ndarray
    pos_w: np.ndarray
    vel_w: np.ndarray
    acc_w: np.ndarray
    yaw: np.ndarray
    yaw_rate: np.ndarray

    def __post_init__(self) -> None:
        k = self.t_s.shape[0]
        for name in ("pos_w", "vel_w", "acc_w"):
            if getattr(self, name).shape != (k, 3):
                raise ValueError(f"{name} must have shape ({k}, 3), got {getattr(self, name).shape}")
        for name in ("yaw", "yaw_rate"):
            if getattr(self, name).shape != (k,):
                raise ValueError(f"{name} must have shape ({k},), got {getattr(self, name).shape}")


def as_grid(t_s: np.ndarray | Sequence[float] | float) -> np.ndarray:
    """Times in s as a 1-D float64 array (a scalar becomes one instant)."""
    return np.asarray(t_s, dtype=np.float64).reshape(-1)


# ------------------------------------------------------------------ yaw modes


class SpecModel(BaseModel):
    """Base of every spec here: frozen, unknown keys are errors.

    Not :class:`rotorlab.config.StrictModel`: its catch-all ``mode="before"`` validator is
    not allowed on a discriminator field. Booleans for numbers are rejected anyway, every
    number being a strict float.
    """

    model_config = ConfigDict(extra="forbid", frozen=True)


class YawFixed(SpecModel):
    """A constant yaw ``psi_deg`` (degrees in the file), zero rate."""

    mode: Literal["fixed"] = "fixed"
    psi_deg: FiniteFloat = 0.0


class YawFollow(SpecModel):
    """Yaw along the horizontal velocity; ``psi_deg`` only if nothing moves on the grid."""

    mode: Literal["follow"] = "follow"
    psi_deg: FiniteFloat = 0.0


class YawRate(SpecModel):
    """``psi_deg + rate_deg_s * (t - t_first)`` while the trajectory runs, held outside."""

    mode: Literal["rate"] = "rate"
    psi_deg: FiniteFloat = 0.0
    rate_deg_s: FiniteFloat


#: A yaw mode, discriminated by its ``mode`` key.
YawField = Annotated[YawFixed | YawFollow | YawRate, Field(discriminator="mode")]


def _follow_heading(
    t: np.ndarray, vel: np.ndarray, acc: np.ndarray, fallback_rad: float
) -> tuple[np.ndarray, np.ndarray]:
    """Heading of the horizontal velocity, held below the speed threshold (see module doc)."""
    k = t.shape[0]
    yaw = np.full(k, fallback_rad)
    rate = np.zeros(k)
    if k == 0:
        return yaw, rate
    order = np.argsort(t, kind="stable")
    vx, vy = vel[order, 0], vel[order, 1]
    ax, ay = acc[order, 0], acc[order, 1]
    speed2 = vx * vx + vy * vy
    moving = np.sqrt(speed2) >= FOLLOW_MIN_SPEED_M_S
    if not moving.any():
        return yaw, rate
    raw = np.arctan2(vy, vx)
    last = np.maximum.accumulate(np.where(moving, np.arange(k), -1))
    last = np.where(last < 0, int(np.argmax(moving)), last)  # before any motion: first heading
    heading = np.unwrap(raw[last])
    safe = np.where(moving, speed2, 1.0)
    w = np.where(moving, (vx * ay - vy * ax) / safe, 0.0)
    yaw[order] = heading
    rate[order] = w
    return yaw, rate


# ------------------------------------------------------------------ common base


class TrajectoryBase(SpecModel):
    """Common base: ``sample`` = the kind's motion plus the yaw mode."""

    yaw: YawField = Field(default_factory=YawFixed)

    def _motion(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity, acceleration, each ``(K, 3)``, at the 1-D grid ``t``."""
        raise NotImplementedError

    def _span(self) -> tuple[float, float]:
        """``(t_first, t_last)`` in s; ``t_last`` is ``inf`` for a trajectory without end."""
        raise NotImplementedError

    def _point_yaw(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        """Yaw and rate from the points' ``psi_deg``, or None if the points have none."""
        return None

    def sample(self, t_s: np.ndarray) -> TrajectorySample:
        """The reference at times ``t_s`` (s, shape ``(K,)``; a scalar is one instant)."""
        t = as_grid(t_s)
        pos, vel, acc = self._motion(t)
        override = self._point_yaw(t)
        if override is not None:
            yaw, rate = override
        elif isinstance(self.yaw, YawFixed):
            yaw, rate = np.full(t.shape, deg_to_rad(self.yaw.psi_deg)), np.zeros(t.shape)
        elif isinstance(self.yaw, YawFollow):
            yaw, rate = _follow_heading(t, vel, acc, deg_to_rad(self.yaw.psi_deg))
        else:
            t0, t1 = self._span()
            w = deg_to_rad(self.yaw.rate_deg_s)
            yaw = deg_to_rad(self.yaw.psi_deg) + w * (np.clip(t, t0, t1) - t0)
            rate = np.where((t >= t0) & (t < t1), w, 0.0)
        return TrajectorySample(
            t_s=t,
            pos_w=np.ascontiguousarray(pos, dtype=np.float64),
            vel_w=np.ascontiguousarray(vel, dtype=np.float64),
            acc_w=np.ascontiguousarray(acc, dtype=np.float64),
            yaw=np.ascontiguousarray(yaw, dtype=np.float64),
            yaw_rate=np.ascontiguousarray(rate, dtype=np.float64),
        )
