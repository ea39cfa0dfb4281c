"""Oracles 4 and 5 of docs/model.md section 8: the models of the family agree (exactly, or like a^2)."""

from __future__ import annotations

import numpy as np

from ..output.result import Result
from ..scenario.build import Scenario, parse_scenario
from .common import SOURCE, OracleResult, ok_run, oracle_result


def _quadsim_demo(model: str = "body", dt_s: float = 1e-3, duration_s: float = 10.0) -> Scenario:
    """The Quad-Sim demo manoeuvre (docs/model.md appendix A) under the kit's PID."""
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
        SOURCE,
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
    body = ok_run(_quadsim_demo("body"))
    hyb = ok_run(_quadsim_demo("hybrid"))
    diff, text = _max_state_difference(body, hyb)
    return oracle_result(
        "body-vs-hybrid",
        "max canonical-state difference between the body-frame and hybrid models on the Quad-Sim "
        "demo (attitude steps +-10 deg, 45 deg yaw, 10 ft climb, PID), RK4 1 kHz, 10 s; "
        "passes when <= tolerance",
        diff, 1e-9, text,
    )


def quaternion_vs_body() -> OracleResult:
    """Oracle 4: the quaternion and Euler body-frame models agree away from +-90 deg pitch."""
    body = ok_run(_quadsim_demo("body"))
    quat = ok_run(_quadsim_demo("quaternion"))
    diff, text = _max_state_difference(body, quat)
    return oracle_result(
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
        SOURCE,
    )


def _convergence(model: str) -> OracleResult:
    errors = []
    for a in _AMPLITUDES:
        ref = ok_run(_step_scenario("body", a))
        approx = ok_run(_step_scenario(model, a))
        errors.append(_max_state_difference(ref, approx)[0])
    e = np.array(errors)
    amps = np.array(_AMPLITUDES)
    exponents = np.log(e[:-1] / e[1:]) / np.log(amps[:-1] / amps[1:])
    detail = ", ".join(f"a = {a:g} rad: {err:.3e}" for a, err in zip(amps, e, strict=True))
    detail += "; exponents p " + ", ".join(f"{x:.3f}" for x in exponents)
    return oracle_result(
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
