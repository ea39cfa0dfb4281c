"""Simplified model (lecture eq 45): Euler accelerations taken as J^-1 U directly.

States: x y z [m], phi theta psi [rad], x_dot y_dot z_dot [m/s, world],
phi_dot theta_dot psi_dot [rad/s], rotors. Gyroscopic and Coriolis terms are dropped;
the drag option acts as in lecture eq 52 (corrected).
"""

from __future__ import annotations

from ..layout import D_TORQUE_B, P_ARM, P_DRAG, S_RATE
from .common import euler_trig, inline, inverse_inertia, motor_lag, rotation_entries, rotor_wrench
from .coordinates import canonical_lanes, canonical_of, project_lanes, status_lanes
from .hybrid import translation_world
from .jit import block_jit
from .lane import dist_of, put_state, speeds_of, state_of

#: whether the lane derivative reads the trigonometry of Euler angles (lane_derivative_trig's t)
EULER_TRIG = True


@inline
def euler_acceleration(s, U2, U3, U4, P, d, j):
    """(phi_dd, theta_dd, psi_dd) = J^-1 (U + tau_drag(Theta_dot) + tau_dist) of a lane."""
    fd, td, pd = s[S_RATE], s[S_RATE + 1], s[S_RATE + 2]
    L = P[P_ARM, j]
    dx = -P[P_DRAG + 3, j] * L * fd
    dy = -P[P_DRAG + 4, j] * L * td
    dz = -P[P_DRAG + 5, j] * pd
    tb = D_TORQUE_B
    return inverse_inertia(U2 + dx + d[tb], U3 + dy + d[tb + 1], U4 + dz + d[tb + 2], P, j)


@inline
def euler_rates_and_motors(s, u, U2, U3, U4, P, d, j):
    """The rows of the models with Euler rates after translation: attitude (the Euler rates
    themselves, the fourth slot zero), Euler accelerations and motors (11 values)."""
    fd, td, pd = s[S_RATE], s[S_RATE + 1], s[S_RATE + 2]
    e0, e1, e2 = euler_acceleration(s, U2, U3, U4, P, d, j)
    m0, m1, m2, m3 = motor_lag(s, u, P, j)
    return fd, td, pd, 0.0 * fd, e0, e1, e2, m0, m1, m2, m3


@inline
def lane_derivative_trig(s, t, u, P, d, j):
    """dX/dt (NX-tuple) of one lane, t the trigonometry of its Euler angles
    (rotorlab.dynamics.common.euler_trig; arguments as rotorlab.dynamics.body.lane_derivative_trig)."""
    sf, cf, st, ct, sp, cp = t
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rotation_entries(sf, cf, st, ct, sp, cp)
    U1, U2, U3, U4, _ = rotor_wrench(s, P, d, j)
    x0, x1, x2, v0, v1, v2 = translation_world(s, r00, r01, r02, r10, r11, r12, r20, r21, r22, U1, P, d, j)
    a0, a1, a2, a3, e0, e1, e2, m0, m1, m2, m3 = euler_rates_and_motors(s, u, U2, U3, U4, P, d, j)
    return x0, x1, x2, a0, a1, a2, a3, v0, v1, v2, e0, e1, e2, m0, m1, m2, m3


@inline
def lane_canonical(s):
    """The canonical 12-state (tuple) of one lane's state s (NX-tuple)."""
    return canonical_of(s, False, True, True)


@block_jit
def derivative(X, U, P, D, OUT):
    """dX/dt of a block (arguments as rotorlab.dynamics.body.derivative)."""
    for j in range(X.shape[1]):
        s = state_of(X, j)
        put_state(OUT, j, lane_derivative_trig(s, euler_trig(s), speeds_of(U, j), P, dist_of(D, j), j))


@block_jit
def to_canonical(X, C):
    """Canonical 12-state C (NC, L) of the block X (NX, L)."""
    canonical_lanes(X, C, False, True, True)


@block_jit
def project(X, P):
    """After a step, in place: the ground where P[P_GROUND] = 1."""
    project_lanes(X, P, False, True)


@block_jit
def status(X, ST):
    """ST (L,) int64: STATUS_DIVERGED or STATUS_SINGULAR where a lane went wrong (others untouched)."""
    status_lanes(X, ST, True)
