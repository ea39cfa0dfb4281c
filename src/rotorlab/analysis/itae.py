"""The tuning objective: normalised ITAE of a flight's commanded channels.

ITAE (:func:`itae`, :func:`itae_channels`) is the sum over the commanded channels of

    integral of (t - t_c) |e(t)| / S dt

on the output rows (trapezoid rule), where

* e = command - response in SI units (angles in rad, wrapped to [-pi, pi]; lengths in m);
* t_c is the time of the channel's most recent command change at or before t: the first
  output row where the command leaves a constant stretch (a step, or the start of a ramp
  or sine); t_c = 0 before the first change, so the initial transient counts from t = 0;
* S, the channel's scale, makes angle and length errors comparable: the span
  max - min of the channel's command together with its initial response y(0) (for
  step commands: the size of the largest step, the initial offset counting as one), but no
  less than 1 deg for angles, 0.1 m for lengths, 1 for other units.

So a channel that follows a unit step like a first-order lag of time constant tau adds
tau^2 [s^2] per step, whatever its unit. A run that stopped early (diverged, Euler
singularity) has ITAE inf.
"""

from __future__ import annotations

import math

import numpy as np

from .. import units
from ..output.result import Result
from ..scenario.schema import CHANNELS
from .metrics import channel_response

#: smallest channel scale S per SI unit (see the module docstring)
SCALE_FLOOR = {"rad": units.DEG_TO_RAD * 1.0, "m": 0.1}


def _change_rows(cmd: np.ndarray) -> np.ndarray:
    """Rows k where the command leaves a constant stretch: cmd[k] != cmd[k-1] and
    (k == 1 or cmd[k-1] == cmd[k-2])."""
    d = np.abs(np.diff(cmd)) > 1e-12  # d[k-1]: cmd changes between rows k-1 and k
    prev_flat = np.concatenate(([True], ~d[:-1]))
    return np.nonzero(d & prev_flat)[0] + 1


def channel_scale(unit: str, cmd: np.ndarray, y0: float) -> float:
    """The normalising scale S of a channel: span of its command and y(0), floored."""
    lo = min(float(np.min(cmd)), y0)
    hi = max(float(np.max(cmd)), y0)
    return max(hi - lo, SCALE_FLOOR.get(unit, 1.0))


def itae_channels(result: Result) -> dict[str, float]:
    """Normalised ITAE of each commanded channel (see the module docstring); inf when the
    run stopped early. Open-loop scenarios (controller 'none') command no tracked channel."""
    sc = result.scenario
    out: dict[str, float] = {}
    if sc.controller == "none":
        return out
    for (name, unit, _), commanded in zip(CHANNELS[sc.command_set], sc.commanded, strict=True):
        if not commanded:
            continue
        if not result.ok or len(result.t) < 2:
            out[name] = math.inf
            continue
        t = result.t
        cmd = result.commands[name]
        y = channel_response(result, name)
        e = cmd - y
        if unit == "rad":
            e = (e + np.pi) % (2.0 * np.pi) - np.pi
        t_c = np.zeros_like(t)
        for k in _change_rows(cmd):
            t_c[k:] = t[k]
        # (t - t_c) restarts at 0 on each change row, so one trapezoid sum over all rows
        # integrates every stretch from its own change
        f = (t - t_c) * np.abs(e) / channel_scale(unit, cmd, float(y[0]))
        value = float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(t)))
        out[name] = value if math.isfinite(value) else math.inf
    return out


def itae(result: Result) -> float:
    """Sum of :func:`itae_channels`: integral of t |e| / S over the commanded channels."""
    vals = itae_channels(result).values()
    return float(sum(vals)) if vals else 0.0
