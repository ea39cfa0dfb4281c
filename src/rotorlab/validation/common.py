"""What every oracle shares: its result, the pass rule, and the small open-loop scenarios it flies."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from ..output.result import Result
from ..scenario.build import Scenario, parse_scenario
from ..sim.simulate import simulate

SOURCE = "oracle.toml"


@dataclass(frozen=True)
class OracleResult:
    """One oracle: what was measured, against what, and whether it passed.

    name: short identifier; description: what is measured and the pass criterion;
    measured: the measured number (units in the description); tolerance: the bound it
    is compared with; passed: the verdict; detail: the numbers behind it.
    """

    name: str
    description: str
    measured: float
    tolerance: float
    passed: bool
    detail: str


def oracle_result(name: str, description: str, measured: float, tolerance: float, detail: str,
                  *, passed: bool | None = None) -> OracleResult:
    """A result that passes when measured <= tolerance (and ``passed``, if given)."""
    measured = float(measured)
    ok = bool(measured <= tolerance) and (passed is None or bool(passed))
    if not math.isfinite(measured):
        ok = False
    return OracleResult(name, description, measured, float(tolerance), ok, detail)


def speed_scenario(vehicle: str | dict[str, Any], *, model: str = "body", dt_s: float = 1e-3,
                   duration_s: float = 10.0, commands: dict[str, Any] | None = None,
                   initial: dict[str, Any] | None = None) -> Scenario:
    """An open-loop scenario commanding rotor speeds [rad/s] (hover by default)."""
    cmd = {f"omega{i}_rad_s": "hover" for i in range(1, 5)} if commands is None else commands
    return parse_scenario(
        {
            "vehicle": vehicle,
            "model": model,
            "dt_s": dt_s,
            "duration_s": duration_s,
            "controller": {"type": "none", "actuation": "speed"},
            "commands": cmd,
            "initial": {"rotor_speed": "hover"} if initial is None else initial,
        },
        SOURCE,
    )


def ok_run(scenario: Scenario) -> Result:
    r = simulate(scenario)
    if r.status != "ok":
        raise RuntimeError(f"oracle run stopped early: {r.message}")
    return r
