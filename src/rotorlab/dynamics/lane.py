"""One vehicle's state, commands and disturbance as tuples of scalars: the lane form of a block.

The fused integrator step (rotorlab.sim.kernel_template) loads lane j of a block once, keeps
its state in registers through the four stages of RK4 and stores the result once; the
models' lane derivatives (``lane_derivative_trig`` of each model module) take and return these
tuples. ``s`` an NX-tuple (the model's own coordinates, rotorlab.layout slots S_*), ``u`` the
four rotor speed commands [rad/s], ``d`` an ND-tuple of disturbance columns (D_*).

The functions are written out slot by slot: a loop over a tuple's slots would leave the
tuple in memory, and the lane loop around it would no longer run in SIMD lanes.
tests/test_lane.py checks that their widths are NX and ND.
"""

from __future__ import annotations

from ..layout import D_FORCE_B, D_TORQUE_B
from .common import inline

#: the widths these functions are written for (rotorlab.layout.NX, ND)
WIDTH_STATE = 17
WIDTH_DIST = 16
WIDTH_CANONICAL = 12

@inline
def state_of(X, j):
    """Lane j of a block X (NX, L) as an NX-tuple."""
    return (
        X[0, j], X[1, j], X[2, j], X[3, j], X[4, j], X[5, j], X[6, j], X[7, j], X[8, j], X[9, j], X[10, j],
        X[11, j], X[12, j], X[13, j], X[14, j], X[15, j], X[16, j],
    )  # fmt: skip


@inline
def put_state(X, j, s):
    """Write the NX-tuple s into lane j of X (NX, L)."""
    X[0, j] = s[0]
    X[1, j] = s[1]
    X[2, j] = s[2]
    X[3, j] = s[3]
    X[4, j] = s[4]
    X[5, j] = s[5]
    X[6, j] = s[6]
    X[7, j] = s[7]
    X[8, j] = s[8]
    X[9, j] = s[9]
    X[10, j] = s[10]
    X[11, j] = s[11]
    X[12, j] = s[12]
    X[13, j] = s[13]
    X[14, j] = s[14]
    X[15, j] = s[15]
    X[16, j] = s[16]


@inline
def dist_of(D, j):
    """Lane j of a disturbance block D (ND, L) as an ND-tuple."""
    return (
        D[0, j], D[1, j], D[2, j], D[3, j], D[4, j], D[5, j], D[6, j], D[7, j], D[8, j], D[9, j], D[10, j],
        D[11, j], D[12, j], D[13, j], D[14, j], D[15, j],
    )  # fmt: skip


@inline
def put_dist(D, j, d):
    """Write the ND-tuple d into lane j of D (ND, L)."""
    D[0, j] = d[0]
    D[1, j] = d[1]
    D[2, j] = d[2]
    D[3, j] = d[3]
    D[4, j] = d[4]
    D[5, j] = d[5]
    D[6, j] = d[6]
    D[7, j] = d[7]
    D[8, j] = d[8]
    D[9, j] = d[9]
    D[10, j] = d[10]
    D[11, j] = d[11]
    D[12, j] = d[12]
    D[13, j] = d[13]
    D[14, j] = d[14]
    D[15, j] = d[15]


@inline
def canonical_row_of(C, j):
    """Lane j of a canonical block C (NC, L) as a 12-tuple."""
    return (
        C[0, j], C[1, j], C[2, j], C[3, j], C[4, j], C[5, j], C[6, j], C[7, j], C[8, j], C[9, j], C[10, j],
        C[11, j],
    )  # fmt: skip


@inline
def speeds_of(U, j):
    """Lane j of a (4, L) block (rotor speed commands [rad/s]) as a 4-tuple."""
    return U[0, j], U[1, j], U[2, j], U[3, j]


