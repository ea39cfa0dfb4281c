"""Linearisation (StateSpace, complex step) and closed-loop poles against known answers."""

from __future__ import annotations

import copy
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

from rotorlab.analysis.closed_loop import closed_loop_poles
from rotorlab.control.design import hover_lqr_gain, hover_wrench_linearisation
from rotorlab.linearize import jacobians, state_space
from rotorlab.scenario.build import parse_scenario
from rotorlab.vehicle.build import load_vehicle, preset_path

MODELS = ["body", "hybrid", "simplified", "hover-linear", "quaternion"]


@pytest.mark.parametrize("model", MODELS)
def test_hover_structure_of_lecture_eq_46(model: str) -> None:
    v = load_vehicle("quadsim-plus")
    sys_ = state_space(v, model, method="complex-step")
    A = np.asarray(sys_.A)
    idx = {n: i for i, n in enumerate(sys_.state_labels)}
    g = v.gravity_m_s2
    # u_dot = g theta, v_dot = -g phi (world and body velocity coincide at hover)
    assert A[idx["u"], idx["theta"]] == pytest.approx(g, rel=1e-12)
    assert A[idx["v"], idx["phi"]] == pytest.approx(-g, rel=1e-12)
    # kinematics: position from velocity, angles from rates
    for a, b in (("x", "u"), ("y", "v"), ("z", "w"), ("phi", "p"), ("theta", "q"), ("psi", "r")):
        assert A[idx[a], idx[b]] == pytest.approx(1.0, rel=1e-12)
    # every other entry vanishes at hover without drag
    mask = np.zeros_like(A, dtype=bool)
    for a, b in (("u", "theta"), ("v", "phi"), ("x", "u"), ("y", "v"), ("z", "w"),
                 ("phi", "p"), ("theta", "q"), ("psi", "r")):  # fmt: skip
        mask[idx[a], idx[b]] = True
    assert np.max(np.abs(A[~mask])) < 1e-9
    # the open-loop spectrum is all zero (a chain of integrators)
    assert np.max(np.abs(np.linalg.eigvals(A))) < 1e-6
    assert np.max(np.abs(np.linalg.matrix_power(A, 4))) < 1e-9


def test_wrench_inputs_are_mass_and_inertia() -> None:
    v = load_vehicle("quadsim-x")
    sys_ = state_space(v, inputs="wrench")
    B = np.asarray(sys_.B)
    idx = {n: i for i, n in enumerate(sys_.state_labels)}
    assert list(sys_.input_labels) == ["U1", "U2", "U3", "U4"]
    assert B[idx["w"], 0] == pytest.approx(1.0 / v.mass_kg, rel=1e-6)
    for k, rate in enumerate(("p", "q", "r")):
        assert B[idx[rate], k + 1] == pytest.approx(1.0 / v.inertia_kg_m2[k, k], rel=1e-6)


def test_complex_step_agrees_with_central_differences_off_trim() -> None:
    v = load_vehicle("quadsim-plus")
    c = np.array([0.3, -0.2, 5.0, 0.2, -0.3, 0.7, 1.0, -0.5, 0.2, 0.3, -0.4, 0.5])
    om = v.hover_speed_rad_s * np.array([1.05, 0.97, 1.02, 0.99])
    for model in MODELS:
        A1, B1 = jacobians(v, model, c, om, method="central")
        A2, B2 = jacobians(v, model, c, om, method="complex-step")
        assert np.allclose(A1, A2, rtol=1e-6, atol=1e-7), model
        assert np.allclose(B1, B2, rtol=1e-6, atol=1e-9), model


def test_lqr_poles_from_the_closed_loop_map_match_a_minus_bk() -> None:
    """With instantaneous motors and a fast controller, the poles of the simulated closed
    loop are those of the continuous design A - B K."""
    data = tomllib.loads(preset_path("quadsim-plus").read_text())
    data = copy.deepcopy(data)
    data["motor"]["time_constant_s"] = 0.0
    sc = parse_scenario(
        {"vehicle": data, "dt_s": 0.0005, "duration_s": 1.0, "initial": {"z_m": 1.0},
         "controller": {"type": "lqr"}},
        "lqr.toml",
    )  # fmt: skip
    K, poles_design = hover_lqr_gain(sc.vehicle)
    A, B = hover_wrench_linearisation(sc.vehicle)
    expected = np.sort_complex(np.linalg.eigvals(A - B @ K))
    assert np.allclose(np.sort_complex(poles_design), expected, rtol=1e-8)
    measured = np.sort_complex(closed_loop_poles(sc))
    assert len(measured) == 12
    assert np.all(measured.real < 0)
    # ZOH at 2 kHz against poles up to ~30 rad/s: agreement to a few per cent
    for s_ in expected:
        assert np.min(np.abs(measured - s_)) < 0.03 * abs(s_) + 1e-3


def test_attitude_pid_leaves_the_horizontal_position_unregulated() -> None:
    sc = parse_scenario(
        {"vehicle": "quadsim-plus", "dt_s": 0.001, "duration_s": 1.0, "controller": {"type": "quadsim-pid"}},
        "pid.toml",
    )
    poles = closed_loop_poles(sc)
    near_zero = np.sum(np.abs(poles) < 1e-6)
    assert near_zero == 4  # x, y and their velocities
    assert np.all(poles.real < 1e-9)


def test_cli_linearize_prints_matrices_and_poles(tmp_path: Path) -> None:
    root = Path(__file__).resolve().parents[1]
    proc = subprocess.run(
        [sys.executable, "-m", "rotorlab.cli", "linearize", str(root / "examples" / "quadsim_demo.toml")],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert "open-loop eigenvalues" in proc.stdout
    assert "closed-loop poles with quadsim-pid" in proc.stdout
    assert "9.81" in proc.stdout
