"""The oracles of MODEL.md section 8: facts any correct implementation satisfies.

Each function flies (or evaluates) something small, measures one number and compares
it with a tolerance, returning an :class:`OracleResult`. :func:`run_all` runs them in
order (``rotorlab validate`` prints the table and fails unless every one passes).
The comparison of each oracle is stated in its ``description``; each passes when
``measured <= tolerance`` (a deviation, drift or error bound). Everything runs in a
few seconds once the kernel is compiled (numba caches it on disk).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from .dynamics.api import wrench_to_speed
from .dynamics.registry import MODEL_NAMES
from .inertia import point_mass_inertia
from .linearize import jacobians
from .mixer import to_frd
from .result import Result
from .rotation import euler_to_rotation
from .scenario import Scenario, parse_scenario
from .simulate import simulate
from .vehicle import PRESETS, Vehicle, load_vehicle, parse_vehicle

__all__ = [
    "ORACLES",
    "OracleResult",
    "body_vs_hybrid",
    "free_fall",
    "free_fall_tumbling",
    "hover_drift",
    "hover_linear_convergence",
    "inertia_components_correct",
    "inertia_components_kit",
    "inertia_point_masses",
    "linearisation_eigenvalues",
    "linearisation_structure",
    "mixer_presets_match_sources",
    "mixer_round_trip",
    "motor_lag",
    "quadsim_point_cloud",
    "quaternion_vs_body",
    "rk4_order",
    "run_all",
    "simplified_convergence",
    "source_matrices",
    "torque_free_conservation",
    "torque_free_extreme_axes_stable",
    "torque_free_intermediate_axis_flips",
]

_SOURCE = "oracle.toml"


@dataclass(frozen=True)
class OracleResult:
    """One oracle: what was measured, against what, and whether it passed.

    name: short identifier; description: what is measured and the pass criterion;
    measured: the measured number (units in the description); tolerance: the bound it
    is compared with; passed: the verdict; detail: the numbers behind it.
    """

    name: str
    description: str
    measured: float
    tolerance: float
    passed: bool
    detail: str


def _result(name: str, description: str, measured: float, tolerance: float, detail: str,
            *, passed: bool | None = None) -> OracleResult:
    """A result that passes when measured <= tolerance (and ``passed``, if given)."""
    measured = float(measured)
    ok = bool(measured <= tolerance) and (passed is None or bool(passed))
    if not math.isfinite(measured):
        ok = False
    return OracleResult(name, description, measured, float(tolerance), ok, detail)


# --------------------------------------------------------------------------- helpers


def _speed_scenario(vehicle: str | dict[str, Any], *, model: str = "body", dt_s: float = 1e-3,
                    duration_s: float = 10.0, commands: dict[str, Any] | None = None,
                    initial: dict[str, Any] | None = None) -> Scenario:
    """An open-loop scenario commanding rotor speeds [rad/s] (hover by default)."""
    cmd = {f"omega{i}_rad_s": "hover" for i in range(1, 5)} if commands is None else commands
    return parse_scenario(
        {
            "vehicle": vehicle,
            "model": model,
            "dt_s": dt_s,
            "duration_s": duration_s,
            "controller": {"type": "none", "actuation": "speed"},
            "commands": cmd,
            "initial": {"rotor_speed": "hover"} if initial is None else initial,
        },
        _SOURCE,
    )


def _ok_run(scenario: Scenario) -> Result:
    r = simulate(scenario)
    if r.status != "ok":
        raise RuntimeError(f"oracle run stopped early: {r.message}")
    return r


def _quadsim_demo(model: str = "body", dt_s: float = 1e-3, duration_s: float = 10.0) -> Scenario:
    """The Quad-Sim demo manoeuvre (MODEL.md appendix A) under the kit's PID."""
    return parse_scenario(
        {
            "vehicle": "quadsim-plus",
            "model": model,
            "dt_s": dt_s,
            "duration_s": duration_s,
            "initial": {"rotor_speed": "hover"},
            "controller": {"type": "quadsim-pid"},
            "commands": {
                "phi_deg": {"kind": "table", "interpolation": "hold",
                            "points": [[0, 0], [1, 10], [3, -10], [5, 0]]},
                "theta_deg": {"kind": "table", "interpolation": "hold",
                              "points": [[0, 0], [2, -10], [4, 10], [6, 0]]},
                "psi_deg": {"kind": "step", "time_s": 7.0, "final": 45.0},
                "z_ft": 10.0,
            },
        },
        _SOURCE,
    )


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
    sc = _speed_scenario(_torque_free_vehicle(), model="quaternion", duration_s=duration_s,
                         commands=_OFF, initial=init)
    return _ok_run(sc)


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
            r = _ok_run(_speed_scenario(name, model=model, duration_s=10.0))
            per = max(per, float(np.max(np.abs(r.position_w - r.position_w[0]))))
        parts.append(f"{name} {per:.2e} m")
        worst = max(worst, per)
    return _result(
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
        sc = _speed_scenario("quadsim-plus", model=model, duration_s=10.0, commands=_OFF,
                             initial={"z_m": 100.0, "rotor_speed": "off"})
        r = _ok_run(sc)
        g = sc.vehicle.gravity_m_s2
        exact = np.zeros_like(r.position_w)
        exact[:, 2] = 100.0 - 0.5 * g * r.t**2
        err = float(np.max(np.abs(r.position_w - exact)))
        parts.append(f"{model} {err:.2e} m")
        worst = max(worst, err)
    return _result(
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
    sc = _speed_scenario("quadsim-x", model="quaternion", duration_s=5.0, commands=_OFF, initial=init)
    r = _ok_run(sc)
    g = sc.vehicle.gravity_m_s2
    t = r.t[:, None]
    exact = np.array([1.0, -1.0, 50.0]) + v0_w * t + np.array([0.0, 0.0, -0.5 * g]) * t**2
    err_pos = float(np.max(np.abs(r.position_w - exact)))
    err_vel = float(np.max(np.abs(r.velocity_w - (v0_w + np.array([0.0, 0.0, -g]) * t))))
    return _result(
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
    return _result(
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
    return _result(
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
    return _result(
        "torque-free-extreme-axes-stable",
        "max angle [rad] between omega and its spin axis over 10 s for omega0 = [5, 0.1, 0.1] and "
        "[0.1, 0.1, 5] rad/s (initial angle 0.028 rad); passes when <= tolerance",
        worst, 0.1, "; ".join(parts),
    )


# --------------------------------------------------------------------------- 4. agreement


def _max_state_difference(a: Result, b: Result) -> tuple[float, str]:
    d = np.abs(a.state - b.state)
    d[:, 3:6] = np.abs(np.angle(np.exp(1j * (a.euler - b.euler))))  # wrap angles
    groups = {"position m": d[:, 0:3], "angles rad": d[:, 3:6], "velocity m/s": d[:, 6:9],
              "rates rad/s": d[:, 9:12]}
    text = ", ".join(f"{k} {np.max(v):.1e}" for k, v in groups.items())
    return float(np.max(d)), text


def body_vs_hybrid() -> OracleResult:
    """Oracle 4: body-frame and H-frame models fly the same trajectory."""
    body = _ok_run(_quadsim_demo("body"))
    hyb = _ok_run(_quadsim_demo("hybrid"))
    diff, text = _max_state_difference(body, hyb)
    return _result(
        "body-vs-hybrid",
        "max canonical-state difference between the body-frame and hybrid models on the Quad-Sim "
        "demo (attitude steps +-10 deg, 45 deg yaw, 10 ft climb, PID), RK4 1 kHz, 10 s; "
        "passes when <= tolerance",
        diff, 1e-9, text,
    )


def quaternion_vs_body() -> OracleResult:
    """Oracle 4: the quaternion and Euler body-frame models agree away from +-90 deg pitch."""
    body = _ok_run(_quadsim_demo("body"))
    quat = _ok_run(_quadsim_demo("quaternion"))
    diff, text = _max_state_difference(body, quat)
    return _result(
        "quaternion-vs-body",
        "max canonical-state difference between the quaternion and body-frame models on the "
        "Quad-Sim demo, RK4 1 kHz, 10 s; passes when <= tolerance",
        diff, 1e-9, text + f"; max |theta| {np.max(np.abs(body.theta)):.3f} rad",
    )


# --------------------------------------------------------------------------- 5. small angles

_AMPLITUDES = (0.04, 0.02, 0.01)


def _step_scenario(model: str, amplitude: float) -> Scenario:
    """Small attitude steps (phi = a, theta = -a, psi = a at 0.5 s) under the Quad-Sim PID."""
    step = {"kind": "step", "time_s": 0.5}
    return parse_scenario(
        {
            "vehicle": "quadsim-plus",
            "model": model,
            "dt_s": 1e-3,
            "duration_s": 4.0,
            "initial": {"rotor_speed": "hover"},
            "controller": {"type": "quadsim-pid"},
            "commands": {
                "phi_rad": {**step, "final": amplitude},
                "theta_rad": {**step, "final": -amplitude},
                "psi_rad": {**step, "final": amplitude},
                "z_m": 0.0,
            },
        },
        _SOURCE,
    )


def _convergence(model: str) -> OracleResult:
    errors = []
    for a in _AMPLITUDES:
        ref = _ok_run(_step_scenario("body", a))
        approx = _ok_run(_step_scenario(model, a))
        errors.append(_max_state_difference(ref, approx)[0])
    e = np.array(errors)
    amps = np.array(_AMPLITUDES)
    exponents = np.log(e[:-1] / e[1:]) / np.log(amps[:-1] / amps[1:])
    detail = ", ".join(f"a = {a:g} rad: {err:.3e}" for a, err in zip(amps, e, strict=True))
    detail += "; exponents p " + ", ".join(f"{x:.3f}" for x in exponents)
    return _result(
        f"{model}-convergence",
        f"max |p - 2| where max|state_{model} - state_body| ~ a^p, from attitude steps of amplitude "
        f"a = 0.04, 0.02, 0.01 rad under the Quad-Sim PID (both halvings); passes when <= tolerance",
        float(np.max(np.abs(exponents - 2.0))), 0.2, detail,
    )


def simplified_convergence() -> OracleResult:
    """Oracle 5: the simplified model converges to the body model like a^2."""
    return _convergence("simplified")


def hover_linear_convergence() -> OracleResult:
    """Oracle 5: the hover-linear model converges to the body model like a^2."""
    return _convergence("hover-linear")


# --------------------------------------------------------------------------- 6. mixer


def _canal_vehicle() -> Vehicle:
    """Canal's '+' (eq 5-9), rotor positions written in FRD axes, Quad-Sim numbers."""
    d = 0.22225
    return parse_vehicle(
        {
            "name": "canal-plus-frd",
            "mass_kg": 1.023,
            "inertia": {"diagonal_kg_m2": [0.0095, 0.0095, 0.018576]},
            "rotors": {
                "frame": "frd",
                "list": [
                    {"position_m": [d, 0.0, 0.0], "spin": "ccw"},
                    {"position_m": [0.0, d, 0.0], "spin": "cw"},
                    {"position_m": [-d, 0.0, 0.0], "spin": "ccw"},
                    {"position_m": [0.0, -d, 0.0], "spin": "cw"},
                ],
                "thrust_coefficient": 1.4865e-7,
                "thrust_coefficient_unit": "N/RPM^2",
                "torque_coefficient": 2.925e-9,
                "torque_coefficient_unit": "N m/RPM^2",
            },
            "motor": {"time_constant_s": 0.076, "max_speed_rpm": 9034.6},
        },
        _SOURCE,
    )


def source_matrices() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """(rotorlab's matrix, the source's matrix) per source, both [Omega^2] to U.

    quadsim-plus: Okten eq 4; quadsim-x: Okten eq 5; qball-x4: lecture eq 47 (thrust
    form, times C_T); canal: Canal eq 5-9 in FRD torques (through :func:`to_frd`).
    """
    out = {}
    v = load_vehicle("quadsim-plus")
    cT, cQ, d = v.thrust_coeff, v.torque_coeff, 0.22225
    out["quadsim-plus (Okten eq 4)"] = (v.mixer, np.array([
        [cT, cT, cT, cT], [0, d * cT, 0, -d * cT], [-d * cT, 0, d * cT, 0], [-cQ, cQ, -cQ, cQ]]))
    v = load_vehicle("quadsim-x")
    dx = d * math.sin(math.pi / 4)
    out["quadsim-x (Okten eq 5)"] = (v.mixer, np.array([
        [cT, cT, cT, cT], [-dx * cT, dx * cT, dx * cT, -dx * cT],
        [-dx * cT, -dx * cT, dx * cT, dx * cT], [-cQ, cQ, -cQ, cQ]]))
    v = load_vehicle("qball-x4")
    L, K = 0.2, 0.02
    thrust_form = np.array([[1, 1, 1, 1], [0, 0, L, -L], [L, -L, 0, 0], [K, K, -K, -K]], dtype=float)
    out["qball-x4 (lecture eq 47)"] = (v.mixer, thrust_form * v.thrust_coeff)
    v = _canal_vehicle()
    cT, cQ = v.thrust_coeff, v.torque_coeff
    out["canal (Canal eq 5-9, FRD)"] = (to_frd(v.mixer), np.array([
        [cT, cT, cT, cT], [0, -d * cT, 0, d * cT], [d * cT, 0, -d * cT, 0], [cQ, -cQ, cQ, -cQ]]))
    return out


def mixer_presets_match_sources() -> OracleResult:
    """Oracle 6: every preset's allocation matrix equals its source's."""
    worst = 0.0
    parts = []
    for label, (ours, theirs) in source_matrices().items():
        dev = float(np.max(np.abs(ours - theirs)) / np.max(np.abs(theirs)))
        parts.append(f"{label} {dev:.1e}")
        worst = max(worst, dev)
    return _result(
        "mixer-presets-match-sources",
        "max |A_preset - A_source| / max |A_source| over Okten eq 4, eq 5, lecture eq 47 and Canal "
        "eq 5-9 (through to_frd); passes when <= tolerance",
        worst, 1e-12, "; ".join(parts),
    )


def mixer_round_trip() -> OracleResult:
    """Oracle 6: A applied to A^-1 U returns U (through the motor stage) when nothing saturates."""
    rng = np.random.default_rng(8)
    worst = 0.0
    n = 0
    saturated = 0
    for name in PRESETS:
        v = load_vehicle(name)
        p = v.to_params()
        A = v.mixer
        w0 = v.hover_speed_rad_s
        for _ in range(50):
            omega = w0 * rng.uniform(0.6, 1.3, 4)
            U = A @ omega**2
            out = np.zeros(4)
            sat = np.zeros(4, dtype=np.uint8)
            wrench_to_speed(U, p, out, sat)
            saturated += int(np.count_nonzero(sat))
            back = A @ out**2
            dev = np.abs(back - U) / np.abs(A).max(axis=1) / w0**2
            worst = max(worst, float(np.max(dev)))
            n += 1
    return _result(
        "mixer-round-trip",
        "max |A Omega^2 - U| per row (scaled by the row's size at hover) with Omega from "
        "rotorlab.dynamics.api.wrench_to_speed(U), random unsaturated U on every preset; passes when <= "
        "tolerance",
        worst, 1e-12, f"{n} wrenches, {saturated} saturation flags (expected 0)",
        passed=saturated == 0,
    )


# --------------------------------------------------------------------------- 7. linearisation


def _eq46_expected(v: Vehicle) -> tuple[np.ndarray, np.ndarray]:
    """A, B of lecture eq 46 in the canonical coordinates at hover."""
    g, m = v.gravity_m_s2, v.mass_kg
    A = np.zeros((12, 12))
    A[0:3, 6:9] = np.eye(3)
    A[3:6, 9:12] = np.eye(3)
    A[6, 4] = g
    A[7, 3] = -g
    w0 = v.hover_speed_rad_s
    dU = v.mixer * (2.0 * w0)  # dU/dOmega at hover
    B = np.zeros((12, 4))
    B[8] = dU[0] / m
    B[9:12] = np.linalg.inv(v.inertia_kg_m2) @ dU[1:]
    return A, B


def linearisation_structure() -> OracleResult:
    """Oracle 7: the full model linearised at hover is lecture eq 46 (x_dd = g theta, ...)."""
    worst = 0.0
    parts = []
    for name in PRESETS:
        v = load_vehicle(name)
        A0, B0 = _eq46_expected(v)
        for model in ("body", "hybrid", "quaternion"):
            A, B = jacobians(v, model)
            A2 = A @ A
            dev = max(
                float(np.max(np.abs(A - A0))) / v.gravity_m_s2,
                float(np.max(np.abs(B - B0)) / np.max(np.abs(B0))),
                abs(A2[0, 4] - v.gravity_m_s2) / v.gravity_m_s2,
                abs(A2[1, 3] + v.gravity_m_s2) / v.gravity_m_s2,
            )
            worst = max(worst, dev)
        parts.append(f"{name} xdd/theta = {A2[0, 4]:.9f}, ydd/phi = {A2[1, 3]:.9f}")
    return _result(
        "linearisation-structure",
        "max relative deviation of the hover Jacobians (A, B; body, hybrid and quaternion models, "
        "every preset) from lecture eq 46: x_dd = g theta, y_dd = -g phi, z_dd = U1/M, "
        "Theta_dd = J^-1 U; passes when <= tolerance",
        worst, 1e-6, "; ".join(parts),
    )


def linearisation_eigenvalues() -> OracleResult:
    """Oracle 7: every open-loop eigenvalue at hover is zero."""
    worst = 0.0
    nilpotent = 0.0
    for name in PRESETS:
        v = load_vehicle(name)
        for model in ("body", "hybrid", "quaternion"):
            A, _ = jacobians(v, model)
            worst = max(worst, float(np.max(np.abs(np.linalg.eigvals(A)))))
            nilpotent = max(nilpotent, float(np.max(np.abs(np.linalg.matrix_power(A, 12)))))
    return _result(
        "linearisation-eigenvalues",
        "max |eigenvalue| [1/s] of the hover Jacobian A (body, hybrid, quaternion; every preset); "
        "passes when <= tolerance",
        worst, 1e-6, f"max |A^12| entry {nilpotent:.1e} (A nilpotent)",
    )


# --------------------------------------------------------------------------- 8. RK4 order


def _order_scenario(dt_s: float) -> Scenario:
    """A smooth tumbling climb: unequal constant speed commands, motor lag, initial rates."""
    v = load_vehicle("quadsim-plus")
    w0 = v.hover_speed_rad_s
    cmd = {f"omega{i + 1}_rad_s": w0 * f for i, f in enumerate((1.03, 0.99, 1.01, 0.98))}
    init = {"u_m_s": 1.0, "v_m_s": -0.5, "w_m_s": 0.3, "p_rad_s": 0.5, "q_rad_s": -0.4,
            "r_rad_s": 0.3, "phi_rad": 0.1, "theta_rad": -0.1, "rotor_speed": "hover"}
    return _speed_scenario("quadsim-plus", model="body", dt_s=dt_s, duration_s=2.0, commands=cmd,
                           initial=init)


def rk4_order() -> OracleResult:
    """Oracle 8: halving dt divides the RK4 error by about 16."""
    ref = _ok_run(_order_scenario(2.5e-4)).state[-1]
    errs = []
    for dt in (0.008, 0.004, 0.002):
        errs.append(float(np.max(np.abs(_ok_run(_order_scenario(dt)).state[-1] - ref))))
    ratios = [errs[0] / errs[1], errs[1] / errs[2]]
    orders = [math.log2(q) for q in ratios]
    detail = (f"errors at dt = 8, 4, 2 ms: {errs[0]:.3e}, {errs[1]:.3e}, {errs[2]:.3e} "
              f"(reference dt = 0.25 ms); ratios {ratios[0]:.2f}, {ratios[1]:.2f}; "
              f"orders {orders[0]:.3f}, {orders[1]:.3f}")
    return _result(
        "rk4-order",
        "max |order - 4| with order = log2(e(dt) / e(dt/2)) of RK4 at t = 2 s on a tumbling flight "
        "with motor lag, dt = 8 -> 4 -> 2 ms; passes when <= tolerance",
        max(abs(q - 4.0) for q in orders), 0.2, detail,
    )


# --------------------------------------------------------------------------- 9. motor lag


def motor_lag() -> OracleResult:
    """Oracle 9: after a step in commanded speed a rotor reaches 63.2 % of it at t = tau_m."""
    target = 1.0 - math.exp(-1.0)
    worst = 0.0
    parts = []
    for name in PRESETS:
        v = load_vehicle(name)
        tau = v.motor_time_constant_s
        dt = tau / 100.0
        w0 = v.hover_speed_rad_s
        w1 = 1.2 * w0
        step = {"kind": "step", "time_s": 9.5 * dt, "initial": w0, "final": w1}
        sc = _speed_scenario(name, dt_s=dt, duration_s=200 * dt,
                             commands={f"omega{i}_rad_s": step for i in range(1, 5)},
                             initial={"z_m": 10.0, "rotor_speed": "hover"})
        r = _ok_run(sc)
        frac = (r.rotor_speed[110] - w0) / (w1 - w0)  # the step acts from row 10
        dev = float(np.max(np.abs(frac - target)))
        parts.append(f"{name} (tau {tau:g} s) {frac[0] * 100:.4f} %")
        worst = max(worst, dev)
    return _result(
        "motor-lag",
        "max |fraction of a +20 % speed step reached at t = tau_m - (1 - 1/e)| over the presets "
        "(RK4, dt = tau_m/100); passes when <= tolerance",
        worst, 1e-6, "; ".join(parts),
    )


# --------------------------------------------------------------------------- 10. inertia

_PUBLISHED = {"correct": (0.010349, 0.010349, 0.020275), "kit": (0.0094999, 0.0094999, 0.018576)}


def _digits_off(value: np.ndarray, published: tuple[float, ...]) -> tuple[float, str]:
    """Max |value - published| in units of each published figure's last digit."""
    worst = 0.0
    parts = []
    for v, pub in zip(value, published, strict=True):
        text = repr(pub)
        ulp = 10.0 ** -(len(text.split(".")[1])) if "." in text else 1.0
        off = abs(v - pub) / ulp
        parts.append(f"{v:.7g} vs {pub}")
        worst = max(worst, off)
    return worst, ", ".join(parts)


def _inertia_against(kind: str) -> OracleResult:
    v = load_vehicle("quadsim-plus")
    rep = v.inertia_components
    J = rep.correct if kind == "correct" else rep.kit
    off_diag = float(np.max(np.abs(J - np.diag(np.diag(J)))))
    worst, text = _digits_off(np.diag(J), _PUBLISHED[kind])
    return _result(
        f"inertia-components-{kind}",
        f"max |J - J_published| of the Quad-Sim components ({kind} arm formula, MODEL.md section 6) "
        f"in units of the published figure's last digit; passes when <= tolerance (rounding)",
        worst, 0.5, text + f"; off-diagonal {off_diag:.1e}",
        passed=off_diag == 0.0,
    )


def inertia_components_correct() -> OracleResult:
    """Oracle 10: correct formula gives 0.010349 / 0.020275 kg m^2."""
    return _inertia_against("correct")


def inertia_components_kit() -> OracleResult:
    """Oracle 10: the kit's arm formula gives 0.0094999 / 0.018576 kg m^2."""
    return _inertia_against("kit")


def _mid(lo: float, hi: float, n: int) -> np.ndarray:
    return lo + (np.arange(n) + 0.5) * (hi - lo) / n


def _cylinder(radius: float, z0: float, z1: float, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Solid cylinder (axis z) as point masses: weights summing to 1, points (k, 3).

    Rings of equal radial width, each weighted by its exact area, sampled on its
    centroid radius, so the polar second moment of each ring is exact.
    """
    edges = np.linspace(0.0, radius, n + 1)
    area = edges[1:] ** 2 - edges[:-1] ** 2
    rho = np.sqrt((edges[1:] ** 2 + edges[:-1] ** 2) / 2.0)  # exact r^2 mean of a ring
    ang = _mid(0.0, 2.0 * math.pi, 4 * n)
    z = _mid(z0, z1, n)
    Rr, Aa, Zz = np.meshgrid(rho, ang, z, indexing="ij")
    W = np.broadcast_to(area[:, None, None], Rr.shape)
    pts = np.column_stack([(Rr * np.cos(Aa)).ravel(), (Rr * np.sin(Aa)).ravel(), Zz.ravel()])
    w = W.ravel()
    return w / w.sum(), pts


def _plate(a: float, b: float, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Flat plate, b along x, a along y, z = 0."""
    X, Y = np.meshgrid(_mid(-b / 2, b / 2, n), _mid(-a / 2, a / 2, n), indexing="ij")
    return np.full(X.size, 1.0 / X.size), np.column_stack([X.ravel(), Y.ravel(), np.zeros(X.size)])


def _on_four_arms(mass: float, w: np.ndarray, pts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    rots = [np.array([[math.cos(k * math.pi / 2), -math.sin(k * math.pi / 2), 0.0],
                      [math.sin(k * math.pi / 2), math.cos(k * math.pi / 2), 0.0],
                      [0.0, 0.0, 1.0]]) for k in range(4)]
    return np.tile(mass * w, 4), np.vstack([pts @ R.T for R in rots])


def quadsim_point_cloud(n: int = 24) -> tuple[np.ndarray, np.ndarray]:
    """The Quad-Sim components (appendix A) as point masses: masses (k,) kg, points (k, 3) m."""
    # motor: cylinder standing on the arm at d, base at arm level
    w, p = _cylinder(0.0140335, 0.0, 0.03175, n)
    motors = _on_four_arms(0.073, w, p + [0.22225, 0.0, 0.0])
    # ESC: plate a x b (b along the arm) centred at ds
    w, p = _plate(0.0254, 0.05715, n)
    escs = _on_four_arms(0.03, w, p + [0.08255, 0.0, 0.0])
    # hub: cylinder centred on the origin
    w, p = _cylinder(0.056388, -0.0428625 / 2, 0.0428625 / 2, n)
    hub = (0.431 * w, p)
    # arm: rod along +x from da to da + L
    w, p = _cylinder(0.0325374, 0.0508, 0.0508 + 0.185738, n)
    arms = _on_four_arms(0.045, w, p[:, [2, 0, 1]])
    parts = (motors, escs, hub, arms)
    return np.concatenate([m for m, _ in parts]), np.vstack([x for _, x in parts])


def inertia_point_masses() -> OracleResult:
    """Oracle 10: the vehicle split into many point masses gives the same J as its formula."""
    masses, pts = quadsim_point_cloud()
    J_pts = point_mass_inertia(masses, pts, about=np.zeros(3))
    J_formula = load_vehicle("quadsim-plus").inertia_components.correct
    dev = float(np.max(np.abs(J_pts - J_formula)) / np.max(np.abs(J_formula)))
    return _result(
        "inertia-point-masses",
        "max |J_points - J_formula| / max J of the Quad-Sim components split into point masses "
        "(midpoint grids) against the component formulas (correct arm formula); passes when <= "
        "tolerance",
        dev, 5e-4,
        f"{len(masses)} points, total {masses.sum():.6f} kg; J_points diag "
        + ", ".join(f"{x:.6g}" for x in np.diag(J_pts)),
    )


# --------------------------------------------------------------------------- all

#: every oracle, in the order of MODEL.md section 8
ORACLES: tuple[Callable[[], OracleResult], ...] = (
    hover_drift,
    free_fall,
    free_fall_tumbling,
    torque_free_conservation,
    torque_free_intermediate_axis_flips,
    torque_free_extreme_axes_stable,
    body_vs_hybrid,
    quaternion_vs_body,
    simplified_convergence,
    hover_linear_convergence,
    mixer_round_trip,
    mixer_presets_match_sources,
    linearisation_structure,
    linearisation_eigenvalues,
    rk4_order,
    motor_lag,
    inertia_components_correct,
    inertia_components_kit,
    inertia_point_masses,
)


def run_all() -> list[OracleResult]:
    """Run every oracle of MODEL.md section 8 and return their results in order.

    An oracle that raises (a run that stopped early, say) is reported as failed, with the
    error in its detail, so that the table is always complete.
    """
    results = []
    for oracle in ORACLES:
        try:
            results.append(oracle())
        except Exception as exc:  # noqa: BLE001 - reported, never swallowed silently
            name = oracle.__name__.replace("_", "-")
            results.append(OracleResult(name, (oracle.__doc__ or "").strip(), float("nan"),
                                        float("nan"), False, f"error: {type(exc).__name__}: {exc}"))
    return results
