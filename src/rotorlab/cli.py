"""The ``rotorlab`` command line: a thin shell over the library, no physics in here.

Every user mistake is an InputError: one line on stderr, exit code 2, no traceback.
A run that diverges writes what it flew, says why it stopped, and exits with code 1.
"""

from __future__ import annotations

import functools
import sys
from pathlib import Path
from typing import Annotated

import numpy as np
import typer
from rich.console import Console
from rich.table import Table

from . import units
from .errors import InputError

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    help="rotorlab: quadrotor models, simulation and control, flown from files.",
)
console = Console()
err_console = Console(stderr=True)

EXIT_INPUT = 2
EXIT_STOPPED = 1


def user_errors(fn):
    """Turn InputError into one line on stderr and exit code 2."""

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except InputError as exc:
            err_console.print(f"error: {exc}", markup=False, highlight=False, soft_wrap=True)
            raise typer.Exit(EXIT_INPUT) from None

    return wrapper


def _matrix_table(title: str, M: np.ndarray, rows: list[str], cols: list[str]) -> Table:
    t = Table(title=title, show_header=True, header_style="bold")
    t.add_column("")
    for c in cols:
        t.add_column(c, justify="right")
    tiny = 1e-9 * float(np.max(np.abs(M)))
    for name, row in zip(rows, M, strict=True):
        t.add_row(name, *[f"{(0.0 if abs(v) < tiny else v): .6g}" for v in row])
    return t


@app.command()
@user_errors
def vehicle(name_or_file: Annotated[str, typer.Argument(help="preset name or vehicle .toml")]):
    """Print a vehicle's derived facts: hover, thrust/weight, mixer, inertia, rotor picture."""
    from .diagram import rotor_diagram
    from .vehicle import load_vehicle

    v = load_vehicle(name_or_file)
    console.print(f"[bold]{v.name}[/bold]  {v.description}")
    for a in v.assumptions:
        console.print(f"  assumption: {a}", highlight=False)
    facts = Table(show_header=False, box=None)
    facts.add_column(style="bold")
    facts.add_column()
    w0 = v.hover_speed_rad_s
    facts.add_row("mass", f"{v.mass_kg:g} kg (weight {v.weight_n:.4g} N)")
    facts.add_row("layout", f"{v.layout}, arm {v.arm_length_m:.5g} m")
    facts.add_row("C_T, C_Q", f"{v.thrust_coeff:.5g} N/(rad/s)^2, {v.torque_coeff:.5g} N m/(rad/s)^2")
    facts.add_row("hover speed", f"{w0:.2f} rad/s = {units.rad_s_to_rpm(w0):.0f} RPM")
    if v.has_throttle_map:
        facts.add_row("hover throttle", f"{v.hover_throttle_pct:.1f} %")
        facts.add_row(
            "100 % throttle",
            f"{units.rad_s_to_rpm(v.max_speed_rad_s):.1f} RPM = {v.max_thrust_per_rotor_n:.2f} N per motor",
        )
    else:
        facts.add_row(
            "max speed",
            f"{v.max_speed_rad_s:.1f} rad/s = {v.max_thrust_per_rotor_n:.4g} N per motor",
        )
    facts.add_row("thrust/weight", f"{v.thrust_to_weight:.2f}")
    facts.add_row("motor time constant", f"{v.motor_time_constant_s:g} s")
    facts.add_row("rotor inertia J_TP", f"{v.rotor_inertia_kg_m2:g} kg m^2")
    console.print(facts)
    motors = [f"O{i}^2" for i in range(1, 5)]
    wrench = ["U1 [N]", "U2 [N m]", "U3 [N m]", "U4 [N m]"]
    console.print(_matrix_table("mixer A: [U] = A [Omega^2]", v.mixer, wrench, motors))
    console.print(_matrix_table("inverse mixer A^-1", v.mixer_inverse, motors, ["U1", "U2", "U3", "U4"]))
    if v.has_throttle_map:
        console.print(
            _matrix_table(
                "% throttle mixer", v.throttle_mixer, [f"mc{i}" for i in range(1, 5)],
                ["Z", "phi", "theta", "psi"],
            )  # fmt: skip
        )
    J = v.inertia_kg_m2
    console.print(_matrix_table("inertia flown [kg m^2]", J, ["x", "y", "z"], ["x", "y", "z"]))
    if v.inertia_components is not None:
        rep = v.inertia_components
        t = Table(title="inertia from components [kg m^2]")
        for c in ("formula", "Jxx", "Jyy", "Jzz"):
            t.add_column(c, justify="right")
        t.add_row("correct (rod about its centre)", *[f"{x:.6g}" for x in np.diag(rep.correct)])
        t.add_row("Quad-Sim kit (drops m da L)", *[f"{x:.6g}" for x in np.diag(rep.kit)])
        console.print(t)
    console.print(rotor_diagram(v), highlight=False, markup=False)


