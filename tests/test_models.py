"""The model family against the equations of docs/model.md sections 2-4, written out by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorlab.dynamics.api import state_derivative, throttle_to_speed
from rotorlab.dynamics.registry import MODEL_NAMES
from rotorlab.layout import ND, S_ATT, S_RATE, S_ROTOR, S_VEL
from rotorlab.params import vehicle_params
from rotorlab.rotation import euler_to_rotation
from rotorlab.scenario.build import parse_scenario
from rotorlab.sim.pack import model_state as from_canonical
from rotorlab.sim.simulate import simulate
from rotorlab.vehicle.build import load_vehicle, parse_vehicle

RPM = 2.0 * math.pi / 60.0
MODEL_BODY, MODEL_HYBRID, MODEL_SIMPLIFIED, MODEL_HOVER_LINEAR, MODEL_QUATERNION = MODEL_NAMES

# an asymmetric "+" vehicle (Jxx != Jyy != Jzz) so that every term of eq 37 shows
M, G = 1.1, 9.81
JXX, JYY, JZZ, JTP = 0.011, 0.013, 0.021, 4.0e-5
CT, CQ, D = 1.3e-5, 2.6e-7, 0.22
K_DRAG = (0.3, 0.4, 0.5, 0.02, 0.03, 0.01)


def _vehicle_dict(**over):
    data = {
        "name": "asym-plus",
        "mass_kg": M,
        "gravity_m_s2": G,
        "inertia": {"diagonal_kg_m2": [JXX, JYY, JZZ]},
        "rotors": {"layout": "plus", "arm_length_m": D, "thrust_coefficient": CT,
                   "torque_coefficient": CQ, "rotor_inertia_kg_m2": JTP},
        "motor": {"time_constant_s": 0.05, "max_speed_rad_s": 1000.0},
    }
    data.update(over)
    return data


VEH = parse_vehicle(_vehicle_dict(), "asym.toml")
VEH_DRAG = parse_vehicle(_vehicle_dict(drag=dict(zip(("k1", "k2", "k3", "k4", "k5", "k6"), K_DRAG,
                                                     strict=True))), "asym-drag.toml")


def _deriv(model: str, x: np.ndarray, p: np.ndarray, dist: np.ndarray | None = None) -> np.ndarray:
    cmd = np.ascontiguousarray(x[S_ROTOR:S_ROTOR + 4])
    return state_derivative(model, x, cmd, p, np.zeros(ND) if dist is None else dist)


def _random_state(rng, scale=1.0):
    c = np.concatenate([rng.uniform(-5, 5, 3), scale * rng.uniform(-0.8, 0.8, 3),
                        scale * rng.uniform(-3, 3, 3), scale * rng.uniform(-3, 3, 3)])
    omega = rng.uniform(200.0, 900.0, 4)
    return c, omega


# --------------------------------------------------------------------------- eq 37


@pytest.mark.parametrize("seed", range(12))
def test_body_model_is_lecture_eq37_by_hand(seed):
    rng = np.random.default_rng(seed)
    c, om = _random_state(rng)
    x0, y0, z0, phi, th, ps, u, v, w, p, q, r = c
    O1, O2, O3, O4 = om
    # Okten eq 4 for the "+" numbering (1 front, CCW numbering; 1 and 3 spin CCW)
    U1 = CT * (O1**2 + O2**2 + O3**2 + O4**2)
    U2 = D * CT * (O2**2 - O4**2)
    U3 = D * CT * (O3**2 - O1**2)
    U4 = CQ * (-O1**2 + O2**2 - O3**2 + O4**2)
    Obar = O1 - O2 + O3 - O4  # s_i = +1 for the CCW rotors 1 and 3
    sf, cf, st, ct = math.sin(phi), math.cos(phi), math.sin(th), math.cos(th)
    sp, cp = math.sin(ps), math.cos(ps)
    expected = {
        "u": (v * r - w * q) + G * st,
        "v": (w * p - u * r) - G * ct * sf,
        "w": (u * q - v * p) - G * ct * cf + U1 / M,
        "p": (JYY - JZZ) / JXX * q * r - JTP / JXX * q * Obar + U2 / JXX,
        "q": (JZZ - JXX) / JYY * p * r + JTP / JYY * p * Obar + U3 / JYY,
        "r": (JXX - JYY) / JZZ * p * q + U4 / JZZ,
        # X_E_dot = R V_B with R = Rz Ry Rx (lecture eq 3)
        "x": cp * ct * u + (cp * st * sf - sp * cf) * v + (cp * st * cf + sp * sf) * w,
        "y": sp * ct * u + (sp * st * sf + cp * cf) * v + (sp * st * cf - cp * sf) * w,
        "z": -st * u + ct * sf * v + ct * cf * w,
        # lecture eq 7
        "phi": p + sf * math.tan(th) * q + cf * math.tan(th) * r,
        "theta": cf * q - sf * r,
        "psi": (sf * q + cf * r) / ct,
    }
    x = from_canonical(MODEL_BODY, c, om)
    f = _deriv(MODEL_BODY, x, vehicle_params(VEH, drag=False))
    slots = {"x": 0, "y": 1, "z": 2, "phi": S_ATT, "theta": S_ATT + 1, "psi": S_ATT + 2,
             "u": S_VEL, "v": S_VEL + 1, "w": S_VEL + 2, "p": S_RATE, "q": S_RATE + 1, "r": S_RATE + 2}
    for name, want in expected.items():
        assert f[slots[name]] == pytest.approx(want, rel=1e-12, abs=1e-12), name


def test_full_inertia_matrix_uses_the_general_euler_equation():
    """J omega_dot + omega x J omega = tau with a non-diagonal J (a vehicle parameter)."""
    J = np.array([[0.011, 0.001, -0.0005], [0.001, 0.013, 0.0008], [-0.0005, 0.0008, 0.021]])
    veh = parse_vehicle(_vehicle_dict(inertia={"matrix_kg_m2": J.tolist()}), "full.toml")
    rng = np.random.default_rng(3)
    c, om = _random_state(rng)
    x = from_canonical(MODEL_BODY, c, om)
    f = _deriv(MODEL_BODY, x, vehicle_params(veh, drag=False))
    w = c[9:12]
    O = om
    tau = np.array([D * CT * (O[1]**2 - O[3]**2), D * CT * (O[2]**2 - O[0]**2),
                    CQ * (-O[0]**2 + O[1]**2 - O[2]**2 + O[3]**2)])
    tau += -np.cross(w, [0.0, 0.0, JTP * (O[0] - O[1] + O[2] - O[3])])
    want = np.linalg.solve(J, tau - np.cross(w, J @ w))
    np.testing.assert_allclose(f[S_RATE:S_RATE + 3], want, rtol=1e-10)


# --------------------------------------------------------------------------- same physics


@pytest.mark.parametrize("seed", range(8))
def test_hybrid_and_quaternion_are_the_body_model_in_other_coordinates(seed):
    """V_w_dot = R (V_b_dot + omega x V_b); rates and attitude kinematics identical.

    With drag and every disturbance channel on (world force, body force, body torque).
    """
    rng = np.random.default_rng(100 + seed)
    c, om = _random_state(rng)
    dist = rng.uniform(-2.0, 2.0, ND)
    p = vehicle_params(VEH_DRAG)
    fb = _deriv(MODEL_BODY, from_canonical(MODEL_BODY, c, om), p, dist)
    fh = _deriv(MODEL_HYBRID, from_canonical(MODEL_HYBRID, c, om), p, dist)
    fq = _deriv(MODEL_QUATERNION, from_canonical(MODEL_QUATERNION, c, om), p, dist)
    R = euler_to_rotation(*c[3:6])
    vb, wb = c[6:9], c[9:12]
    vdot_b = fb[S_VEL:S_VEL + 3]
    np.testing.assert_allclose(fh[S_VEL:S_VEL + 3], R @ (vdot_b + np.cross(wb, vb)), rtol=1e-11, atol=1e-11)
    np.testing.assert_allclose(fh[0:3], fb[0:3], rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(fh[S_ATT:S_ATT + 3], fb[S_ATT:S_ATT + 3], rtol=1e-13)
    np.testing.assert_allclose(fh[S_RATE:S_RATE + 3], fb[S_RATE:S_RATE + 3], rtol=1e-13)
    # quaternion model: same body-frame translational and rotational dynamics
    np.testing.assert_allclose(fq[S_VEL:S_VEL + 3], vdot_b, rtol=1e-11, atol=1e-11)
    np.testing.assert_allclose(fq[S_RATE:S_RATE + 3], fb[S_RATE:S_RATE + 3], rtol=1e-13)
    np.testing.assert_allclose(fq[0:3], fb[0:3], rtol=1e-12, atol=1e-12)
    # and its q_dot is the time derivative of the quaternion of the Euler angles
    h = 1e-6
    e = c[3:6]
    ed = fb[S_ATT:S_ATT + 3]
    qp = from_canonical(MODEL_QUATERNION, np.concatenate([c[:3], e + h * ed, c[6:]]), om)[S_ATT:S_ATT + 4]
    qm = from_canonical(MODEL_QUATERNION, np.concatenate([c[:3], e - h * ed, c[6:]]), om)[S_ATT:S_ATT + 4]
    np.testing.assert_allclose(fq[S_ATT:S_ATT + 4], (qp - qm) / (2 * h), atol=1e-7)


# --------------------------------------------------------------------------- singularity

TUMBLE = {"q_rad_s": 3.0, "z_m": 10.0, "rotor_speed": "hover"}


def _pitch_over(model: str, duration_s: float = 2.0):
    return parse_scenario(
        {"vehicle": "quadsim-plus", "model": model, "dt_s": 1e-3, "duration_s": duration_s,
         "controller": {"type": "none", "actuation": "speed"},
         "commands": {f"omega{i}_rad_s": "hover" for i in range(1, 5)}, "initial": TUMBLE},
        "pitch.toml",
    )


@pytest.mark.parametrize("model", ["body", "hybrid", "simplified", "hover-linear"])
def test_euler_models_stop_at_the_singularity_without_nan(model):
    r = simulate(_pitch_over(model))
    assert r.status == "euler-singularity"
    assert "quaternion" in r.message
    assert np.all(np.isfinite(r.state)) and np.all(np.isfinite(r.rotor_speed))
    # theta = 3 t reaches 90 deg at t = 0.5236 s; the run stops right there
    t90 = (math.pi / 2) / 3.0
    assert t90 - 0.01 < r.t[-1] <= t90
    assert r.theta[-1] == pytest.approx(3.0 * r.t[-1], abs=1e-6)
    assert len(r.t) < 2001


def test_quaternion_model_flies_through_the_vertical():
    """A pure pitch spin at 3 rad/s: body x axis = (cos 3t, 0, -sin 3t) through +-90 deg."""
    r = simulate(_pitch_over("quaternion"))
    assert r.status == "ok" and len(r.t) == 2001
    assert np.all(np.isfinite(r.state))
    nose = np.array([euler_to_rotation(*e)[:, 0] for e in r.euler])
    want = np.column_stack([np.cos(3 * r.t), np.zeros_like(r.t), -np.sin(3 * r.t)])
    np.testing.assert_allclose(nose, want, atol=1e-9)
    np.testing.assert_allclose(r.rates_b, np.tile([0.0, 3.0, 0.0], (len(r.t), 1)), atol=1e-10)
    assert np.max(np.abs(r.theta)) > math.radians(89.5)


# --------------------------------------------------------------------------- gyroscopic


def test_gyroscopic_torque_sign_in_the_derivative():
    """tau_gyro = -omega x (J_TP Omega_bar e_z): [-J_TP q Obar, +J_TP p Obar, 0]."""
    c = np.zeros(12)
    c[9:12] = [0.7, -1.3, 0.4]
    om = np.array([600.0, 400.0, 600.0, 400.0])  # U2 = U3 = 0, Obar = 400
    x = from_canonical(MODEL_BODY, c, om)
    on = _deriv(MODEL_BODY, x, vehicle_params(VEH, gyroscopic=True))
    off = _deriv(MODEL_BODY, x, vehicle_params(VEH, gyroscopic=False))
    obar = 400.0
    p, q = 0.7, -1.3
    np.testing.assert_allclose(on[S_RATE:S_RATE + 3] - off[S_RATE:S_RATE + 3],
                               [-JTP * q * obar / JXX, JTP * p * obar / JYY, 0.0], rtol=1e-12, atol=1e-15)


def test_gyroscopic_sign_conserves_total_angular_momentum():
    """Body + spinning rotors, no external or net rotor torque: R (J omega + J_TP Obar e_z) is constant.

    Rotor speeds (500, 100, 500, 700) with spins (+, -, +, -) give sum s_i Omega_i^2 = 0 (no
    reaction torque), and the rotor positions are chosen so the thrust has no moment: only
    the gyroscopic coupling acts. The opposite sign would not conserve it.
    """
    veh = {
        "name": "gyro-box", "mass_kg": 1.0, "gravity_m_s2": 0.0,
        "inertia": {"diagonal_kg_m2": [0.01, 0.02, 0.03]},
        "rotors": {"list": [{"position_m": [0.2, 0.0, 0.0], "spin": "ccw"},
                            {"position_m": [0.0, 0.49, 0.0], "spin": "cw"},
                            {"position_m": [-0.2, 0.0, 0.0], "spin": "ccw"},
                            {"position_m": [0.0, -0.01, 0.0], "spin": "cw"}],
                   "thrust_coefficient": 1e-5, "torque_coefficient": 2e-7, "rotor_inertia_kg_m2": 1e-4},
        "motor": {"time_constant_s": 0.0, "max_speed_rad_s": 1000.0},
    }
    speeds = (500.0, 100.0, 500.0, 700.0)
    sc = parse_scenario(
        {"vehicle": veh, "model": "quaternion", "dt_s": 1e-3, "duration_s": 5.0,
         "controller": {"type": "none", "actuation": "speed"},
         "commands": {f"omega{i + 1}_rad_s": s for i, s in enumerate(speeds)},
         "initial": {"p_rad_s": 1.0, "q_rad_s": -0.5, "r_rad_s": 0.8, "rotor_speed_rad_s": list(speeds)}},
        "gyro.toml",
    )
    r = simulate(sc)
    assert r.ok
    np.testing.assert_allclose(r.wrench[:, 1:], 0.0, atol=1e-12)
    J = np.diag([0.01, 0.02, 0.03])
    h = 1e-4 * (500 - 100 + 500 - 700)
    pairs = list(zip(r.euler, r.rates_b, strict=True))
    total = np.array([euler_to_rotation(*e) @ (J @ w + [0, 0, h]) for e, w in pairs])
    body_only = np.array([euler_to_rotation(*e) @ (J @ w) for e, w in pairs])
    scale = np.linalg.norm(total[0])
    assert np.max(np.linalg.norm(total - total[0], axis=1)) < 1e-9 * scale
    assert np.max(np.linalg.norm(body_only - body_only[0], axis=1)) > 0.1 * h  # the coupling acted


# --------------------------------------------------------------------------- drag


@pytest.mark.parametrize("model", list(MODEL_NAMES))
@pytest.mark.parametrize("eps", [1e-2, 1e-3])
def test_drag_reduces_to_eq52_near_hover(model, eps):
    """Near hover the drag part of every model is lecture eq 52 (corrected), to O(eps^2)."""
    mid = model
    rng = np.random.default_rng(7)
    c = np.zeros(12)
    c[3:6] = eps * rng.uniform(-1, 1, 3)
    c[6:9] = eps * rng.uniform(-1, 1, 3)
    c[9:12] = eps * rng.uniform(-1, 1, 3)
    om = np.full(4, VEH.hover_speed_rad_s)
    x = from_canonical(mid, c, om)
    f_on = _deriv(mid, x, vehicle_params(VEH_DRAG, drag=True))
    f_off = _deriv(mid, x, vehicle_params(VEH_DRAG, drag=False))
    drag = f_on - f_off
    k1, k2, k3, k4, k5, k6 = K_DRAG
    L = D
    vel = c[6:9]  # at small angles world and body velocity agree to O(eps^2)
    rates = c[9:12]  # and Euler rates equal body rates to O(eps^2)
    want_acc = [-k1 * vel[0] / M, -k2 * vel[1] / M, -k3 * vel[2] / M]
    want_ang = [-k4 * L * rates[0] / JXX, -k5 * L * rates[1] / JYY, -k6 * rates[2] / JZZ]
    tol = 5.0 * eps**2
    np.testing.assert_allclose(drag[S_VEL:S_VEL + 3], want_acc, atol=tol * max(K_DRAG[:3]) / M)
    np.testing.assert_allclose(drag[S_RATE:S_RATE + 3], want_ang, atol=tol * max(k4 * L / JXX, k6 / JZZ))
    # and the drag part is really there (first order in eps)
    assert np.abs(drag[S_VEL:S_VEL + 3]).max() > 0.1 * eps * min(K_DRAG[:3]) / M


def test_drag_exact_at_level_attitude():
    """At Theta = 0 the world and body frames coincide and eq 52 holds exactly, all models."""
    c = np.zeros(12)
    c[6:9] = [0.5, -0.3, 0.2]
    om = np.full(4, VEH.hover_speed_rad_s)
    for model in (MODEL_BODY, MODEL_HYBRID, MODEL_QUATERNION, MODEL_SIMPLIFIED, MODEL_HOVER_LINEAR):
        x = from_canonical(model, c, om)
        on, off = vehicle_params(VEH_DRAG, drag=True), vehicle_params(VEH_DRAG, drag=False)
        d = _deriv(model, x, on) - _deriv(model, x, off)
        np.testing.assert_allclose(d[S_VEL:S_VEL + 3], -np.array(K_DRAG[:3]) * c[6:9] / M, rtol=1e-12)


# --------------------------------------------------------------------------- motor chain

QS = load_vehicle("quadsim-plus")
QP = vehicle_params(QS)


def _rpm(thr):
    return 80.584 * thr + 976.2


@pytest.mark.parametrize(
    "cmd, applied, rpm, sat",
    [
        (-10.0, 0.0, 0.0, True),  # below 0 %: saturated to 0 %, below the cut-off: stopped
        (0.0, 0.0, 0.0, False),
        (4.99, 4.99, 0.0, False),  # cut-off: below 5 % gives 0 RPM
        (5.0, 5.0, _rpm(5.0), False),
        (38.9, 38.9, _rpm(38.9), False),
        (100.0, 100.0, _rpm(100.0), False),
        (150.0, 100.0, _rpm(100.0), True),  # saturated to 100 %
    ],
)
def test_throttle_to_speed_chain(cmd, applied, rpm, sat):
    thr, omega, s = throttle_to_speed(cmd, QP)
    assert thr == pytest.approx(applied, abs=1e-12)
    assert omega / RPM == pytest.approx(rpm, rel=1e-12, abs=1e-9)
    assert bool(s) is sat


def test_quadsim_derived_figures():
    """Appendix A: hover 4108 RPM, hover throttle 38.9 %, 100 % = 9034.6 RPM = 12.13 N, T/W 4.84."""
    assert QS.hover_speed_rad_s / RPM == pytest.approx(4108, abs=1)
    assert QS.hover_throttle_pct == pytest.approx(38.9, abs=0.05)
    assert QS.max_speed_rad_s / RPM == pytest.approx(9034.6, abs=0.05)
    assert QS.max_thrust_per_rotor_n == pytest.approx(12.13, abs=0.005)
    assert QS.thrust_to_weight == pytest.approx(4.84, abs=0.005)


def _throttle_run(throttles, duration_s=0.6, dt=1e-3):
    sc = parse_scenario(
        {"vehicle": "quadsim-plus", "dt_s": dt, "duration_s": duration_s,
         "controller": {"type": "none", "actuation": "throttle"},
         "commands": {f"throttle{i + 1}_pct": t for i, t in enumerate(throttles)},
         "initial": {"z_m": 50.0, "rotor_speed": "hover"}},
        "thr.toml",
    )
    return simulate(sc)


def test_motor_first_order_lag_in_flight():
    """Omega(t) = Omega_ss + (Omega_0 - Omega_ss) exp(-t / tau) for each motor's throttle step."""
    r = _throttle_run([60.0, 120.0, 3.0, 38.9])
    assert r.ok
    tau = 0.076
    w0 = QS.hover_speed_rad_s
    ss = np.array([_rpm(60.0), _rpm(100.0), 0.0, _rpm(38.9)]) * RPM
    want = ss + (w0 - ss) * np.exp(-r.t[:, None] / tau)
    np.testing.assert_allclose(r.rotor_speed, want, rtol=1e-8, atol=1e-8)
    np.testing.assert_allclose(r.throttle[0], [60.0, 100.0, 3.0, 38.9])
    assert r.saturated[:, 1].all() and not r.saturated[:, [0, 2, 3]].any()
    np.testing.assert_allclose(r.rotor_cmd[0], ss, rtol=1e-12)


def test_instantaneous_motor_follows_its_command():
    veh = parse_vehicle(_vehicle_dict(motor={"time_constant_s": 0.0, "max_speed_rad_s": 1000.0}), "inst.toml")
    sc = parse_scenario(
        {"vehicle": _vehicle_dict(motor={"time_constant_s": 0.0, "max_speed_rad_s": 1000.0}),
         "dt_s": 1e-3, "duration_s": 0.2, "controller": {"type": "none", "actuation": "speed"},
         "commands": {"omega1_rad_s": {"kind": "step", "time_s": 0.1, "initial": 300.0, "final": 700.0},
                      "omega2_rad_s": 500.0, "omega3_rad_s": 1500.0, "omega4_rad_s": 450.0},
         "initial": {"rotor_speed": "off"}},
        "inst.toml",
    )
    r = simulate(sc)
    assert veh.motor_time_constant_s == 0.0
    want1 = np.where(r.t >= 0.1 - 1e-12, 700.0, 300.0)
    np.testing.assert_array_equal(r.rotor_speed[:, 0], want1)
    np.testing.assert_array_equal(r.rotor_speed[:, 1:], np.tile([500.0, 1000.0, 450.0], (len(r.t), 1)))
    assert r.saturated[:, 2].all()
