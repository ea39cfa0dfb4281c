"""Body-frame Newton-Euler model (lecture eq 35-37), the default.

States: x y z [m], phi theta psi [rad], u v w [m/s, body], p q r [rad/s, body], rotors.
    M (V_b_dot + omega_b x V_b) = F_b,  J omega_b_dot + omega_b x J omega_b = tau_b,
    X_w_dot = R V_b,  Theta_dot = T(Theta) omega_b.
"""

from __future__ import annotations

from ..layout import D_FORCE_B, D_FORCE_W, D_WIND_W, P_DRAG, P_G, P_INV_MASS, P_MASS, S_RATE, S_VEL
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


@inline
def lane_derivative(s, u, P, d, j):
    """dX/dt (NX-tuple) of one lane: s its state (NX-tuple), u its rotor speed commands
    [rad/s] (4-tuple), P (NP, L) the parameters, d its disturbance (ND-tuple): force [N]
    (world, body), torque [N m] (body), wind [m/s] (world), rotor losses."""
    vu, vv, vw = s[S_VEL], s[S_VEL + 1], s[S_VEL + 2]
    wx, wy, wz = s[S_RATE], s[S_RATE + 1], s[S_RATE + 2]
    sf, cf, st, ct, sp, cp = euler_trig(s)
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rotation_entries(sf, cf, st, ct, sp, cp)
    m = P[P_MASS, j]
    inv_m = P[P_INV_MASS, j]
    g = P[P_G, j]
    U1, U2, U3, U4, obar = rotor_wrench(s, P, d, j)
    # world velocity, world force (gravity, drag on the air-relative velocity, disturbance)
    xd = r00 * vu + r01 * vv + r02 * vw
    yd = r10 * vu + r11 * vv + r12 * vw
    zd = r20 * vu + r21 * vv + r22 * vw
    fwx = -P[P_DRAG, j] * (xd - d[D_WIND_W]) + d[D_FORCE_W]
    fwy = -P[P_DRAG + 1, j] * (yd - d[D_WIND_W + 1]) + d[D_FORCE_W + 1]
    fwz = -m * g - P[P_DRAG + 2, j] * (zd - d[D_WIND_W + 2]) + d[D_FORCE_W + 2]
    # into body axes (R^T), plus thrust and body disturbance
    fbx = r00 * fwx + r10 * fwy + r20 * fwz + d[D_FORCE_B]
    fby = r01 * fwx + r11 * fwy + r21 * fwz + d[D_FORCE_B + 1]
    fbz = r02 * fwx + r12 * fwy + r22 * fwz + d[D_FORCE_B + 2] + U1
    a0, a1, a2, a3 = euler_kinematics(sf, cf, st, ct, wx, wy, wz)
    p0, p1, p2 = body_rate_dot(s, U2, U3, U4, obar, P, d, j)
    m0, m1, m2, m3 = motor_lag(s, u, P, j)
    return (
        xd, yd, zd, a0, a1, a2, a3,
        fbx * inv_m - (wy * vw - wz * vv), fby * inv_m - (wz * vu - wx * vw),
        fbz * inv_m - (wx * vv - wy * vu),
        p0, p1, p2, m0, m1, m2, m3,
    )  # fmt: skip


@inline
def lane_canonical(s):
    """The canonical 12-state (tuple) of one lane's state s (NX-tuple)."""
    return canonical_of(s, False, False, False)


@block_jit
def derivative(X, U, P, D, OUT):
    """dX/dt of a block: X (NX, L) states, U (4, L) rotor speed commands [rad/s],
    P (NP, L) parameters, D (ND, L) disturbance force [N] (world, body), torque [N m]
    (body) and wind [m/s] (world); writes OUT (NX, L)."""
    for j in range(X.shape[1]):
        put_state(OUT, j, lane_derivative(state_of(X, j), speeds_of(U, j), P, dist_of(D, j), j))


@block_jit
def to_canonical(X, C):
    """Canonical 12-state C (NC, L) of the block X (NX, L)."""
    canonical_lanes(X, C, False, False, False)


@block_jit
def project(X, P):
    """After a step, in place: the ground where P[P_GROUND] = 1."""
    project_lanes(X, P, False, False)


@block_jit
def status(X, ST):
    """ST (L,) int64: STATUS_DIVERGED or STATUS_SINGULAR where a lane went wrong (others untouched)."""
    status_lanes(X, ST, True)
