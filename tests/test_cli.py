"""The ``rotorlab`` command line end to end on every shipped example.

Each test runs the commands it checks itself, in-process through typer's CliRunner
(:func:`subprocess_env.invoke`: the real exit code, stdout and stderr apart). Two smoke
tests run the installed command in a real subprocess, each under its own timeout. The
Python API round trip (load_scenario, simulate, output.io.write_result_csv and read_result_csv) runs
in-process too.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

import rotorlab
from rotorlab.layout import SENSORS
from rotorlab.output.io import read_result_csv, write_canal16, write_result_csv
from rotorlab.scenario.estimator import estimate_columns
from rotorlab.scenario.sensors import SENSOR_COLUMNS
from rotorlab.units import rad_s_to_rpm
from rotorlab.vehicle.build import PRESETS, load_vehicle, parse_vehicle, preset_path
from subprocess_env import invoke, run_rotorlab

ROOT = Path(__file__).resolve().parents[1]


def _is_scenario(path: Path) -> bool:
    """A scenario file (sweep files name a scenario and a mode instead)."""
    data = tomllib.loads(path.read_text())
    return "dt_s" in data and "scenario" not in data and "mode" not in data


EXAMPLES = sorted(p for p in (ROOT / "examples").glob("*.toml") if _is_scenario(p))
EXAMPLE_NAMES = [p.stem for p in EXAMPLES]
MODELS = ("body", "hybrid", "simplified", "hover-linear", "quaternion")
#: controllers that track x, y, psi, z (the position command set)
POSITION_LOOPS = ("quadsim-position", "lqr", "se3", "cascade")

STATE = ("x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r")
CANAL16 = (
    "x", "y", "z", "yaw", "pitch", "roll", "dx", "dy", "dz",
    "dyaw", "dpitch", "droll", "w1", "w2", "w3", "w4",
)  # fmt: skip
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"

#: open loop on rotor speeds at hover, pitched 80 deg and pitching up at 5 rad/s: the
#: body-frame (Euler) model reaches theta = 90 deg within a few hundredths of a second
DIVERGING = """\
name = "diverging"
vehicle = "quadsim-plus"
model = "body"
dt_s = 0.001
duration_s = 2.0

[initial]
theta_deg = 80.0
q_rad_s = 5.0
rotor_speed = "hover"

[controller]
type = "none"
actuation = "speed"

[commands]
omega1_rad_s = "hover"
omega2_rad_s = "hover"
omega3_rad_s = "hover"
omega4_rad_s = "hover"
"""

SHORT = """\
name = "short"
vehicle = "quadsim-plus"
dt_s = 0.001
duration_s = 0.5

[initial]
phi_deg = 5.0
theta_deg = -3.0
rotor_speed = "hover"

[controller]
type = "quadsim-pid"

