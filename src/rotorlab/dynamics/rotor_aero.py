"""Rotor aerodynamics, quadratic body drag (RotorPy's model: Folk et al.) and the ground
effect (Cheeseman and Bennett), docs/model.md section 11, as body force and torque added to
a block's disturbance columns.

Per rotor i at r_i (body axes, from the centre of mass), on its air-relative velocity
v_i = V_b - R^T wind_w + omega_b x r_i [m/s, body axes] and its speed Omega_i >= 0 [rad/s]:

- rotor drag (H-force) and induced inflow: H_i = -Omega_i diag(k_d, k_d, k_z) v_i [N];
- translational lift: + k_h (v_ix^2 + v_iy^2) along body z [N];
- blade flapping: M_flap,i = -k_flap Omega_i (v_i x e_z) = -k_flap Omega_i (v_iy, -v_ix, 0) [N m];
- each rotor's force F_i also acts at r_i: r_i x F_i [N m];
- parasitic drag at the centre of mass: -|v_a| diag(c_Dx, c_Dy, c_Dz) v_a, v_a = V_b - R^T wind_w.

The ground effect multiplies the rotors' thrust and its moments, U1..U3 of
A [(1 - l_i) Omega_i^2], by the gain of :func:`ground_gain`: (gain - 1) U1..U3 is added here.
A rotor with a fault (layout.D_ROTOR_LOSS l_i) gives (1 - l_i) of its terms. The models
take the sum through their body disturbance force and torque (layout.D_FORCE_B,
D_TORQUE_B), so every model feels it as it feels a body disturbance. Compiled only into a
flight shape with aero (rotorlab.sim.codegen): a shape without it has none of this code.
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
    D_ROTOR_LOSS,
    D_WIND_W,
    P_AERO,
    P_GE_FLOOR,
    P_GE_K,
    P_MIX,
    P_ROTOR_POS,
)
from .common import inline, rotation_entries
from .jit import block_jit
from .lane import add_body_wrench, canonical_row_of, dist_of, put_dist, speeds_of
from .trig import sincos


@inline
def ground_gain(z, P, j):
    """Cheeseman and Bennett's ground-effect thrust ratio T_IGE / T_OGE = 1 / (1 - (R / 4 z)^2)
    at height z [m], held below the floor P[P_GE_FLOOR] (R / 2: a gain of 4/3), written
    zc^2 / (zc^2 - (R/4)^2); exactly 1 without ground effect (P[P_GE_K] = 0). zc = max(z, floor)
    is written z + max(floor - Re z, 0) so that a complex z (the complex-step linearisation)
    passes: its slope below the floor is then that of the formula at the floor."""
    zc = z + max(P[P_GE_FLOOR, j] - z.real, 0.0)
    zc2 = zc * zc
    return zc2 / (zc2 - P[P_GE_K, j])


@inline
def air_velocity_b(c, d):
    """The body-axis velocity relative to the air, V_b - R^T wind_w [m/s] (3 scalars), of a
    lane's canonical state c (12-tuple) and disturbance d (ND-tuple)."""
    sf, cf = sincos(c[C_PHI])
    st, ct = sincos(c[C_THETA])
    sp, cp = sincos(c[C_PSI])
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rotation_entries(sf, cf, st, ct, sp, cp)
    wx, wy, wz = d[D_WIND_W], d[D_WIND_W + 1], d[D_WIND_W + 2]
    return (
        c[C_U] - (r00 * wx + r10 * wy + r20 * wz),
        c[C_V] - (r01 * wx + r11 * wy + r21 * wz),
        c[C_W] - (r02 * wx + r12 * wy + r22 * wz),
    )


@inline
def rotor_terms(ax, ay, az, p, q, r, om, keep, P, i, j):
    """(F (3) [N], M (3) [N m]) of rotor i about the centre of mass: its H-force, inflow and
    translational lift acting at r_i, and its flapping moment; ``keep`` = 1 - l_i."""
    k = P_ROTOR_POS + 3 * i
    x, y, z = P[k, j], P[k + 1, j], P[k + 2, j]
    vx = ax + (q * z - r * y)
    vy = ay + (r * x - p * z)
    vz = az + (p * y - q * x)
    s = om * keep
    kd, kz, kh, kf = P[P_AERO, j], P[P_AERO + 1, j], P[P_AERO + 2, j], P[P_AERO + 3, j]
    fx = -s * kd * vx
    fy = -s * kd * vy
    fz = -s * kz * vz + keep * kh * (vx * vx + vy * vy)
    mx = y * fz - z * fy - kf * s * vy
    my = z * fx - x * fz + kf * s * vx
    mz = x * fy - y * fx
    return fx, fy, fz, mx, my, mz


