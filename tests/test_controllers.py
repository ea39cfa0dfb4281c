"""The position controllers (lqr, se3, cascade) and the inverse mixer's desaturation, in flight.

Physics, not attributes: every test flies (or solves) something and compares it with a
number that a broken controller would miss. Thresholds carry a margin over the values
measured with rotorlab 0.1 (given next to each), so that they catch regressions without
being tuned to the last digit.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from rotorlab.config import read_toml
from rotorlab.control.design import DEFAULT_Q, default_r, hover_lqr_gain, hover_wrench_linearisation
from rotorlab.dynamics.api import wrench_to_speed
from rotorlab.layout import G_LQR
from rotorlab.params import vehicle_params
from rotorlab.rotation import euler_to_rotation
from rotorlab.scenario.build import load_scenario, parse_scenario
from rotorlab.sim.simulate import simulate
from rotorlab.vehicle.build import load_vehicle, parse_vehicle, preset_path

ROOT = Path(__file__).resolve().parents[1]
DT = 0.002  # rk4; the figure-eight errors agree with dt = 0.001 s to 1e-5 m


def _tilt_deg(phi: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """Angle between body z and world z [deg] (ZYX Euler: R[2, 2] = cos(phi) cos(theta))."""
    return np.degrees(np.arccos(np.clip(np.cos(phi) * np.cos(theta), -1.0, 1.0)))


def _attitude_error_deg(r) -> np.ndarray:
    """Rotation angle of Rd^T R per row [deg]: the attitude reference the controller wrote
    (inner_ref phi*, theta*, psi*) against the flown attitude."""
    out = np.empty(len(r.t))
    for k in range(len(r.t)):
        Rd = euler_to_rotation(*r.inner_ref[k, :3])
        R = euler_to_rotation(*r.euler[k])
        out[k] = math.degrees(math.acos(min(1.0, max(-1.0, 0.5 * (np.trace(Rd.T @ R) - 1.0)))))
    return out


def _hold_step(
    vehicle: str,
    target: tuple[float, float, float],
    controller: dict,
    duration: float,
    model: str = "body",
    t_step: float = 1.0,
):
    """Hover at (0, 0, 1) m, then at t_step a step of the position reference to ``target``."""
    points = [
        {"t_s": 0.0, "x_m": 0.0, "y_m": 0.0, "z_m": 1.0},
        {"t_s": t_step, "x_m": target[0], "y_m": target[1], "z_m": target[2]},
    ]
    sc = parse_scenario(
        {
            "vehicle": vehicle,
            "model": model,
            "dt_s": DT,
            "duration_s": duration,
            "initial": {"z_m": 1.0},
            "controller": controller,
            "path": {"interpolation": "hold", "points": points},
        },
        "step.toml",
    )
    return sc, simulate(sc)


# ------------------------------------------------------------------ figure-eight tracking

#: (vehicle, amplitude m, frequencies Hz, duration s)
EIGHTS = {
    "quadsim-plus": ([2.0, 1.0, 0.0], [0.1, 0.2, 0.1], 20.0),
    "crazyflie": ([1.0, 0.5, 0.0], [0.125, 0.25, 0.125], 16.0),
}

#: limits on the position error after t = 10 s: (rms m, max m); measured in comments
EIGHT_LIMITS = {
    ("quadsim-plus", "lqr"): (0.20, 0.26),  # measured rms 0.129, max 0.171
    ("quadsim-plus", "se3"): (0.07, 0.10),  # 0.045, 0.064
    ("quadsim-plus", "cascade"): (0.10, 0.15),  # 0.067, 0.095
    ("crazyflie", "lqr"): (0.095, 0.12),  # 0.061, 0.078
    ("crazyflie", "se3"): (0.065, 0.09),  # 0.042, 0.060
    ("crazyflie", "cascade"): (0.09, 0.13),  # 0.060, 0.086
}


def _figure_eight(vehicle: str, controller: str):
    amp, freq, duration = EIGHTS[vehicle]
    sc = parse_scenario(
        {
            "vehicle": vehicle,
            "dt_s": DT,
            "duration_s": duration,
            "initial": {"z_m": 1.0},
            "controller": {"type": controller},
            "trajectory": {
                "kind": "lissajous",
                "centre_m": [0.0, 0.0, 1.0],
                "amplitude_m": amp,
                "frequency_hz": freq,
                "ramp_s": 2.0,
            },
        },
        "figure8.toml",
    )
    r = simulate(sc)
    ref = sc.trajectory.sample(r.t).pos_w
    return r, ref


@pytest.mark.parametrize(("vehicle", "controller"), list(EIGHT_LIMITS), ids=lambda v: str(v))
def test_figure_eight_tracking(vehicle: str, controller: str) -> None:
    rms_limit, max_limit = EIGHT_LIMITS[vehicle, controller]
    r, ref = _figure_eight(vehicle, controller)
    assert r.ok, r.message
    err = np.linalg.norm(r.position_w - ref, axis=1)
    late = r.t >= 10.0
    rms = float(np.sqrt(np.mean(err[late] ** 2)))
    # the reference really moves: hovering at the centre would be off by 8-9x the limit
    spread = float(np.sqrt(np.mean(np.sum((ref[late] - ref[late].mean(axis=0)) ** 2, axis=1))))
    assert spread > 5.0 * rms_limit
    assert rms < rms_limit, f"rms {rms:.4f} m"
    assert err[late].max() < max_limit, f"max {err[late].max():.4f} m"
    # and the whole flight, ramp included, stays within twice the late maximum
    assert err.max() < 2.0 * max_limit


# ------------------------------------------------------------------ large attitudes


def _upset(vehicle: str, controller: str, roll_deg: float, desaturation: str, duration: float = 8.0):
    sc = parse_scenario(
        {
            "vehicle": vehicle,
            "model": "quaternion",
            "dt_s": DT,
            "duration_s": duration,
            "initial": {"z_m": 5.0, "phi_deg": roll_deg},
            "controller": {"type": controller, "desaturation": desaturation},
        },
        "upset.toml",
    )
    return simulate(sc)


def _assert_recovered(r) -> None:
    assert r.ok, r.message
    tilt = _tilt_deg(r.phi, r.theta)
    assert tilt[0] > 0.9 * abs(math.degrees(r.phi[0]))  # it did start upset
    after = r.t >= 3.0
    # measured after 3 s: max tilt 1.2 deg (quadsim-plus), 1.1 deg (crazyflie)
    assert tilt[after].max() < 3.0, f"tilt {tilt[after].max():.1f} deg after 3 s"
    home = np.linalg.norm(r.position_w - [0.0, 0.0, 5.0], axis=1)
    assert home[-1] < 0.01, f"{home[-1]:.3f} m from the hover point at the end"


@pytest.mark.parametrize("vehicle", ["quadsim-plus", "crazyflie"])
def test_se3_recovers_from_150_deg_roll(vehicle: str) -> None:
    """The geometric controller has no small-angle approximation: from 150 deg of roll
    (quaternion model, no gimbal lock) it turns back upright and returns to the hover
    point, given a mixer that keeps its moments (attitude priority)."""
    _assert_recovered(_upset(vehicle, "se3", 150.0, "attitude-priority"))


def test_se3_recovers_from_150_deg_roll_with_plain_clipping() -> None:
    _assert_recovered(_upset("quadsim-plus", "se3", 150.0, "clip"))


@pytest.mark.parametrize("vehicle", ["quadsim-plus", "crazyflie"])
def test_se3_recovers_from_60_deg_roll_with_plain_clipping(vehicle: str) -> None:
    _assert_recovered(_upset(vehicle, "se3", 60.0, "clip"))


# ------------------------------------------------------------------ cascade limits


def _speeds(r) -> tuple[np.ndarray, np.ndarray]:
    vw = r.velocity_w
    return np.hypot(vw[:, 0], vw[:, 1]), vw[:, 2]


@pytest.mark.parametrize("target", [(30.0, 0.0, 1.0), (30.0, 20.0, 1.0)], ids=["x", "diagonal"])
def test_cascade_horizontal_speed_limit_on_a_long_step(target) -> None:
    """A 30-36 m step: the vehicle cruises at max_speed_xy (3 m/s), overshooting it by at
    most 15 % (the velocity integrator holds while the acceleration is limited), and
    arrives."""
    vmax = 3.0
    _, r = _hold_step("quadsim-plus", target, {"type": "cascade"}, 25.0)
    assert r.ok
    speed, vz = _speeds(r)
    assert speed.max() < 1.15 * vmax, f"{speed.max():.3f} m/s"
    # the limit is what sets the cruise: mid-leg the speed is at it, not far below
    mid = (r.t > 4.0) & (r.t < 10.0)
    assert np.all(speed[mid] > 0.98 * vmax) and np.all(speed[mid] < 1.1 * vmax)
    assert np.abs(vz).max() < 0.15
    assert np.linalg.norm(r.position_w[-1] - target) < 0.05  # measured 0.014, 0.022 m


def test_cascade_vertical_speed_limit_on_a_long_climb() -> None:
    vmax_z = 2.0
    _, r = _hold_step("quadsim-plus", (0.0, 0.0, 21.0), {"type": "cascade"}, 16.0)
    speed, vz = _speeds(r)
    assert vz.max() < 1.15 * vmax_z, f"{vz.max():.3f} m/s"  # measured 2.118 m/s
    assert np.all(vz[(r.t > 3.0) & (r.t < 9.0)] > 0.98 * vmax_z)
    assert speed.max() < 1e-6 and abs(r.z[-1] - 21.0) < 0.05


TILT_LIMITED = {"type": "cascade", "cascade": {"max_tilt_deg": 15.0, "max_accel_xy_m_s2": 8.0}}


def test_cascade_tilt_limit_along_one_axis() -> None:
    """With the tilt limit binding (15 deg < atan(8 / g) = 39 deg) the attitude reference
    never exceeds it and the flown tilt overshoots it by less than 15 % (measured 16.45 deg)."""
    _, r = _hold_step("quadsim-plus", (30.0, 0.0, 1.0), TILT_LIMITED, 12.0)
    ref_tilt = _tilt_deg(r.inner_ref[:, 0], r.inner_ref[:, 1])
    assert ref_tilt.max() <= 15.0 + 0.01  # measured 15.00001 deg (a trace of phi*)
    assert ref_tilt.max() > 14.9  # the limit binds
    assert _tilt_deg(r.phi, r.theta).max() < 1.15 * 15.0


def test_cascade_tilt_limit_on_a_diagonal() -> None:
    _, r = _hold_step("quadsim-plus", (21.2, 21.2, 1.0), TILT_LIMITED, 12.0)
    ref_tilt = _tilt_deg(r.inner_ref[:, 0], r.inner_ref[:, 1])
    assert ref_tilt.max() <= 15.0 + 0.01, f"reference tilt {ref_tilt.max():.2f} deg"
    assert _tilt_deg(r.phi, r.theta).max() < 1.15 * 15.0


# ------------------------------------------------------------------ LQR design


@pytest.mark.parametrize("model", ["body", "hybrid", "simplified"])
@pytest.mark.parametrize("name", ["quadsim-plus", "quadsim-x", "crazyflie"])
def test_lqr_gain_solves_the_riccati_equation(name: str, model: str) -> None:
    """K = R^-1 B^T P with P from scipy's CARE solver on the same (A, B) agrees with the
    python-control design to 1e-6, and A - B K is stable."""
    v = load_vehicle(name)
    A, B = hover_wrench_linearisation(v, model)
    # the plant itself, by hand (lecture eq 46 in canonical coordinates): positions
    # integrate velocities, u_dot = g theta, v_dot = -g phi, w_dot = U1 / m, p_dot = U2 / Jxx ...
    m, g, J = v.mass_kg, v.gravity_m_s2, np.diag(v.inertia_kg_m2)
    for i, j, value in [
        (0, 6, 1.0),
        (1, 7, 1.0),
        (2, 8, 1.0),
        (3, 9, 1.0),
        (4, 10, 1.0),
        (5, 11, 1.0),
        (6, 4, g),
        (7, 3, -g),
    ]:
        assert A[i, j] == pytest.approx(value, rel=1e-6)
    np.testing.assert_allclose(B[8:12], np.diag([1.0 / m, *(1.0 / J)]), rtol=1e-6, atol=1e-6 / J.min())
    np.testing.assert_allclose(B[:8], 0.0, atol=1e-9)
    Q = np.diag(DEFAULT_Q)
    R = np.diag(default_r(v))
    P = scipy.linalg.solve_continuous_are(A, B, Q, R)
    assert np.allclose(P, P.T, rtol=1e-9, atol=1e-12 * np.abs(P).max())
    assert np.linalg.eigvalsh(0.5 * (P + P.T)).min() > 0.0
    K_ref = np.linalg.solve(R, B.T @ P)
    K, poles = hover_lqr_gain(v, model=model)
    assert K.shape == (4, 12)
    np.testing.assert_allclose(K, K_ref, rtol=1e-6, atol=1e-6 * np.abs(K_ref).max())
    eig = np.linalg.eigvals(A - B @ K_ref)
    assert eig.real.max() < 0.0
    np.testing.assert_allclose(np.sort_complex(poles), np.sort_complex(eig), rtol=1e-6, atol=1e-9)


def test_lqr_custom_weights_and_the_gain_the_scenario_flies() -> None:
    q = (2.0, 3.0, 5.0, 20.0, 15.0, 6.0, 1.0, 0.7, 2.0, 0.3, 0.4, 0.2)
    r = (0.5, 400.0, 300.0, 900.0)
    v = load_vehicle("quadsim-plus")
    A, B = hover_wrench_linearisation(v)
    P = scipy.linalg.solve_continuous_are(A, B, np.diag(q), np.diag(r))
    K_ref = np.diag(1.0 / np.array(r)) @ B.T @ P
    sc = parse_scenario(
        {
            "vehicle": "quadsim-plus",
            "dt_s": 0.01,
            "duration_s": 0.1,
            "controller": {"type": "lqr", "lqr": {"q": list(q), "r": list(r)}},
        },
        "lqr.toml",
    )
    np.testing.assert_allclose(
        sc.gains[G_LQR : G_LQR + 48].reshape(4, 12), K_ref, rtol=1e-6, atol=1e-6 * np.abs(K_ref).max()
    )
    assert np.linalg.eigvals(A - B @ K_ref).real.max() < 0.0
    # heavier position weights: a stiffer (faster) slowest pole than the default design
    _, poles_default = hover_lqr_gain(v)
    assert np.abs(np.linalg.eigvals(A - B @ K_ref).real).min() > np.abs(poles_default.real).min()


# ------------------------------------------------------------------ desaturation


def _modes(v):
    return vehicle_params(v, desaturation="clip"), vehicle_params(v, desaturation="attitude-priority")


def _deliver(U, p):
    om = np.zeros(4)
    sat = np.zeros(4, dtype=np.uint8)
    wrench_to_speed(np.asarray(U, dtype=float), p, om, sat)
    return om, sat


def _authority(v):
    """Largest collective [N] and largest torque per axis [N m] at full speed."""
    hi2 = v.max_speed_rad_s**2
    A = v.mixer
    return A[0].sum() * hi2, np.array(
        [0.5 * np.abs(A[k]).sum() * (hi2 - v.min_speed_rad_s**2) for k in (1, 2, 3)]
    )


@pytest.mark.parametrize("name", ["quadsim-plus", "crazyflie"])
def test_attitude_priority_keeps_the_roll_torque_that_clipping_loses(name: str) -> None:
    """95 % collective and 30 % of the roll authority: clipping delivers only part of the
    roll torque (and a yaw torque nobody asked for); attitude priority delivers roll,
    pitch and yaw exactly, giving up collective thrust, and keeps every rotor in range."""
    v = load_vehicle(name)
    A = v.mixer
    umax, tmax = _authority(v)
    U = np.array([0.95 * umax, 0.3 * tmax[0], 0.0, 0.0])
    p_clip, p_ap = _modes(v)
    om_c, sat_c = _deliver(U, p_clip)
    om_a, sat_a = _deliver(U, p_ap)
    assert sat_c.any() and sat_a.any()  # the request does saturate (flags report the request)
    lo, hi = v.min_speed_rad_s, v.max_speed_rad_s
    for om in (om_c, om_a):
        assert np.all(om >= lo) and np.all(om <= hi * (1 + 1e-12))
    got_c, got_a = A @ om_c**2, A @ om_a**2
    scale = tmax[0]
    assert abs(got_c[1] - U[1]) > 0.1 * U[1]  # clipping: measured 33 % short (plus), 33 % (cf)
    np.testing.assert_allclose(got_a[1:], U[1:], rtol=0, atol=1e-9 * scale)
    assert got_a[0] < U[0] and got_a[0] > 0.5 * umax  # collective given up, not all of it
    assert np.isclose(om_a.max(), hi, rtol=1e-12)  # as much collective as the rotors allow


def _collectives(v, torques) -> tuple[float, float]:
    """The interval [u_lo, u_hi] of collectives U1 for which [U1, torques] (3,) needs no rotor
    outside its speed range (u_lo > u_hi: none); every rotor shares U1 (A^-1 column 0 > 0)."""
    Ai = v.mixer_inverse
    tau = Ai[:, 1:] @ np.asarray(torques, dtype=float)
    b = Ai[:, 0]
    assert np.all(b > 0.0)
    lo, hi = v.min_speed_rad_s**2, v.max_speed_rad_s**2
    return float(np.max((lo - tau) / b)), float(np.min((hi - tau) / b))


def _slack(v, torques) -> float:
    """Width of that interval relative to the whole collective range (negative: infeasible)."""
    u_lo, u_hi = _collectives(v, torques)
    b = v.mixer_inverse[:, 0]
    return (u_hi - u_lo) / float(np.min((v.max_speed_rad_s**2 - v.min_speed_rad_s**2) / b))


def _rp_slack(v, U) -> float:
    """Slack of the roll and pitch torques of U alone (yaw torque zero)."""
    return _slack(v, [U[1], U[2], 0.0])


def _rp_feasible(v, U) -> bool:
    return _rp_slack(v, U) >= 0.0


def _vehicle_with_min_speed():
    data = read_toml(preset_path("quadsim-plus"))
    data["name"] = "quadsim-plus-idle"
    data["motor"]["min_speed_rpm"] = 3000.0  # an idle speed: the lower limit matters too
    return parse_vehicle(data, "quadsim-plus-idle.toml")


DESAT_VEHICLES = {n: load_vehicle(n) for n in ("quadsim-plus", "quadsim-x", "crazyflie")}
DESAT_VEHICLES["quadsim-plus-idle"] = _vehicle_with_min_speed()


@settings(max_examples=300, deadline=None)
@given(
    st.sampled_from(sorted(DESAT_VEHICLES)),
    st.floats(0.0, 1.3),
    st.floats(-1.3, 1.3),
    st.floats(-1.3, 1.3),
    st.floats(-1.3, 1.3),
)
def test_attitude_priority_never_worse_than_clipping(name, f1, f2, f3, f4) -> None:
    """Random saturated requests (fractions of the authority): attitude priority keeps every
    rotor in [omega_min, omega_max]; whenever some collective makes the roll and pitch torques
    feasible it delivers them exactly (so never a larger roll/pitch error than clipping), and
    otherwise it scales them down keeping their direction, by the largest feasible factor."""
    v = DESAT_VEHICLES[name]
    A = v.mixer
    umax, tmax = _authority(v)
    U = np.array([f1 * umax, f2 * tmax[0], f3 * tmax[1], f4 * tmax[2]])
    p_clip, p_ap = _modes(v)
    om_c, sat_c = _deliver(U, p_clip)
    assume(sat_c.any())
    assume(abs(_rp_slack(v, U)) > 1e-9)  # not on the feasibility boundary itself
    om_a, _ = _deliver(U, p_ap)
    lo, hi = v.min_speed_rad_s, v.max_speed_rad_s
    assert np.all(om_a >= lo * (1 - 1e-12)) and np.all(om_a <= hi * (1 + 1e-12))
    got_c, got_a = A @ om_c**2, A @ om_a**2
    tol = 1e-8 * tmax.max()
    err_c = np.linalg.norm(got_c[1:3] - U[1:3])
    err_a = np.linalg.norm(got_a[1:3] - U[1:3])
    if _rp_feasible(v, U):
        assert err_a <= tol
        assert err_a <= err_c + tol
        # yaw is only ever reduced, never reversed or increased ...
        assert got_a[3] * U[3] >= -tol * abs(U[3]) and abs(got_a[3]) <= abs(U[3]) + tol
        # ... and only as far as needed: a little more of it would not fit
        if abs(got_a[3] - U[3]) > tol:
            s_yaw = got_a[3] / U[3]
            assert _slack(v, [U[1], U[2], min(1.0, s_yaw + 1e-6) * U[3]]) < 0.0
        # the collective is the feasible one closest to the request (given the torques kept)
        u_lo, u_hi = _collectives(v, got_a[1:])
        assert got_a[0] == pytest.approx(min(max(U[0], u_lo), u_hi), rel=1e-9, abs=1e-9 * umax)
    else:
        rp = U[1:3]
        s = float(got_a[1:3] @ rp / (rp @ rp))
        assert 0.0 < s < 1.0
        np.testing.assert_allclose(got_a[1:3], s * rp, rtol=0, atol=tol)  # direction kept
        assert abs(got_a[3]) <= tol  # yaw given up before roll/pitch
        assert not _rp_feasible(v, np.array([0.0, *(s * (1 + 1e-6) * rp), 0.0]))  # the largest s


def test_attitude_priority_keeps_the_vehicle_upright_in_an_aggressive_step() -> None:
    """examples/desaturation.toml: a Crazyflie (thrust/weight 1.95) with se3 told to jump
    5 m sideways. Clipping loses the roll/pitch moments at full collective and tumbles
    (measured rms attitude error 79 deg, 14 m of altitude lost); attitude priority keeps them
    (21 deg rms, mostly the reference jumping at t = 1 s; 0.45 m of altitude)."""
    sc = load_scenario(ROOT / "examples" / "desaturation.toml")
    assert sc.desaturation == "attitude-priority"
    flights = {d: simulate(sc.replace(desaturation=d)) for d in ("attitude-priority", "clip")}
    err = {}
    for d, r in flights.items():
        assert r.ok, r.message
        lo, hi = sc.vehicle.min_speed_rad_s, sc.vehicle.max_speed_rad_s
        assert np.all(r.rotor_cmd >= lo) and np.all(r.rotor_cmd <= hi * (1 + 1e-12))
        err[d] = float(np.sqrt(np.mean(_attitude_error_deg(r) ** 2)))
    ap, clip = flights["attitude-priority"], flights["clip"]
    assert err["attitude-priority"] < 0.5 * err["clip"], err
    assert err["attitude-priority"] < 30.0
    assert np.abs(ap.z - 1.0).max() < 1.0 and np.abs(clip.z - 1.0).max() > 3.0
    assert np.linalg.norm(ap.position_w[-1] - [4.0, 3.0, 1.0]) < 0.01
