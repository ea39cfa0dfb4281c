"""The adaptive integrator option (scipy solve_ivp between controller updates)."""

from __future__ import annotations

import numpy as np

from rotorlab.scenario.build import parse_scenario
from rotorlab.sim.simulate import simulate

DEMO = {
    "vehicle": "quadsim-plus", "dt_s": 0.001, "duration_s": 3.0,
    "controller": {"type": "quadsim-pid", "rate_hz": 100},
    "commands": {"phi_deg": {"kind": "step", "time_s": 0.5, "final": 10}, "z_m": 2.0},
}  # fmt: skip


def test_adaptive_agrees_with_rk4_on_the_same_grid() -> None:
    rk4 = simulate(parse_scenario(DEMO, "demo.toml"))
    ada = simulate(parse_scenario({**DEMO, "integrator": "adaptive"}, "demo.toml"))
    assert ada.ok and rk4.ok
    np.testing.assert_array_equal(ada.t, rk4.t)
    # RK4 at 1 ms has a local error ~1e-12 here; the adaptive run is tighter than that
    assert np.max(np.abs(ada.state - rk4.state)) < 1e-8
    assert np.max(np.abs(ada.rotor_speed - rk4.rotor_speed)) < 1e-6
    assert np.max(np.abs(ada.throttle - rk4.throttle)) < 1e-8


def test_adaptive_free_fall_is_exact() -> None:
    sc = parse_scenario(
        {"vehicle": "quadsim-plus", "integrator": "adaptive", "dt_s": 0.01, "duration_s": 2.0,
         "initial": {"z_m": 50.0, "rotor_speed": "off"},
         "controller": {"type": "none", "actuation": "speed"}},
        "fall.toml",
    )  # fmt: skip
    r = simulate(sc)
    g = sc.vehicle.gravity_m_s2
    assert np.max(np.abs(r.z - (50.0 - 0.5 * g * r.t**2))) < 1e-8


def test_adaptive_run_through_the_singularity_stops_and_keeps_its_rows() -> None:
    sc = parse_scenario(
        {"vehicle": "quadsim-plus", "integrator": "adaptive", "dt_s": 0.001, "duration_s": 2.0,
         "initial": {"theta_deg": 80.0, "q_rad_s": 5.0},
         "controller": {"type": "none", "actuation": "speed"},
         "commands": {f"omega{i}_rad_s": "hover" for i in range(1, 5)}},
        "flip.toml",
    )  # fmt: skip
    r = simulate(sc)
    assert r.status == "euler-singularity"
    assert 0 < len(r.t) < 2001
    assert np.all(np.isfinite(r.state))
    assert np.max(np.abs(np.rad2deg(r.theta))) < 90.0
    t_stop = float(r.message.split("t = ")[1].split(" s")[0])
    assert r.t[-1] <= t_stop < r.t[-1] + 2 * sc.dt_s
