"""Terms every model shares, for one vehicle (lane j) of a block of vehicles.

A block holds L vehicles column-wise: state X (NX, L), rotor speed commands U (4, L),
parameters P (NP, L), disturbances D (ND, L) (slots of :mod:`rotorlab.layout`). The
models' lane derivatives take one lane's state s (NX-tuple), commands u (4-tuple) and
disturbance d (ND-tuple) (rotorlab.dynamics.lane) with the parameter block P and the lane
j; these helpers are inlined into them, and they into a loop over the lanes, so that it
runs in SIMD lanes: no allocation, no calls into the C library, no branches on the data.
Each returns scalars.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..layout import (
    C_PHI,
    C_PSI,
    C_THETA,
    C_U,
    C_V,
    C_W,
    D_FORCE_B,
    D_FORCE_W,
    D_ROTOR_LOSS,
    D_TORQUE_B,
    D_WIND_W,
    P_ARM,
    P_DRAG,
    P_G,
    P_INV_MASS,
    P_INV_TAU,
    P_J,
    P_JINV,
    P_JTP,
    P_MASS,
    P_MIX,
    P_SPIN,
    S_ATT,
    S_RATE,
    S_ROTOR,
    S_VEL,
)
from .trig import rotate_trig, sincos

inline = njit(cache=True, inline="always")

TWO_PI = 2.0 * np.pi


@inline
def wrap_angle(a):
    """Angle wrapped to [-pi, pi) rad (branch-free: it vectorises)."""
    b = a + np.pi
    return b - TWO_PI * np.floor(b / TWO_PI) - np.pi


@inline
def clip(v, lim):
    """v limited to [-lim, lim]."""
    return min(max(v, -lim), lim)


@inline
def euler_trig(s):
    """(sin phi, cos phi, sin theta, cos theta, sin psi, cos psi) of a lane state s."""
    sf, cf = sincos(s[S_ATT])
    st, ct = sincos(s[S_ATT + 1])
    sp, cp = sincos(s[S_ATT + 2])
    return sf, cf, st, ct, sp, cp


#: the trigonometry argument of a model that reads no Euler angles (its lane_derivative_trig's t)
NO_TRIG = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


@inline
def stage_trig(t, k, a):
    """The Euler angles' trigonometry (as :func:`euler_trig`) of an RK4 stage s + a k, from t,
    that of s, by angle addition (rotorlab.dynamics.trig.rotate_trig), and the largest of the
    three angle increments |a k[S_ATT + i]| [rad]: the addition holds to a rounding or two
    while that is at most rotorlab.dynamics.trig.SMALL_ANGLE_RAD."""
    d0 = a * k[S_ATT]
    d1 = a * k[S_ATT + 1]
    d2 = a * k[S_ATT + 2]
    sf, cf = rotate_trig(t[0], t[1], d0)
    st, ct = rotate_trig(t[2], t[3], d1)
    sp, cp = rotate_trig(t[4], t[5], d2)
    return (sf, cf, st, ct, sp, cp), max(abs(d0), max(abs(d1), abs(d2)))


@inline
def rotation_entries(sf, cf, st, ct, sp, cp):
    """The nine entries of R = Rz(psi) Ry(theta) Rx(phi) (row-major) from the angles' trig."""
    return (
        cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf,
        sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf,
        -st, ct * sf, ct * cf,
    )  # fmt: skip


@inline
def quaternion_entries(q0, q1, q2, q3):
    """The nine entries of R (row-major) of a scalar-first quaternion, normalised."""
    inv_n = 1.0 / np.sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
    w, x, y, z = q0 * inv_n, q1 * inv_n, q2 * inv_n, q3 * inv_n
    return (
        1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y),
        2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x),
        2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y),
    )  # fmt: skip


