"""`rotorlab compare-models --effects`: a flight with and without each of its effects."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rotorlab.output.io import read_result_csv
from subprocess_env import invoke

SCENARIO = """\
name = "effects"
vehicle = "quadsim-plus"
dt_s = 0.002
duration_s = 1.0
ground_effect = {ground}

[initial]
z_m = 0.3
rotor_speed = "hover"

[controller]
type = "quadsim-pid"

[commands]
z_m = 0.3
{faults}"""

FAULT = """
[[faults]]
rotor = 2
time_s = 0.4
thrust_fraction = 0.6
"""


def test_each_effect_off_in_turn(tmp_path: Path) -> None:
    """With a fault and ground effect on: the flight as given, without the fault, without
    ground effect and without both, overlaid; the flight as given deviates from itself by
    nothing, and without the fault the vehicle no longer tips over after 0.4 s."""
    f = tmp_path / "effects.toml"
    f.write_text(SCENARIO.format(ground="true", faults=FAULT))
    out = tmp_path / "out"
    res = invoke("compare-models", f, "--effects", "--out", out)
    assert res.exit_code == 0, res.stderr
    assert "maximum deviation from the flight with every effect" in res.stdout
    names = ("with_all", "without_faults", "without_ground-effect", "without_any")
    cols = {n: read_result_csv(out / f"result_{n}.csv") for n in names}
    assert (out / "compare.png").is_file()
    early = cols["with_all"]["t"] < 0.4
    # before the fault only the ground effect separates the flights: it scales the rotors'
    # thrust and moments alike, so the roll stays at rounding level in both
    np.testing.assert_allclose(cols["with_all"]["phi"][early], cols["without_ground-effect"]["phi"][early],
                               rtol=0, atol=1e-15)  # fmt: skip
    late = cols["with_all"]["t"] > 0.6
    def tilt(c):
        return np.hypot(c["phi"], c["theta"])[late].max()

    tilt_with, tilt_without = tilt(cols["with_all"]), tilt(cols["without_faults"])
    assert tilt_with > 10 * tilt_without + 1e-3
    # the ground effect lifts the vehicle near the floor: without it the hover speed holds less
    assert not np.array_equal(cols["with_all"]["z"][early], cols["without_ground-effect"]["z"][early])


def test_a_scenario_without_effects_is_a_one_line_error(tmp_path: Path) -> None:
    f = tmp_path / "plain.toml"
    f.write_text(SCENARIO.format(ground="false", faults=""))
    res = invoke("compare-models", f, "--effects", "--out", tmp_path / "out")
    assert res.exit_code == 2
    assert "no effect to compare" in res.stderr and len(res.stderr.strip().splitlines()) == 1


def test_the_compliant_floor_against_the_kits_ground(tmp_path: Path) -> None:
    """examples/takeoff_landing.toml with --effects: without the contact model the kit's
    rigid ground holds the centre of mass at z >= 0, so after the landing (its reference
    is z = 0) the vehicle sits at z = 0 there and on its feet, a leg height less the 2 mm
    sinkage (0.0536 m), with the compliant floor; in the air the two fly alike."""
    example = Path(__file__).parents[1] / "examples" / "takeoff_landing.toml"
    out = tmp_path / "out"
    res = invoke("compare-models", example, "--effects", "--out", out)
    assert res.exit_code == 0, res.stderr
    with_all = read_result_csv(out / "result_with_all.csv")
    without = read_result_csv(out / "result_without_contact.csv")
    assert abs(with_all["z"][-1] - 0.0535625) < 2e-3
    assert abs(without["z"][-1]) < 2e-3
    aloft = (with_all["t"] > 3.5) & (with_all["t"] < 7.0)
    assert np.max(np.abs(with_all["x"][aloft] - without["x"][aloft])) < 0.05
