"""What every wind field shares: the field types, the time grid, the base model."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Annotated

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

#: A finite float; ints are accepted, booleans, strings, NaN and infinities are not.
FiniteFloat = Annotated[float, Field(strict=True, allow_inf_nan=False)]
#: A finite float > 0.
PositiveFloat = Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0.0)]
#: A finite float >= 0.
NonNegativeFloat = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0.0)]
#: A world-axes vector [x, y, z] of finite floats.
Vector3 = tuple[FiniteFloat, FiniteFloat, FiniteFloat]


def as_grid(t_s: np.ndarray | Sequence[float]) -> np.ndarray:
    """Times in s as a 1-D float64 array (a scalar becomes one sample)."""
    t = np.asarray(t_s, dtype=np.float64)
    if t.ndim == 0:
        t = t.reshape(1)
    if t.ndim != 1:
        raise ValueError(f"expected a 1-D time grid of shape (K,), got shape {t.shape}")
    return t


def sample_period(t: np.ndarray) -> float:
    """The period of a uniform, increasing grid with at least 2 samples; ValueError otherwise."""
    if not np.all(np.isfinite(t)):
        raise ValueError("expected finite times in the time grid")
    dt = np.diff(t)
    period = float((t[-1] - t[0]) / (t.shape[0] - 1))
    if not period > 0.0:
        raise ValueError("expected a strictly increasing time grid")
    if np.max(np.abs(dt - period)) > 1e-6 * period:
        raise ValueError(
            "expected a uniform time grid (Dryden turbulence is generated for one sample period), "
            f"got steps from {float(dt.min())!r} s to {float(dt.max())!r} s"
        )
    return period


class WindBase(BaseModel):
    """Common base: frozen, no unknown keys; subclasses implement sample."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    def sample(self, t_s: np.ndarray) -> np.ndarray:
        """Wind velocity in world axes (m/s) at the times ``t_s`` (s), shape ``(K, 3)``."""
        raise NotImplementedError
