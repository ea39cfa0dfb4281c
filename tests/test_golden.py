"""Every shipped example (and a few variants over the model family) reproduces the results
recorded in tests/golden/ to 1e-9 relative, or 1e-12 absolute near zero."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

import rotorlab

GOLDEN = Path(__file__).parent / "golden"
_spec = importlib.util.spec_from_file_location("golden_record", GOLDEN / "record.py")
record = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(record)

RTOL = 1e-9
ATOL = 1e-12

CASES = [(p.stem, p.stem, None) for p in record.example_scenarios()] + [
    (name, example, overrides) for name, example, overrides in record.VARIANTS
]


def test_every_example_has_a_golden_file():
    names = {c[0] for c in CASES}
    files = {p.stem for p in GOLDEN.glob("*.npz")}
    assert names == files


@pytest.mark.parametrize("name,example,overrides", CASES, ids=[c[0] for c in CASES])
def test_matches_golden(name, example, overrides):
    if overrides is None:
        scenario = rotorlab.load_scenario(record.ROOT / "examples" / f"{example}.toml")
    else:
        scenario = record.variant_scenario(example, overrides)
    golden = np.load(GOLDEN / f"{name}.npz")
    result = rotorlab.simulate(scenario)
    assert result.status == str(golden["status"])
    assert len(result.t) == int(golden["n_rows"])
    cols = result.columns()
    assert list(cols) == list(golden["columns"])
    rows = golden["rows"]
    data = np.column_stack([np.asarray(v, dtype=float)[rows] for v in cols.values()])
    for j, col in enumerate(golden["columns"]):
        np.testing.assert_allclose(
            data[:, j], golden["data"][:, j], rtol=RTOL, atol=ATOL, equal_nan=True,
            err_msg=f"{name}: column {col}",
        )  # fmt: skip
