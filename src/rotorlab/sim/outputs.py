"""The kernel's outputs and its sensor inputs, each one structure of arrays (a NamedTuple numba
passes as one value)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..layout import NC, NI, NSENSORS, NX
from .memory import carve


class Outputs(NamedTuple):
    """Per vehicle (N) and output row (R): canonical state (N, R, NC), rotor speeds,
    rotor speed commands [rad/s], throttle [%] (NaN when not a throttle mode), the
    motor-stage request, the inner-loop references, the wrench U [N, N m] of the rotor
    speeds (all (N, R, 4)), saturation flags (N, R, 4) uint8; status (N,), rows written
    n_rec (N,), the step at which each vehicle stopped, stop_step (N,), the held sensor
    readings (N, R, NH) (rotorlab.layout.SENSOR_READINGS; (N, R, 0) without sensors), and
    where each flight ended: its state x_end (N, NX) in the model's coordinates and its
    controller state integ_end (N, NI), taken before the controller's update at the last
    step, so that a flight started from them goes on as if it had not stopped (a vehicle
    that diverged holds its start there); the estimate (N, R, NEO)
    (rotorlab.layout.ESTIMATE_OUTPUTS; (N, R, 0) without an estimator); the battery (N, R, NBO)
    (rotorlab.layout.BATTERY_OUTPUTS; (N, R, 0) without a battery); and, where asked for
    (allocate_outputs' ``sensor_state``), the sensors' and the estimator's rows at the same
    instant as x_end, sb_end (N, NB), hold_end (N, NH), e_end (N, NE) (else (0, 0) each),
    which a flight handed back as SensorInputs' sb0, hold0, e0 goes on from."""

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
    sensors: np.ndarray
    x_end: np.ndarray
    integ_end: np.ndarray
    estimate: np.ndarray
    battery: np.ndarray
    sb_end: np.ndarray
    hold_end: np.ndarray
    e_end: np.ndarray


class SensorInputs(NamedTuple):
    """The sensors of a batch: params (N or 1, NSP) (rotorlab.layout.SENSOR_PARAMS), seed
    (N or 1,) uint64 per vehicle, every (NSENSORS,) int64 plant steps per sample of each
    sensor (0: off), delay (NSENSORS,) int64 plant steps of latency (the GPS's; 0 for the
    others), est (N or 1, NEP) the estimator's settings per vehicle
    (rotorlab.layout.EST_PARAMS; (1, 0) without an estimator). The sensor-free shape gets
    :func:`no_sensors`.

    A flight that goes on from another: step0 (1,) int64 the sensors' clock at the
    flight's first step (the plant steps flown before it; the sample schedule, the GPS
    fixes and the estimator count from it), and sb0 (N, NB), hold0 (N, NH), e0 (N, NE) the
    rows it starts from (the previous flight's Outputs.sb_end, hold_end, e_end; (0, 0): a
    fresh start). k0 (N or 1, NSENSORS) int64: the samples each sensor of each vehicle took
    before its noise stream's start (its draws are those of sample k - k0), so that an
    environment's episode draws from its own start whatever the clock; zeros elsewhere."""

    params: np.ndarray
    seed: np.ndarray
    every: np.ndarray
    delay: np.ndarray
    est: np.ndarray
    step0: np.ndarray = np.zeros(1, dtype=np.int64)
    sb0: np.ndarray = np.zeros((0, 0))
    hold0: np.ndarray = np.zeros((0, 0))
    e0: np.ndarray = np.zeros((0, 0))
    k0: np.ndarray = np.zeros((1, NSENSORS), dtype=np.int64)


def no_sensors() -> SensorInputs:
    """The sensor inputs of a flight without sensors (nothing is read from them)."""
    none = np.zeros(NSENSORS, dtype=np.int64)
    return SensorInputs(np.zeros((1, 0)), np.zeros(1, dtype=np.uint64), none, none.copy(), np.zeros((1, 0)))


#: the Outputs arrays the kernel's record_row writes whole (every column of every row it records)
ROW_ARRAYS = ("state", "rotor", "rotor_cmd", "throttle", "request", "att_ref", "wrench", "saturated")


def allocate_outputs(n: int, n_rows: int, n_steps: int, n_sensor_cols: int = 0, n_estimate_cols: int = 0,
                     n_battery_cols: int = 0, sensor_state: tuple[int, int, int] | None = None,
                     blank: bool = True) -> Outputs:  # fmt: skip
    """The kernel's output arrays for n vehicles and n_rows output rows (n_sensor_cols: NH
    with sensors, else 0; n_estimate_cols: NEO with an estimator, else 0; n_battery_cols: NBO
    with a battery, else 0; sensor_state: the kernel's (NB, NH, NE) to keep the sensors' and
    the estimator's rows at the end, None: not kept). The rows come blank (NaN; saturation
    flags 0); ``blank=False`` leaves those of :data:`ROW_ARRAYS` unset, for a caller that
    blanks what the flight did not write afterwards (:func:`blank_unwritten`) instead of
    writing every row twice. The arrays of rows lie in one block of memory
    (rotorlab.sim.memory.carve: huge pages where a flight's rows fill them)."""
    nb, nh, ne = sensor_state if sensor_state is not None else (0, 0, 0)
    m = n if sensor_state is not None else 0
    widths = {"state": NC, "rotor": 4, "rotor_cmd": 4, "throttle": 4, "request": 4, "att_ref": 4,
              "wrench": 4, "saturated": 4, "sensors": n_sensor_cols, "estimate": n_estimate_cols,
              "battery": n_battery_cols}  # fmt: skip
    rows = carve({name: ((n, n_rows, k), np.uint8 if name == "saturated" else float)
                  for name, k in widths.items()})  # fmt: skip
    for name, a in rows.items():
        if blank or name not in ROW_ARRAYS:
            a[...] = 0 if a.dtype == np.uint8 else np.nan
    return Outputs(
        **{name: rows[name] for name in ROW_ARRAYS},
        status=np.zeros(n, dtype=np.int64),
        n_rec=np.zeros(n, dtype=np.int64),
        stop_step=np.full(n, n_steps, dtype=np.int64),
        sensors=rows["sensors"],
        x_end=np.full((n, NX), np.nan),
        integ_end=np.full((n, NI), np.nan),
        estimate=rows["estimate"],
        battery=rows["battery"],
        sb_end=np.full((m, nb), np.nan),
        hold_end=np.full((m, nh), np.nan),
        e_end=np.full((m, ne), np.nan),
    )


def blank_unwritten(out: Outputs) -> None:
    """Blank (NaN; saturation flags 0) the rows of :data:`ROW_ARRAYS` at or after a vehicle's
    n_rec: those of outputs allocated with ``blank=False`` that its flight did not write (it
    stopped, or was interrupted)."""
    n_rows = out.state.shape[1]
    short = np.flatnonzero(out.n_rec < n_rows)
    if short.size == 0:
        return
    unwritten = np.arange(n_rows)[None, :] >= out.n_rec[short, None]  # (S, R)
    for name in ROW_ARRAYS:
        a = getattr(out, name)
        part = a[short]
        part[unwritten] = 0 if a.dtype == np.uint8 else np.nan
        a[short] = part
