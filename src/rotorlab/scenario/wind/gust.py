"""Deterministic winds: a constant wind and the 1-cosine discrete gust.

Discrete gust
    ``v(t) = A/2 (1 - cos(2 pi (t - start_s) / D))`` for ``start_s <= t <= start_s + D``,
    zero outside, with ``D = duration_s`` or ``D = length_m / airspeed_m_s``. This is the
    full-wave "1-cosine" gust: it rises to the peak ``A`` at ``start_s + D/2`` and falls
    back to zero, with a continuous value and first derivative everywhere. MIL-F-8785C
    (3.7.3) writes the discrete gust as the half-wave ramp ``v = v_m/2 (1 - cos(pi x /
    d_m))`` for ``0 <= x <= d_m`` (and ``v_m`` beyond); the gust here is that ramp with
    ``d_m = length_m / 2`` followed by its mirror image, i.e. the same shape as the
    "1-cosine" gust of CS/FAR 25.341 with gust gradient ``H = length_m / 2``.
    ``length_m`` is therefore the whole length of the gust, not the ramp length.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from pydantic import model_validator

from .base import FiniteFloat, PositiveFloat, Vector3, WindBase, as_grid


class ConstantWind(WindBase):
    """``velocity_m_s`` (world axes, m/s) at all times."""

    kind: Literal["constant"] = "constant"
    velocity_m_s: Vector3

    def sample(self, t_s: np.ndarray) -> np.ndarray:
        """``velocity_m_s`` in every row; float64 array of shape ``(K, 3)``."""
        t = as_grid(t_s)
        return np.tile(np.asarray(self.velocity_m_s, dtype=np.float64), (t.shape[0], 1))


class DiscreteGust(WindBase):
    """The full-wave 1-cosine gust ``A/2 (1 - cos(2 pi (t - start_s) / D))`` on ``[start_s, start_s + D]``.

    Give either ``duration_s`` (``D``) or ``length_m`` with ``airspeed_m_s``
    (``D = length_m / airspeed_m_s``: the whole gust length flown through at that speed).
    Zero outside the window; the peak ``amplitude_m_s`` (world axes) is reached at
    ``start_s + D/2``. See the module docstring for the relation to MIL-F-8785C.
    """

    kind: Literal["gust"] = "gust"
    start_s: FiniteFloat = 0.0
    duration_s: PositiveFloat | None = None
    length_m: PositiveFloat | None = None
    airspeed_m_s: PositiveFloat | None = None
    amplitude_m_s: Vector3

    @model_validator(mode="after")
    def _one_duration(self) -> DiscreteGust:
        if self.duration_s is not None and (self.length_m is not None or self.airspeed_m_s is not None):
            raise ValueError(
                "either duration_s, or length_m with airspeed_m_s, not both "
                f"(duration_s={self.duration_s!r}, length_m={self.length_m!r}, "
                f"airspeed_m_s={self.airspeed_m_s!r})"
            )
        if self.duration_s is None:
            if self.length_m is None and self.airspeed_m_s is None:
                raise ValueError("expected duration_s, or length_m with airspeed_m_s, for the gust window")
            if self.length_m is None:
                raise ValueError(
                    f"length_m (the gust length, m) too, since airspeed_m_s={self.airspeed_m_s!r} is given"
                )
            if self.airspeed_m_s is None:
                raise ValueError(
                    f"airspeed_m_s (speed through the gust) too, since length_m={self.length_m!r} is given"
                )
            if not math.isfinite(self.length_m / self.airspeed_m_s):
                raise ValueError("length_m / airspeed_m_s must be a finite duration")
        return self

    @property
    def window_s(self) -> float:
        """The gust duration ``D`` in s."""
        if self.duration_s is not None:
            return self.duration_s
        assert self.length_m is not None and self.airspeed_m_s is not None
        return self.length_m / self.airspeed_m_s

    def shape(self, t_s: np.ndarray) -> np.ndarray:
        """The scalar profile ``(1 - cos(2 pi (t - start_s)/D)) / 2`` in [0, 1], shaped like ``t_s``."""
        t = np.asarray(t_s, dtype=np.float64)
        tau = (t - self.start_s) / self.window_s
        inside = (tau >= 0.0) & (tau <= 1.0)
        return np.where(inside, 0.5 * (1.0 - np.cos(2.0 * np.pi * tau)), 0.0)

    def sample(self, t_s: np.ndarray) -> np.ndarray:
        """Gust velocity in world axes at ``t_s`` (s); float64 array of shape ``(K, 3)``."""
        t = as_grid(t_s)
        return self.shape(t)[:, None] * np.asarray(self.amplitude_m_s, dtype=np.float64)
