"""Record the golden results of every shipped example scenario.

Run only for an intentional change of results (and commit it on its own, with the
reason): ``.venv/bin/python tests/golden/record.py``. Each example's Result columns are
kept at full float64 precision, at most about 400 evenly spaced rows (the first and last
row always), in ``tests/golden/<example>.npz``; tests/test_golden.py compares against them.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = Path(__file__).resolve().parent
MAX_ROWS = 400

#: the model family, the Euler integrator, drag and wind on the demo: (name, example, overrides)
VARIANTS = (
    ("demo_hybrid", "quadsim_demo", {"model": "hybrid"}),
    ("demo_simplified", "quadsim_demo", {"model": "simplified"}),
    ("demo_hover_linear", "quadsim_demo", {"model": "hover-linear"}),
    ("demo_quaternion", "quadsim_demo", {"model": "quaternion"}),
    ("demo_euler", "quadsim_demo", {"integrator": "euler"}),
    ("demo_no_gyro_ground", "ic_ground", {"gyroscopic": False, "model": "quaternion"}),
    ("canal_pd_hybrid", "canal_pd", {"model": "hybrid"}),
    ("gust_hybrid_drag", "wind_gust_dryden", {"model": "hybrid"}),
    ("gust_quaternion", "wind_gust_dryden", {"model": "quaternion"}),
    ("lqr_simplified", "figure8_lqr", {"model": "simplified"}),
)


def example_scenarios() -> list[Path]:
    """Every example that is a scenario (a vehicle key, no [sweep] table)."""
    import tomllib

    out = []
    for p in sorted((ROOT / "examples").glob("*.toml")):
        table = tomllib.loads(p.read_text())
        if "vehicle" in table and "sweep" not in table:
            out.append(p)
    return out


def golden_rows(n: int) -> np.ndarray:
    """Indices of the rows kept of an n-row result."""
    stride = max(1, -(-n // MAX_ROWS))
    idx = np.arange(0, n, stride)
    if n and idx[-1] != n - 1:
        idx = np.append(idx, n - 1)
    return idx


def variant_scenario(example: str, overrides: dict):
    """The scenario of a golden variant: a shipped example with overrides."""
    import rotorlab
    from rotorlab.scenario.variants import variant

    return variant(rotorlab.load_scenario(ROOT / "examples" / f"{example}.toml"), overrides)


def record(name: str, scenario) -> Path:
    import rotorlab

    result = rotorlab.simulate(scenario)
    cols = result.columns()
    idx = golden_rows(len(result.t))
    target = GOLDEN / f"{name}.npz"
    np.savez_compressed(
        target,
        columns=np.array(list(cols)),
        rows=idx,
        n_rows=np.int64(len(result.t)),
        status=np.array(result.status),
        data=np.column_stack([np.asarray(v, dtype=float)[idx] for v in cols.values()]),
    )
    return target


if __name__ == "__main__":
    names = sys.argv[1:]
    import rotorlab

    for p in example_scenarios():
        if not names or p.stem in names:
            print(record(p.stem, rotorlab.load_scenario(p)))
    for name, example, overrides in VARIANTS:
        if not names or name in names:
            print(record(name, variant_scenario(example, overrides)))
