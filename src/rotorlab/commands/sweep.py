"""``rotorlab sweep``: a grid, list or Monte Carlo sweep under a progress bar, its tables and plots."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.table import Table

from . import common as ui
from .common import user_errors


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

    from ..analysis.sweep_run import run_sweep

    with Progress(
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("{task.fields[rate]} runs/s"),
        TimeElapsedColumn(),
        TextColumn("ETA"),
        TimeRemainingColumn(),
        console=ui.err_console,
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

    from ..analysis.sweep import load_sweep
    from ..analysis.sweep_run import connect, metric_names, summarize, write_tables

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
        from ..output.sweep_plots import plot_sweep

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
    ui.console.print(t)
    ui.console.print(f"wrote {len(files)} files to {out}/", highlight=False)