[commands]
psi_deg = { kind = "step", time_s = 0.1, final = 10.0 }
z_m = 0.5
"""


#: generous: the first run of a session may compile the kernel (numba) on a loaded machine
SMOKE_TIMEOUT_S = 600


def _write(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.write_text(text)
    return path


def _read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    with path.open() as fh:
        header = fh.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return header, data


def _example(name: str) -> dict:
    return tomllib.loads((ROOT / "examples" / f"{name}.toml").read_text())


def _expected_header(ex: dict) -> list[str]:
    ctrl = ex.get("controller", {})
    ctype = ctrl.get("type", "none")
    actuation = ctrl.get("actuation", "throttle") if ctype == "none" else None
    if ctype in POSITION_LOOPS:
        cmds = ["x", "y", "psi", "z"]
    elif ctype != "none":
        cmds = ["phi", "theta", "psi", "z"]
    else:
        cmds = {
            "throttle": [f"throttle{i}" for i in range(1, 5)],
            "speed": [f"omega{i}" for i in range(1, 5)],
            "wrench": ["U1", "U2", "U3", "U4"],
        }[actuation]
    throttle_chain = ctype in ("quadsim-pid", "quadsim-position") or actuation == "throttle"
    header = ["t", *STATE, *(f"omega{i}" for i in range(1, 5)), *(f"rpm{i}" for i in range(1, 5))]
    if throttle_chain:
        header += [f"throttle{i}" for i in range(1, 5)]
    header += [f"cmd_{c}" for c in cmds]
    sensors = ex.get("sensors", {})  # then the readings of the sensors flown, and the estimate
    header += [name for s in SENSORS if s in sensors for name, _ in SENSOR_COLUMNS[s]]
    if "estimator" in ex:
        header += [name for name, _ in estimate_columns(ex["estimator"]["type"])]
    if ex.get("battery", False):  # then the battery's (docs/model.md section 12)
        header += ["soc", "battery_v", "battery_a", "battery_w", "battery_j", "battery_ocv_v", "battery_rc_v"]
    return header


def _core_columns(ex: dict) -> int:
    """How many of the leading result.csv columns are always finite (not sensor readings,
    NaN before a sensor's first sample, nor estimates)."""
    return len(_expected_header({k: v for k, v in ex.items() if k not in ("sensors", "estimator")}))


def _row_every(ex: dict) -> int:
    return int(ex.get("output", {}).get("every", 1))


def _expected_rows(ex: dict) -> int:
    return int(round(ex["duration_s"] / ex["dt_s"])) // _row_every(ex) + 1


# ------------------------------------------------------------------ rotorlab run, examples


def test_examples_are_shipped() -> None:
    assert len(EXAMPLES) >= 9
    assert {"free_fall", "quadsim_demo", "tumble", "diamond_path", "canal_pd"} <= set(EXAMPLE_NAMES)


def _run_ok(*args: object):
    """``rotorlab ARGS`` in-process; it must succeed with nothing on stderr."""
    res = invoke(*args)
    assert res.exit_code == 0, (res.exit_code, res.stdout, res.stderr)
    assert res.stderr == "", res.stderr
    return res


def _run_example(name: str, out: Path, *options: str):
    return _run_ok("run", ROOT / "examples" / f"{name}.toml", "--out", out, *options)


def _check_summary(name: str, ex: dict, stdout: str, out: Path) -> None:
    assert f"{ex.get('name', name)}: ok" in stdout  # the summary table's title
    for row in ("final z", "final psi", "max tilt", "motor saturation time"):
        assert row in stdout, row
    assert "".join(f"to {out}".split()) in "".join(stdout.split())  # long paths wrap anywhere
    assert "wrote " in stdout


def _check_result_csv(ex: dict, out: Path) -> None:
    header, data = _read_csv(out / "result.csv")
    assert header == _expected_header(ex)
    assert data.shape == (_expected_rows(ex), len(header))
    assert np.all(np.isfinite(data[:, : _core_columns(ex)]))
    t = data[:, 0]
    np.testing.assert_allclose(t, np.arange(len(t)) * ex["dt_s"] * _row_every(ex), rtol=0, atol=1e-9)
    cols = dict(zip(header, data.T, strict=True))
    for i in range(1, 5):
        np.testing.assert_allclose(
            cols[f"rpm{i}"], cols[f"omega{i}"] * 60 / (2 * math.pi), rtol=1e-8, atol=1e-6
        )
    # the first row is the initial condition the file asks for
    row = dict(zip(header, data[0], strict=True))
    state, rotors = _expected_initial(ex)
    assert row["t"] == 0.0
    for n, v in state.items():
        assert row[n] == pytest.approx(v, abs=1e-8), n
    for i in range(4):
        assert row[f"omega{i + 1}"] == pytest.approx(rotors[i], rel=1e-8, abs=1e-8)


def _check_result16_csv(ex: dict, out: Path) -> None:
    header, data = _read_csv(out / "result16.csv")
    assert tuple(header) == CANAL16
    assert data.shape == (_expected_rows(ex), 16)
    assert np.all(np.isfinite(data))
    h, full = _read_csv(out / "result.csv")
    c = dict(zip(h, full.T, strict=True))
    c16 = dict(zip(header, data.T, strict=True))
    for a, b in [("x", "x"), ("y", "y"), ("z", "z"), ("yaw", "psi"), ("pitch", "theta"), ("roll", "phi")]:
        np.testing.assert_allclose(c16[a], c[b], rtol=1e-8, atol=1e-9)
    for i in range(1, 5):
        np.testing.assert_allclose(c16[f"w{i}"], c[f"omega{i}"], rtol=1e-8, atol=1e-9)


def _check_plots(ex: dict, out: Path) -> None:
    expected = {"attitude.png", "altitude.png", "motors.png", "path3d.png"}
    if ex.get("controller", {}).get("type") in POSITION_LOOPS:
        expected.add("position.png")
    if ex.get("battery", False):
        expected.add("battery.png")
    assert expected <= {p.name for p in out.glob("*.png")}
    for png in expected:
        data = (out / png).read_bytes()
        assert data[:8] == PNG_SIGNATURE and len(data) > 5000, png


def _plot_kind(name: str) -> tuple:
    """What decides which figures a flight gets: controller, model, battery, sensors, estimator."""
    ex = _example(name)
    ctype = ex.get("controller", {}).get("type", "none")
    return ctype, ex.get("model", "body"), bool(ex.get("battery", False)), "sensors" in ex, "estimator" in ex


#: the first example of each kind of figures is run with its plots (about 1.3 s of matplotlib
#: each), the others with --no-plots (and must then write no figure)
PLOTTED = {next(n for n in EXAMPLE_NAMES if _plot_kind(n) == kind) for kind in map(_plot_kind, EXAMPLE_NAMES)}


@pytest.mark.parametrize("name", EXAMPLE_NAMES)
def test_example(name: str, tmp_path: Path) -> None:
    """`rotorlab run EXAMPLE`: the summary, both CSV files (first row: the initial
    condition) and, for one example of each kind, the plots, from one run of this test's own."""
    out = tmp_path / name
    plots = name in PLOTTED
    res = _run_example(name, out) if plots else _run_example(name, out, "--no-plots")
    ex = _example(name)
    _check_summary(name, ex, res.stdout, out)
    _check_result_csv(ex, out)
    _check_result16_csv(ex, out)
    if plots:
        _check_plots(ex, out)
    else:
        assert not list(out.glob("*.png"))


def _expected_initial(ex: dict) -> tuple[dict[str, float], np.ndarray]:
    """The t = 0 state and rotor speeds that the file asks for, SI, computed here."""
    ini = ex.get("initial", {})
    state = {}
    for n in ("x", "y", "z"):
        state[n] = float(ini.get(f"{n}_m", 0.0))
    for n in ("phi", "theta", "psi"):
        state[n] = math.radians(ini[f"{n}_deg"]) if f"{n}_deg" in ini else float(ini.get(f"{n}_rad", 0.0))
    for n in ("u", "v", "w"):
        state[n] = float(ini.get(f"{n}_m_s", 0.0))
    for n in ("p", "q", "r"):
        state[n] = (
            math.radians(ini[f"{n}_deg_s"]) if f"{n}_deg_s" in ini else float(ini.get(f"{n}_rad_s", 0.0))
        )
    if "rotor_speed_rpm" in ini:
        rotors = np.array(ini["rotor_speed_rpm"], dtype=float) * 2 * math.pi / 60
    elif "rotor_speed_rad_s" in ini:
        rotors = np.array(ini["rotor_speed_rad_s"], dtype=float)
    elif ini.get("rotor_speed") == "off":
        rotors = np.zeros(4)
    else:
        v = ex["vehicle"]
        if isinstance(v, dict):
            veh = parse_vehicle(v, "inline")
        else:
            veh = load_vehicle(v if v in PRESETS else ROOT / "examples" / v)  # paths: relative to the file
        rotors = np.full(4, veh.hover_speed_rad_s)
    return state, rotors


def test_quadsim_hover_speed_is_4108_rpm() -> None:
    """The hover speed the initial rows use, against the kit's numbers by hand."""
    m, g, ct_rpm = 1.023, 9.81, 1.4865e-7
    hover_rpm = math.sqrt(m * g / (4 * ct_rpm))
    v = load_vehicle("quadsim-plus")
    assert round(rad_s_to_rpm(v.hover_speed_rad_s)) == 4108
    assert v.hover_speed_rad_s == pytest.approx(hover_rpm * 2 * math.pi / 60, rel=1e-9)


def test_free_fall_is_parabolic(tmp_path: Path) -> None:
    out = tmp_path / "free_fall"
    _run_example("free_fall", out, "--no-plots")
    header, data = _read_csv(out / "result.csv")
    c = dict(zip(header, data.T, strict=True))
    ex = _example("free_fall")
    z0, g = ex["initial"]["z_m"], 9.81
    t = c["t"]
    np.testing.assert_allclose(c["z"], z0 - 0.5 * g * t**2, rtol=0, atol=1e-6)
    np.testing.assert_allclose(c["w"], -g * t, rtol=0, atol=1e-6)
    for n in ("x", "y", "phi", "theta", "psi", "u", "v", "p", "q", "r"):
        assert np.all(c[n] == 0.0), n
    assert t[-1] == pytest.approx(4.0)
    assert c["z"][-1] == pytest.approx(100 - 0.5 * 9.81 * 16, abs=1e-6)


def test_quadsim_demo_commands_in_si(tmp_path: Path) -> None:
    """z_ft = 10 is flown as 3.048 m; the 45 deg yaw step arrives at 7 s (radians in the file)."""
    out = tmp_path / "quadsim_demo"
    _run_example("quadsim_demo", out, "--no-plots")
    header, data = _read_csv(out / "result.csv")
    c = dict(zip(header, data.T, strict=True))
    np.testing.assert_allclose(c["cmd_z"], 3.048, rtol=0, atol=1e-12)
    t = c["t"]
    np.testing.assert_allclose(c["cmd_psi"][t < 7.0 - 1e-9], 0.0, atol=1e-12)
    np.testing.assert_allclose(c["cmd_psi"][t >= 7.0 - 1e-9], math.radians(45.0), atol=1e-9)
    np.testing.assert_allclose(
        c["cmd_phi"][(t >= 1.0 - 1e-9) & (t < 3.0 - 1e-9)], math.radians(10.0), atol=1e-9
    )


def test_no_plots_writes_only_the_csv_files(tmp_path: Path) -> None:
    out = tmp_path / "no_plots"
    _run_ok("run", _write(tmp_path, "short.toml", SHORT), "--out", out, "--no-plots")
    names = {p.name for p in out.iterdir()}
    assert {"result.csv", "result16.csv"} <= names
    assert not [n for n in names if n.endswith(".png")]
    header, data = _read_csv(out / "result.csv")
    assert data.shape == (501, len(header))


# ------------------------------------------------------------------ rotorlab vehicle


def test_vehicle_quadsim_plus_facts() -> None:
    text = _run_ok("vehicle", "quadsim-plus").stdout
    assert "4108 RPM" in text  # hover speed
    assert "38.9 %" in text  # hover throttle
    assert "4.84" in text  # thrust to weight
    assert "0.0103491" in text  # inertia, correct rod formula
    assert "0.00949987" in text  # inertia, the kit's formula
    assert "correct" in text and "kit" in text


@pytest.mark.parametrize("name", PRESETS)
def test_vehicle_every_preset(name: str) -> None:
    text = _run_ok("vehicle", name).stdout
    assert name in text
    for fact in ("mass", "hover speed", "thrust/weight", "mixer A", "inverse mixer"):
        assert fact in text, fact
    v = load_vehicle(name)
    assert f"{v.hover_speed_rad_s * 60 / (2 * math.pi):.0f} RPM" in text
    assert f"{v.thrust_to_weight:.2f}" in text


def test_vehicle_by_file() -> None:
    by_file = _run_ok("vehicle", preset_path("qball-x4")).stdout
    assert "qball-x4" in by_file
    assert by_file == _run_ok("vehicle", "qball-x4").stdout


# ------------------------------------------------------------------ a run that stops


def test_diverging_run_stops_and_keeps_what_it_flew(tmp_path: Path) -> None:
    out = tmp_path / "diverging"
    res = invoke("run", _write(tmp_path, "diverging.toml", DIVERGING), "--out", out)
    assert res.exit_code == 1, (res.stdout, res.stderr)
    assert len(res.stderr.strip().splitlines()) == 1, res.stderr  # the reason, on one line
    err = " ".join(res.stderr.split())
    assert "singular" in err and "quaternion" in err, err
    header, data = _read_csv(out / "result.csv")
    assert header[:13] == ["t", *STATE]
    assert 2 < len(data) < 2001  # stopped early, but wrote the rows up to the stop
    assert np.all(np.isfinite(data))
    c = dict(zip(header, data.T, strict=True))
    assert c["theta"][0] == pytest.approx(math.radians(80.0))
    assert abs(c["theta"][-1]) < math.pi / 2  # the last row written is before the singularity
    assert c["theta"][-1] > math.radians(85.0)
    _, data16 = _read_csv(out / "result16.csv")
    assert data16.shape == (len(data), 16)
    assert np.all(np.isfinite(data16))
    assert "euler-singularity" in res.stdout  # the summary's title shows the status


# ------------------------------------------------------------------ compare-models


def test_compare_models(tmp_path: Path) -> None:
    out = tmp_path / "compare"
    res = _run_ok("compare-models", _write(tmp_path, "short.toml", SHORT), "--out", out)
    png = out / "compare.png"
    assert png.read_bytes()[:8] == PNG_SIGNATURE
    rows = int(round(0.5 / 0.001)) + 1
    for model in MODELS:
        assert model in res.stdout, model
        header, data = _read_csv(out / f"result_{model}.csv")
        assert header[:13] == ["t", *STATE]
        assert data.shape[0] == rows, model
        assert np.all(np.isfinite(data))
    # the body-frame model deviates from itself by exactly zero
    table = {}
    for line in res.stdout.splitlines():
        cells = line.replace("\u2502", " ").replace("|", " ").split()
        if cells and cells[0] in MODELS:
            table[cells[0]] = cells[1:]
    assert set(table) == set(MODELS), res.stdout
    assert table["body"] == ["ok", "0", "0", "0", "0"]
    assert all(cells[0] == "ok" for cells in table.values())
    # the hybrid and quaternion models are exact rewrites of the body-frame model
    _, body = _read_csv(out / "result_body.csv")
    for model in ("hybrid", "quaternion"):
        _, other = _read_csv(out / f"result_{model}.csv")
        np.testing.assert_allclose(other[:, 1:4], body[:, 1:4], atol=1e-8)


# ------------------------------------------------------------------ user mistakes on the command line


def test_out_is_a_file_cannot_be_written(tmp_path: Path) -> None:
    a_file = _write(tmp_path, "a_file", "not a folder\n")
    res = invoke("run", _write(tmp_path, "short.toml", SHORT), "--out", a_file, "--no-plots")
    assert res.exit_code == 3, res.stderr[-400:]
    assert "it is a file, not a folder" in res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: --out "), res.stderr
    assert str(a_file) in lines[0]
    assert a_file.read_text() == "not a folder\n"


def test_help_lists_the_commands() -> None:
    res = invoke("--help")
    assert res.exit_code == 0
    for cmd in ("run", "vehicle", "compare-models", "sweep", "animate", "linearize", "tune", "validate"):
        assert cmd in res.stdout, cmd


# ------------------------------------------------------------------ smoke tests: real processes


def test_smoke_help_in_a_real_process() -> None:
    """The installed command starts and lists its commands."""
    proc = run_rotorlab("--help", timeout=SMOKE_TIMEOUT_S, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    for cmd in ("run", "vehicle", "compare-models"):
        assert cmd in proc.stdout


def test_smoke_run_example_in_a_real_process(tmp_path: Path) -> None:
    """`rotorlab run` of a shipped example from a fresh interpreter: exit 0, the summary,
    the CSV files, no traceback."""
    out = tmp_path / "free_fall"
    proc = run_rotorlab(
        "run", ROOT / "examples" / "free_fall.toml", "--out", out, "--no-plots",
        timeout=SMOKE_TIMEOUT_S, cwd=tmp_path,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stdout + proc.stderr
    ex = _example("free_fall")
    _check_summary("free_fall", ex, proc.stdout, out)
    _check_result_csv(ex, out)
    assert not list(out.glob("*.png"))


# ------------------------------------------------------------------ Python API


def test_api_round_trip(tmp_path: Path) -> None:
    path = tmp_path / "short.toml"
    path.write_text(SHORT)
    sc = rotorlab.load_scenario(path)
    assert isinstance(sc, rotorlab.Scenario)
    result = rotorlab.simulate(sc)
    assert isinstance(result, rotorlab.Result)
    assert result.ok and result.status == "ok" and result.message == ""
    assert len(result.t) == sc.n_steps + 1 == 501
    written = write_result_csv(result, tmp_path / "result.csv")
    assert written == tmp_path / "result.csv"
    back = read_result_csv(written)
    cols = result.columns()
    assert list(back) == list(cols)
    assert list(cols)[:13] == ["t", *STATE]
    for name, values in cols.items():
        np.testing.assert_allclose(back[name], values, rtol=1e-9, atol=1e-12, err_msg=name)
    # the first row is the scenario's initial condition
    np.testing.assert_allclose(result.state[0], sc.x0, atol=1e-12)
    np.testing.assert_allclose(result.rotor_speed[0], sc.rotor0_rad_s, rtol=1e-12)
    assert result.state[0, 3] == pytest.approx(math.radians(5.0))
    assert result.state[0, 4] == pytest.approx(math.radians(-3.0))
    # canal16 through the API has the same rows
    c16 = write_canal16(result, tmp_path / "r16.csv")
    h16, d16 = _read_csv(c16)
    assert tuple(h16) == CANAL16 and d16.shape == (501, 16)


def test_api_diverging_result_has_status(tmp_path: Path) -> None:
    path = tmp_path / "div.toml"
    path.write_text(DIVERGING)
    result = rotorlab.simulate(rotorlab.load_scenario(path))
    assert not result.ok
    assert result.status == "euler-singularity"
    assert "singular" in result.message
    assert 2 < len(result.t) < 2001
    assert np.all(np.isfinite(result.state))
    back = read_result_csv(write_result_csv(result, tmp_path / "r.csv"))
    assert len(back["t"]) == len(result.t)
