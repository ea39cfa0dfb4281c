"""Quaternion model: the body-frame physics with a scalar-first quaternion attitude.

States: x y z [m], q0..q3, u v w [m/s, body], p q r [rad/s, body], rotors. No gimbal
lock; the kernel renormalises q after every step.
"""

from __future__ import annotations

from ..layout import S_ATT, S_RATE
from .common import (
    NO_TRIG,
    body_frame_translation,
    body_rate_dot,
    inline,
    motor_lag,
    quaternion_entries,
    rotor_wrench,
)
from .coordinates import canonical_lanes, canonical_of, project_lanes, status_lanes
from .jit import block_jit
from .lane import dist_of, put_state, speeds_of, state_of

#: whether the lane derivative reads the trigonometry of Euler angles (lane_derivative_trig's t)
EULER_TRIG = False


@inline
def lane_derivative_trig(s, t, u, P, d, j):
    """dX/dt (NX-tuple) of one lane (arguments as rotorlab.dynamics.body.lane_derivative_trig;
    this model reads no Euler angles, and t is not used)."""
    q0, q1, q2, q3 = s[S_ATT], s[S_ATT + 1], s[S_ATT + 2], s[S_ATT + 3]
    wx, wy, wz = s[S_RATE], s[S_RATE + 1], s[S_RATE + 2]
    R = quaternion_entries(q0, q1, q2, q3)
    U1, U2, U3, U4, obar = rotor_wrench(s, P, d, j)
    x0, x1, x2, v0, v1, v2 = body_frame_translation(R, s, U1, P, d, j)
    p0, p1, p2 = body_rate_dot(s, U2, U3, U4, obar, P, d, j)
    m0, m1, m2, m3 = motor_lag(s, u, P, j)
    return (
        x0, x1, x2,
        0.5 * (-q1 * wx - q2 * wy - q3 * wz), 0.5 * (q0 * wx + q2 * wz - q3 * wy),
        0.5 * (q0 * wy + q3 * wx - q1 * wz), 0.5 * (q0 * wz + q1 * wy - q2 * wx),
        v0, v1, v2, p0, p1, p2, m0, m1, m2, m3,
    )  # fmt: skip


@inline
def lane_canonical(s):
    """The canonical 12-state (tuple) of one lane's state s (NX-tuple)."""
    return canonical_of(s, True, False, False)


@block_jit
def derivative(X, U, P, D, OUT):
    """dX/dt of a block (arguments as rotorlab.dynamics.body.derivative)."""
    for j in range(X.shape[1]):
        put_state(OUT, j, lane_derivative_trig(state_of(X, j), NO_TRIG, speeds_of(U, j), P, dist_of(D, j), j))


@block_jit
def to_canonical(X, C):
    """Canonical 12-state C (NC, L) of the block X (NX, L)."""
    canonical_lanes(X, C, True, False, False)


@block_jit
def project(X, P):
    """After a step, in place: unit quaternion, the ground where P[P_GROUND] = 1."""
    project_lanes(X, P, True, False)


@block_jit
def status(X, ST):
    """ST (L,) int64: STATUS_DIVERGED where a lane went wrong (others untouched)."""
    status_lanes(X, ST, False)
