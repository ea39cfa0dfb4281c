"""simulate_batch(base, overrides): element i equals simulate(variant(base, overrides_i)) exactly.

Overrides are dotted keys into the scenario file (vehicle, controller, initial conditions,
commands, disturbances, structure keys such as model and dt_s). Runs with different
structures share one call, runs that stop early sit beside normal ones, and a bad override
is an InputError naming its key. Runs are short (1 s at dt = 2 ms, every 10th row kept).
"""

from __future__ import annotations

import copy

import numpy as np
import pytest

from rotorlab.errors import InputError
from rotorlab.scenario.build import load_scenario, parse_scenario
from rotorlab.scenario.variants import variant
from rotorlab.sim.batch import simulate_batch, structure_key
from rotorlab.sim.simulate import simulate

#: Result arrays compared element for element (NaN where a quantity does not apply)
ARRAYS = ("t", "state", "rotor_speed", "rotor_cmd", "request", "inner_ref", "wrench", "saturated")

BASE = {
    "name": "batch-base",
    "vehicle": "quadsim-plus",
    "dt_s": 0.002,
    "duration_s": 1.0,
    "output": {"every": 10},
    "initial": {"z_m": 1.0, "rotor_speed": "hover"},
    "controller": {"type": "quadsim-pid"},
    "commands": {"phi_deg": {"kind": "step", "time_s": 0.2, "final": 5.0}, "z_m": 1.0},
}

#: pitches through 90 deg within a few steps: the Euler-angle model stops early
SINGULAR = {
    "initial.theta_deg": 80.0, "initial.q_rad_s": 6.0, "initial.phi_deg": 0.0, "initial.psi_deg": 0.0,
    "controller": {"type": "none", "actuation": "speed"}, "commands": {},
}  # fmt: skip
#: a roll rate no fixed-step integrator can follow: the state overflows to inf / NaN
DIVERGING = {"initial.p_rad_s": 1.0e6}


@pytest.fixture(scope="module")
def base():
    return parse_scenario(copy.deepcopy(BASE), "batch-base.toml")


def assert_same(a, b) -> None:
    """Two Results are the same flight, bit for bit."""
    assert a.status == b.status
    assert a.message == b.message
    for name in ARRAYS:
        x, y = getattr(a, name), getattr(b, name)
        assert x.shape == y.shape, name
        assert np.array_equal(x, y, equal_nan=True), name
    assert (a.throttle is None) == (b.throttle is None)
    if a.throttle is not None:
        assert np.array_equal(a.throttle, b.throttle, equal_nan=True)
    assert a.commands.keys() == b.commands.keys()
    for key in a.commands:
        assert np.array_equal(a.commands[key], b.commands[key]), key


def assert_batch_equals_singles(base, overrides, **kwargs):
    batch = simulate_batch(base, overrides, **kwargs)
    assert len(batch) == len(overrides)
    singles = [simulate(variant(base, o)) for o in overrides]
    for i, (b, s) in enumerate(zip(batch, singles, strict=True)):
        try:
            assert_same(b, s)
        except AssertionError as exc:
            raise AssertionError(f"run {i} ({overrides[i]}): {exc}") from None
    return batch


def test_mixed_parameters_of_every_category(base) -> None:
    overrides = [
        {},
        {"vehicle.mass_kg": 1.2},
        {"vehicle.inertia.diagonal_kg_m2": [0.011, 0.009, 0.02], "vehicle.motor.time_constant_s": 0.05},
        {"controller.roll.kp": 3.0, "controller.roll.kd": 0.8},
        {"controller.pitch.kd": 2.0, "controller.altitude.ki": 0.3},
        {"initial.phi_deg": 8.0, "initial.q_deg_s": 20.0},
        {"commands.phi_deg": -4.0, "commands.theta_deg": {"kind": "step", "time_s": 0.3, "final": 3.0}},
        {"disturbance.fx_N": 0.4},
        {"disturbance.ty_N_m": {"kind": "step", "time_s": 0.4, "final": 0.02}},
        {  # one run changing all five categories at once
            "vehicle.mass_kg": 0.9, "controller.yaw.kp": 2.0, "initial.psi_deg": 10.0,
            "commands.z_m": 1.3, "disturbance.fy_N": -0.2,
        },
    ]  # fmt: skip
    batch = assert_batch_equals_singles(base, overrides)
    assert [r.status for r in batch] == ["ok"] * len(overrides)
    # every run flies in the one structure group, and the overrides really were applied
    assert len({structure_key(r.scenario) for r in batch}) == 1
    assert batch[1].scenario.vehicle.mass_kg == 1.2
    assert np.array_equal(np.diag(batch[2].scenario.vehicle.inertia_kg_m2), [0.011, 0.009, 0.02])
    assert batch[5].state[0, 3] == pytest.approx(np.deg2rad(8.0))
    assert batch[6].commands["phi"][-1] == pytest.approx(np.deg2rad(-4.0))
    # and the flights differ from each other (no row is the base flown again)
    finals = np.array([r.state[-1] for r in batch])
    gaps = np.abs(finals[:, None, :] - finals[None, :, :]).sum(axis=2) + np.eye(len(batch))
    assert gaps.min() > 1e-9


def test_different_structures_in_one_batch(base) -> None:
    overrides = [
        {},
        {"model": "quaternion"},
        {"dt_s": 0.001},
        {"model": "quaternion", "dt_s": 0.001, "vehicle.mass_kg": 1.1},
        {"integrator": "euler", "controller.roll.kp": 2.5},
        {"output.every": 5, "initial.phi_deg": 3.0},
        {"vehicle": "quadsim-x"},
        {"model": "quaternion", "initial.theta_deg": 4.0},
    ]
    batch = assert_batch_equals_singles(base, overrides)
    assert len({structure_key(r.scenario) for r in batch}) == 6
    assert [r.scenario.model for r in batch[:4]] == ["body", "quaternion", "body", "quaternion"]
    assert [len(r.t) for r in batch[:3]] == [51, 51, 101]
    assert len(batch[5].t) == 101
    assert batch[6].scenario.vehicle.layout == "x"


