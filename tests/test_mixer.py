"""Allocation (mixer) matrices against their sources, written out by hand (docs/model.md section 4)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from rotorlab.dynamics.api import wrench_to_speed
from rotorlab.params import vehicle_params
from rotorlab.scenario.build import parse_scenario
from rotorlab.sim.simulate import simulate
from rotorlab.vehicle.build import load_vehicle, parse_vehicle
from rotorlab.vehicle.mixer import allocation_matrix, inverse_allocation, to_frd

RPM = 2.0 * math.pi / 60.0
# Quad-Sim coefficients (appendix A), converted from per-RPM^2 by hand
CT_QS = 1.4865e-7 / RPM**2
CQ_QS = 2.925e-9 / RPM**2
D_QS = 0.22225


def test_quadsim_coefficients_in_si():
    assert CT_QS == pytest.approx(1.3556e-5, rel=1e-4)
    assert CQ_QS == pytest.approx(2.6673e-7, rel=1e-4)
    v = load_vehicle("quadsim-plus")
    assert v.thrust_coeff == pytest.approx(CT_QS, rel=1e-14)
    assert v.torque_coeff == pytest.approx(CQ_QS, rel=1e-14)


def test_quadsim_plus_is_okten_eq4():
    A = load_vehicle("quadsim-plus").mixer
    cT, cQ, d = CT_QS, CQ_QS, D_QS
    # U1 = cT (O1^2 + O2^2 + O3^2 + O4^2)
    for i in range(4):
        assert A[0, i] == pytest.approx(cT, rel=1e-14)
    # U2 = d cT (O2^2 - O4^2)
    assert A[1, 0] == 0.0 and A[1, 2] == 0.0
    assert A[1, 1] == pytest.approx(d * cT, rel=1e-14)
    assert A[1, 3] == pytest.approx(-d * cT, rel=1e-14)
    # U3 = d cT (O3^2 - O1^2)
    assert A[2, 1] == 0.0 and A[2, 3] == 0.0
    assert A[2, 0] == pytest.approx(-d * cT, rel=1e-14)
    assert A[2, 2] == pytest.approx(d * cT, rel=1e-14)
    # U4 = cQ (-O1^2 + O2^2 - O3^2 + O4^2)
    for i, sign in enumerate((-1, 1, -1, 1)):
        assert A[3, i] == pytest.approx(sign * cQ, rel=1e-14)


def test_quadsim_x_is_okten_eq5():
    A = load_vehicle("quadsim-x").mixer
    cT, cQ = CT_QS, CQ_QS
    dx = D_QS * math.sin(math.radians(45.0))
    expected = [
        [cT, cT, cT, cT],
        [-dx * cT, dx * cT, dx * cT, -dx * cT],
        [-dx * cT, -dx * cT, dx * cT, dx * cT],
        [-cQ, cQ, -cQ, cQ],
    ]
    for r in range(4):
        for c in range(4):
            assert A[r, c] == pytest.approx(expected[r][c], rel=1e-12), (r, c)


def test_qball_is_lecture_eq47_thrust_form():
    """U1 = T1+T2+T3+T4, U2 = L (T3 - T4), U3 = L (T1 - T2), U4 = K_yaw (T1 + T2 - T3 - T4)."""
    v = load_vehicle("qball-x4")
    A = v.mixer / v.thrust_coeff  # thrust form: [U] = M [T_i]
    L, K = 0.2, 0.02
    expected = [[1, 1, 1, 1], [0, 0, L, -L], [L, -L, 0, 0], [K, K, -K, -K]]
    for r in range(4):
        for c in range(4):
            assert A[r, c] == pytest.approx(expected[r][c], rel=1e-12, abs=1e-15), (r, c)
    assert v.thrust_coeff == 1.0e-5


def test_crazyflie_is_rotorpy():
    """Rotors at 45, -45, -135, 135 deg, arm 0.043 m; yaw +k_torque for rotors 1 and 3."""
    A = load_vehicle("crazyflie").mixer
    kt, kq, d = 2.3e-8, 7.8e-10, 0.043
    for i, ang in enumerate((45.0, -45.0, -135.0, 135.0)):
        x, y = d * math.cos(math.radians(ang)), d * math.sin(math.radians(ang))
        assert A[0, i] == pytest.approx(kt, rel=1e-14)
        assert A[1, i] == pytest.approx(y * kt, rel=1e-12)  # roll: y F
        assert A[2, i] == pytest.approx(-x * kt, rel=1e-12)  # pitch: -x F
        assert A[3, i] == pytest.approx((1.0 if i in (0, 2) else -1.0) * kq, rel=1e-14)


def _canal_vehicle(frame: str, positions):
    return parse_vehicle(
        {
            "name": "canal",
            "mass_kg": 1.023,
            "inertia": {"diagonal_kg_m2": [0.0095, 0.0095, 0.018576]},
            "rotors": {
                "frame": frame,
                "list": [{"position_m": p, "spin": s}
                         for p, s in zip(positions, ("ccw", "cw", "ccw", "cw"), strict=True)],
                "thrust_coefficient": CT_QS,
                "torque_coefficient": CQ_QS,
            },
            "motor": {"time_constant_s": 0.0, "max_speed_rad_s": 1000.0},
        },
        "canal.toml",
    )


def test_canal_through_the_frd_adapter_is_canal_eq5_9():
    """tau_phi = d cT (O4^2 - O2^2), tau_theta = d cT (O1^2 - O3^2),
    tau_psi = cQ (O1^2 + O3^2 - O2^2 - O4^2)."""
    d = D_QS
    v = _canal_vehicle("frd", [[d, 0, 0], [0, d, 0], [-d, 0, 0], [0, -d, 0]])
    A = to_frd(v.mixer)
    cT, cQ = CT_QS, CQ_QS
    expected = [
        [cT, cT, cT, cT],
        [0.0, -d * cT, 0.0, d * cT],
        [d * cT, 0.0, -d * cT, 0.0],
        [cQ, -cQ, cQ, -cQ],
    ]
    for r in range(4):
        for c in range(4):
            assert A[r, c] == pytest.approx(expected[r][c], rel=1e-12, abs=1e-18), (r, c)
    # every torque sign is the opposite of Okten eq 4 for the same numbering (docs/model.md)
    okten = load_vehicle("quadsim-plus").mixer
    np.testing.assert_allclose(A[1:], -okten[1:], rtol=1e-12, atol=1e-18)
    np.testing.assert_allclose(A[0], okten[0], rtol=1e-12)
    # in rotorlab's own axes, the FRD positions are rotor 2 on the right (-y)
    np.testing.assert_allclose(v.rotor_positions_b[1], [0.0, -d, 0.0], atol=0)
    # the adapter is its own inverse
    np.testing.assert_allclose(to_frd(to_frd(v.mixer)), v.mixer, rtol=0, atol=0)


# --- the Quad-Sim % throttle mixers (appendix A) -----------------------------------


def test_quadsim_plus_throttle_mixer():
    """mc1 = Z - theta - psi, mc2 = Z + phi + psi, mc3 = Z + theta - psi, mc4 = Z - phi + psi."""
    M = load_vehicle("quadsim-plus").throttle_mixer  # columns Z, phi, theta, psi
    expected = [[1, 0, -1, -1], [1, 1, 0, 1], [1, 0, 1, -1], [1, -1, 0, 1]]
    np.testing.assert_array_equal(M, np.array(expected, dtype=float))


def test_quadsim_x_throttle_mixer():
    """mc1 = Z - phi - theta - psi, mc2 = Z + phi - theta + psi, mc3 = Z + phi + theta - psi,
    mc4 = Z - phi + theta + psi."""
    M = load_vehicle("quadsim-x").throttle_mixer
    expected = [[1, -1, -1, -1], [1, 1, -1, 1], [1, 1, 1, -1], [1, -1, 1, 1]]
    np.testing.assert_array_equal(M, np.array(expected, dtype=float))


@pytest.mark.parametrize("preset", ["quadsim-plus", "quadsim-x"])
def test_throttle_mixer_drives_the_commanded_axis(preset):
    """A +5 deg step on one attitude channel under the kit PID moves that angle, positively."""
    for channel, col in (("phi_deg", 3), ("theta_deg", 4), ("psi_deg", 5)):
        sc = parse_scenario(
            {"vehicle": preset, "dt_s": 0.002, "duration_s": 3.0, "initial": {"z_m": 5.0},
             "controller": {"type": "quadsim-pid"},
             "commands": {channel: {"kind": "step", "time_s": 0.1, "final": 5.0}, "z_m": 5.0}},
            "t.toml",
        )
        r = simulate(sc)
        assert r.ok
        angle = r.state[:, col]
        others = [c for c in (3, 4, 5) if c != col]
        assert angle[-1] > math.radians(2.5), (channel, angle[-1])
        assert np.max(np.abs(r.state[:, others])) < 0.1 * np.max(np.abs(angle)), channel


# --- round trip and physics on random layouts -------------------------------------


layouts = st.lists(
    st.tuples(st.floats(-0.5, 0.5), st.floats(-0.5, 0.5), st.floats(-0.05, 0.05)),
    min_size=4, max_size=4,
)
spins = st.lists(st.sampled_from([1.0, -1.0]), min_size=4, max_size=4)


@settings(max_examples=200, deadline=None)
@given(layouts, spins, st.floats(1e-7, 1e-4), st.floats(1e-9, 1e-5),
       st.lists(st.floats(-10.0, 10.0), min_size=4, max_size=4))
def test_allocation_round_trip_random_layouts(pos, spin, ct, cq, u):
    pos = np.array(pos)
    A = allocation_matrix(pos, np.array(spin), ct, cq)
    assume(np.linalg.matrix_rank(A) == 4 and np.linalg.cond(A) < 1e8)
    Ainv = inverse_allocation(A)
    U = np.array(u)
    back = A @ (Ainv @ U)
    np.testing.assert_allclose(back, U, atol=1e-12 * np.linalg.cond(A) * max(1.0, np.abs(U).max()))


@settings(max_examples=100, deadline=None)
@given(layouts, spins, st.floats(1e-7, 1e-4), st.floats(1e-9, 1e-5),
       st.lists(st.floats(0.0, 1000.0), min_size=4, max_size=4))
def test_allocation_is_rigid_body_physics(pos, spin, ct, cq, omega):
    """A [Omega^2] equals the sum of r_i x (0, 0, T_i) plus the reaction torques -s_i Q_i e_z."""
    pos = np.array(pos)
    om2 = np.array(omega) ** 2
    A = allocation_matrix(pos, np.array(spin), ct, cq)
    thrust = ct * om2
    torque = np.zeros(3)
    for i in range(4):
        torque += np.cross(pos[i], [0.0, 0.0, thrust[i]])
        torque += np.array([0.0, 0.0, -spin[i] * cq * om2[i]])  # CCW rotor: reaction CW on body
    expected = np.concatenate([[thrust.sum()], torque])
    np.testing.assert_allclose(A @ om2, expected, rtol=1e-12, atol=1e-12 * max(1.0, expected.max()))


@settings(max_examples=50, deadline=None)
@given(st.lists(st.tuples(st.floats(0.05, 0.4), st.floats(0.0, 360.0)), min_size=4, max_size=4),
       st.lists(st.floats(100.0, 900.0), min_size=4, max_size=4))
def test_wrench_to_speed_inverts_random_vehicles(arms, omega):
    rotors = [{"position_m": [r * math.cos(math.radians(a)), r * math.sin(math.radians(a)), 0.0],
               "spin": s} for (r, a), s in zip(arms, ("ccw", "cw", "ccw", "cw"), strict=True)]
    data = {
        "name": "random", "mass_kg": 1.0, "inertia": {"diagonal_kg_m2": [0.01, 0.01, 0.02]},
        "rotors": {"list": rotors, "thrust_coefficient": 1e-5, "torque_coefficient": 2e-7},
        "motor": {"time_constant_s": 0.0, "max_speed_rad_s": 1000.0},
    }
    A = allocation_matrix(np.array([r["position_m"] for r in rotors]),
                          np.array([1.0, -1.0, 1.0, -1.0]), 1e-5, 2e-7)
    assume(np.linalg.cond(A) < 1e6)
    v = parse_vehicle(data, "random.toml")
    p = vehicle_params(v)
    om = np.array(omega)
    U = v.mixer @ om**2
    out = np.zeros(4)
    sat = np.ones(4, dtype=np.uint8)
    wrench_to_speed(U, p, out, sat)
    assert not np.any(sat)
    np.testing.assert_allclose(out, om, rtol=1e-6 * np.linalg.cond(A) / 1e3 + 1e-9)
    np.testing.assert_allclose(v.mixer @ out**2, U, rtol=1e-9, atol=1e-9 * np.abs(U).max())


# --- saturation --------------------------------------------------------------------


def _inverse(v, U):
    out = np.zeros(4)
    sat = np.zeros(4, dtype=np.uint8)
    wrench_to_speed(np.array(U, dtype=float), vehicle_params(v), out, sat)
    return out, sat


def test_wrench_saturation_reported():
    v = load_vehicle("quadsim-plus")
    wmax = v.max_speed_rad_s
    # more thrust than four motors at full speed: every rotor pinned at max and flagged
    out, sat = _inverse(v, [5.0 * v.max_thrust_per_rotor_n * 4, 0, 0, 0])
    np.testing.assert_allclose(out, wmax, rtol=1e-15)
    assert sat.tolist() == [1, 1, 1, 1]
    # weight plus a roll torque no rotor pair can give without a negative Omega_4^2
    W = v.weight_n
    U2 = 0.6 * W * D_QS  # beyond the (W/2) d available with rotor 4 at zero
    out, sat = _inverse(v, [W, U2, 0, 0])
    assert sat.tolist() == [0, 0, 0, 1]
    assert out[3] == 0.0
    # unsaturated: hover wrench gives the hover speed and no flag
    out, sat = _inverse(v, [W, 0, 0, 0])
    assert sat.tolist() == [0, 0, 0, 0]
    np.testing.assert_allclose(out, v.hover_speed_rad_s, rtol=1e-12)


def test_saturation_reaches_the_result():
    """An unattainable thrust in wrench mode flies at full speed, every row flagged."""
    v = load_vehicle("quadsim-plus")
    sc = parse_scenario(
        {"vehicle": "quadsim-plus", "dt_s": 0.01, "duration_s": 0.5,
         "controller": {"type": "none", "actuation": "wrench"},
         "commands": {"U1_N": 10.0 * v.weight_n}, "initial": {"rotor_speed": "hover"}},
        "t.toml",
    )
    r = simulate(sc)
    assert r.saturated.all()
    np.testing.assert_allclose(r.rotor_cmd, v.max_speed_rad_s, rtol=1e-15)
    assert r.saturation_time_s == pytest.approx(0.5, abs=0.011)
    # the thrust in flight is bounded by 4 C_T Omega_max^2, well below the request
    assert r.wrench[:, 0].max() <= 4 * v.max_thrust_per_rotor_n * (1 + 1e-12)


def test_a_vehicles_mixers_are_read_only_and_follow_a_replaced_vehicle():
    import dataclasses

    from rotorlab.vehicle.mixer import throttle_mixer

    v = load_vehicle("quadsim-plus")
    for A in (v.mixer, v.mixer_inverse, v.throttle_mixer):
        with pytest.raises(ValueError):
            A[0, 0] = 1.0
    w = dataclasses.replace(v, thrust_coeff=2.0 * v.thrust_coeff)
    expect = allocation_matrix(w.rotor_positions_b, w.rotor_spin, w.thrust_coeff, w.torque_coeff)
    np.testing.assert_array_equal(w.mixer, expect)
    np.testing.assert_array_equal(w.mixer_inverse, inverse_allocation(expect))
    np.testing.assert_array_equal(w.throttle_mixer, throttle_mixer(expect))
    np.testing.assert_array_equal(w.mixer[0], 2.0 * v.mixer[0])