@inline
def body_frame_translation(R, s, U1, P, d, j):
    """(x_dot, y_dot, z_dot, u_dot, v_dot, w_dot) of a lane with body-axis velocity, R its
    rotation's nine entries (row by row): X_w_dot = R V_b and M (V_b_dot + omega_b x V_b) =
    R^T (-M g e_z - diag(k1, k2, k3) (X_w_dot - wind_w) + F_w) + F_b + U1 e_z."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = R
    vu, vv, vw = s[S_VEL], s[S_VEL + 1], s[S_VEL + 2]
    wx, wy, wz = s[S_RATE], s[S_RATE + 1], s[S_RATE + 2]
    m = P[P_MASS, j]
    inv_m = P[P_INV_MASS, j]
    # world velocity, world force (gravity, drag on the air-relative velocity, disturbance)
    xd = r00 * vu + r01 * vv + r02 * vw
    yd = r10 * vu + r11 * vv + r12 * vw
    zd = r20 * vu + r21 * vv + r22 * vw
    fwx = -P[P_DRAG, j] * (xd - d[D_WIND_W]) + d[D_FORCE_W]
    fwy = -P[P_DRAG + 1, j] * (yd - d[D_WIND_W + 1]) + d[D_FORCE_W + 1]
    fwz = -m * P[P_G, j] - P[P_DRAG + 2, j] * (zd - d[D_WIND_W + 2]) + d[D_FORCE_W + 2]
    # into body axes (R^T), plus thrust and body disturbance
    fbx = r00 * fwx + r10 * fwy + r20 * fwz + d[D_FORCE_B]
    fby = r01 * fwx + r11 * fwy + r21 * fwz + d[D_FORCE_B + 1]
    fbz = r02 * fwx + r12 * fwy + r22 * fwz + d[D_FORCE_B + 2] + U1
    return (
        xd, yd, zd,
        fbx * inv_m - (wy * vw - wz * vv), fby * inv_m - (wz * vu - wx * vw),
        fbz * inv_m - (wx * vv - wy * vu),
    )  # fmt: skip


@inline
def rotor_wrench(s, P, d, j):
    """(U1 [N], U2, U3, U4 [N m], Omega_bar [rad/s]) of a lane state's rotor speeds s[S_ROTOR ..].

    [U1..U4] = A [(1 - l_i) Omega_i^2] with A the allocation matrix and l_i the fraction of
    rotor i's thrust and drag torque lost to a fault (d[D_ROTOR_LOSS + i], zero when healthy:
    then the product is Omega_i^2 bit for bit); Omega_bar = sum s_i Omega_i is the net rotor
    speed of the gyroscopic torque. (The ground effect's gain on U1..U3 is added by the
    flight shape with aero: rotorlab.dynamics.rotor_aero.)
    """
    o0, o1, o2, o3 = s[S_ROTOR], s[S_ROTOR + 1], s[S_ROTOR + 2], s[S_ROTOR + 3]
    w0 = o0 * o0 * (1.0 - d[D_ROTOR_LOSS])
    w1 = o1 * o1 * (1.0 - d[D_ROTOR_LOSS + 1])
    w2 = o2 * o2 * (1.0 - d[D_ROTOR_LOSS + 2])
    w3 = o3 * o3 * (1.0 - d[D_ROTOR_LOSS + 3])
    M = P_MIX
    u0 = 0.0 + P[M, j] * w0 + P[M + 1, j] * w1 + P[M + 2, j] * w2 + P[M + 3, j] * w3
    u1 = 0.0 + P[M + 4, j] * w0 + P[M + 5, j] * w1 + P[M + 6, j] * w2 + P[M + 7, j] * w3
    u2 = 0.0 + P[M + 8, j] * w0 + P[M + 9, j] * w1 + P[M + 10, j] * w2 + P[M + 11, j] * w3
    u3 = 0.0 + P[M + 12, j] * w0 + P[M + 13, j] * w1 + P[M + 14, j] * w2 + P[M + 15, j] * w3
    obar = 0.0 + P[P_SPIN, j] * o0 + P[P_SPIN + 1, j] * o1 + P[P_SPIN + 2, j] * o2 + P[P_SPIN + 3, j] * o3
    return u0, u1, u2, u3, obar


@inline
def motor_lag(s, u, P, j):
    """(Omega_cmd_i - Omega_i) / tau_m of the four rotors (zero when tau_m = 0: P_INV_TAU = 0)."""
    inv_tau = P[P_INV_TAU, j]  # zero for instantaneous motors
    return (
        (u[0] - s[S_ROTOR]) * inv_tau,
        (u[1] - s[S_ROTOR + 1]) * inv_tau,
        (u[2] - s[S_ROTOR + 2]) * inv_tau,
        (u[3] - s[S_ROTOR + 3]) * inv_tau,
    )


@inline
def body_torque(wx, wy, wz, u1, u2, u3, obar, P, d, j):
    """Total body torque [N m]: rotors + gyroscopic (-omega x J_TP Omega_bar e_z) + drag
    (-diag(k4 L, k5 L, k6) omega) + disturbance."""
    h = P[P_JTP, j] * obar
    L = P[P_ARM, j]
    return (
        u1 + -wy * h + -P[P_DRAG + 3, j] * L * wx + d[D_TORQUE_B],
        u2 + wx * h + -P[P_DRAG + 4, j] * L * wy + d[D_TORQUE_B + 1],
        u3 + 0.0 + -P[P_DRAG + 5, j] * wz + d[D_TORQUE_B + 2],
    )


@inline
def inverse_inertia(tx, ty, tz, P, j):
    """J^-1 tau for a torque (3 scalars) [rad/s^2]."""
    ji = P_JINV
    return (
        P[ji + 0, j] * tx + P[ji + 1, j] * ty + P[ji + 2, j] * tz,
        P[ji + 3, j] * tx + P[ji + 4, j] * ty + P[ji + 5, j] * tz,
        P[ji + 6, j] * tx + P[ji + 7, j] * ty + P[ji + 8, j] * tz,
    )


@inline
def rate_dot(wx, wy, wz, tx, ty, tz, P, j):
    """omega_b_dot = J^-1 (tau - omega_b x J omega_b) [rad/s^2] for a full J."""
    k = P_J
    hx = P[k + 0, j] * wx + P[k + 1, j] * wy + P[k + 2, j] * wz
    hy = P[k + 3, j] * wx + P[k + 4, j] * wy + P[k + 5, j] * wz
    hz = P[k + 6, j] * wx + P[k + 7, j] * wy + P[k + 8, j] * wz
    cx = wy * hz - wz * hy
    cy = wz * hx - wx * hz
    cz = wx * hy - wy * hx
    return inverse_inertia(tx - cx, ty - cy, tz - cz, P, j)


@inline
def euler_kinematics(sf, cf, st, ct, wx, wy, wz):
    """Theta_dot = T(Theta) omega_b (lecture eq 7): the four attitude rows (the fourth, unused
    by Euler angles, zero)."""
    inv_ct = 1.0 / ct
    tt = st * inv_ct
    return (
        wx + sf * tt * wy + cf * tt * wz,
        cf * wy - sf * wz,
        (sf * wy + cf * wz) * inv_ct,
        0.0 * wx,
    )


@inline
def body_rate_dot(s, u2, u3, u4, obar, P, d, j):
    """omega_b_dot = J^-1 (tau - omega_b x J omega_b) of a lane with body rates, with the rotor
    torques u2..u4, the gyroscopic torque of Omega_bar, drag and the disturbance torque."""
    wx, wy, wz = s[S_RATE], s[S_RATE + 1], s[S_RATE + 2]
    tx, ty, tz = body_torque(wx, wy, wz, u2, u3, u4, obar, P, d, j)
    return rate_dot(wx, wy, wz, tx, ty, tz, P, j)


@inline
def rotation_and_world_velocity(C, j):
    """R (9 entries, row by row) and the world velocity (3) [m/s] of lane j of a canonical
    block C (NC, L): the controllers' and the sensors' one computation of both."""
    sf, cf = sincos(C[C_PHI, j])
    st, ct = sincos(C[C_THETA, j])
    sp, cp = sincos(C[C_PSI, j])
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rotation_entries(sf, cf, st, ct, sp, cp)
    u, v, w = C[C_U, j], C[C_V, j], C[C_W, j]
    vx = r00 * u + r01 * v + r02 * w
    vy = r10 * u + r11 * v + r12 * w
    vz = r20 * u + r21 * v + r22 * w
    return r00, r01, r02, r10, r11, r12, r20, r21, r22, vx, vy, vz
