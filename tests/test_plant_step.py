"""The fused plant step: one lane loop that holds RK4's stages in registers.

It must be the textbook RK4 (and explicit Euler) of the shape's derivative, for every model,
motor form and optional effect, for blocks of any width; the tuple helpers it is built from
must have the widths of the kernel's arrays; and rows a flight did not write must come back
blank."""

from __future__ import annotations

import numpy as np
import pytest

from rotorlab import layout
from rotorlab.dynamics import lane
from rotorlab.dynamics.trig import SMALL_ANGLE_RAD
from rotorlab.layout import NC, ND, NX, S_ATT, S_POS, S_RATE, S_ROTOR, S_VEL
from rotorlab.scenario.build import parse_scenario
from rotorlab.sim.codegen import kernel_module
from rotorlab.sim.pack import prepare
from rotorlab.sim.simulate import run_prepared


def test_the_tuple_helpers_have_the_widths_of_the_kernel_arrays():
    assert (lane.WIDTH_STATE, lane.WIDTH_DIST, lane.WIDTH_CANONICAL) == (NX, ND, NC)
    rng = np.random.default_rng(1)
    X = rng.normal(size=(NX, 3))
    OUT = np.zeros((NX, 3))
    _copy_lane(X, OUT, 1)
    assert np.array_equal(OUT[:, 1], X[:, 1]) and not OUT[:, [0, 2]].any()
    d = lane.add_body_wrench(tuple(float(v) for v in range(ND)), 1.0, 2.0, 3.0, 4.0, 5.0, 6.0)
    expected = np.arange(ND, dtype=float)
    expected[layout.D_FORCE_B : layout.D_FORCE_B + 3] += [1.0, 2.0, 3.0]
    expected[layout.D_TORQUE_B : layout.D_TORQUE_B + 3] += [4.0, 5.0, 6.0]
    assert np.array_equal(np.array(d), expected)
    s = tuple(float(v) for v in range(NX))
    assert np.array_equal(np.array(lane.with_rotors(s, -1.0, -2.0, -3.0, -4.0))[S_ROTOR:], [-1, -2, -3, -4])


def _copy_lane(X, OUT, j):
    lane.put_state(OUT, j, lane.state_of(X, j))


def _block(model: str, motor: str, L: int, aero: bool = False, contact: bool = False):
    """A block of L different vehicles of one scenario, in flight (tilted, turning, off hover)."""
    table = {
        "vehicle": "quadsim-plus", "model": model, "dt_s": 1e-3, "duration_s": 0.01,
        "initial": {"z_m": 0.05 if contact else 2.0, "rotor_speed": "hover"},
        "controller": {"type": "none", "actuation": "speed"},
        "commands": {f"omega{i}_rad_s": 400.0 for i in range(1, 5)},
    }
    if aero:  # the Crazyflie's rotor-aerodynamics coefficients, low enough for ground effect
        table["vehicle"] = "crazyflie"
        table["aero"] = {}
        table["ground_effect"] = True
        table["initial"]["z_m"] = 0.05
    if contact:
        table["ground"] = "contact"
    if motor == "thrust-lag":
        table["vehicle"] = "qball-x4"  # the lecture's vehicle: its motor slots hold rotor thrusts
    sc = parse_scenario(table, "plant.toml")
    pr = prepare(sc)
    rng = np.random.default_rng(7)
    X = np.repeat(pr.x0[:, None], L, axis=1)
    X[S_POS : S_POS + 3] += rng.normal(scale=0.01, size=(3, L))
    X[S_ATT : S_ATT + 3] += rng.normal(scale=0.2, size=(3, L))
    if model == "quaternion":
        X[S_ATT : S_ATT + 4] /= np.linalg.norm(X[S_ATT : S_ATT + 4], axis=0)
    X[S_VEL : S_VEL + 3] += rng.normal(scale=0.5, size=(3, L))
    X[S_RATE : S_RATE + 3] += rng.normal(scale=1.0, size=(3, L))
    X[S_ROTOR : S_ROTOR + 4] *= 1.0 + rng.normal(scale=0.05, size=(4, L))
    if contact:
        X[S_POS + 2] -= 0.1  # the feet pressed into the floor
    P = np.ascontiguousarray(np.repeat(pr.params[:, None], L, axis=1))
    U = np.full((4, L), 1.1 * sc.vehicle.hover_speed_rad_s)
    D = np.zeros((ND, L))
    D[layout.D_WIND_W] = 1.5
    D[layout.D_FORCE_B + 1] = 0.3
    D[layout.D_ROTOR_LOSS + 2] = 0.2
    return sc.kernel_shape, np.ascontiguousarray(X), U, P, D


def _rk4_by_hand(derivative, X, U, P, D, h):
    def f(x):
        out = np.empty_like(x)
        derivative(np.ascontiguousarray(x), U, P, D, out)
        return out

    k1 = f(X)
    k2 = f(X + (h * 0.5) * k1)
    k3 = f(X + (h * 0.5) * k2)
    k4 = f(X + h * k3)
    return X + h * (k1 / 6.0 + k2 / 3.0 + k3 / 3.0 + k4 / 6.0)


