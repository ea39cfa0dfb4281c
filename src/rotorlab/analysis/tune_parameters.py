"""What :func:`rotorlab.analysis.tune.tune` searches: dotted keys of the scenario file,
their start values (the file's, else the controller's defaults) and the overrides a set of
values makes. What a controller tunes by default and its defaults are its gains module's
(``tuning``, ``start_value``: rotorlab.control.gains)."""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import Any

from ..control.registry import controller_entry
from ..errors import InputError
from ..scenario.build import Scenario
from ..scenario.variants import get_dotted

_INDEXED = re.compile(r"^(.+)\[(\d+)\]$")


def default_parameters(base: Scenario) -> list[str]:
    """The dotted keys :func:`tune` searches when none are given: the controller's gains
    module says (its ``tuning``, rotorlab.control.gains).

    quadsim-pid, canal-pd: kp, ki, kd of the loops whose channel is commanded (roll phi,
    pitch theta, yaw psi, altitude z), except gains that are zero in the scenario (a PD
    stays a PD); quadsim-position: also the position loop's kp, kd and, when x or y is
    commanded, the roll and pitch loops; lqr: the twelve q and four r weights
    (``controller.lqr.q[i]``, ``controller.lqr.r[j]``).
    """
    ctrl = base.controller
    if ctrl == "none":
        raise InputError(
            f"{base.source}: controller 'none' flies open loop: there are no gains to tune",
            file=base.source,
            key="controller.type",
            value=ctrl,
        )
    tuning = getattr(controller_entry(ctrl).gains_module(), "tuning", None)
    if tuning is None:
        raise InputError(
            f"{base.source}: controller '{ctrl}' has no default tuning parameters; "
            "name the dotted keys to tune (e.g. controller.se3.kx)",
            file=base.source,
            key="controller.type",
            value=ctrl,
        )
    commanded = {n for n, c in zip(base.command_names, base.commanded, strict=True) if c}
    keys = tuning(commanded, base.gains)
    if not keys:
        raise InputError(
            f"{base.source}: no commanded channel with a loop to tune", file=base.source, key="commands"
        )
    return keys


def _controller_default(base: Scenario, key: str) -> Any:
    """The controller's default of a dotted key under [controller] (None: none known)."""
    prefix = "controller."
    if not key.startswith(prefix):
        return None
    start = getattr(controller_entry(base.controller).gains_module(), "start_value", None)
    return None if start is None else start(key[len(prefix) :], base.gains, base.vehicle)


def _list_default(base: Scenario, key: str) -> list[float]:
    """The list at ``key``: the file's, else the controller's (which, for a per-axis gain
    the file gives as one number, is that number per axis as packed)."""
    try:
        given = get_dotted(base.raw or {}, key)
    except KeyError:
        given = None
    if isinstance(given, list | tuple):
        return [float(v) for v in given]
    value = _controller_default(base, key)
    if isinstance(value, list | tuple):
        return [float(v) for v in value]
    problem = "is not in the file" if given is None else f"is {given!r}"
    raise InputError(
        f"{base.source}: '{key}' {problem}; give the list there to tune its entries",
        file=base.source,
        key=key,
    )


def start_value(base: Scenario, key: str) -> float:
    """The value of a dotted key in the base scenario: the file's, else the controller's
    default (PID loops, position loop, LQR weights, cascade fields)."""
    m = _INDEXED.match(key)
    if m:
        values = _list_default(base, m.group(1))
        i = int(m.group(2))
        if i >= len(values):
            raise InputError(f"{base.source}: '{key}': '{m.group(1)}' has {len(values)} entries", key=key)
        return values[i]
    try:
        value = get_dotted(base.raw or {}, key)
    except KeyError:
        value = _default_value(base, key)
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InputError(
            f"{base.source}: '{key}' is {value!r}, expected a number to tune", file=base.source, key=key
        )
    return float(value)


def _default_value(base: Scenario, key: str) -> float:
    value = _controller_default(base, key)
    if isinstance(value, float | int) and not isinstance(value, bool):
        return float(value)
    raise InputError(
        f"{base.source}: '{key}' is not in the file and has no known default; give it a starting value there",
        file=base.source,
        key=key,
    )


def overrides_for(base: Scenario, values: Mapping[str, float]) -> dict[str, Any]:
    """File overrides for parameter values: plain keys as they are, indexed keys
    (``controller.lqr.q[3]``) gathered into their whole list."""
    out: dict[str, Any] = {}
    lists: dict[str, list[float]] = {}
    for key, value in values.items():
        m = _INDEXED.match(key)
        if m:
            name = m.group(1)
            if name not in lists:
                lists[name] = _list_default(base, name)
            lists[name][int(m.group(2))] = float(value)
        else:
            out[key] = float(value)
    out.update(lists)
    return out