@inline
def lane_wrench(c, w, P, d, j):
    """The rotor-aerodynamics, parasitic-drag and ground-effect body force [N] and torque [N m]
    (6 scalars) of a lane: c its canonical state (12-tuple), w its rotor speeds [rad/s]
    (4-tuple), P (NP, L) the parameters, d its disturbance (ND-tuple: wind, rotor losses)."""
    ax, ay, az = air_velocity_b(c, d)
    p, q, r = c[C_P], c[C_Q], c[C_R]
    speed = np.sqrt(ax * ax + ay * ay + az * az)
    fx = -speed * P[P_AERO + 4, j] * ax
    fy = -speed * P[P_AERO + 5, j] * ay
    fz = -speed * P[P_AERO + 6, j] * az
    # the ground effect's share of the rotors' thrust and moments, (gain - 1) U1..U3
    k0 = 1.0 - d[D_ROTOR_LOSS]
    k1 = 1.0 - d[D_ROTOR_LOSS + 1]
    k2 = 1.0 - d[D_ROTOR_LOSS + 2]
    k3 = 1.0 - d[D_ROTOR_LOSS + 3]
    w0 = w[0] * w[0] * k0
    w1 = w[1] * w[1] * k1
    w2 = w[2] * w[2] * k2
    w3 = w[3] * w[3] * k3
    M = P_MIX
    u0 = 0.0 + P[M, j] * w0 + P[M + 1, j] * w1 + P[M + 2, j] * w2 + P[M + 3, j] * w3
    u1 = 0.0 + P[M + 4, j] * w0 + P[M + 5, j] * w1 + P[M + 6, j] * w2 + P[M + 7, j] * w3
    u2 = 0.0 + P[M + 8, j] * w0 + P[M + 9, j] * w1 + P[M + 10, j] * w2 + P[M + 11, j] * w3
    extra = ground_gain(c[C_Z], P, j) - 1.0
    fz += extra * u0
    mx = extra * u1
    my = extra * u2
    mz = 0.0
    a, b, e, f, g, h = rotor_terms(ax, ay, az, p, q, r, w[0], k0, P, 0, j)
    fx, fy, fz, mx, my, mz = fx + a, fy + b, fz + e, mx + f, my + g, mz + h
    a, b, e, f, g, h = rotor_terms(ax, ay, az, p, q, r, w[1], k1, P, 1, j)
    fx, fy, fz, mx, my, mz = fx + a, fy + b, fz + e, mx + f, my + g, mz + h
    a, b, e, f, g, h = rotor_terms(ax, ay, az, p, q, r, w[2], k2, P, 2, j)
    fx, fy, fz, mx, my, mz = fx + a, fy + b, fz + e, mx + f, my + g, mz + h
    a, b, e, f, g, h = rotor_terms(ax, ay, az, p, q, r, w[3], k3, P, 3, j)
    fx, fy, fz, mx, my, mz = fx + a, fy + b, fz + e, mx + f, my + g, mz + h
    return fx, fy, fz, mx, my, mz


@block_jit
def add_wrench(C, W, P, D, DA):
    """DA (ND, L) = D (ND, L) with the rotor-aerodynamics, parasitic-drag and ground-effect
    body force [N] and torque [N m] added to its D_FORCE_B and D_TORQUE_B rows; C (NC, L) the
    canonical state, W (4, L) the rotor speeds [rad/s], P (NP, L) the parameters."""
    for j in range(C.shape[1]):
        d = dist_of(D, j)
        fx, fy, fz, mx, my, mz = lane_wrench(canonical_row_of(C, j), speeds_of(W, j), P, d, j)
        put_dist(DA, j, add_body_wrench(d, fx, fy, fz, mx, my, mz))
