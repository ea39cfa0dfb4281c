"""What :func:`rotorlab.analysis.tune.tune` searches: dotted keys of the scenario file,
their start values (the file's, else the controller's defaults) and the overrides a set of
values makes."""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import Any

from .. import units
from ..errors import InputError
from ..layout import G_ILIM, G_KD, G_KI, G_KP, G_POS_KD, G_POS_KP, G_TILT
from ..scenario.build import Scenario
from ..scenario.variants import get_dotted

#: the PID loops in gain-array order and the attitude channel each one tracks
LOOPS = ("roll", "pitch", "yaw", "altitude")
_LOOP_CHANNEL = {"roll": "phi", "pitch": "theta", "yaw": "psi", "altitude": "z"}
_PID_SLOTS = {"kp": G_KP, "ki": G_KI, "kd": G_KD, "integrator_limit": G_ILIM}
_INDEXED = re.compile(r"^(.+)\[(\d+)\]$")


def default_parameters(base: Scenario) -> list[str]:
    """The dotted keys :func:`tune` searches when none are given.

    quadsim-pid, canal-pd: kp, ki, kd of the loops whose channel is commanded (roll phi,
    pitch theta, yaw psi, altitude z), except gains that are zero in the scenario (a PD
    stays a PD); quadsim-position: also the position loop's kp, kd and, when x or y is
    commanded, the roll and pitch loops; lqr: the twelve q and four r weights
    (``controller.lqr.q[i]``, ``controller.lqr.r[j]``).
    """
    ctrl = base.controller
    if ctrl == "lqr":
        return [f"controller.lqr.q[{i}]" for i in range(12)] + [f"controller.lqr.r[{j}]" for j in range(4)]
    if ctrl == "none":
        raise InputError(
            f"{base.source}: controller 'none' flies open loop: there are no gains to tune",
            file=base.source,
            key="controller.type",
            value=ctrl,
        )
    if ctrl not in ("quadsim-pid", "canal-pd", "quadsim-position"):
        raise InputError(
            f"{base.source}: controller '{ctrl}' has no default tuning parameters; "
            "name the dotted keys to tune (e.g. controller.se3.kx)",
            file=base.source,
            key="controller.type",
            value=ctrl,
        )
    commanded = {n for n, c in zip(base.command_names, base.commanded, strict=True) if c}
    keys: list[str] = []
    if ctrl == "quadsim-position":
        keys += ["controller.position.kp", "controller.position.kd"]
    for loop_idx, loop in enumerate(LOOPS):
        active = _LOOP_CHANNEL[loop] in commanded or (
            ctrl == "quadsim-position" and loop in ("roll", "pitch") and commanded & {"x", "y"}
        )
        if not active:
            continue
        for gain in ("kp", "ki", "kd"):
            if base.gains[4 * loop_idx + _PID_SLOTS[gain]] > 0:
                keys.append(f"controller.{loop}.{gain}")
    if not keys:
        raise InputError(
            f"{base.source}: no commanded channel with a loop to tune", file=base.source, key="commands"
        )
    return keys


def _list_default(base: Scenario, key: str) -> list[float]:
    try:
        return [float(v) for v in get_dotted(base.raw or {}, key)]
    except KeyError:
        pass
    if key == "controller.lqr.q":
        from ..control.design import DEFAULT_Q

        return list(DEFAULT_Q)
    if key == "controller.lqr.r":
        from ..control.design import default_r

        return list(default_r(base.vehicle))
    raise InputError(
        f"{base.source}: '{key}' is not in the file; give the list there to tune its entries",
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
    parts = key.split(".")
    if len(parts) == 3 and parts[0] == "controller":
        _, group, name = parts
        if group in LOOPS and name in _PID_SLOTS:
            return float(base.gains[4 * LOOPS.index(group) + _PID_SLOTS[name]])
        if group == "position" and base.controller == "quadsim-position":
            slot = {"kp": G_POS_KP, "kd": G_POS_KD}.get(name)
            if slot is not None:
                return float(base.gains[slot])
            if name == "tilt_limit_deg":
                return units.rad_to_deg(float(base.gains[G_TILT]))
        if group == "cascade":
            from ..scenario.schema import CascadeSpec

            value = getattr(CascadeSpec(), name, None)
            if isinstance(value, float):
                return value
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
