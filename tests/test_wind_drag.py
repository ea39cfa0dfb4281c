"""Wind through drag: the air-relative velocity in every model, in open and closed loop.

Drag acts on the velocity relative to the air, F = -diag(k1, k2, k3) (V_w - wind_w), with
the wind sampled into the disturbance columns layout.D_WIND_W. Without drag (or with zero
coefficients) the wind cannot act at all. Closed-loop numbers were measured with rotorlab
0.1 and are given next to the thresholds.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from rotorlab.config import read_toml
from rotorlab.dynamics.api import state_derivative
from rotorlab.dynamics.registry import MODEL_NAMES, MODELS
from rotorlab.layout import D_WIND_W, ND, S_VEL
from rotorlab.params import vehicle_params
from rotorlab.rotation import euler_to_rotation
from rotorlab.scenario.build import parse_scenario
from rotorlab.sim.pack import model_state as from_canonical
from rotorlab.sim.simulate import simulate
from rotorlab.vehicle.build import parse_vehicle, preset_path

ROOT = Path(__file__).resolve().parents[1]
MODEL_LIST = MODEL_NAMES  # body, hybrid, simplified, hover-linear, quaternion
DRAG_VEHICLE = ROOT / "examples" / "quadsim_drag.toml"  # quadsim-plus, k1 = k2 = 0.1, k3 = 0.15

#: large, unequal coefficients so that the time constants m / k are ~1 s and differ per axis
K = (1.0, 1.5, 0.8)


def _draggy_vehicle_data(k=K) -> dict:
    data = read_toml(preset_path("quadsim-plus"))
    data["name"] = "quadsim-plus-draggy"
    data["drag"] = {"k1": k[0], "k2": k[1], "k3": k[2]}
    return data


# ------------------------------------------------------------------ the drag force itself


@pytest.mark.parametrize("model", MODEL_LIST)
def test_drag_force_is_minus_k_times_the_air_relative_velocity(model: str) -> None:
    """Rotors stopped and no rates: the only forces are gravity and drag, so
    m (a_w + g e_z) must equal -diag(k) (V_w - wind) for any attitude, velocity and wind
    (level attitude for the hover-linear model, which takes R = I)."""
    v = parse_vehicle(_draggy_vehicle_data(), "draggy.toml")
    p = vehicle_params(v, drag=True)
    mid = model
    rng = np.random.default_rng(11)
    k = np.array(K)
    for _ in range(20):
        att = np.zeros(3) if model == "hover-linear" else rng.uniform(-1.2, 1.2, 3)
        R = euler_to_rotation(*att)
        v_w = rng.uniform(-5.0, 5.0, 3)
        wind = rng.uniform(-6.0, 6.0, 3)
        c = np.concatenate([rng.uniform(-3, 3, 3), att, R.T @ v_w, np.zeros(3)])
        x = from_canonical(mid, c, np.zeros(4))
        dist = np.zeros(ND)
        dist[D_WIND_W : D_WIND_W + 3] = wind
        out = state_derivative(mid, x, np.zeros(4), p, dist)
        a_w = out[S_VEL : S_VEL + 3] if MODELS[mid].world_velocity else R @ out[S_VEL : S_VEL + 3]
        force = v.mass_kg * (a_w + np.array([0.0, 0.0, v.gravity_m_s2]))
        np.testing.assert_allclose(force, -k * (v_w - wind), rtol=1e-12, atol=1e-12)
        # in still air moving with the wind there is no drag at all
        c_still = c.copy()
        c_still[6:9] = R.T @ wind
        out = state_derivative(mid, from_canonical(mid, c_still, np.zeros(4)), np.zeros(4), p, dist)
        a_w = out[S_VEL : S_VEL + 3] if MODELS[mid].world_velocity else R @ out[S_VEL : S_VEL + 3]
        np.testing.assert_allclose(a_w, [0.0, 0.0, -v.gravity_m_s2], rtol=0, atol=1e-12)


# ------------------------------------------------------------------ terminal velocity


@pytest.mark.parametrize("wind", [(2.0, -1.5, 0.0), (0.0, 0.0, 0.6)], ids=["horizontal", "vertical"])
@pytest.mark.parametrize("model", MODEL_LIST)
def test_weight_balanced_vehicle_drifts_to_the_wind_velocity(model: str, wind) -> None:
    """Rotors held at the hover speed (thrust = weight exactly, no torque), level, at rest,
    in a constant wind: each axis relaxes as V = w (1 - exp(-k t / m)) and the vehicle ends
    up moving with the air, in every model."""
    dt, T = 0.005, 15.0
    sc = parse_scenario(
        {
            "vehicle": _draggy_vehicle_data(),
            "model": model,
            "drag": True,
            "dt_s": dt,
            "duration_s": T,
            "initial": {"z_m": 10.0, "rotor_speed": "hover"},
            "controller": {"type": "none", "actuation": "speed"},
            "commands": {f"omega{i}_rad_s": "hover" for i in range(1, 5)},
            "wind": {"kind": "constant", "velocity_m_s": list(wind)},
        },
        "drift.toml",
    )
    r = simulate(sc)
    assert r.ok
    m = sc.vehicle.mass_kg
    tau = m / np.array(K)
    w = np.array(wind)
    t = r.t[:, None]
    v_expected = w * (1.0 - np.exp(-t / tau))
    x_expected = np.array([0.0, 0.0, 10.0]) + w * (t - tau * (1.0 - np.exp(-t / tau)))
    np.testing.assert_allclose(r.velocity_w, v_expected, rtol=0, atol=1e-8)
    np.testing.assert_allclose(r.position_w, x_expected, rtol=0, atol=1e-7)
    np.testing.assert_allclose(r.velocity_w[-1], w, rtol=0, atol=1e-5)  # terminal = wind
    assert np.abs(r.euler).max() < 1e-12 and np.abs(r.rates_b).max() < 1e-12


# ------------------------------------------------------------------ no drag, no wind


def _hover(
    vehicle,
    wind,
    *,
    drag: bool,
    model: str = "body",
    controller: str = "se3",
    duration: float = 6.0,
    dt: float = 0.002,
):
    sc = parse_scenario(
        {
            "vehicle": str(vehicle),
            "model": model,
            "drag": drag,
            "dt_s": dt,
            "duration_s": duration,
            "initial": {"z_m": 2.0},
            "controller": {"type": controller},
            "wind": wind,
        },
        str(ROOT / "examples" / "hover.toml"),
    )
    return sc, simulate(sc)


WINDY = {
    "kind": "sum",
    "terms": [
        {"kind": "constant", "velocity_m_s": [4.0, -2.0, 0.5]},
        {"kind": "gust", "start_s": 1.0, "duration_s": 1.5, "amplitude_m_s": [0.0, 6.0, 0.0]},
    ],
}


@pytest.mark.parametrize("model", MODEL_LIST)
def test_without_drag_the_wind_has_no_effect(model: str) -> None:
    _, calm = _hover(DRAG_VEHICLE, None, drag=False, model=model, duration=3.0, dt=0.005)
    _, windy = _hover(DRAG_VEHICLE, WINDY, drag=False, model=model, duration=3.0, dt=0.005)
    np.testing.assert_array_equal(windy.state, calm.state)
    # the preset has zero drag coefficients: drag = true changes nothing either
    _, preset = _hover("quadsim-plus", WINDY, drag=True, model=model, duration=3.0, dt=0.005)
    np.testing.assert_array_equal(preset.state, calm.state)
    # ... while with drag coefficients the same wind does move the vehicle
    _, dragged = _hover(DRAG_VEHICLE, WINDY, drag=True, model=model, duration=3.0, dt=0.005)
    assert np.abs(dragged.position_w - calm.position_w).max() > 0.01


# ------------------------------------------------------------------ closed loop in a gust

GUST = {"kind": "gust", "start_s": 1.0, "duration_s": 2.0, "amplitude_m_s": [0.0, 6.0, 0.0]}


@pytest.mark.parametrize(
    ("controller", "peak_range", "recovered_after_s", "recovered_m"),
    [
        ("se3", (0.04, 0.2), 8.0, 1e-3),  # measured peak 0.088 m at 2.4 s; 8e-7 m after 8 s
        ("cascade", (0.05, 0.3), 10.0, 0.02),  # measured 0.122 m at 2.6 s; 0.010 m after 10 s
    ],
)
def test_hovering_vehicle_deviates_in_a_one_cosine_gust_and_recovers(
    controller, peak_range, recovered_after_s, recovered_m
) -> None:
    """A 6 m/s side gust (+y) for 2 s on the Quad-Sim vehicle with k2 = 0.1 N s/m: the
    drag pushes it downwind, the controller brings it back."""
    _, r = _hover(DRAG_VEHICLE, GUST, drag=True, controller=controller, duration=14.0)
    assert r.ok
    d = r.position_w - [0.0, 0.0, 2.0]
    dist = np.linalg.norm(d, axis=1)
    assert dist[r.t <= 1.0].max() < 1e-12  # nothing happens before the gust
    peak = int(np.argmax(dist))
    assert peak_range[0] < dist[peak] < peak_range[1], f"peak {dist[peak]:.3f} m"
    assert d[peak, 1] > 0.99 * dist[peak]  # downwind, along +y
    assert 1.0 < r.t[peak] < 4.0
    assert dist[r.t >= recovered_after_s].max() < recovered_m
    assert dist[-1] < dist[peak] / 10.0


# ------------------------------------------------------------------ Dryden turbulence


def _dryden(seed: int, sigma: float = 1.0, mean=(0.0, 0.0, 0.0)) -> dict:
    return {
        "kind": "dryden",
        "seed": seed,
        "airspeed_m_s": 3.0,
        "sigma_u_m_s": sigma,
        "sigma_v_m_s": sigma,
        "sigma_w_m_s": 0.5 * sigma,
        "L_u_m": 15.0,
        "L_v_m": 15.0,
        "L_w_m": 2.0,
        "mean_m_s": list(mean),
    }


@pytest.mark.parametrize("controller", ["cascade", "se3"])
def test_dryden_flight_is_reproducible_and_its_deviations_are_bounded(controller: str) -> None:
    """Same seed, same flight (bit for bit); another seed, another flight. In 1 m/s
    turbulence the hover deviations are millimetres to centimetres: nonzero, bounded, and
    (the closed loop being near linear there) twice as large in twice the turbulence."""

    def fly(wind):
        return _hover(DRAG_VEHICLE, wind, drag=True, controller=controller, duration=30.0)[1]

    a, b, other = fly(_dryden(3)), fly(_dryden(3)), fly(_dryden(4))
    np.testing.assert_array_equal(a.state, b.state)
    assert np.abs(other.position_w - a.position_w).max() > 1e-3
    for r in (a, other):
        d = r.position_w - [0.0, 0.0, 2.0]
        std = d.std(axis=0)
        # measured std: cascade ~(0.019, 0.016, 0.007) m, se3 ~(0.012, 0.009, 0.007) m
        assert np.all(std > 2e-3) and np.all(std < 0.1), std
        assert np.abs(d).max() < 0.3
        assert abs(d[:, 2]).max() < abs(d[:, :2]).max()  # w is weaker (sigma_w = sigma / 2, k3 ...)
    double = fly(_dryden(3, sigma=2.0))
    ratio = (double.position_w - [0, 0, 2]).std(axis=0) / (a.position_w - [0, 0, 2]).std(axis=0)
    np.testing.assert_allclose(ratio, 2.0, rtol=0.02)  # measured 1.999-2.001


def test_dryden_with_a_mean_wind_in_the_example_scenario() -> None:
    """examples/wind_gust_dryden.toml (cascade, 3 m/s mean wind + turbulence + side gust):
    the integrators take out the mean drag, the flight stays within 0.2 m of the hover point
    (measured 0.104 m at the gust), and reruns agree exactly."""
    from rotorlab.scenario.build import load_scenario

    sc = load_scenario(ROOT / "examples" / "wind_gust_dryden.toml")
    assert sc.drag and sc.vehicle.drag[0] > 0.0
    r1, r2 = simulate(sc), simulate(sc)
    np.testing.assert_array_equal(r1.state, r2.state)
    d = r1.position_w - [0.0, 0.0, 2.0]
    assert np.abs(d).max() < 0.2
    late = r1.t >= 12.0
    assert np.abs(d[late].mean(axis=0)).max() < 0.05  # no steady offset from the 3 m/s mean wind
    assert d[late].std(axis=0).min() > 2e-3  # but turbulence keeps it moving
