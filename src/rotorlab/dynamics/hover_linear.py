"""Hover-linear model (lecture eq 46): small angles, psi = 0, U1 near M g.

    x_dd = g theta,  y_dd = -g phi,  z_dd = -g + U1 / M,  Theta_dd = J^-1 U

plus the drag of lecture eq 52 (corrected) and disturbances taken in world axes
(R = I at this linearisation). States as the simplified model.
"""

from __future__ import annotations

from ..layout import D_FORCE_B, D_FORCE_W, D_WIND_W, P_DRAG, P_G, P_INV_MASS, S_ATT, S_VEL
from .common import NO_TRIG, inline, rotor_wrench
from .coordinates import canonical_lanes, canonical_of, project_lanes, status_lanes
from .jit import block_jit
from .lane import dist_of, put_state, speeds_of, state_of
from .simplified import euler_rates_and_motors

#: whether the lane derivative reads the trigonometry of Euler angles (lane_derivative_trig's t)
EULER_TRIG = False


@inline
def lane_derivative_trig(s, t, u, P, d, j):
    """dX/dt (NX-tuple) of one lane (arguments as rotorlab.dynamics.body.lane_derivative_trig;
    this model reads no Euler angles, and t is not used)."""
    inv_m = P[P_INV_MASS, j]
    g = P[P_G, j]
    U1, U2, U3, U4, _ = rotor_wrench(s, P, d, j)
    xd, yd, zd = s[S_VEL], s[S_VEL + 1], s[S_VEL + 2]
    dgx = -P[P_DRAG, j] * (xd - d[D_WIND_W])
    dgy = -P[P_DRAG + 1, j] * (yd - d[D_WIND_W + 1])
    dgz = -P[P_DRAG + 2, j] * (zd - d[D_WIND_W + 2])
    v0 = g * s[S_ATT + 1] + (dgx + d[D_FORCE_W] + d[D_FORCE_B]) * inv_m
    v1 = -g * s[S_ATT] + (dgy + d[D_FORCE_W + 1] + d[D_FORCE_B + 1]) * inv_m
    v2 = -g + (U1 + dgz + d[D_FORCE_W + 2] + d[D_FORCE_B + 2]) * inv_m
    a0, a1, a2, a3, e0, e1, e2, m0, m1, m2, m3 = euler_rates_and_motors(s, u, U2, U3, U4, P, d, j)
    return xd, yd, zd, a0, a1, a2, a3, v0, v1, v2, e0, e1, e2, m0, m1, m2, m3


@inline
def lane_canonical(s):
    """The canonical 12-state (tuple) of one lane's state s (NX-tuple)."""
    return canonical_of(s, False, True, True)


@block_jit
def derivative(X, U, P, D, OUT):
    """dX/dt of a block (arguments as rotorlab.dynamics.body.derivative)."""
    for j in range(X.shape[1]):
        put_state(OUT, j, lane_derivative_trig(state_of(X, j), NO_TRIG, speeds_of(U, j), P, dist_of(D, j), j))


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