def test_early_stops_mixed_with_normal_runs(base) -> None:
    overrides = [
        {},
        SINGULAR,
        {"controller.roll.kp": 3.0},
        DIVERGING,
        {"initial.phi_deg": 2.0},
        {**SINGULAR, "vehicle.mass_kg": 1.3},
    ]
    batch = assert_batch_equals_singles(base, overrides)
    statuses = [r.status for r in batch]
    assert statuses == ["ok", "euler-singularity", "ok", "diverged", "ok", "euler-singularity"]
    full = len(batch[0].t)
    for r in batch:
        if r.ok:
            assert len(r.t) == full and not r.message
        else:
            assert 1 <= len(r.t) < full and r.message
            assert np.all(np.isfinite(r.state))  # the rows kept are the ones flown before the stop


@pytest.mark.parametrize("chunk_size", [1, 2])
def test_chunking_does_not_change_results(base, chunk_size) -> None:
    overrides = [{}, SINGULAR, {"vehicle.mass_kg": 1.1}, {"dt_s": 0.001}, DIVERGING]
    assert_batch_equals_singles(base, overrides, chunk_size=chunk_size)


def test_disturbance_in_some_runs_only(base) -> None:
    """A constant (absent) disturbance and a per-step one share a kernel call."""
    torque_step = {"kind": "step", "time_s": 0.1, "final": 0.01}
    overrides = [{}, {"disturbance.fx_N": 0.5}, {}, {"disturbance.tz_N_m": torque_step}]
    batch = assert_batch_equals_singles(base, overrides)
    assert batch[1].state[-1, 0] > batch[0].state[-1, 0] + 1e-3  # pushed along +x


def test_no_overrides_is_the_base_run(base) -> None:
    (only,) = simulate_batch(base)
    assert_same(only, simulate(base))
    assert variant(base, {}) is base


def test_overrides_leave_the_base_untouched(base) -> None:
    before = copy.deepcopy(base.raw)
    simulate_batch(base, [{"vehicle.mass_kg": 2.0, "controller.roll.kp": 9.0, "initial.phi_deg": 1.0}])
    assert base.raw == before
    # the preset read for one variant is not shared with the next one
    heavy = variant(base, {"vehicle.mass_kg": 2.0})
    other = variant(base, {"vehicle.motor.time_constant_s": 0.05})
    assert heavy.vehicle.mass_kg == 2.0
    assert other.vehicle.mass_kg == base.vehicle.mass_kg


def test_vehicle_file_relative_to_the_scenario(tmp_path) -> None:
    (tmp_path / "craft").mkdir()
    (tmp_path / "craft" / "box.toml").write_text(
        'name = "box"\nmass_kg = 1.0\ninertia = { diagonal_kg_m2 = [0.01, 0.01, 0.02] }\n'
        'rotors = { layout = "x", arm_length_m = 0.2, thrust_coefficient = 1e-5, '
        "torque_coefficient = 2e-7 }\n"
        "motor = { time_constant_s = 0.02, max_speed_rad_s = 1500.0 }\n"
    )
    (tmp_path / "s.toml").write_text(
        'vehicle = "craft/box.toml"\ndt_s = 0.002\nduration_s = 0.5\n'
        '[initial]\nz_m = 1.0\nrotor_speed = "hover"\n'
        '[controller]\ntype = "none"\nactuation = "speed"\n'
        '[commands]\nomega1_rad_s = "hover"\nomega2_rad_s = "hover"\nomega3_rad_s = "hover"\n'
        'omega4_rad_s = "hover"\n'
    )
    sc = load_scenario(tmp_path / "s.toml")
    overrides = [{}, {"vehicle.mass_kg": 1.5}, {"vehicle.rotors.arm_length_m": 0.25, "initial.phi_deg": 2.0}]
    batch = assert_batch_equals_singles(sc, overrides)
    assert [r.scenario.vehicle.mass_kg for r in batch] == [1.0, 1.5, 1.0]
    # "hover" is the variant's own hover speed: sqrt(1.5) times the base's, and it still hovers
    assert batch[1].rotor_speed[-1, 0] == pytest.approx(batch[0].rotor_speed[-1, 0] * np.sqrt(1.5))
    assert batch[1].state[-1, 2] == pytest.approx(1.0)


BAD = [
    ("vehicle.mass_kg", -1.0),
    ("vehicle.mas_kg", 1.0),
    ("vehicle.inertia.diagonal_kg_m2", [0.01, 0.01]),
    ("controller.roll.kpp", 1.0),
    ("controller.roll.kp", -2.0),
    ("initial.phi_deg", "five"),
    ("commands.foo_deg", 1.0),
    ("disturbance.fx_N", "abc"),
    ("dt_s", 0.0),
    ("initial.z_m.x", 3.0),  # a table where the file has a number
]


@pytest.mark.parametrize(("key", "value"), BAD, ids=[k for k, _ in BAD])
def test_bad_override_names_its_key(base, key, value) -> None:
    with pytest.raises(InputError) as info:
        simulate_batch(base, [{}, {"controller.roll.kp": 3.0}, {key: value}])
    msg = str(info.value)
    assert f"'{key}'" in msg, msg
    assert "\n" not in msg
    assert info.value.key == key
