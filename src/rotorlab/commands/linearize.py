"""``rotorlab linearize``: A, B and the open-loop eigenvalues at hover, the closed-loop poles."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import numpy as np
import typer
from rich.table import Table

from ..errors import InputError
from . import common as ui
from .common import matrix_table, user_errors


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
    from ..analysis.closed_loop import closed_loop_poles
    from ..linearize import state_space  # python-control, imported here only
    from ..scenario.build import load_scenario

    sc = load_scenario(scenario)
    model = "body" if sc.model == "quaternion" else sc.model
    sys = state_space(sc.vehicle, model, inputs=inputs, method=method)
    states = list(sys.state_labels)
    ui.console.print(f"[bold]{sc.vehicle.name}[/bold], model '{model}', linearised at hover ({method})")
    ui.console.print(matrix_table("A", np.asarray(sys.A), states, states))
    ui.console.print(matrix_table("B", np.asarray(sys.B), states, list(sys.input_labels)))
    eig = np.linalg.eigvals(np.asarray(sys.A))
    ui.console.print("open-loop eigenvalues: " + ", ".join(f"{e.real:.4g}{e.imag:+.4g}j" for e in eig))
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
        ui.console.print(t)
        unstable = [s_ for s_ in poles if s_.real > 1e-9]
        if unstable:
            ui.console.print(f"[red]{len(unstable)} unstable closed-loop pole(s)[/red]")
