"""PNG plots of a Result: files written, valid, of sensible size and not blank."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
from matplotlib import image as mpimg

from rotorlab.output.plots import plot_comparison, plot_result
from rotorlab.scenario.build import parse_scenario
from rotorlab.sim.simulate import simulate

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
HOVER_SPEEDS = {f"omega{i}_rad_s": "hover" for i in range(1, 5)}


def _check_png(path: Path, min_px: int = 300) -> None:
    assert path.is_file(), path
    assert path.suffix == ".png"
    assert path.read_bytes()[:8] == PNG_SIGNATURE, path
    assert path.stat().st_size > 10_000, path
    img = mpimg.imread(path)
    assert img.ndim == 3 and img.shape[0] >= min_px and img.shape[1] >= min_px, img.shape
    assert img.shape[0] <= 3000 and img.shape[1] <= 3000, img.shape
    rgb = img[..., :3]
    assert float(rgb.var()) > 1e-3, f"{path} looks blank"
    # more than a handful of distinct colours: lines, text and axes were drawn
    q = np.rint(rgb * 255).astype(np.uint32)
    assert len(np.unique((q[..., 0] << 16) | (q[..., 1] << 8) | q[..., 2])) > 8, path


def _names(paths: list[Path]) -> list[str]:
    return [p.name for p in paths]


@pytest.fixture(scope="module")
def attitude_result():
    return simulate(
        parse_scenario(
            {
                "vehicle": "quadsim-plus",
                "dt_s": 0.001,
                "duration_s": 10.0,
                "controller": {"type": "quadsim-pid"},
                "commands": {
                    "phi_deg": {"kind": "step", "time_s": 1, "final": 10},
                    "theta_deg": {"kind": "step", "time_s": 3, "final": -10},
                    "psi_deg": {"kind": "step", "time_s": 7, "final": 45},
                    "z_m": 3.048,
                },
            },
            "demo.toml",
        )
    )


def _open_loop(initial: dict, model: str = "body", duration_s: float = 2.0):
    return simulate(
        parse_scenario(
            {
                "vehicle": "quadsim-plus",
                "model": model,
                "dt_s": 0.001,
                "duration_s": duration_s,
                "controller": {"type": "none", "actuation": "speed"},
                "initial": {"rotor_speed": "hover", **initial},
                "commands": HOVER_SPEEDS,
            },
            "open_loop.toml",
        )
    )


def test_plot_result_attitude(attitude_result, tmp_path):
    r = attitude_result
    assert r.ok and r.throttle is not None
    paths = plot_result(r, tmp_path / "out")
    assert _names(paths) == ["attitude.png", "altitude.png", "motors.png", "path3d.png"]
    for p in paths:
        assert p.parent == tmp_path / "out"
        _check_png(p)
    # plain Figure objects: nothing is left registered with pyplot
    plt = sys.modules.get("matplotlib.pyplot")
    if plt is not None:
        assert plt.get_fignums() == []


def test_plot_result_open_loop_without_throttle(tmp_path):
    r = _open_loop({})
    assert r.ok and r.throttle is None
    assert np.isnan(r.inner_ref).all()
    paths = plot_result(r, tmp_path)
    assert _names(paths) == ["attitude.png", "altitude.png", "motors.png", "path3d.png"]
    for p in paths:
        _check_png(p)


def test_plot_result_stopped_early(tmp_path):
    r = _open_loop({"theta_deg": 80, "q_rad_s": 5})
    assert r.status == "euler-singularity"
    assert r.t[-1] < 1.0
    paths = plot_result(r, tmp_path)
    assert len(paths) == 4
    for p in paths:
        _check_png(p)


def test_plot_result_position_set_adds_position_png(tmp_path):
    r = simulate(
        parse_scenario(
            {
                "vehicle": "quadsim-plus",
                "dt_s": 0.001,
                "duration_s": 3.0,
                "controller": {"type": "quadsim-position"},
                "commands": {"x_m": {"kind": "step", "time_s": 0.5, "final": 1.0}, "z_m": 2.0},
            },
            "position.toml",
        )
    )
    assert r.scenario.command_set == "position"
    paths = plot_result(r, tmp_path)
    assert "position.png" in _names(paths)
    for p in paths:
        _check_png(p)


def test_plot_result_with_saturation(tmp_path):
    r = simulate(
        parse_scenario(
            {
                "vehicle": "quadsim-plus",
                "dt_s": 0.001,
                "duration_s": 2.0,
                "controller": {"type": "quadsim-pid"},
                "commands": {"z_m": {"kind": "step", "time_s": 0.5, "final": 40.0}},
            },
            "climb.toml",
        )
    )
    assert r.saturated.any()
    for p in plot_result(r, tmp_path):
        _check_png(p)


def test_plot_comparison_two_models(attitude_result, tmp_path):
    other = simulate(attitude_result.scenario.replace(model="hybrid"))
    out = plot_comparison({"body": attitude_result, "hybrid": other}, tmp_path / "sub" / "compare.png")
    assert out == tmp_path / "sub" / "compare.png"
    _check_png(out)


def test_plot_comparison_with_a_stopped_flight(attitude_result, tmp_path):
    stopped = _open_loop({"theta_deg": 80, "q_rad_s": 5})
    out = plot_comparison({"body": attitude_result, "stopped": stopped}, tmp_path / "compare.png")
    _check_png(out)


def test_plot_comparison_needs_a_result(tmp_path):
    with pytest.raises(ValueError):
        plot_comparison({}, tmp_path / "none.png")
