"""The same scenario through every model of the family, and how far each strays."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..dynamics.registry import MODEL_NAMES
from ..output.result import Result
from ..scenario.build import load_scenario
from ..sim.simulate import simulate


def max_deviation(result: Result, reference: Result) -> dict[str, float]:
    """Largest deviation over the common rows: position [m], attitude [rad] (wrapped),
    body velocity [m/s], body rates [rad/s]."""
    n = min(len(result.t), len(reference.t))
    if n == 0:
        return dict.fromkeys(("position", "attitude", "velocity", "rates"), float("nan"))
    a, b = result.state[:n], reference.state[:n]
    d_att = (a[:, 3:6] - b[:, 3:6] + np.pi) % (2 * np.pi) - np.pi
    return {
        "position": float(np.max(np.linalg.norm(a[:, 0:3] - b[:, 0:3], axis=1))),
        "attitude": float(np.max(np.abs(d_att))),
        "velocity": float(np.max(np.linalg.norm(a[:, 6:9] - b[:, 6:9], axis=1))),
        "rates": float(np.max(np.linalg.norm(a[:, 9:12] - b[:, 9:12], axis=1))),
    }


def compare_models(scenario_path: str | Path) -> tuple[dict[str, Result], dict[str, dict[str, float]]]:
    """Fly every model with the scenario's inputs; deviations from the body-frame model."""
    base = load_scenario(scenario_path)
    results = {name: simulate(base.replace(model=name)) for name in MODEL_NAMES}
    ref = results["body"]
    return results, {name: max_deviation(r, ref) for name, r in results.items()}