def _summary_table(result) -> Table:
    from .metrics import channel_metrics, max_tilt_rad
    from .result import STATE_NAMES

    t = Table(title=f"{result.scenario.name}: {result.status}", show_header=True)
    t.add_column("quantity")
    t.add_column("value", justify="right")
    final = result.state[-1] if len(result.t) else np.full(12, np.nan)
    for j, name in enumerate(STATE_NAMES):
        if 3 <= j <= 5:
            t.add_row(f"final {name}", f"{units.rad_to_deg(final[j]):.4g} deg")
        elif j >= 9:
            t.add_row(f"final {name}", f"{units.rad_to_deg(final[j]):.4g} deg/s")
        elif j >= 6:
            t.add_row(f"final {name}", f"{final[j]:.4g} m/s")
        else:
            t.add_row(f"final {name}", f"{final[j]:.4g} m")
    t.add_row("max tilt", f"{units.rad_to_deg(max_tilt_rad(result)):.3g} deg")
    t.add_row("motor saturation time", f"{result.saturation_time_s:.3g} s")
    short = result.wrench_shortfall
    if short is not None and len(short):
        worst = np.max(np.abs(short), axis=0)
        t.add_row(
            "max wrench shortfall U1..U4",
            f"{worst[0]:.3g} N, " + ", ".join(f"{w:.3g}" for w in worst[1:]) + " N m",
        )
    for name, m in channel_metrics(result).items():
        if m is None:
            continue
        settle = "never" if np.isnan(m.settling_time_s) else f"{m.settling_time_s:.3g} s"
        t.add_row(f"{name} settling (2 %) after t = {m.t_step:.3g} s", settle)
    return t


def _out_dir(out: Path) -> Path:
    """Create the output folder up front: a path that is a file, or unwritable, is a user error."""
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(
            f"--out {out}: cannot create the output folder ({exc.strerror or exc}), expected a folder path",
            key="--out", value=str(out),
        ) from None  # fmt: skip
    return out


def _write_outputs(result, out: Path, plots: bool) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    from .io import write_vehicle_json

    files = [result.to_csv(out / "result.csv"), result.to_canal16(out / "result16.csv")]
    files.append(write_vehicle_json(result.scenario.vehicle, out / "vehicle.json"))
    if plots and len(result.t) > 1:
        files += result.plot(out)
    return files


@app.command()
@user_errors
def run(
    scenario: Annotated[Path, typer.Argument(help="scenario .toml")],
    out: Annotated[Path, typer.Option("--out", "-o", help="output directory")] = Path("out"),
    plots: Annotated[bool, typer.Option("--plots/--no-plots", help="write PNG plots")] = True,
    animate: Annotated[
        bool, typer.Option("--animate", help="also write flight.html, the replay (see 'rotorlab animate')")
    ] = False,
):
    """Fly a scenario: write result.csv, result16.csv, vehicle.json and plots, print a summary."""
    from .scenario import load_scenario

    sc = load_scenario(scenario)
    _out_dir(out)
    from .simulate import simulate

    result = simulate(sc)
    files = _write_outputs(result, out, plots)
    if animate:
        from .animate import write_flight_html

        files.append(write_flight_html(out / "result.csv"))  # this run only, whatever else is in out/
    console.print(_summary_table(result))
    console.print(f"wrote {len(files)} files to {out}/", highlight=False)
    if not result.ok:
        err_console.print(result.message, highlight=False, markup=False, soft_wrap=True)
        raise typer.Exit(EXIT_STOPPED)


