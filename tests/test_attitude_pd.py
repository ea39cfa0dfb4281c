"""The attitude PD in torque form (controller "attitude-pd"): its outputs against the
formula worked by hand, and a roll step flown."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from rotorlab.control.attitude_pd import update
from rotorlab.control.gains.attitude_pd import DEFAULT_KD, DEFAULT_KP
from rotorlab.layout import G_APD_KD, G_APD_KP, G_APD_Z, NC, NG, NP, NR, P_J
from rotorlab.params import vehicle_params
from rotorlab.rotation import euler_to_rotation
from rotorlab.scenario.build import parse_scenario
from rotorlab.sim.simulate import simulate

ROOT = Path(__file__).resolve().parents[1]
BASE = {"vehicle": "quadsim-plus", "dt_s": 0.001, "initial": {"rotor_speed": "hover"}}


def _scenario(duration: float, controller: dict | None = None, commands: dict | None = None):
    data = {**BASE, "duration_s": duration, "controller": {"type": "attitude-pd", **(controller or {})},
            "commands": commands or {}}  # fmt: skip
    return parse_scenario(data, "attitude_pd.toml")


def test_defaults_fit_the_vehicle():
    """Per-axis gains as the module gives them; the altitude gains scale with the mass."""
    sc = _scenario(0.01)
    g = sc.gains
    assert (sc.actuation, sc.command_set, sc.desaturation) == ("wrench", "attitude", "attitude-priority")
    assert list(g[G_APD_KP : G_APD_KP + 3]) == list(DEFAULT_KP)
    assert list(g[G_APD_KD : G_APD_KD + 3]) == list(DEFAULT_KD)
    m = sc.vehicle.mass_kg
    assert g[G_APD_Z] == pytest.approx(4.0 * m) and g[G_APD_Z + 1] == pytest.approx(3.2 * m)
    g = _scenario(0.01, {"attitude_pd": {"kp": 20.0, "kd": [1.0, 2.0, 3.0], "altitude_kp": 5.0}}).gains
    assert list(g[G_APD_KP : G_APD_KP + 3]) == [20.0] * 3
    assert list(g[G_APD_KD : G_APD_KD + 3]) == [1.0, 2.0, 3.0]
    assert g[G_APD_Z] == 5.0 and g[G_APD_Z + 1] == pytest.approx(3.2 * m)


def test_wrench_at_a_tilted_turning_climbing_state_is_the_formula():
    """U1 = m g / (cos phi cos theta) + kz e_z - kdz z_dot, U2..U4 = J (kp e - kd omega),
    by hand, with a full (non-diagonal) inertia and a yaw error that wraps."""
    controller = {"attitude_pd": {"kp": [30.0, 40.0, 10.0], "kd": [5.0, 6.0, 3.0],
                                  "altitude_kp": 7.0, "altitude_kd": 2.0}}  # fmt: skip
    sc = _scenario(0.01, controller)
    P = vehicle_params(sc.vehicle).reshape(NP, 1).copy()
    J = np.array([[0.011, 0.001, -0.0005], [0.001, 0.012, 0.0008], [-0.0005, 0.0008, 0.02]])
    P[P_J : P_J + 9, 0] = J.ravel()
    phi, theta, psi = 0.3, -0.2, 0.4
    pos = np.array([0.1, -0.2, 0.5])
    vel_b = np.array([0.4, -0.3, 0.6])
    rates = np.array([0.5, -0.7, 0.2])
    C = np.concatenate([pos, [phi, theta, psi], vel_b, rates]).reshape(NC, 1)
    ref = np.zeros((NR, 1))
    ref[:4, 0] = (0.1, 0.05, -3.0, 1.0)  # psi* - psi = -3.4 rad wraps to 2 pi - 3.4
    G = sc.gains.reshape(NG, 1).copy()
    integ, integ_new = np.zeros((4, 1)), np.zeros((4, 1))
    req, att = np.zeros((4, 1)), np.zeros((4, 1))
    update(C, ref, G, integ, integ_new, P, 0.002, req, att)

    m, g = sc.vehicle.mass_kg, sc.vehicle.gravity_m_s2
    z_dot = (euler_to_rotation(phi, theta, psi) @ vel_b)[2]
    u1 = m * g / (math.cos(phi) * math.cos(theta)) + 7.0 * (1.0 - 0.5) - 2.0 * z_dot
    e = np.array([0.1 - phi, 0.05 - theta, 2 * math.pi - 3.4])
    torque = J @ (np.array([30.0, 40.0, 10.0]) * e - np.array([5.0, 6.0, 3.0]) * rates)
    np.testing.assert_allclose(req[:, 0], [u1, *torque], rtol=1e-12, atol=1e-15)
    np.testing.assert_array_equal(att[:, 0], ref[:4, 0])  # tracks the references themselves
    assert np.all(integ_new == 0.0)  # no integrators


def test_tracks_a_10_deg_roll_step():
    """Defaults on the Quad-Sim vehicle (motor lag 76 ms): within 2 % of a 10 deg roll step
    in under 2 s (measured 1.0 s, overshoot 0.4 deg), altitude and the other axes held."""
    sc = _scenario(4.0, commands={"phi_deg": {"kind": "step", "time_s": 0.5, "final": 10.0}})
    r = simulate(sc)
    assert r.ok
    phi = np.degrees(r.euler[:, 0])
    outside = (r.t >= 0.5) & (np.abs(phi - 10.0) > 0.2)
    settled_at = r.t[np.nonzero(outside)[0][-1]] - 0.5
    assert settled_at < 2.0, settled_at
    assert phi.max() < 11.0  # no more than 10 % overshoot
    assert np.all(np.abs(phi[r.t >= 2.5] - 10.0) < 0.2)  # and stays there
    assert np.degrees(np.abs(r.euler[:, 1:]).max()) < 0.5  # pitch and yaw stay level
    assert np.abs(r.position_w[:, 2]).max() < 0.05  # the collective holds the altitude while tilted


def test_closed_loop_is_stable_at_hover():
    """Every pole in the left half-plane but the four of the horizontal position and
    velocity, which no loop of an attitude controller acts on."""
    from rotorlab.analysis.closed_loop import closed_loop_poles
    from rotorlab.scenario.build import load_scenario

    poles = closed_loop_poles(load_scenario(ROOT / "examples" / "attitude_pd.toml"))
    at_zero = np.abs(poles) < 1e-6
    assert at_zero.sum() == 4
    assert np.all(poles[~at_zero].real < -1.0)


def test_tuning_reads_its_gains_module():
    """The default tuning keys are the commanded axes' kp, kd (per-axis entries) and the
    altitude gains; their start values are the packed gains, and overrides of entries
    gather into whole per-axis lists the file takes."""
    from rotorlab.analysis.tune_parameters import default_parameters, overrides_for, start_value
    from rotorlab.scenario.variants import variant

    sc = _scenario(0.01, {"attitude_pd": {"kp": 30.0}}, {"phi_deg": 5.0, "z_m": 1.0})
    keys = default_parameters(sc)
    assert keys == ["controller.attitude_pd.kp[0]", "controller.attitude_pd.kd[0]",
                    "controller.attitude_pd.altitude_kp", "controller.attitude_pd.altitude_kd"]  # fmt: skip
    assert start_value(sc, "controller.attitude_pd.kp[0]") == 30.0  # one number in the file: per axis
    assert start_value(sc, "controller.attitude_pd.kd[0]") == DEFAULT_KD[0]
    assert start_value(sc, "controller.attitude_pd.altitude_kp") == pytest.approx(4.0 * sc.vehicle.mass_kg)
    over = overrides_for(sc, {"controller.attitude_pd.kp[0]": 40.0})
    assert over == {"controller.attitude_pd.kp": [40.0, 30.0, 30.0]}
    assert list(variant(sc, over).gains[G_APD_KP : G_APD_KP + 3]) == [40.0, 30.0, 30.0]
