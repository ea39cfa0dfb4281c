"""Position references for the position controllers: waypoints, circle, lissajous, minimum snap.

A scenario file gives the reference as a table with a ``kind`` key, e.g. in TOML::

    [trajectory]
    kind = "circle"
    centre_m = [0.0, 0.0, 1.0]
    radius_m = 1.0
    period_s = 4.0
    ramp_s = 2.0
    yaw = { mode = "follow" }

or, for a minimum-snap path through timed points::

    [trajectory]
    kind = "minimum-snap"
    points = [ { t_s = 0, x_m = 0, y_m = 0, z_m = 1 },
               { t_s = 2, x_m = 1, y_m = 0, z_m = 1 },
               { t_s = 4, x_m = 1, y_m = 1, z_m = 1.5 } ]

Every spec has :meth:`sample`, vectorised over a time grid ``t_s`` (s, shape ``(K,)``),
returning a :class:`TrajectorySample` of world-frame position, velocity and acceleration
(z up) plus yaw and yaw rate. Derivatives are analytic wherever the trajectory is.

Conventions, for every kind:

* SI inside (m, s, rad); only keys ending in ``_deg`` / ``_deg_s`` are degrees, converted
  with :mod:`rotorlab.units`.
* Before the first time (``start_s``, or the first waypoint's ``t_s``) the start point is
  held with zero derivatives; waypoint kinds hold the last point with zero derivatives for
  ``t >= t_last`` (the interpolant is used on ``[t_first, t_last)``).
* ``yaw`` is a continuous angle (never wrapped to (-pi, pi]): controllers wrap the error.

Yaw modes (``yaw = {...}``, default ``{ mode = "fixed", psi_deg = 0 }``):

* ``fixed``: ``psi_deg`` at all times, zero rate.
* ``follow``: the heading of the horizontal velocity, ``atan2(vy, vx)``. Where the
  horizontal speed is below
  :data:`~rotorlab.scenario.trajectory.base.FOLLOW_MIN_SPEED_M_S` the last heading is
  held (the grid is scanned in time order); before the first moving sample the first moving
  heading is used, and ``psi_deg`` (default 0) only if nothing moves on the grid. The
  heading is unwrapped along the grid; the rate is the exact derivative of that angle,
  ``(vx ay - vy ax) / (vx^2 + vy^2)``, and zero where the heading is held. Being a hold,
  this mode depends on the grid: sample the whole grid at once.
* ``rate``: ``psi_deg + rate_deg_s * (t - t_first)`` while the trajectory runs
  (``t_first <= t < t_last``; circle and lissajous never end), held outside.

Waypoint kinds accept ``psi_deg`` on their points (all points or none); when given it
overrides ``yaw`` and is interpolated exactly like the positions.

Validation (pydantic ``ValidationError`` naming the key): unknown keys, booleans or
strings for numbers, non-finite numbers, non-positive radius/period/frequencies, negative
ramps, waypoint times not strictly increasing, fewer than 2 points for ``cubic`` and
``minimum-snap`` (1 for ``hold``/``linear``), ``psi_deg`` on some points only.
"""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import ConfigDict, Field, TypeAdapter

from .minimum_snap import MinimumSnap
from .periodic import Circle, Lissajous
from .waypoints import Waypoints

#: Any trajectory spec, discriminated by its ``kind`` key; usable as a pydantic field type.
TrajectoryField = Annotated[Waypoints | Circle | Lissajous | MinimumSnap, Field(discriminator="kind")]
#: Alias of :data:`TrajectoryField` for annotations in code.
Trajectory = TrajectoryField

_TRAJECTORY_ADAPTER: TypeAdapter[Any] = TypeAdapter(TrajectoryField, config=ConfigDict(title="trajectory"))


def parse_trajectory(data: Any) -> Trajectory:
    """Validate plain data (a dict from TOML) into a trajectory spec.

    Raises ``pydantic.ValidationError`` on bad input; the error locations name the
    offending key.
    """
    return _TRAJECTORY_ADAPTER.validate_python(data)
