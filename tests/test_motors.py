"""The motor forms of the registry: the speed lag and the lecture's thrust lag (eq 48, 51).

The thrust lag T_i = K w/(s + w) u_i keeps the rotor thrusts in the motor slots; these
tests check its step response against the closed form T(t) = T1 + (T0 - T1) exp(-w t), in
the fixed-step kernel and in the adaptive path, that it differs from a speed lag of the
same time constant as docs/model.md section 4 says, and the vehicle file's motor keys.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorlab.dynamics.registry import MOTORS, motor_entry
from rotorlab.errors import InputError
from rotorlab.params import vehicle_params
from rotorlab.scenario.build import parse_scenario
from rotorlab.sim.simulate import simulate
from rotorlab.vehicle.build import load_vehicle, parse_vehicle

QBALL = load_vehicle("qball-x4")
W = 1.0 / QBALL.motor_time_constant_s  # the bandwidth w [rad/s]


def _step_scenario(vehicle, *, dt_s: float, n_rows: int, w0: float, w1: float, integrator: str = "rk4"):
    """Open loop on rotor speeds: every command steps from w0 to w1 at t = 0 (the first
    controller update), the rotors starting at w0."""
    step = {"kind": "step", "time_s": 0.0, "initial": w0, "final": w1}
    return parse_scenario(
        {
            "vehicle": vehicle,
            "dt_s": dt_s,
            "duration_s": n_rows * dt_s,
            "integrator": integrator,
            "controller": {"type": "none", "actuation": "speed"},
            "commands": {f"omega{i}_rad_s": step for i in range(1, 5)},
            "initial": {"z_m": 50.0, "rotor_speed_rad_s": [w0] * 4},
        },
        "motor-step.toml",
    )


def test_qball_preset_uses_the_thrust_lag():
    assert QBALL.motor_form == "thrust-lag"
    assert W == pytest.approx(15.0, rel=1e-12)
    assert QBALL.pwm_gain_n == 10.0
    # the top speed is that of full PWM: C_T Omega_max^2 = K
    assert QBALL.thrust_coeff * QBALL.max_speed_rad_s**2 == pytest.approx(10.0, rel=1e-12)


def test_full_step_reaches_63_percent_of_its_thrust_at_one_over_w():
    """From rest to full PWM: T(1/w) = (1 - 1/e) K, RK4 with dt = 1/(100 w)."""
    dt = 1.0 / (100.0 * W)
    r = simulate(_step_scenario("qball-x4", dt_s=dt, n_rows=300, w0=0.0, w1=QBALL.max_speed_rad_s))
    assert r.ok, r.message
    thrust = QBALL.thrust_coeff * r.rotor_speed**2  # (R, 4) [N]
    np.testing.assert_allclose(thrust[100], (1.0 - math.exp(-1.0)) * 10.0, rtol=1e-9)
    # and the whole response is the first-order one, T(t) = K (1 - exp(-w t))
    np.testing.assert_allclose(thrust[:, 0], 10.0 * (1.0 - np.exp(-W * r.t)), rtol=0, atol=1e-9)


def test_adaptive_path_flies_the_thrust_lag_too():
    dt = 1.0 / (100.0 * W)
    w0, w1 = 500.0, 900.0
    r = simulate(_step_scenario("qball-x4", dt_s=dt, n_rows=200, w0=w0, w1=w1, integrator="adaptive"))
    assert r.ok, r.message
    ct = QBALL.thrust_coeff
    expected = ct * w1**2 + (ct * w0**2 - ct * w1**2) * np.exp(-W * r.t)
    np.testing.assert_allclose(ct * r.rotor_speed[:, 2] ** 2, expected, rtol=1e-8)


def test_a_speed_lag_of_the_same_time_constant_lags_thrust_more():
    """docs/model.md section 4: for a full step from rest a speed lag gives
    T = K (1 - exp(-t/tau))^2, 40 % of K at t = tau, where the thrust lag gives 63.2 %."""
    data = _qball_dict(motor={"time_constant_s": 1.0 / 15.0, "max_speed_rad_s": 1000.0})
    speed_lag = parse_vehicle(data, "qball-speed-lag.toml")
    assert speed_lag.motor_form == "speed-lag"
    dt = 1.0 / (100.0 * W)
    r = simulate(_step_scenario(data, dt_s=dt, n_rows=120, w0=0.0, w1=1000.0))
    frac = speed_lag.thrust_coeff * r.rotor_speed[100, 0] ** 2 / 10.0
    assert frac == pytest.approx((1.0 - math.exp(-1.0)) ** 2, rel=1e-8)
    # small steps about a trim agree to first order: a 1 % speed step is a 2 % thrust
    # step either way, and the two responses differ by second-order terms only
    w0 = 700.0
    r_t = simulate(_step_scenario("qball-x4", dt_s=dt, n_rows=120, w0=w0, w1=1.01 * w0))
    r_s = simulate(_step_scenario(data, dt_s=dt, n_rows=120, w0=w0, w1=1.01 * w0))
    dev = np.max(np.abs(r_t.rotor_speed - r_s.rotor_speed)) / (0.01 * w0)
    assert 1e-4 < dev < 1e-2


def test_hover_holds_with_the_thrust_lag():
    v = QBALL
    h = v.hover_speed_rad_s
    r = simulate(_step_scenario("qball-x4", dt_s=1e-3, n_rows=2000, w0=h, w1=h))
    assert r.ok
    assert np.max(np.abs(r.z - 50.0)) < 1e-9
    np.testing.assert_allclose(r.rotor_speed, h, rtol=1e-12)
    np.testing.assert_allclose(r.wrench[:, 0], v.weight_n, rtol=1e-12)


def test_motor_entries_map_state_and_speed():
    om = np.array([0.0, 100.0, 400.0, 900.0])
    for entry in MOTORS.values():
        np.testing.assert_allclose(entry.speed_of_state(entry.state_of_speed(om, 2e-5), 2e-5), om, rtol=1e-15)
    np.testing.assert_allclose(motor_entry("thrust-lag").state_of_speed(om, 2e-5), 2e-5 * om**2)
    with pytest.raises(ValueError, match="thrust-lag"):
        motor_entry("rpm-lag")
    # the kernel reads w from the time-constant slot and 1/C_T from its own
    p = vehicle_params(QBALL)
    from rotorlab.layout import P_INV_CT, P_INV_TAU

    assert p[P_INV_TAU] == pytest.approx(15.0, rel=1e-12)
    assert p[P_INV_CT] == pytest.approx(1e5, rel=1e-12)


def _qball_dict(motor: dict) -> dict:
    import tomllib

    from rotorlab.vehicle.build import preset_path

    data = tomllib.loads(preset_path("qball-x4").read_text())
    data["motor"] = motor
    return data


@pytest.mark.parametrize(
    ("motor", "needle"),
    [
        ({"form": "thrust-lag", "pwm_gain_n": 10.0}, "bandwidth_rad_s and pwm_gain_n"),
        ({"form": "thrust-lag", "bandwidth_rad_s": 15.0, "pwm_gain_n": 10.0, "time_constant_s": 0.1},
         "no time_constant_s"),
        ({"form": "thrust-lag", "bandwidth_rad_s": 15.0, "pwm_gain_n": 10.0, "max_speed_rad_s": 900.0},
         "no max_speed_rad_s"),
        ({"form": "thrust-lag", "bandwidth_rad_s": -1.0, "pwm_gain_n": 10.0}, "bandwidth_rad_s"),
        ({"form": "speed-lag", "max_speed_rad_s": 900.0}, "time_constant_s"),
        ({"time_constant_s": 0.1, "max_speed_rad_s": 900.0, "pwm_gain_n": 3.0}, "pwm_gain_n only"),
        ({"form": "rpm-lag", "time_constant_s": 0.1, "max_speed_rad_s": 900.0}, "form"),
    ],
)  # fmt: skip
def test_bad_motor_keys_name_the_key(motor: dict, needle: str):
    with pytest.raises(InputError) as exc:
        parse_vehicle(_qball_dict(motor), "v.toml")
    msg = str(exc.value)
    assert "v.toml" in msg and "motor" in msg and needle in msg


def test_the_vehicle_schema_offers_every_registered_motor_form():
    from typing import get_args

    from rotorlab.dynamics.registry import MOTOR_NAMES
    from rotorlab.vehicle.schema import MotorSpec

    assert set(get_args(MotorSpec.model_fields["form"].annotation)) == set(MOTOR_NAMES)
    for entry in MOTORS.values():
        mod = entry.compiled()
        for name in ("rotor_speed", "state_of_speed", "lane_view", "lane_rows"):
            assert callable(getattr(mod, name)), (entry.name, name)
