"""A batch of prepared rows flies exactly like the same scenarios flown one by one."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rotorlab.scenario.build import parse_scenario
from rotorlab.sim.pack import prepare, result_from_outputs
from rotorlab.sim.simulate import run_prepared, simulate

FIELDS = ("t", "state", "rotor_speed", "rotor_cmd", "request", "inner_ref", "wrench", "saturated")


def _pid(vehicle="quadsim-plus", commands=None, initial=None, controller=None, **extra):
    data = {
        "vehicle": vehicle, "model": "body", "dt_s": 2e-3, "duration_s": 2.0,
        "initial": initial if initial and "rotor_speed_rpm" in initial
        else {"rotor_speed": "hover", **(initial or {})},
        "controller": {"type": "quadsim-pid", **(controller or {})},
        "commands": commands or {"phi_deg": {"kind": "step", "time_s": 0.2, "final": 5.0}},
        **extra,
    }
    return parse_scenario(data, "batch.toml")


def _assert_same(a, b):
    assert a.status == b.status and a.message == b.message
    for name in FIELDS:
        x, y = getattr(a, name), getattr(b, name)
        assert x.shape == y.shape, name
        assert np.array_equal(x, y, equal_nan=True), name
    if a.throttle is None:
        assert b.throttle is None
    else:
        assert np.array_equal(a.throttle, b.throttle, equal_nan=True)
    for key in a.commands:
        assert np.array_equal(a.commands[key], b.commands[key])


def _fly_batch(scenarios):
    out = run_prepared(scenarios[0], [prepare(s) for s in scenarios])
    return [result_from_outputs(s, out, i) for i, s in enumerate(scenarios)]


def test_batch_equals_single_runs_including_an_early_stop():
    scenarios = [
        _pid(),
        _pid(commands={"theta_deg": {"kind": "step", "time_s": 0.5, "final": -8.0}, "z_m": 1.0},
             initial={"z_m": 0.5, "psi_deg": 20.0}),
        _pid(controller={"roll": {"kp": 4.0, "ki": 0.5, "kd": 2.0}}),  # other gains
        _pid(vehicle="quadsim-x", commands={"psi_deg": {"kind": "step", "time_s": 0.1, "final": 30.0}}),
        _pid(initial={"q_rad_s": 10.0}),  # pitches through 90 deg: stops early
        _pid(initial={"u_m_s": 1.0, "p_deg_s": 30.0, "rotor_speed_rpm": [4000, 4200, 4100, 3900]}),
    ]
    batch = _fly_batch(scenarios)
    singles = [simulate(s) for s in scenarios]
    statuses = [r.status for r in singles]
    assert statuses == ["ok", "ok", "ok", "ok", "euler-singularity", "ok"]
    assert len(singles[4].t) < len(singles[0].t)  # really stopped early
    for b, s in zip(batch, singles, strict=True):
        _assert_same(b, s)
    # and the rows really are different flights
    finals = np.array([r.state[-1] for r in singles if r.ok])
    assert np.min(np.abs(finals[:, None, :] - finals[None, :, :]).sum(axis=2) + np.eye(len(finals))) > 1e-6


def test_batch_open_loop_quaternion_with_decimated_output():
    def sc(cmds, initial):
        return parse_scenario(
            {"vehicle": "crazyflie", "model": "quaternion", "integrator": "euler", "dt_s": 1e-3,
             "duration_s": 0.5, "output": {"every": 7},
             "controller": {"type": "none", "actuation": "speed"},
             "commands": cmds, "initial": initial}, "batch.toml")

    h = 1788.55
    scenarios = [
        sc({f"omega{i}_rad_s": "hover" for i in range(1, 5)}, {"rotor_speed": "hover"}),
        sc({"omega1_rad_s": h * 1.1, "omega2_rad_s": h, "omega3_rad_s": h * 0.9, "omega4_rad_s": h},
           {"rotor_speed": "hover", "theta_deg": 80.0}),
        sc({"omega1_rad_s": {"kind": "sine", "amplitude": 100.0, "frequency_hz": 3.0}},
           {"rotor_speed": "off", "r_rad_s": 2.0}),
    ]
    batch = _fly_batch(scenarios)
    for b, s in zip(batch, [simulate(s) for s in scenarios], strict=True):
        assert b.ok
        _assert_same(b, s)
    assert len(batch[0].t) == 500 // 7 + 1


def test_batch_rows_with_and_without_a_disturbance():
    """Rows may differ in whether they carry a disturbance signal (different dist lengths)."""
    plain = _pid()
    pushed = _pid(disturbance={"fx_N": {"kind": "step", "time_s": 0.5, "final": 1.0}})
    try:
        batch = _fly_batch([plain, pushed])
    except ValueError as exc:  # simulate._stack_shared stacks (1, ND) with (T, ND)
        pytest.fail(f"run_prepared cannot batch rows with and without a disturbance: {exc}")
    for b, s in zip(batch, [simulate(plain), simulate(pushed)], strict=True):
        _assert_same(b, s)
    assert not np.array_equal(batch[0].state, batch[1].state)


def test_an_adaptive_run_in_a_batch_is_flown_by_the_adaptive_integrator() -> None:
    """Adaptive runs cannot share a kernel call: fly_groups flies them one by one, so element
    i of a mixed batch equals its own simulate()."""
    from rotorlab.sim.batch import fly_groups

    fixed = _pid()
    adaptive = _pid(integrator="adaptive", controller={"rate_hz": 100.0})
    got = {tuple(idx): out for idx, out in fly_groups([fixed, adaptive, fixed])}
    assert set(got) == {(0, 2), (1,)}
    (flown,) = got[(1,)]
    _assert_same(flown, simulate(adaptive))
    _assert_same(result_from_outputs(fixed, got[(0, 2)], 1), simulate(fixed))


@settings(max_examples=200, deadline=None)
@given(n=st.integers(0, 5000), lanes=st.sampled_from([1, 4, 16, 32, 64]), k=st.integers(1, 64))
def test_slices_cover_the_batch_in_order_each_a_fair_share(n, lanes, k):
    """One slice a thread (at most one per block), contiguous and in order; every slice but the
    last a whole number of SLICE_LANES groups, none more than its share and one group."""
    from rotorlab.sim.threads import SLICE_LANES, slices

    bounds = slices(n, lanes, k)
    assert bounds[0][0] == 0 and bounds[-1][1] == n
    assert all(a[1] == b[0] for a, b in zip(bounds, bounds[1:], strict=False))
    assert 1 <= len(bounds) <= max(1, min(k, -(-n // lanes)))
    sizes = [hi - lo for lo, hi in bounds]
    assert all(s % SLICE_LANES == 0 for s in sizes[:-1]) and all(s > 0 for s in sizes[:-1])
    share = -(-n // len(bounds)) if n else 0
    assert max(sizes) <= share + SLICE_LANES - 1 or max(sizes) == SLICE_LANES


@pytest.mark.parametrize("n, workers", [(40, 2), (70, 3)])
def test_a_batch_split_inside_a_block_flies_as_its_runs_one_by_one(n, workers):
    """Slices that end inside a block of lanes (24 + 16 of 40 vehicles on two threads, 24 + 24 + 22
    of 70 on three): every run as flown alone."""
    from unittest import mock

    from rotorlab.sim import threads

    scenarios = [_pid(commands={"phi_deg": {"kind": "step", "time_s": 0.1, "final": -10.0 + 0.5 * i}},
                      initial={"z_m": 0.01 * i}, duration_s=0.5) for i in range(n)]  # fmt: skip
    with mock.patch.object(threads, "worker_count", lambda: workers):
        assert [hi - lo for lo, hi in threads.slices(n, 32)] == ([24, 16] if n == 40 else [24, 24, 22])
        batch = _fly_batch(scenarios)
    for i in (0, 23, 24, n - 1):
        _assert_same(batch[i], simulate(scenarios[i]))
    assert not np.array_equal(batch[23].state, batch[24].state)