@app.command("compare-models")
@user_errors
def compare_models(
    scenario: Annotated[Path, typer.Argument(help="scenario .toml")],
    out: Annotated[Path, typer.Option("--out", "-o", help="output directory")] = Path("out/compare"),
):
    """Fly the same inputs through every model; overlay plot and deviation table."""
    _out_dir(out)
    from .compare import compare_models as run_compare

    results, deviations = run_compare(scenario)
    for name, r in results.items():
        r.to_csv(out / f"result_{name}.csv")
    from .io import write_vehicle_json
    from .plots import plot_comparison

    write_vehicle_json(next(iter(results.values())).scenario.vehicle, out / "vehicle.json")
    plot_comparison(results, out / "compare.png")
    t = Table(title="maximum deviation from the body-frame model")
    for c in ("model", "status", "position [m]", "attitude [deg]", "velocity [m/s]", "rates [deg/s]"):
        t.add_column(c, justify="right")
    for name, d in deviations.items():
        t.add_row(
            name, results[name].status, f"{d['position']:.3g}", f"{units.rad_to_deg(d['attitude']):.3g}",
            f"{d['velocity']:.3g}", f"{units.rad_to_deg(d['rates']):.3g}",
        )  # fmt: skip
    console.print(t)
    console.print(f"wrote {out}/compare.png and one result CSV per model", highlight=False)


def _sweep_with_progress(sw, out: Path, keep_trajectories: bool, client, start: float) -> list:
    """Run the sweep under a rich progress bar (runs done, runs/s, ETA) on stderr."""
    import time

    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    from .sweep import run_sweep

    with Progress(
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("{task.fields[rate]} runs/s"),
        TimeElapsedColumn(),
        TextColumn("ETA"),
        TimeRemainingColumn(),
        console=err_console,
        transient=False,
    ) as bar:
        task = bar.add_task(sw.name, total=len(sw.overrides), rate="-")

        def advance(n: int) -> None:
            done = bar.tasks[0].completed + n
            rate = done / max(time.perf_counter() - start, 1e-9)
            bar.update(task, advance=n, rate=f"{rate:.1f}")

        return run_sweep(
            sw, keep_dir=out / "trajectories" if keep_trajectories else None,
            scheduler=client, progress=advance,
        )  # fmt: skip


@app.command()
@user_errors
def sweep(
    sweep_file: Annotated[Path, typer.Argument(help="sweep .toml")],
    out: Annotated[Path, typer.Option("--out", "-o", help="output directory")] = Path("out/sweep"),
    keep_trajectories: Annotated[
        bool, typer.Option("--keep-trajectories", help="write every run's trajectory, chunked")
    ] = False,
    scheduler: Annotated[
        str | None, typer.Option("--scheduler", help="Dask scheduler address tcp://HOST:PORT")
    ] = None,
    plots: Annotated[bool, typer.Option("--plots/--no-plots", help="write PNG plots")] = True,
):
    """Fly a grid, list or Monte Carlo sweep: runs.parquet, runs.csv, plots, a summary."""
    import time

    from .sweep import connect, load_sweep, metric_names, summarize, write_tables

    sw = load_sweep(sweep_file)
    client = connect(scheduler) if scheduler is not None else None  # before the progress bar
    start = time.perf_counter()
    try:
        rows = _sweep_with_progress(sw, out, keep_trajectories, client, start)
    finally:
        if client is not None:
            client.close()
    files = write_tables(rows, out, sw.seed)
    if plots:
        from .sweep_plots import plot_sweep

        files += plot_sweep(rows, sw.parameter_names, metric_names(rows, sw), out)
    summary = summarize(rows)
    seed = f", seed {sw.seed}" if sw.seed is not None else ""
    t = Table(title=f"sweep {sw.name}: {summary['runs']} runs ({sw.mode}{seed})")
    t.add_column("status")
    t.add_column("runs", justify="right")
    for status, count in sorted(summary["statuses"].items()):
        t.add_row(status, str(count))
    share = 100 * summary["settled_share"]
    t.add_row("settled (every commanded channel)", f"{summary['settled']} ({share:.1f} %)")
    console.print(t)
    console.print(f"wrote {len(files)} files to {out}/", highlight=False)


@app.command()
@user_errors
def animate(
    results: Annotated[
        list[Path], typer.Argument(help="result directories (or result CSV files) to overlay")
    ],
    out: Annotated[
        Path | None, typer.Option("--out", "-o", help="page to write (default RESULT_DIR/flight.html)")
    ] = None,
    gif: Annotated[bool, typer.Option("--gif", help="also write flight.gif of the same view")] = False,
    mp4: Annotated[bool, typer.Option("--mp4", help="also write flight.mp4 of the same view")] = False,
    view: Annotated[str, typer.Option("--view", help="GIF/MP4 view: iso, top, front or side")] = "iso",
    fps: Annotated[float, typer.Option("--fps", help="GIF/MP4 frames per second")] = 20.0,
    speed: Annotated[float, typer.Option("--speed", help="GIF/MP4 playback speed (1 = real time)")] = 1.0,
    max_frames: Annotated[
        int, typer.Option("--max-frames", help="most rows kept per flight in the page")
    ] = 2001,
):
    """Write flight.html, a self-contained replay (3-D path, vehicle, slider, readouts), and
    optionally a GIF or MP4; several results (or a compare-models directory) overlay."""
    from .animate import load_flights, write_flight_html

    page = write_flight_html(results, out, max_frames=max_frames)
    written = [page]
    if gif or mp4:
        from .export_video import export_videos

        videos = [page.with_suffix(f".{ext}") for ext, wanted in (("gif", gif), ("mp4", mp4)) if wanted]
        written += export_videos(load_flights(results), videos, view=view, fps=fps, speed=speed)
    for p in written:
        console.print(f"wrote {p}", highlight=False)


