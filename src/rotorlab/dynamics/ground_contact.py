"""A compliant floor at z = 0: a Kelvin-Voigt spring-damper normal force and regularised
Coulomb friction at each of the vehicle's contact points (docs/model.md section 11), as body
force and torque added to a block's disturbance columns.

Contact point i sits at r_i (body axes, from the centre of mass; layout.P_CONTACT_POS, used
where P_CONTACT_ON is 1). With R the attitude (body to world) and the canonical state:

- its height z_i = z + (R r_i)_z [m] and world velocity v_i = R (V_b + omega_b x r_i) [m/s];
- its penetration d_i = max(0, -z_i) [m], at the rate d_i_dot = -v_iz;
- the normal force (world z) N_i = max(0, k d_i + c d_i_dot) where d_i > 0, else 0 [N]: it
  pushes, never pulls (k [N/m], c [N s/m] per point: P_CONTACT_K, P_CONTACT_C);
- the friction (world x, y) F_t,i = -mu N_i (v_ix, v_iy) / sqrt(v_ix^2 + v_iy^2 + eps^2) [N]:
  Coulomb's mu N_i against the slip, made smooth near zero slip with the slip speed eps
  (P_CONTACT_MU, P_CONTACT_EPS), so that RK4 integrates it;
- the force F_i = (F_t,i, N_i) acts at r_i: body force R^T F_i and torque r_i x R^T F_i [N m].

The models take the sum through their body disturbance force and torque (layout.D_FORCE_B,
D_TORQUE_B), so every model feels the floor as it feels a body disturbance. Compiled only
into a flight shape with contact (rotorlab.sim.codegen): a shape without it has none of this
code.
"""

from __future__ import annotations

import numpy as np

from ..layout import (
    C_P,
    C_PHI,
    C_PSI,
    C_Q,
    C_R,
    C_THETA,
    C_U,
    C_V,
    C_W,
    C_Z,
    MAX_CONTACT_POINTS,
    P_CONTACT_C,
    P_CONTACT_EPS,
    P_CONTACT_K,
    P_CONTACT_MU,
    P_CONTACT_ON,
    P_CONTACT_POS,
)
from .common import inline, rotation_entries
from .jit import block_jit
from .lane import add_body_wrench, canonical_row_of, dist_of, put_dist
from .trig import sincos


@inline
def lane_wrench(c, P, j):
    """The floor's contact force [N] and torque [N m], body axes (6 scalars), of a lane: c its
    canonical state (12-tuple), P (NP, L) the parameters (layout.P_CONTACT_*)."""
    sf, cf = sincos(c[C_PHI])
    st, ct = sincos(c[C_THETA])
    sp, cp = sincos(c[C_PSI])
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rotation_entries(sf, cf, st, ct, sp, cp)
    z = c[C_Z]
    u, v, w = c[C_U], c[C_V], c[C_W]
    p, q, r = c[C_P], c[C_Q], c[C_R]
    k, damping = P[P_CONTACT_K, j], P[P_CONTACT_C, j]
    mu, eps2 = P[P_CONTACT_MU, j], P[P_CONTACT_EPS, j] * P[P_CONTACT_EPS, j]
    fx = 0.0
    fy = 0.0
    fz = 0.0
    mx = 0.0
    my = 0.0
    mz = 0.0
    for i in range(MAX_CONTACT_POINTS):
        o = P_CONTACT_POS + 3 * i
        x_, y_, z_ = P[o, j], P[o + 1, j], P[o + 2, j]
        height = z + r20 * x_ + r21 * y_ + r22 * z_
        # the point's velocity, body then world axes
        bx = u + (q * z_ - r * y_)
        by = v + (r * x_ - p * z_)
        bz = w + (p * y_ - q * x_)
        vx = r00 * bx + r01 * by + r02 * bz
        vy = r10 * bx + r11 * by + r12 * bz
        vz = r20 * bx + r21 * by + r22 * bz
        push = max(-k * height - damping * vz, 0.0)  # k d + c d_dot, d = -height, never pulling
        normal = P[P_CONTACT_ON + i, j] * (push if height < 0.0 else 0.0)
        slip = mu * normal / np.sqrt(vx * vx + vy * vy + eps2)
        wx = -slip * vx
        wy = -slip * vy
        # the world force (wx, wy, normal) in body axes, and its moment about the centre of mass
        ex = r00 * wx + r10 * wy + r20 * normal
        ey = r01 * wx + r11 * wy + r21 * normal
        ez = r02 * wx + r12 * wy + r22 * normal
        fx += ex
        fy += ey
        fz += ez
        mx += y_ * ez - z_ * ey
        my += z_ * ex - x_ * ez
        mz += x_ * ey - y_ * ex
    return fx, fy, fz, mx, my, mz


@block_jit
def add_wrench(C, P, D, DC):
    """DC (ND, L) = D (ND, L) with the floor's contact force [N] and torque [N m], body axes,
    added to its D_FORCE_B and D_TORQUE_B rows; C (NC, L) the canonical state, P (NP, L) the
    parameters (layout.P_CONTACT_*). D and DC must be distinct arrays."""
    for j in range(C.shape[1]):
        d = dist_of(D, j)
        fx, fy, fz, mx, my, mz = lane_wrench(canonical_row_of(C, j), P, j)
        put_dist(DC, j, add_body_wrench(d, fx, fy, fz, mx, my, mz))
