"""No controller (the open loop): no gain tables, an all-zero gain row."""

from __future__ import annotations

from typing import Any

import numpy as np

from ...layout import NG

TABLES: dict[str, tuple[Any, Any]] = {}


def pack(spec: Any, vehicle: Any, file: str, model: str = "body") -> np.ndarray:
    """An all-zero gain row (NG,)."""
    return np.zeros(NG)


def used_integrators(gains: np.ndarray) -> list[int]:
    return []
