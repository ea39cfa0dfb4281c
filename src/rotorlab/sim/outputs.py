"""The kernel's outputs, one structure of arrays (a NamedTuple numba passes as one value)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..layout import NC


class Outputs(NamedTuple):
    """Per vehicle (N) and output row (R): canonical state (N, R, NC), rotor speeds,
    rotor speed commands [rad/s], throttle [%] (NaN when not a throttle mode), the
    motor-stage request, the inner-loop references, the wrench U [N, N m] of the rotor
    speeds (all (N, R, 4)), saturation flags (N, R, 4) uint8; status (N,), rows written
    n_rec (N,), and the step at which each vehicle stopped, stop_step (N,)."""

    state: np.ndarray
    rotor: np.ndarray
    rotor_cmd: np.ndarray
    throttle: np.ndarray
    request: np.ndarray
    att_ref: np.ndarray
    wrench: np.ndarray
    saturated: np.ndarray
    status: np.ndarray
    n_rec: np.ndarray
    stop_step: np.ndarray


def allocate_outputs(n: int, n_rows: int, n_steps: int) -> Outputs:
    """The kernel's output arrays for n vehicles and n_rows output rows."""
    return Outputs(
        state=np.full((n, n_rows, NC), np.nan),
        rotor=np.full((n, n_rows, 4), np.nan),
        rotor_cmd=np.full((n, n_rows, 4), np.nan),
        throttle=np.full((n, n_rows, 4), np.nan),
        request=np.full((n, n_rows, 4), np.nan),
        att_ref=np.full((n, n_rows, 4), np.nan),
        wrench=np.full((n, n_rows, 4), np.nan),
        saturated=np.zeros((n, n_rows, 4), dtype=np.uint8),
        status=np.zeros(n, dtype=np.int64),
        n_rec=np.zeros(n, dtype=np.int64),
        stop_step=np.full(n, n_steps, dtype=np.int64),
    )