@pytest.mark.parametrize(
    "model,motor,L,aero,contact",
    [
        ("body", "speed-lag", 16, False, False),
        ("body", "speed-lag", 1, False, False),
        ("body", "speed-lag", 21, False, False),
        ("body", "speed-lag", 32, False, False),
        ("body", "speed-lag", 37, False, False),
        ("hybrid", "speed-lag", 16, False, False),
        ("simplified", "speed-lag", 5, False, False),
        ("hover-linear", "speed-lag", 16, False, False),
        ("quaternion", "speed-lag", 16, False, False),
        ("body", "thrust-lag", 16, False, False),
        ("body", "speed-lag", 16, True, False),
        ("body", "speed-lag", 16, False, True),
    ],
)  # fmt: skip
def test_plant_step_is_the_textbook_rk4_of_the_shape_derivative(model, motor, L, aero, contact):
    shape, X, U, P, D = _block(model, motor, L, aero, contact)
    k = kernel_module(*shape)
    h = 2e-3
    XN = np.zeros_like(X)
    k.plant_step(X, XN, U, P, D, h, np.zeros(L, dtype=np.int64))
    expected = _rk4_by_hand(k.derivative, X, U, P, D, h)
    if contact:  # the floor pushes: the contact wrench is in the step
        free = kernel_module(*_block(model, motor, L)[0])  # the same shape without the floor
        F_floor, F_free = np.empty_like(X), np.empty_like(X)
        k.derivative(X, U, P, D, F_floor)
        free.derivative(X, U, P, D, F_free)
        assert np.abs(F_floor[S_VEL + 2] - F_free[S_VEL + 2]).max() > 1.0
    assert np.all(np.isfinite(XN))
    # the same sums in the same order, the fused one contracted into FMAs: rounding apart
    np.testing.assert_allclose(XN, expected, rtol=1e-13, atol=1e-13 * np.abs(X).max())
    assert np.abs(XN - X).max() > 1e-4  # it moved


@pytest.mark.parametrize("model", ["body", "hybrid", "simplified"])
def test_a_lane_with_a_stage_past_the_small_angle_limit_is_stepped_directly(model):
    """The fused step takes its stages' trigonometry by angle addition, which holds for
    increments up to SMALL_ANGLE_RAD; a lane turning faster (500 rad/s for 4 ms: 2 rad at
    the last stage) is stepped again with sincos at every stage and is the textbook RK4 all
    the same, and every other lane is what it is in a block without that lane."""
    shape, X, U, P, D = _block(model, "speed-lag", 16)
    k = kernel_module(*shape)
    h = 4e-3
    calm, wide = np.zeros_like(X), np.zeros_like(X)
    flags = np.zeros(16, dtype=np.int64)
    k.plant_step(X, calm, U, P, D, h, flags)
    assert not flags.any()
    X[S_RATE, 5] = 500.0
    assert h * 500.0 > SMALL_ANGLE_RAD
    k.plant_step(X, wide, U, P, D, h, flags)
    assert np.flatnonzero(flags).tolist() == [5]
    others = np.arange(16) != 5
    assert np.array_equal(wide[:, others], calm[:, others])
    direct = np.zeros_like(X)
    k.plant_step_direct(X, direct, U, P, D, h, np.ones(16, dtype=np.int64))
    assert np.array_equal(wide[:, 5], direct[:, 5])
    expected = _rk4_by_hand(k.derivative, X, U, P, D, h)
    np.testing.assert_allclose(wide, expected, rtol=1e-13, atol=1e-13 * np.abs(X).max())


def test_plant_step_euler_is_x_plus_h_f():
    shape, X, U, P, D = _block("body", "speed-lag", 16)
    k = kernel_module(shape[0], shape[1], shape[2], "euler", *shape[4:])
    XN = np.zeros_like(X)
    k.plant_step(X, XN, U, P, D, 1e-3, np.zeros(16, dtype=np.int64))
    F = np.empty_like(X)
    k.derivative(X, U, P, D, F)
    np.testing.assert_allclose(XN, X + 1e-3 * F, rtol=1e-15, atol=1e-15 * np.abs(X).max())


def test_rows_a_stopped_vehicle_did_not_write_are_blank():
    base = {
        "vehicle": "quadsim-plus", "model": "body", "dt_s": 2e-3, "duration_s": 1.0,
        "initial": {"rotor_speed": "hover"}, "controller": {"type": "quadsim-pid"},
        "commands": {"z_m": 0.0}, "output": {"every": 5},
    }  # fmt: skip
    ok = parse_scenario(base, "a.toml")
    tumbling = parse_scenario({**base, "initial": {"rotor_speed": "hover", "q_rad_s": 10.0}}, "b.toml")
    out = run_prepared(ok, [prepare(ok), prepare(tumbling)])
    n_rows = out.state.shape[1]
    assert out.n_rec[0] == n_rows and 0 < out.n_rec[1] < n_rows
    for name in ("state", "rotor", "rotor_cmd", "throttle", "request", "att_ref", "wrench"):
        a = getattr(out, name)
        assert np.all(np.isnan(a[1, out.n_rec[1] :])), name
        assert np.all(np.isfinite(a[1, : out.n_rec[1]])) or name in ("throttle", "att_ref"), name
        assert np.all(np.isfinite(a[0])) or name in ("throttle", "att_ref"), name
    assert not out.saturated[1, out.n_rec[1] :].any()
