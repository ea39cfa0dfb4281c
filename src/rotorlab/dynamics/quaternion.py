"""Quaternion model: the body-frame physics with a scalar-first quaternion attitude.

States: x y z [m], q0..q3, u v w [m/s, body], p q r [rad/s, body], rotors. No gimbal
lock; the kernel renormalises q after every step.
"""

from __future__ import annotations

from ..layout import (
    D_FORCE_B,
    D_FORCE_W,
    D_WIND_W,
    P_DRAG,
    P_G,
    P_INV_MASS,
    P_MASS,
    S_ATT,
    S_RATE,
    S_VEL,
)
from .common import body_rate_dot, inline, motor_lag, quaternion_entries, rotor_wrench
from .coordinates import canonical_lanes, canonical_of, project_lanes, status_lanes
from .jit import block_jit
from .lane import dist_of, put_state, speeds_of, state_of


@inline
def lane_derivative(s, u, P, d, j):
    """dX/dt (NX-tuple) of one lane (arguments as rotorlab.dynamics.body.lane_derivative)."""
    q0, q1, q2, q3 = s[S_ATT], s[S_ATT + 1], s[S_ATT + 2], s[S_ATT + 3]
    vu, vv, vw = s[S_VEL], s[S_VEL + 1], s[S_VEL + 2]
    wx, wy, wz = s[S_RATE], s[S_RATE + 1], s[S_RATE + 2]
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = quaternion_entries(q0, q1, q2, q3)
    m = P[P_MASS, j]
    inv_m = P[P_INV_MASS, j]
    U1, U2, U3, U4, obar = rotor_wrench(s, P, d, j)
    xd = r00 * vu + r01 * vv + r02 * vw
    yd = r10 * vu + r11 * vv + r12 * vw
    zd = r20 * vu + r21 * vv + r22 * vw
    fwx = -P[P_DRAG, j] * (xd - d[D_WIND_W]) + d[D_FORCE_W]
    fwy = -P[P_DRAG + 1, j] * (yd - d[D_WIND_W + 1]) + d[D_FORCE_W + 1]
    fwz = -m * P[P_G, j] - P[P_DRAG + 2, j] * (zd - d[D_WIND_W + 2]) + d[D_FORCE_W + 2]
    fbx = r00 * fwx + r10 * fwy + r20 * fwz + d[D_FORCE_B]
    fby = r01 * fwx + r11 * fwy + r21 * fwz + d[D_FORCE_B + 1]
    fbz = r02 * fwx + r12 * fwy + r22 * fwz + d[D_FORCE_B + 2] + U1
    p0, p1, p2 = body_rate_dot(s, U2, U3, U4, obar, P, d, j)
    m0, m1, m2, m3 = motor_lag(s, u, P, j)
    return (
        xd, yd, zd,
        0.5 * (-q1 * wx - q2 * wy - q3 * wz), 0.5 * (q0 * wx + q2 * wz - q3 * wy),
        0.5 * (q0 * wy + q3 * wx - q1 * wz), 0.5 * (q0 * wz + q1 * wy - q2 * wx),
        fbx * inv_m - (wy * vw - wz * vv), fby * inv_m - (wz * vu - wx * vw),
        fbz * inv_m - (wx * vv - wy * vu),
        p0, p1, p2, m0, m1, m2, m3,
    )  # fmt: skip


@inline
def lane_canonical(s):
    """The canonical 12-state (tuple) of one lane's state s (NX-tuple)."""
    return canonical_of(s, True, False, False)


@block_jit
def derivative(X, U, P, D, OUT):
    """dX/dt of a block (arguments as rotorlab.dynamics.body.derivative)."""
    for j in range(X.shape[1]):
        put_state(OUT, j, lane_derivative(state_of(X, j), speeds_of(U, j), P, dist_of(D, j), j))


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
