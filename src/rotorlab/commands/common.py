"""What every command shares: the two consoles, the exit codes, the InputError guard, tables.

The consoles are module attributes looked up at each print (``common.console``), so that
a caller (the tests) can swap them for plain ones.
"""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
import typer
from rich.console import Console
from rich.table import Table

from ..errors import InputError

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


def matrix_table(title: str, M: np.ndarray, rows: list[str], cols: list[str]) -> Table:
    t = Table(title=title, show_header=True, header_style="bold")
    t.add_column("")
    for c in cols:
        t.add_column(c, justify="right")
    tiny = 1e-9 * float(np.max(np.abs(M)))
    for name, row in zip(rows, M, strict=True):
        t.add_row(name, *[f"{(0.0 if abs(v) < tiny else v): .6g}" for v in row])
    return t


def out_dir(out: Path) -> Path:
    """Create the output folder up front: a path that is a file, or unwritable, is a user error."""
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(
            f"--out {out}: cannot create the output folder ({exc.strerror or exc}), expected a folder path",
            key="--out", value=str(out),
        ) from None  # fmt: skip
    return out
