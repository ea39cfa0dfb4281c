"""Edges of validation and recording: non-finite numbers, pitch past 90 deg, durations that
are not whole steps, throttle against the speed range, commands as the controller held them."""

from __future__ import annotations

import copy
import tomllib

import numpy as np
import pytest

from rotorlab.errors import InputError
from rotorlab.scenario.build import parse_scenario
from rotorlab.sim.simulate import simulate
from rotorlab.vehicle.build import preset_path

BASE = {"vehicle": "quadsim-plus", "dt_s": 0.001, "duration_s": 0.5, "controller": {"type": "quadsim-pid"}}


def _with(**changes):
    data = copy.deepcopy(BASE)
    for dotted, value in changes.items():
        node = data
        *head, last = dotted.split("__")
        for part in head:
            node = node.setdefault(part, {})
        node[last] = value
    return data


@pytest.mark.parametrize(
    ("dotted", "value", "key"),
    [
        ("controller__roll", {"kp": float("inf")}, "controller.roll.kp"),
        ("controller__hover", float("nan"), "controller.hover"),
        ("controller__rate_hz", float("inf"), "controller.rate_hz"),
    ],
)
def test_non_finite_numbers_are_input_errors(dotted: str, value, key: str) -> None:
    with pytest.raises(InputError) as info:
        parse_scenario(_with(**{dotted: value}), "edge.toml")
    assert key in str(info.value) and "edge.toml" in str(info.value)


def test_non_finite_vehicle_coefficients_are_input_errors() -> None:
    vehicle = tomllib.loads(preset_path("quadsim-plus").read_text())
    for section, field in (("rotors", "thrust_coefficient"), ("rotors", "rotor_inertia_kg_m2"),
                           ("motor", "time_constant_s"), ("motor", "throttle_to_rpm_slope")):  # fmt: skip
        v = copy.deepcopy(vehicle)
        v[section][field] = float("inf")
        with pytest.raises(InputError) as info:
            parse_scenario({**BASE, "vehicle": v}, "edge.toml")
        assert f"vehicle.{section}.{field}" in str(info.value)


@pytest.mark.parametrize("theta_deg", [120.0, -95.0, 90.0])
def test_initial_pitch_at_or_past_90_deg_is_refused_on_euler_models(theta_deg: float) -> None:
    with pytest.raises(InputError) as info:
        parse_scenario(_with(initial__theta_deg=theta_deg), "edge.toml")
    assert "theta_deg" in str(info.value)
    # the quaternion model has no such limit
    sc = parse_scenario({**_with(initial__theta_deg=theta_deg), "model": "quaternion"}, "edge.toml")
    assert sc.x0[4] == pytest.approx(np.deg2rad(theta_deg))


def test_duration_must_be_a_whole_number_of_steps() -> None:
    with pytest.raises(InputError) as info:
        parse_scenario({**BASE, "dt_s": 0.003, "duration_s": 0.01}, "edge.toml")
    assert "duration_s" in str(info.value) and "0.009" in str(info.value)


def test_full_throttle_is_held_to_the_motor_speed_range() -> None:
    vehicle = tomllib.loads(preset_path("quadsim-plus").read_text())
    vehicle["motor"]["max_speed_rpm"] = 8000.0
    sc = parse_scenario(
        {"vehicle": vehicle, "dt_s": 0.001, "duration_s": 0.5, "initial": {"rotor_speed": "off"},
         "controller": {"type": "none", "actuation": "throttle"},
         "commands": {f"throttle{i}_pct": 100.0 for i in range(1, 5)}},
        "edge.toml",
    )  # fmt: skip
    r = simulate(sc)
    assert np.max(r.rotor_rpm) <= 8000.0 + 1e-6
    # a first-order approach to the limit, not to the fit's 9034.6 RPM
    tau = sc.vehicle.motor_time_constant_s
    np.testing.assert_allclose(r.rotor_rpm[:, 0], 8000.0 * (1 - np.exp(-r.t / tau)), rtol=1e-6, atol=1e-6)
    assert r.saturated.all()


def test_recorded_commands_are_those_the_controller_held() -> None:
    sc = parse_scenario(
        {**BASE, "controller": {"type": "quadsim-pid", "rate_hz": 50},
         "commands": {"phi_deg": {"kind": "step", "time_s": 0.005, "final": 10.0}}},
        "edge.toml",
    )  # fmt: skip
    r = simulate(sc)
    # the controller updates at 0, 0.02, 0.04 s: the step is seen from t = 0.02 s on
    held = r.commands["phi"]
    assert np.all(held[r.t < 0.02 - 1e-12] == 0.0)
    assert np.all(held[r.t >= 0.02 - 1e-12] == pytest.approx(np.deg2rad(10.0)))
    np.testing.assert_allclose(held, r.inner_ref[:, 0])