@app.command()
@user_errors
def linearize(
    scenario: Annotated[Path, typer.Argument(help="scenario .toml")],
    method: Annotated[str, typer.Option(help="central | complex-step")] = "complex-step",
    inputs: Annotated[str, typer.Option(help="rotor (Omega_i) | wrench (U1..U4)")] = "wrench",
):
    """Linearise the scenario's model at hover: A, B, open-loop eigenvalues, closed-loop poles."""
    if method not in ("central", "complex-step"):
        raise InputError(f"--method: got {method!r}, expected 'central' or 'complex-step'", value=method)
    if inputs not in ("rotor", "wrench"):
        raise InputError(f"--inputs: got {inputs!r}, expected 'rotor' or 'wrench'", value=inputs)
    from .analysis import closed_loop_poles
    from .linearize import state_space  # python-control, imported here only
    from .scenario import load_scenario

    sc = load_scenario(scenario)
    model = "body" if sc.model == "quaternion" else sc.model
    sys = state_space(sc.vehicle, model, inputs=inputs, method=method)
    states = list(sys.state_labels)
    console.print(f"[bold]{sc.vehicle.name}[/bold], model '{model}', linearised at hover ({method})")
    console.print(_matrix_table("A", np.asarray(sys.A), states, states))
    console.print(_matrix_table("B", np.asarray(sys.B), states, list(sys.input_labels)))
    eig = np.linalg.eigvals(np.asarray(sys.A))
    console.print("open-loop eigenvalues: " + ", ".join(f"{e.real:.4g}{e.imag:+.4g}j" for e in eig))
    if sc.controller != "none":
        poles = np.sort_complex(closed_loop_poles(sc))
        rate = 1 / sc.control_period_s
        t = Table(title=f"closed-loop poles with {sc.controller} (controller at {rate:g} Hz)")
        for col in ("pole [1/s]", "natural frequency [rad/s]", "damping"):
            t.add_column(col, justify="right")
        for s_ in poles:
            wn = abs(s_)
            zeta = -s_.real / wn if wn > 0 else float("nan")
            t.add_row(f"{s_.real:.4g}{s_.imag:+.4g}j", f"{wn:.4g}", f"{zeta:.3g}")
        console.print(t)
        unstable = [s_ for s_ in poles if s_.real > 1e-9]
        if unstable:
            console.print(f"[red]{len(unstable)} unstable closed-loop pole(s)[/red]")


def _tune_table(tr) -> Table:
    """Before / after ITAE and python-control step_info per commanded channel."""

    def num(v: float | None, unit: str = "", fmt: str = ".4g") -> str:
        if v is None or not np.isfinite(v):
            return "-" if v is None else ("inf" if v == np.inf else "never")
        return f"{v:{fmt}}{unit}"

    t = Table(title="rotorlab tune: before / after (step_info after each channel's last command change)")
    for c in ("channel", "quantity", "before", "after"):
        t.add_column(c, justify="left" if c in ("channel", "quantity") else "right")
    b, a = tr.before, tr.after
    t.add_row("all", "ITAE (s^2)", num(b.itae), num(a.itae))
    t.add_row("", "max tilt", num(b.max_tilt_deg, " deg", ".3g"), num(a.max_tilt_deg, " deg", ".3g"))
    t.add_row("", "saturation time", num(b.saturation_s, " s", ".3g"), num(a.saturation_s, " s", ".3g"))
    t.add_row("", "status", b.status + ("" if b.feasible else " (over limits)"), a.status)
    rows = (
        ("rise time", "rise_time_s", " s"),
        ("settling time (2 %)", "settling_time_s", " s"),
        ("overshoot", "overshoot_pct", " %"),
        ("peak time", "peak_time_s", " s"),
    )
    for name in b.itae_channels:
        t.add_row(name, "ITAE (s^2)", num(b.itae_channels[name]), num(a.itae_channels[name]))
        sb, sa = b.step_info.get(name), a.step_info.get(name)
        for i, (label, key, unit) in enumerate(rows):
            before = num(sb[key] if sb else None, unit, ".3g")
            after = num(sa[key] if sa else None, unit, ".3g")
            t.add_row("", label, before, after, end_section=i == len(rows) - 1)
    return t


