"""rotorlab.analysis.tune: ITAE, step_info metrics, the gain search, the tuned file and ``rotorlab tune``.

The search runs on a shortened copy of the Quad-Sim demo (4.5 s at dt = 2 ms, every 5th
row kept, the yaw step moved to 3.5 s so that every channel steps), with small
populations: each tune flies about 50 runs.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import shutil
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from rotorlab.analysis.itae import itae, itae_channels
from rotorlab.analysis.metrics import max_tilt_rad
from rotorlab.analysis.step_info import step_info_arrays, step_info_metrics
from rotorlab.analysis.tune import evaluate, tune, tuned_path, write_tuned
from rotorlab.analysis.tune_parameters import default_parameters, overrides_for
from rotorlab.scenario.build import load_scenario, parse_scenario
from rotorlab.scenario.variants import variant
from rotorlab.sim.simulate import simulate
from rotorlab.vehicle.build import preset_path

ROOT = Path(__file__).resolve().parents[1]
DEMO = ROOT / "examples" / "quadsim_demo.toml"
SEARCH = {"iterations": 6, "population": 8, "seed": 1}


def short_demo_data() -> dict:
    data = copy.deepcopy(load_scenario(DEMO).raw)
    data.update(duration_s=4.5, dt_s=0.002, output={"every": 5})
    data["commands"]["psi_deg"] = {"kind": "step", "time_s": 3.5, "final": 45.0}
    return data


@pytest.fixture(scope="module")
def short():
    return parse_scenario(short_demo_data(), str(DEMO.parent / "quadsim_demo_short.toml"), DEMO.parent)


@pytest.fixture(scope="module")
def tuned(short):
    return tune(short, **SEARCH)


# ----------------------------------------------------------------- the search


def test_tuning_improves_itae(short, tuned):
    assert tuned.parameters == tuple(
        f"controller.{loop}.{g}" for loop in ("roll", "pitch", "yaw", "altitude") for g in ("kp", "ki", "kd")
    )
    assert tuned.before.feasible and tuned.after.feasible
    assert tuned.itae_before == pytest.approx(itae(simulate(short)), rel=1e-12)
    assert tuned.itae_after < 0.8 * tuned.itae_before
    assert tuned.improved
    assert len(tuned.history) == SEARCH["iterations"]
    # one batch per generation, the first also flies the base
    assert tuned.evaluations == SEARCH["iterations"] * SEARCH["population"] + 1
    best = [g.best_so_far for g in tuned.history]
    assert best == sorted(best, reverse=True) and best[-1] == tuned.itae_after
    for k, (lo, hi) in tuned.bounds.items():
        assert lo <= tuned.values[k] <= hi
    # step_info of every commanded channel, before and after
    assert set(tuned.after.step_info) == {"phi", "theta", "psi", "z"}
    assert all(v is not None for v in tuned.after.step_info.values())


def test_tuned_file_reproduces_the_tuned_itae(short, tuned, tmp_path):
    path = write_tuned(short, tuned.best, tmp_path / "demo_tuned.toml", header="tuned\nby a test")
    text = path.read_text()
    assert text.startswith("# tuned\n# by a test\n")
    sc = load_scenario(path)
    assert np.array_equal(sc.gains, variant(short, tuned.best).gains)
    result = simulate(sc)
    assert itae(result) == tuned.itae_after
    assert itae_channels(result) == tuned.after.itae_channels


def test_tuned_file_keeps_vehicle_paths_resolving(tmp_path):
    src_dir = tmp_path / "project"
    (src_dir / "vehicles").mkdir(parents=True)
    shutil.copy(preset_path("quadsim-plus"), src_dir / "vehicles" / "mine.toml")
    data = short_demo_data()
    data["vehicle"] = "vehicles/mine.toml"
    data["duration_s"] = 1.0
    scenario_file = src_dir / "demo.toml"
    import tomli_w

    scenario_file.write_text(tomli_w.dumps(data))
    base = load_scenario(scenario_file)
    overrides = {"controller.roll.kp": 3.0}
    for target in (tuned_path(scenario_file), tmp_path / "elsewhere" / "deep" / "t.toml"):
        out = write_tuned(base, overrides, target)
        sc = load_scenario(out)
        assert sc.vehicle.name == base.vehicle.name
        assert np.array_equal(sc.gains, variant(base, overrides).gains)
        assert itae(simulate(sc)) == itae(simulate(variant(base, overrides)))
    assert tuned_path(scenario_file) == src_dir / "demo_tuned.toml"


def test_tilt_limit_is_respected(short, tuned):
    # the unconstrained answer tilts further than the base: a limit between them binds
    assert tuned.after.max_tilt_deg > tuned.before.max_tilt_deg + 0.5
    limit = 0.5 * (tuned.before.max_tilt_deg + tuned.after.max_tilt_deg)
    limited = tune(short, max_tilt_deg=limit, **SEARCH)
    assert sum(g.feasible for g in limited.history) < limited.evaluations - 1  # some runs were over
    assert limited.after.feasible
    assert limited.after.max_tilt_deg <= limit
    assert np.degrees(max_tilt_rad(simulate(variant(short, limited.best)))) <= limit
    assert limited.itae_after < limited.itae_before


def test_base_over_the_limit_and_no_feasible_run(short):
    res = tune(short, max_tilt_deg=1.0, iterations=1, population=2, seed=0)
    assert not res.before.feasible and not res.after.feasible
    assert res.before.violation > 0
    assert res.values == res.start  # nothing met the limit: the base stays


def test_diverged_run_is_infeasible(short):
    result = simulate(variant(short, {"initial.p_rad_s": 1.0e6}))
    assert not result.ok
    ev = evaluate(result)
    assert ev.itae == math.inf and ev.violation == math.inf and not ev.feasible


def test_seed_makes_the_search_reproducible(short, tuned):
    again = tune(short, **SEARCH)
    assert again.values == tuned.values
    assert again.history == tuned.history
    other = tune(short, **{**SEARCH, "seed": 2})
    assert other.values != tuned.values


def test_lqr_weights_are_tuned_as_whole_lists(tmp_path):
    data = {
        "name": "lqr-step", "vehicle": "quadsim-plus", "dt_s": 0.002, "duration_s": 2.0,
        "output": {"every": 5}, "initial": {"z_m": 1.0, "rotor_speed": "hover"},
        "controller": {"type": "lqr"},
        "commands": {"x_m": {"kind": "step", "time_s": 0.5, "final": 1.0}, "z_m": 1.0},
    }  # fmt: skip
    base = parse_scenario(data, str(tmp_path / "lqr.toml"))
    keys = default_parameters(base)
    weights = [f"controller.lqr.q[{i}]" for i in range(12)] + [f"controller.lqr.r[{j}]" for j in range(4)]
    assert keys == weights
    o = overrides_for(base, {"controller.lqr.q[3]": 7.0})
    assert set(o) == {"controller.lqr.q"} and len(o["controller.lqr.q"]) == 12
    assert o["controller.lqr.q"][3] == 7.0
    res = tune(base, iterations=2, population=4, seed=0)
    assert res.after.feasible and res.itae_after <= res.itae_before
    assert len(res.best["controller.lqr.q"]) == 12 and len(res.best["controller.lqr.r"]) == 4
    sc = load_scenario(write_tuned(base, res.best, tmp_path / "lqr_tuned.toml"))
    assert itae(simulate(sc)) == res.itae_after


# ----------------------------------------------------------------- ITAE and step_info by hand


def _fake(short, t: np.ndarray, phi: np.ndarray, phi_cmd: np.ndarray):
    """A Result of the short demo whose phi follows ``phi`` and whose other channels track
    their commands exactly."""
    res = simulate(dataclasses.replace(short, duration_s=0.1))
    state = np.zeros((len(t), 12))
    state[:, 3] = phi
    cmds = {"phi": phi_cmd, "theta": np.zeros_like(t), "psi": np.zeros_like(t), "z": np.full_like(t, 3.0)}
    state[:, 2] = 3.0
    return dataclasses.replace(res, t=t, state=state, commands=cmds, saturated=np.zeros((len(t), 4), bool))


def first_order(t, t0, tau, before, after):
    return np.where(t < t0, before, after + (before - after) * np.exp(-(t - t0) / tau))


def test_itae_of_a_first_order_lag_is_tau_squared(short):
    tau, t0, amp = 0.2, 1.0, np.radians(10.0)
    t = np.arange(0, 6.0 + 1e-9, 1e-4)
    cmd = np.where(t >= t0, amp, 0.0)
    res = _fake(short, t, first_order(t, t0, tau, 0.0, amp), cmd)
    per = itae_channels(res)
    # integral of (t - t0) e^{-(t - t0)/tau} dt = tau^2; the scale S is the step
    assert per["phi"] == pytest.approx(tau**2, rel=1e-3)
    assert per["theta"] == per["psi"] == per["z"] == 0.0
    assert itae(res) == pytest.approx(tau**2, rel=1e-3)


def test_step_info_first_order(short):
    tau, t0 = 0.3, 0.5
    t = np.arange(0, 5.0 + 1e-9, 1e-4)
    for before, after in ((0.0, np.radians(10.0)), (np.radians(5.0), np.radians(-5.0))):
        cmd = np.where(t >= t0, after, before)
        y = first_order(t, t0, tau, before, after)
        info = step_info_metrics(_fake(short, t, y, cmd), "phi")
        assert info["t_step_s"] == pytest.approx(t0)
        assert info["initial"] == before and info["final"] == after
        assert info["step"] == pytest.approx(after - before)
        assert info["rise_time_s"] == pytest.approx(tau * math.log(9.0), abs=2e-4)
        assert info["settling_time_s"] == pytest.approx(tau * math.log(50.0), abs=2e-4)
        assert info["overshoot_pct"] == 0.0 and info["undershoot_pct"] == 0.0
        assert info["peak"] == pytest.approx(after, rel=1e-6)


def test_step_info_second_order(short):
    zeta, wn, t0 = 0.5, 4.0, 0.2
    wd = wn * math.sqrt(1 - zeta**2)

    def y_of(s):  # unit step response, s from the step
        s = np.asarray(s, dtype=float)
        return 1 - np.exp(-zeta * wn * s) * (np.cos(wd * s) + zeta / math.sqrt(1 - zeta**2) * np.sin(wd * s))

    dt = 1e-4
    t = np.arange(0, 6.0 + 1e-9, dt)
    s = np.clip(t - t0, 0.0, None)
    y = np.where(t >= t0, y_of(s), 0.0)
    cmd = np.where(t >= t0, 1.0, 0.0)
    info = step_info_arrays(t, y, cmd)
    t10 = brentq(lambda x: y_of(x) - 0.1, 0.0, math.pi / wd)
    t90 = brentq(lambda x: y_of(x) - 0.9, 0.0, math.pi / wd)
    assert info["rise_time_s"] == pytest.approx(t90 - t10, abs=2 * dt)
    os_pct = 100 * math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2))
    assert info["overshoot_pct"] == pytest.approx(os_pct, rel=1e-4)
    assert info["peak_time_s"] == pytest.approx(math.pi / wd, abs=dt)
    assert info["peak"] == pytest.approx(1 + os_pct / 100, rel=1e-6)
    # settling: the last time |y - 1| >= 2 %, found on the analytic response
    grid = np.arange(0, 6.0, 1e-5)
    last_out = grid[np.nonzero(np.abs(y_of(grid) - 1) >= 0.02)[0][-1]]
    assert info["settling_time_s"] == pytest.approx(last_out, abs=2 * dt)
    assert info["settling_max"] == pytest.approx(1 + os_pct / 100, rel=1e-6)


def test_step_info_of_a_response_that_never_rises():
    t = np.linspace(0, 2, 201)
    cmd = np.where(t >= 0.5, 1.0, 0.0)
    y = np.where(t >= 0.5, 0.5 * (1 - np.exp(-(t - 0.5))), 0.0)
    info = step_info_arrays(t, y, cmd)
    assert math.isnan(info["rise_time_s"]) and math.isnan(info["settling_time_s"])
    assert info["overshoot_pct"] == 0.0
    assert step_info_arrays(t, y, np.zeros_like(t)) is None  # flat command at y(0): no step


def test_step_info_on_a_simulated_flight(short):
    res = simulate(short)
    info = step_info_metrics(res, "phi")
    assert info["t_step_s"] == pytest.approx(3.0)
    assert info["step"] == pytest.approx(np.radians(-20.0))
    assert 0 < info["rise_time_s"] < 1.5
    with pytest.raises(KeyError):
        step_info_metrics(res, "x")


# ----------------------------------------------------------------- the command line


def test_cli_tune_end_to_end(tmp_path):
    import tomli_w
    from typer.testing import CliRunner

    from rotorlab.cli import app

    data = short_demo_data()
    src = tmp_path / "demo_short.toml"
    src.write_text(tomli_w.dumps(data))
    args = ["--iterations", "3", "--population", "6", "--seed", "1", "--max-tilt-deg", "30"]
    result = CliRunner().invoke(app, ["tune", str(src), *args])
    assert result.exit_code == 0, result.output
    out = tmp_path / "demo_short_tuned.toml"
    assert out.is_file()
    text = result.output
    for word in ("ITAE", "rise time", "settling time", "overshoot", "phi", "theta", "psi", "z", "wrote"):
        assert word in text
    sc = load_scenario(out)
    assert itae(simulate(sc)) <= itae(simulate(load_scenario(src)))

    custom = tmp_path / "custom.toml"
    result = CliRunner().invoke(
        app, ["tune", str(src), "--out", str(custom), "--iterations", "1", "--population", "2",
              "--param", "controller.roll.kp", "--max-saturation-s", "0.1"],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    assert custom.is_file() and "controller.roll.kp" in result.output
