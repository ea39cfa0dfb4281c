"""Oracles 1 to 3 of docs/model.md section 8: rigid-body facts (hover, free fall, torque-free spin)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..dynamics.registry import MODEL_NAMES
from ..output.result import Result
from ..rotation import euler_to_rotation
from ..vehicle.build import PRESETS
from .common import OracleResult, ok_run, oracle_result, speed_scenario


def _torque_free_vehicle() -> dict[str, Any]:
    """An asymmetric rigid body (Jxx < Jyy < Jzz) in zero gravity, rotors off."""
    return {
        "name": "torque-free-box",
        "mass_kg": 1.0,
        "gravity_m_s2": 0.0,
        "inertia": {"diagonal_kg_m2": list(_TORQUE_FREE_J)},
        "rotors": {"layout": "x", "arm_length_m": 0.2, "thrust_coefficient": 1e-5,
                   "torque_coefficient": 2e-7},
        "motor": {"time_constant_s": 0.0, "max_speed_rad_s": 1000.0},
    }


_TORQUE_FREE_J = (0.01, 0.02, 0.03)
_OFF = {f"omega{i}_rad_s": 0.0 for i in range(1, 5)}


def _torque_free_run(omega0: tuple[float, float, float], duration_s: float = 10.0) -> Result:
    init = {"p_rad_s": omega0[0], "q_rad_s": omega0[1], "r_rad_s": omega0[2], "rotor_speed": "off"}
    sc = speed_scenario(_torque_free_vehicle(), model="quaternion", duration_s=duration_s,
                        commands=_OFF, initial=init)
    return ok_run(sc)


def _world_momentum(r: Result) -> np.ndarray:
    """(R, 3) angular momentum R J omega in world axes [kg m^2/s]."""
    J = np.diag(_TORQUE_FREE_J)
    out = np.empty((len(r.t), 3))
    for k in range(len(r.t)):
        out[k] = euler_to_rotation(*r.euler[k]) @ (J @ r.rates_b[k])
    return out


# --------------------------------------------------------------------------- 1. hover


def hover_drift() -> OracleResult:
    """Oracle 1: hover speeds on a level vehicle at rest keep it at rest."""
    worst = 0.0
    parts = []
    for name in PRESETS:
        per = 0.0
        for model in MODEL_NAMES:
            r = ok_run(speed_scenario(name, model=model, duration_s=10.0))
            per = max(per, float(np.max(np.abs(r.position_w - r.position_w[0]))))
        parts.append(f"{name} {per:.2e} m")
        worst = max(worst, per)
    return oracle_result(
        "hover-drift",
        "max |X(t) - X(0)| [m] over 10 s at hover speeds, RK4 1 kHz, every preset and model; "
        "passes when <= tolerance",
        worst, 1e-9, "; ".join(parts),
    )


# --------------------------------------------------------------------------- 2. free fall


def free_fall() -> OracleResult:
    """Oracle 2: rotors off from rest, z = z0 - g t^2/2 (RK4 is exact on a parabola)."""
    worst = 0.0
    parts = []
    for model in MODEL_NAMES:
        sc = speed_scenario("quadsim-plus", model=model, duration_s=10.0, commands=_OFF,
                            initial={"z_m": 100.0, "rotor_speed": "off"})
        r = ok_run(sc)
        g = sc.vehicle.gravity_m_s2
        exact = np.zeros_like(r.position_w)
        exact[:, 2] = 100.0 - 0.5 * g * r.t**2
        err = float(np.max(np.abs(r.position_w - exact)))
        parts.append(f"{model} {err:.2e} m")
        worst = max(worst, err)
    return oracle_result(
        "free-fall",
        "max |X(t) - (X0 - g t^2/2 e_z)| [m] over 10 s (490 m of fall), rotors off, RK4 1 kHz, "
        "every model; passes when <= tolerance",
        worst, 1e-9, "; ".join(parts),
    )


def free_fall_tumbling() -> OracleResult:
    """Oracle 2 (tumbling): a spinning, tilted, moving body with rotors off still flies a parabola."""
    v0_w = np.array([3.0, -2.0, 5.0])
    euler0 = (0.4, -0.3, 1.2)
    rates0 = (1.5, -2.0, 0.7)
    R0 = euler_to_rotation(*euler0)
    v0_b = R0.T @ v0_w
    init = {
        "x_m": 1.0, "y_m": -1.0, "z_m": 50.0,
        "phi_rad": euler0[0], "theta_rad": euler0[1], "psi_rad": euler0[2],
        "u_m_s": float(v0_b[0]), "v_m_s": float(v0_b[1]), "w_m_s": float(v0_b[2]),
        "p_rad_s": rates0[0], "q_rad_s": rates0[1], "r_rad_s": rates0[2],
        "rotor_speed": "off",
    }
    sc = speed_scenario("quadsim-x", model="quaternion", duration_s=5.0, commands=_OFF, initial=init)
    r = ok_run(sc)
    g = sc.vehicle.gravity_m_s2
    t = r.t[:, None]
    exact = np.array([1.0, -1.0, 50.0]) + v0_w * t + np.array([0.0, 0.0, -0.5 * g]) * t**2
    err_pos = float(np.max(np.abs(r.position_w - exact)))
    err_vel = float(np.max(np.abs(r.velocity_w - (v0_w + np.array([0.0, 0.0, -g]) * t))))
    return oracle_result(
        "free-fall-tumbling",
        "max world position error [m] against X0 + V0 t - g t^2/2 e_z of a tumbling body "
        "(rates 1.5, -2, 0.7 rad/s, quaternion model, body-frame velocity), rotors off, 5 s, "
        "RK4 1 kHz; passes when <= tolerance",
        err_pos, 1e-8, f"position {err_pos:.2e} m, world velocity {err_vel:.2e} m/s",
    )


# --------------------------------------------------------------------------- 3. torque-free


def torque_free_conservation() -> OracleResult:
    """Oracle 3: rotational energy and angular momentum of a torque-free body are conserved."""
    J = np.diag(_TORQUE_FREE_J)
    worst = 0.0
    parts = []
    for label, w0 in (("intermediate", (0.1, 5.0, 0.1)), ("smallest", (5.0, 0.1, 0.1)),
                      ("largest", (0.1, 0.1, 5.0))):
        r = _torque_free_run(w0)
        w = r.rates_b
        energy = 0.5 * np.einsum("ki,ij,kj->k", w, J, w)
        hnorm = np.linalg.norm(w @ J, axis=1)
        hw = _world_momentum(r)
        d_e = float(np.max(np.abs(energy / energy[0] - 1.0)))
        d_h = float(np.max(np.abs(hnorm / hnorm[0] - 1.0)))
        d_hw = float(np.max(np.linalg.norm(hw - hw[0], axis=1)) / hnorm[0])
        parts.append(f"{label}: energy {d_e:.1e}, |J w| {d_h:.1e}, world J w {d_hw:.1e}")
        worst = max(worst, d_e, d_h, d_hw)
    return oracle_result(
        "torque-free-conservation",
        "max relative drift of rotational energy, |J omega| and the world vector R J omega over "
        "10 s, J = diag(0.01, 0.02, 0.03), spins about each axis, RK4 1 kHz; passes when <= tolerance",
        worst, 1e-6, "; ".join(parts),
    )


def _axis_cosines(r: Result, axis: int) -> np.ndarray:
    w = r.rates_b
    return w[:, axis] / np.linalg.norm(w, axis=1)


def torque_free_intermediate_axis_flips() -> OracleResult:
    """Oracle 3: spin about the intermediate axis is unstable (tennis-racket effect)."""
    r = _torque_free_run((0.1, 5.0, 0.1))
    cos = _axis_cosines(r, 1)
    flips = int(np.count_nonzero(np.diff(np.sign(r.rates_b[:, 1])) != 0))
    t_first = float(r.t[np.argmax(cos < 0.0)]) if np.any(cos < 0.0) else float("nan")
    return oracle_result(
        "torque-free-intermediate-flips",
        "1 + min over 10 s of cos(angle between omega and +y_b) for omega0 = [0.1, 5, 0.1] rad/s "
        "(0: the spin fully reversed, 2: it never moved); passes when <= tolerance",
        1.0 + float(np.min(cos)), 0.1,
        f"min cos {np.min(cos):.5f}; q changes sign {flips} times, first reversal at t = {t_first:.3f} s",
    )


def torque_free_extreme_axes_stable() -> OracleResult:
    """Oracle 3: spins about the smallest and largest principal axes are stable."""
    worst = 0.0
    parts = []
    for label, w0, axis in (("smallest (x)", (5.0, 0.1, 0.1), 0), ("largest (z)", (0.1, 0.1, 5.0), 2)):
        r = _torque_free_run(w0)
        ang = np.arccos(np.clip(_axis_cosines(r, axis), -1.0, 1.0))
        parts.append(f"{label}: initial {ang[0]:.4f} rad, max {np.max(ang):.4f} rad")
        worst = max(worst, float(np.max(ang)))
    return oracle_result(
        "torque-free-extreme-axes-stable",
        "max angle [rad] between omega and its spin axis over 10 s for omega0 = [5, 0.1, 0.1] and "
        "[0.1, 0.1, 5] rad/s (initial angle 0.028 rad); passes when <= tolerance",
        worst, 0.1, "; ".join(parts),
    )
