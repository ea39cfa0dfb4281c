"""How the CLI tests run ``rotorlab``: in-process through typer's CliRunner (:func:`invoke`,
for every check of messages, exit codes and outputs) or, for a handful of smoke tests, in
a real subprocess (:func:`run_rotorlab`, with the environment of :func:`cli_env`)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from unittest import mock

import numba
from rich.console import Console
from typer.testing import CliRunner

import rotorlab  # noqa: F401  (sets numba's cache folder for this source)


def cli_env() -> dict[str, str]:
    """No colours, the default width, and numba's cache pinned to the folder this session
    chose at import, so that a source edit during the session does not make every
    subprocess compile the kernel again."""
    env = {k: v for k, v in os.environ.items() if k not in ("COLUMNS", "LINES", "FORCE_COLOR")}
    env["NO_COLOR"] = "1"
    cache = numba.config.CACHE_DIR
    if cache and "NUMBA_CACHE_DIR" not in env:
        env["NUMBA_CACHE_DIR"] = str(cache)
    return env


def run_rotorlab(*args: object, timeout: float, cwd: Path | None = None) -> subprocess.CompletedProcess:
    """``rotorlab ARGS`` in a fresh interpreter, through the installed console script when it
    sits next to this interpreter (else ``python -m rotorlab.cli``)."""
    exe = Path(sys.executable).parent / "rotorlab"
    cmd = [str(exe)] if exe.is_file() else [sys.executable, "-m", "rotorlab.cli"]
    return subprocess.run(
        [*cmd, *map(str, args)], capture_output=True, text=True, timeout=timeout, env=cli_env(), cwd=cwd
    )


def invoke(*args: object):
    """``rotorlab ARGS`` in this process: a click Result with the command's real exit code
    (``typer.Exit`` codes and usage errors) and its stdout and stderr kept apart.

    The commands print through two module-level rich consoles (rotorlab.commands.common);
    for the call they are swapped for plain ones (no colour, 80 columns, as for a pipe), so
    that what the tests read does not depend on the terminal pytest runs in. An exception
    other than SystemExit propagates (with its traceback) instead of passing for exit code 1.
    """
    from rotorlab import cli
    from rotorlab.commands import common

    plain = {"color_system": None, "width": 80, "force_terminal": False}
    with (
        mock.patch.object(common, "console", Console(**plain)),
        mock.patch.object(common, "err_console", Console(stderr=True, **plain)),
    ):
        return CliRunner().invoke(cli.app, [str(a) for a in args], catch_exceptions=False)
