"""``rotorlab validate``: every physics oracle of docs/model.md section 8, as a table."""

from __future__ import annotations

import typer
from rich.table import Table

from . import common as ui
from .common import EXIT_STOPPED, user_errors


@user_errors
def validate():
    """Run every oracle of docs/model.md section 8; exit 0 only if all pass."""
    from ..validation import run_all

    results = run_all()
    t = Table(title="rotorlab validate: physics oracles")
    for c in ("oracle", "measured", "tolerance", "result"):
        t.add_column(c, justify="right" if c in ("measured", "tolerance") else "left")
    for r in results:
        t.add_row(
            r.name, f"{r.measured:.3g}", f"{r.tolerance:.3g}",
            "[green]pass[/green]" if r.passed else "[red]FAIL[/red]",
        )  # fmt: skip
    ui.console.print(t)
    failed = [r for r in results if not r.passed]
    if failed:
        ui.err_console.print(f"{len(failed)} of {len(results)} oracles failed", highlight=False)
        raise typer.Exit(EXIT_STOPPED)
    ui.console.print(f"all {len(results)} oracles pass")
