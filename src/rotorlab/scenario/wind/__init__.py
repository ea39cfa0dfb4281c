"""Wind fields: constant wind, the 1-cosine discrete gust, Dryden turbulence and their sums.

A scenario file gives the wind as a table with a ``kind`` key, e.g. in TOML::

    wind = { kind = "constant", velocity_m_s = [3.0, 0.0, 0.0] }
    wind = { kind = "gust", start_s = 2.0, duration_s = 1.5, amplitude_m_s = [0.0, 4.0, 0.0] }
    wind = { kind = "dryden", seed = 7, airspeed_m_s = 5.0, altitude_m = 10.0,
             wind_speed_at_6m_m_s = 7.7, mean_m_s = [5.0, 0.0, 0.0] }
    wind = { kind = "sum", terms = [ { kind = "constant", velocity_m_s = [2, 0, 0] },
             { kind = "dryden", seed = 1, airspeed_m_s = 2.0, sigma_u_m_s = 0.5,
               sigma_v_m_s = 0.5, sigma_w_m_s = 0.3, L_u_m = 30.0, L_v_m = 30.0, L_w_m = 5.0 } ] }

Every model's :meth:`sample` takes a time grid ``t_s`` of shape ``(K,)`` (s) and returns
the wind velocity in world axes, shape ``(K, 3)``, m/s (world frame, z up). The wind is
sampled once, before the compiled simulation kernel runs; the kernel uses the
air-relative velocity in its drag model.

The kinds: :mod:`~rotorlab.scenario.wind.gust` (constant wind, the discrete gust) and
:mod:`~rotorlab.scenario.wind.dryden` (Dryden turbulence); a ``sum`` adds any of them.

Every model is frozen and forbids unknown keys; validation (``pydantic.ValidationError``,
naming the field) rejects non-finite numbers, booleans and strings where numbers are
expected, ``sigma < 0``, ``L <= 0``, ``airspeed_m_s <= 0``, ``duration_s <= 0``,
``length_m <= 0``, vectors without exactly 3 components, a negative or non-integer seed,
an empty ``sum`` and inconsistent parameter groups (both ``duration_s`` and ``length_m``,
``length_m`` without ``airspeed_m_s``, explicit and low-altitude Dryden parameters
together, or an incomplete group).
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

import numpy as np
from pydantic import ConfigDict, Field, TypeAdapter

from .base import WindBase, as_grid
from .dryden import DrydenTurbulence
from .gust import ConstantWind, DiscreteGust


class WindSum(WindBase):
    """The sum of one or more wind fields."""

    kind: Literal["sum"] = "sum"
    terms: tuple[WindField, ...] = Field(min_length=1)

    def sample(self, t_s: np.ndarray) -> np.ndarray:
        """Sum of the terms' velocities at ``t_s`` (s), shape ``(K, 3)``."""
        t = as_grid(t_s)
        total = np.zeros((t.shape[0], 3), dtype=np.float64)
        for term in self.terms:
            total = total + term.sample(t)
        return total


#: Any wind field, discriminated by its ``kind`` key; usable as a pydantic field type.
WindField = Annotated[
    ConstantWind | DiscreteGust | DrydenTurbulence | WindSum,
    Field(discriminator="kind"),
]

WindSum.model_rebuild()

_WIND_ADAPTER: TypeAdapter[Any] = TypeAdapter(WindField, config=ConfigDict(title="wind"))


def parse_wind(data: Any) -> ConstantWind | DiscreteGust | DrydenTurbulence | WindSum:
    """Validate plain data (a dict from TOML) into a wind field.

    Raises ``pydantic.ValidationError`` on bad input; the error locations (or, for checks
    across keys, the messages) name the offending keys.
    """
    return _WIND_ADAPTER.validate_python(data)


def sample_wind(
    wind: ConstantWind | DiscreteGust | DrydenTurbulence | WindSum | None, t_s: np.ndarray
) -> np.ndarray:
    """``wind.sample(t_s)``, or zeros of shape ``(K, 3)`` for ``None`` (no wind)."""
    t = as_grid(t_s)
    if wind is None:
        return np.zeros((t.shape[0], 3), dtype=np.float64)
    return wind.sample(t)
