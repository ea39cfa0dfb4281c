"""Body-frame Newton-Euler model (lecture eq 35-37), the default.

States: x y z [m], phi theta psi [rad], u v w [m/s, body], p q r [rad/s, body], rotors.
    M (V_b_dot + omega_b x V_b) = F_b,  J omega_b_dot + omega_b x J omega_b = tau_b,
    X_w_dot = R V_b,  Theta_dot = T(Theta) omega_b.
"""

from __future__ import annotations

from ..layout import S_RATE
from .common import (
    body_frame_translation,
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
def lane_derivative_trig(s, t, u, P, d, j):
    """dX/dt (NX-tuple) of one lane, t the trigonometry of its Euler angles
    (rotorlab.dynamics.common.euler_trig): s its state (NX-tuple), u its rotor speed commands
    [rad/s] (4-tuple), P (NP, L) the parameters, d its disturbance (ND-tuple): force [N]
    (world, body), torque [N m] (body), wind [m/s] (world), rotor losses."""
    wx, wy, wz = s[S_RATE], s[S_RATE + 1], s[S_RATE + 2]
    sf, cf, st, ct, sp, cp = t
    R = rotation_entries(sf, cf, st, ct, sp, cp)
    U1, U2, U3, U4, obar = rotor_wrench(s, P, d, j)
    x0, x1, x2, v0, v1, v2 = body_frame_translation(R, s, U1, P, d, j)
    a0, a1, a2, a3 = euler_kinematics(sf, cf, st, ct, wx, wy, wz)
    p0, p1, p2 = body_rate_dot(s, U2, U3, U4, obar, P, d, j)
    m0, m1, m2, m3 = motor_lag(s, u, P, j)
    return x0, x1, x2, a0, a1, a2, a3, v0, v1, v2, p0, p1, p2, m0, m1, m2, m3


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
        s = state_of(X, j)
        put_state(OUT, j, lane_derivative_trig(s, euler_trig(s), speeds_of(U, j), P, dist_of(D, j), j))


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
