"""Hybrid H-frame model (lecture eq 38-44): translation in the world frame, rotation in B.

States: x y z [m], phi theta psi [rad], x_dot y_dot z_dot [m/s, world],
p q r [rad/s, body], rotors. Same physics as the body-frame model in other coordinates.
"""

from __future__ import annotations

from ..layout import D_FORCE_B, D_FORCE_W, D_WIND_W, P_DRAG, P_G, P_INV_MASS, S_RATE, S_VEL
from .common import (
    body_rate_dot,
    euler_kinematics,
    euler_trig,
    inline,
    motor_lag,
    rotation_entries,
    rotor_wrench,
)
from .coordinates import canonical_lanes, canonical_of, project_lanes, status_lanes
from .jit import block_jit
from .lane import dist_of, put_state, speeds_of, state_of

#: whether the lane derivative reads the trigonometry of Euler angles (lane_derivative_trig's t)
EULER_TRIG = True


@inline
def translation_world(s, r00, r01, r02, r10, r11, r12, r20, r21, r22, U1, P, d, j):
    """World-frame translation of a lane: (x_dot, y_dot, z_dot, x_dd, y_dd, z_dd) with
    X_w_dd = (R [0, 0, U1] - M g e_z - diag(k1, k2, k3) (X_w_dot - wind_w) + F_w + R F_b) / M.
    """
    inv_m = P[P_INV_MASS, j]
    xd, yd, zd = s[S_VEL], s[S_VEL + 1], s[S_VEL + 2]
    fbx, fby, fbz = d[D_FORCE_B], d[D_FORCE_B + 1], d[D_FORCE_B + 2] + U1
    dgx = -P[P_DRAG, j] * (xd - d[D_WIND_W])
    dgy = -P[P_DRAG + 1, j] * (yd - d[D_WIND_W + 1])
    dgz = -P[P_DRAG + 2, j] * (zd - d[D_WIND_W + 2])
    return (
        xd, yd, zd,
        (r00 * fbx + r01 * fby + r02 * fbz + dgx + d[D_FORCE_W]) * inv_m,
        (r10 * fbx + r11 * fby + r12 * fbz + dgy + d[D_FORCE_W + 1]) * inv_m,
        (r20 * fbx + r21 * fby + r22 * fbz + dgz + d[D_FORCE_W + 2]) * inv_m - P[P_G, j],
    )  # fmt: skip


@inline
def lane_derivative_trig(s, t, u, P, d, j):
    """dX/dt (NX-tuple) of one lane, t the trigonometry of its Euler angles
    (rotorlab.dynamics.common.euler_trig; arguments as rotorlab.dynamics.body.lane_derivative_trig)."""
    wx, wy, wz = s[S_RATE], s[S_RATE + 1], s[S_RATE + 2]
    sf, cf, st, ct, sp, cp = t
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rotation_entries(sf, cf, st, ct, sp, cp)
    U1, U2, U3, U4, obar = rotor_wrench(s, P, d, j)
    x0, x1, x2, v0, v1, v2 = translation_world(s, r00, r01, r02, r10, r11, r12, r20, r21, r22, U1, P, d, j)
    a0, a1, a2, a3 = euler_kinematics(sf, cf, st, ct, wx, wy, wz)
    p0, p1, p2 = body_rate_dot(s, U2, U3, U4, obar, P, d, j)
    m0, m1, m2, m3 = motor_lag(s, u, P, j)
    return x0, x1, x2, a0, a1, a2, a3, v0, v1, v2, p0, p1, p2, m0, m1, m2, m3


@inline
def lane_canonical(s):
    """The canonical 12-state (tuple) of one lane's state s (NX-tuple)."""
    return canonical_of(s, False, True, False)


@block_jit
def derivative(X, U, P, D, OUT):
    """dX/dt of a block (arguments as rotorlab.dynamics.body.derivative)."""
    for j in range(X.shape[1]):
        s = state_of(X, j)
        put_state(OUT, j, lane_derivative_trig(s, euler_trig(s), speeds_of(U, j), P, dist_of(D, j), j))


@block_jit
def to_canonical(X, C):
    """Canonical 12-state C (NC, L) of the block X (NX, L)."""
    canonical_lanes(X, C, False, True, False)


@block_jit
def project(X, P):
    """After a step, in place: the ground where P[P_GROUND] = 1."""
    project_lanes(X, P, False, True)


@block_jit
def status(X, ST):
    """ST (L,) int64: STATUS_DIVERGED or STATUS_SINGULAR where a lane went wrong (others untouched)."""
    status_lanes(X, ST, True)
