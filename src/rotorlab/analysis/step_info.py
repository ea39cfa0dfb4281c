"""python-control's ``step_info`` of a simulated response, after its last command change."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..output.result import Result
from .metrics import channel_response


def _step_segment(t: np.ndarray, y: np.ndarray, cmd: np.ndarray) -> tuple[int, float, float] | None:
    """(first row, level before, final command) of the last command change; None if flat."""
    change = np.nonzero(np.abs(np.diff(cmd)) > 1e-12)[0]
    if len(t) < 2:
        return None
    if len(change) == 0:
        k0, before = 0, float(y[0])
    else:
        k0 = int(change[-1]) + 1
        before = float(cmd[k0 - 1])
    final = float(cmd[-1])
    if abs(final - before) < 1e-12:
        return None
    return k0, before, final


def step_info_arrays(
    t: np.ndarray,
    y: np.ndarray,
    cmd: np.ndarray,
    *,
    settling_threshold: float = 0.02,
    rise_limits: tuple[float, float] = (0.1, 0.9),
) -> dict[str, float] | None:
    """python-control's ``step_info`` of response y (R,) to its last command change.

    The response from that change on is shifted by the level before it (the previous
    command, or y(0) when the command never changes) and handed to
    ``control.step_info(y, T, yfinal=final - before)``. Returns None when the command is
    flat. Keys (SI units of the channel; times from the change):

    t_step_s, initial, final (levels), step (final - initial); rise_time_s (10 % to 90 %);
    settling_time_s (stays within ``settling_threshold`` of the step; NaN if it never
    settles within the run); settling_min, settling_max (extremes after the rise);
    overshoot_pct, undershoot_pct (% of the step); peak (the response at the largest
    excursion from the initial level), peak_time_s; steady_state_value (= final).
    Rise and settling are NaN when the response never reaches 90 % of the step.
    """
    import control

    seg = _step_segment(t, y, cmd)
    if seg is None:
        return None
    k0, before, final = seg
    T = t[k0:] - t[k0]
    yr = np.asarray(y[k0:], dtype=float) - before
    step = final - before
    if len(T) < 2:
        return None
    reached = np.any(np.sign(step) * (yr - rise_limits[1] * step) >= 0)
    if reached:
        info = control.step_info(
            yr, T, yfinal=step, SettlingTimeThreshold=settling_threshold, RiseTimeLimits=rise_limits
        )
    else:  # step_info indexes the 90 % crossing; fill in what it would give by hand
        sgn = np.sign(step)
        i_us = int(np.argmin(sgn * yr))
        info = {
            "RiseTime": math.nan,
            "SettlingTime": math.nan,
            "SettlingMin": math.nan,
            "SettlingMax": math.nan,
            "Overshoot": 0.0,
            "Undershoot": float(-100.0 * yr[i_us] / step) if sgn * yr[i_us] < 0 else 0.0,
            "Peak": float(np.max(np.abs(yr))),
            "PeakTime": float(T[int(np.argmax(np.abs(yr)))]),
        }
    i_peak = int(np.argmax(np.abs(yr)))
    return {
        "t_step_s": float(t[k0]),
        "initial": before,
        "final": final,
        "step": step,
        "rise_time_s": float(info["RiseTime"]),
        "settling_time_s": float(info["SettlingTime"]),
        "settling_min": float(info["SettlingMin"]) + before,
        "settling_max": float(info["SettlingMax"]) + before,
        "overshoot_pct": float(info["Overshoot"]),
        "undershoot_pct": float(info["Undershoot"]),
        "peak": float(yr[i_peak]) + before,
        "peak_time_s": float(info["PeakTime"]),
        "steady_state_value": final,
    }


def step_info_metrics(result: Result, channel: str, **kwargs: Any) -> dict[str, float] | None:
    """:func:`step_info_arrays` of a commanded channel ('phi', 'z', 'x', ...) of a result:
    python-control's ``step_info`` on the response from the channel's last command change.
    None when that command is flat (or the run has fewer than two rows)."""
    if channel not in result.commands:
        raise KeyError(f"no command channel {channel!r} (channels: {', '.join(result.commands)})")
    return step_info_arrays(result.t, channel_response(result, channel), result.commands[channel], **kwargs)