@inline
def axpy(s, k, a):
    """The NX-tuple s + a k (an RK4 stage: a = h a_i)."""
    return (
        s[0] + a * k[0], s[1] + a * k[1], s[2] + a * k[2], s[3] + a * k[3], s[4] + a * k[4],
        s[5] + a * k[5], s[6] + a * k[6], s[7] + a * k[7], s[8] + a * k[8], s[9] + a * k[9],
        s[10] + a * k[10], s[11] + a * k[11], s[12] + a * k[12], s[13] + a * k[13], s[14] + a * k[14],
        s[15] + a * k[15], s[16] + a * k[16],
    )  # fmt: skip


@inline
def rk4_sum(s, k1, k2, k3, k4, h):
    """The NX-tuple s + h (k1 / 6 + k2 / 3 + k3 / 3 + k4 / 6): the RK4 update, summed in the
    textbook tableau's order."""
    b1 = 1.0 / 6.0
    b2 = 1.0 / 3.0
    return (
        s[0] + h * (b1 * k1[0] + b2 * k2[0] + b2 * k3[0] + b1 * k4[0]),
        s[1] + h * (b1 * k1[1] + b2 * k2[1] + b2 * k3[1] + b1 * k4[1]),
        s[2] + h * (b1 * k1[2] + b2 * k2[2] + b2 * k3[2] + b1 * k4[2]),
        s[3] + h * (b1 * k1[3] + b2 * k2[3] + b2 * k3[3] + b1 * k4[3]),
        s[4] + h * (b1 * k1[4] + b2 * k2[4] + b2 * k3[4] + b1 * k4[4]),
        s[5] + h * (b1 * k1[5] + b2 * k2[5] + b2 * k3[5] + b1 * k4[5]),
        s[6] + h * (b1 * k1[6] + b2 * k2[6] + b2 * k3[6] + b1 * k4[6]),
        s[7] + h * (b1 * k1[7] + b2 * k2[7] + b2 * k3[7] + b1 * k4[7]),
        s[8] + h * (b1 * k1[8] + b2 * k2[8] + b2 * k3[8] + b1 * k4[8]),
        s[9] + h * (b1 * k1[9] + b2 * k2[9] + b2 * k3[9] + b1 * k4[9]),
        s[10] + h * (b1 * k1[10] + b2 * k2[10] + b2 * k3[10] + b1 * k4[10]),
        s[11] + h * (b1 * k1[11] + b2 * k2[11] + b2 * k3[11] + b1 * k4[11]),
        s[12] + h * (b1 * k1[12] + b2 * k2[12] + b2 * k3[12] + b1 * k4[12]),
        s[13] + h * (b1 * k1[13] + b2 * k2[13] + b2 * k3[13] + b1 * k4[13]),
        s[14] + h * (b1 * k1[14] + b2 * k2[14] + b2 * k3[14] + b1 * k4[14]),
        s[15] + h * (b1 * k1[15] + b2 * k2[15] + b2 * k3[15] + b1 * k4[15]),
        s[16] + h * (b1 * k1[16] + b2 * k2[16] + b2 * k3[16] + b1 * k4[16]),
    )  # fmt: skip


@inline
def with_rotors(s, r0, r1, r2, r3):
    """The NX-tuple s with its four motor slots (S_ROTOR ..) replaced."""
    return (
        s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7], s[8], s[9], s[10], s[11], s[12], r0, r1, r2, r3,
    )  # fmt: skip


@inline
def add_body_wrench(d, fx, fy, fz, mx, my, mz):
    """The ND-tuple d with a body force (fx, fy, fz) [N] added to its D_FORCE_B columns and a
    body torque (mx, my, mz) [N m] to its D_TORQUE_B columns."""
    return (
        d[0], d[1], d[2],
        d[D_FORCE_B] + fx, d[D_FORCE_B + 1] + fy,
        d[D_FORCE_B + 2] + fz,
        d[D_TORQUE_B] + mx, d[D_TORQUE_B + 1] + my,
        d[D_TORQUE_B + 2] + mz,
        d[9], d[10], d[11], d[12], d[13], d[14], d[15],
    )  # fmt: skip