@app.command("tune")
@user_errors
def tune_command(
    scenario: Annotated[Path, typer.Argument(help="scenario .toml")],
    out: Annotated[
        Path | None, typer.Option("--out", "-o", help="tuned scenario file (default SCENARIO_tuned.toml)")
    ] = None,
    iterations: Annotated[int, typer.Option("--iterations", min=1, help="generations")] = 15,
    population: Annotated[
        int, typer.Option("--population", min=2, help="runs per generation (one batch each)")
    ] = 12,
    seed: Annotated[int, typer.Option("--seed", help="seed of the search")] = 0,
    max_tilt_deg: Annotated[
        float | None, typer.Option("--max-tilt-deg", help="limit on the largest tilt [deg]")
    ] = None,
    max_saturation_s: Annotated[
        float | None, typer.Option("--max-saturation-s", help="limit on motor saturation time [s]")
    ] = None,
    param: Annotated[
        list[str] | None,
        typer.Option("--param", help="dotted key to tune, repeatable (default: the controller's loop gains)"),
    ] = None,
):
    """Tune controller gains for the least ITAE under tilt and saturation limits; write the tuned scenario."""
    from .scenario import load_scenario

    sc = load_scenario(scenario)
    from . import tune as tuning

    def report(g) -> None:
        err_console.print(
            f"generation {g.generation + 1}/{iterations}: best ITAE {g.best_so_far:.4g} "
            f"({g.feasible}/{population} feasible, step {g.sigma:.3g})",
            highlight=False,
        )

    try:
        tr = tuning.tune(
            sc, parameters=param or None, iterations=iterations, population=population, seed=seed,
            max_tilt_deg=max_tilt_deg, max_saturation_s=max_saturation_s, progress=report,
        )  # fmt: skip
    except ValueError as exc:
        raise InputError(f"{scenario}: {exc}") from None
    console.print(_tune_table(tr))
    gains = Table(title="tuned parameters")
    for c in ("parameter", "before", "after"):
        gains.add_column(c, justify="left" if c == "parameter" else "right")
    for k in tr.parameters:
        gains.add_row(k, f"{tr.start[k]:.5g}", f"{tr.values[k]:.5g}")
    console.print(gains)
    if not tr.after.feasible:
        err_console.print("no run met the limits (or every run stopped): nothing written", highlight=False)
        raise typer.Exit(EXIT_STOPPED)
    path = out if out is not None else tuning.tuned_path(scenario)
    limits = (
        f"max tilt {'none' if max_tilt_deg is None else f'{max_tilt_deg:g} deg'}, "
        f"max saturation {'none' if max_saturation_s is None else f'{max_saturation_s:g} s'}"
    )
    header = (
        f"tuned by 'rotorlab tune' from {scenario}: ITAE {tr.itae_before:.6g} -> {tr.itae_after:.6g}\n"
        f"seed {seed}, {iterations} generations of {population}, {limits}"
    )
    tuning.write_tuned(sc, tr.best, path, header=header)
    console.print(f"ITAE {tr.itae_before:.4g} -> {tr.itae_after:.4g}; wrote {path}", highlight=False)


@app.command()
@user_errors
def validate():
    """Run every oracle of MODEL.md section 8; exit 0 only if all pass."""
    from .oracles import run_all

    results = run_all()
    t = Table(title="rotorlab validate: physics oracles")
    for c in ("oracle", "measured", "tolerance", "result"):
        t.add_column(c, justify="right" if c in ("measured", "tolerance") else "left")
    for r in results:
        t.add_row(
            r.name, f"{r.measured:.3g}", f"{r.tolerance:.3g}",
            "[green]pass[/green]" if r.passed else "[red]FAIL[/red]",
        )  # fmt: skip
    console.print(t)
    failed = [r for r in results if not r.passed]
    if failed:
        err_console.print(f"{len(failed)} of {len(results)} oracles failed", highlight=False)
        raise typer.Exit(EXIT_STOPPED)
    console.print(f"all {len(results)} oracles pass")


def main() -> None:
    """Console-script entry point."""
    try:
        app()
    except KeyboardInterrupt:
        sys.exit(130)


if __name__ == "__main__":
    main()
