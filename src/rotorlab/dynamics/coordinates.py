"""The models' own coordinates and the canonical 12-state, for a block of vehicles.

Every model stores world position in S_POS; the attitude is Euler angles or a
quaternion, the velocity body or world, the rates body rates or Euler rates. The
canonical state (NC,) is x y z [m], phi theta psi [rad], u v w [m/s, body],
p q r [rad/s, body]. The compiled block helpers take those three choices as constant
arguments, which fold away when a model's own function is compiled
(:mod:`rotorlab.dynamics.model_functions`); :func:`from_canonical` is plain numpy.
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
    C_X,
    C_Y,
    C_Z,
    NC,
    NX,
    P_GROUND,
    S_ATT,
    S_POS,
    S_RATE,
    S_ROTOR,
    S_VEL,
    STATUS_DIVERGED,
    STATUS_SINGULAR,
)
from ..rotation import euler_rotation_entries, euler_to_quaternion
from .common import inline, quaternion_entries, rotation_entries
from .lane import state_of
from .trig import asin, atan2, sincos

# |cos(theta)| below this stops an Euler-angle model: |theta| > arccos(1e-2) (~89.4 deg)
SINGULARITY_COS = 1e-2
SINGULAR_THETA = float(np.arccos(SINGULARITY_COS))


@inline
def _euler_of_quaternion(q0, q1, q2, q3):
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = quaternion_entries(q0, q1, q2, q3)
    s = min(max(-r20, -1.0), 1.0)
    return atan2(r21, r22), asin(s), atan2(r10, r00)


@inline
def canonical_of(s, quaternion, world_velocity, euler_rates):
    """The canonical 12-state (tuple) of a lane state s (NX-tuple, rotorlab.dynamics.lane)."""
    if quaternion:
        phi, theta, psi = _euler_of_quaternion(s[S_ATT], s[S_ATT + 1], s[S_ATT + 2], s[S_ATT + 3])
    else:
        phi, theta, psi = s[S_ATT], s[S_ATT + 1], s[S_ATT + 2]
    a, b, c = s[S_VEL], s[S_VEL + 1], s[S_VEL + 2]
    sf, cf = sincos(phi)
    st, ct = sincos(theta)
    if world_velocity:
        sp, cp = sincos(psi)
        r00, r01, r02, r10, r11, r12, r20, r21, r22 = rotation_entries(sf, cf, st, ct, sp, cp)
        u = r00 * a + r10 * b + r20 * c
        v = r01 * a + r11 * b + r21 * c
        w = r02 * a + r12 * b + r22 * c
    else:
        u, v, w = a, b, c
    fd, td, pd = s[S_RATE], s[S_RATE + 1], s[S_RATE + 2]
    if euler_rates:
        p = fd - st * pd
        q = cf * td + sf * ct * pd
        r = -sf * td + cf * ct * pd
    else:
        p, q, r = fd, td, pd
    return s[S_POS], s[S_POS + 1], s[S_POS + 2], phi, theta, psi, u, v, w, p, q, r


@inline
def canonical_lanes(X, C, quaternion, world_velocity, euler_rates):
    """Write the canonical state of every lane of X (NX, L) into C (NC, L)."""
    for j in range(X.shape[1]):
        c = canonical_of(state_of(X, j), quaternion, world_velocity, euler_rates)
        C[C_X, j] = c[C_X]
        C[C_Y, j] = c[C_Y]
        C[C_Z, j] = c[C_Z]
        C[C_PHI, j] = c[C_PHI]
        C[C_THETA, j] = c[C_THETA]
        C[C_PSI, j] = c[C_PSI]
        C[C_U, j] = c[C_U]
        C[C_V, j] = c[C_V]
        C[C_W, j] = c[C_W]
        C[C_P, j] = c[C_P]
        C[C_Q, j] = c[C_Q]
        C[C_R, j] = c[C_R]


@inline
def project_lanes(X, P, quaternion, world_velocity):
    """After a step, in place: renormalise a quaternion attitude, and where the vehicle
    has a ground (P[P_GROUND] = 1) keep z >= 0 with no downward world velocity there
    (the Quad-Sim kit's rough ground: no bounce, no friction, no torques)."""
    for j in range(X.shape[1]):
        if quaternion:
            n = np.sqrt(X[S_ATT, j] ** 2 + X[S_ATT + 1, j] ** 2 + X[S_ATT + 2, j] ** 2 + X[S_ATT + 3, j] ** 2)
            for i in range(4):
                X[S_ATT + i, j] /= n
    below = 0
    for j in range(X.shape[1]):  # a loop that vectorises: is any lane below its ground? (mostly none)
        below += 1 if P[P_GROUND, j] > 0.0 and X[S_POS + 2, j] < 0.0 else 0
    if below == 0:
        return
    for j in range(X.shape[1]):
        if P[P_GROUND, j] > 0.0 and X[S_POS + 2, j] < 0.0:
            X[S_POS + 2, j] = 0.0
            if world_velocity:
                if X[S_VEL + 2, j] < 0.0:
                    X[S_VEL + 2, j] = 0.0
                continue
            if quaternion:
                R = quaternion_entries(X[S_ATT, j], X[S_ATT + 1, j], X[S_ATT + 2, j], X[S_ATT + 3, j])
            else:
                sf, cf = sincos(X[S_ATT, j])
                st, ct = sincos(X[S_ATT + 1, j])
                sp, cp = sincos(X[S_ATT + 2, j])
                R = rotation_entries(sf, cf, st, ct, sp, cp)
            r20, r21, r22 = R[6], R[7], R[8]
            zd = r20 * X[S_VEL, j] + r21 * X[S_VEL + 1, j] + r22 * X[S_VEL + 2, j]
            if zd < 0.0:
                X[S_VEL, j] -= zd * r20
                X[S_VEL + 1, j] -= zd * r21
                X[S_VEL + 2, j] -= zd * r22


@inline
def status_lanes(X, ST, euler):
    """ST[j] = STATUS_DIVERGED where lane j has a non-finite entry, STATUS_SINGULAR where
    an Euler-angle model nears theta = +-90 deg; lanes that are fine are left as they are."""
    for j in range(X.shape[1]):
        probe = 0.0
        for i in range(NX):
            probe += X[i, j] * 0.0  # NaN as soon as one entry is NaN or infinite
        singular = euler and np.abs(X[S_ATT + 1, j]) > SINGULAR_THETA
        st = STATUS_SINGULAR if singular else ST[j]
        ST[j] = STATUS_DIVERGED if probe != 0.0 else st


def from_canonical(c: np.ndarray, rotor_speeds: np.ndarray, *, quaternion: bool, world_velocity: bool,
                   euler_rates: bool) -> np.ndarray:  # fmt: skip
    """A model's state row (NX,) from a canonical state (NC,) and rotor speeds (4,) [rad/s].

    The row has the dtype of ``c`` (complex for complex-step differentiation)."""
    c = np.asarray(c)
    if c.shape != (NC,):
        raise ValueError(f"canonical state: expected shape ({NC},), got {c.shape}")
    x = np.zeros(NX, dtype=np.result_type(c.dtype, float))
    x[S_POS : S_POS + 3] = c[0:3]
    phi, theta, psi = c[3], c[4], c[5]
    if quaternion:
        x[S_ATT : S_ATT + 4] = euler_to_quaternion(phi, theta, psi)
    else:
        x[S_ATT : S_ATT + 3] = (phi, theta, psi)
    u, v, w = c[6], c[7], c[8]
    if world_velocity:
        r00, r01, r02, r10, r11, r12, r20, r21, r22 = euler_rotation_entries(phi, theta, psi)
        x[S_VEL] = r00 * u + r01 * v + r02 * w
        x[S_VEL + 1] = r10 * u + r11 * v + r12 * w
        x[S_VEL + 2] = r20 * u + r21 * v + r22 * w
    else:
        x[S_VEL : S_VEL + 3] = (u, v, w)
    p_, q_, r_ = c[9], c[10], c[11]
    if euler_rates:
        cf, sf = np.cos(phi), np.sin(phi)
        ct, tt = np.cos(theta), np.tan(theta)
        x[S_RATE] = p_ + sf * tt * q_ + cf * tt * r_
        x[S_RATE + 1] = cf * q_ - sf * r_
        x[S_RATE + 2] = (sf * q_ + cf * r_) / ct
    else:
        x[S_RATE : S_RATE + 3] = (p_, q_, r_)
    x[S_ROTOR : S_ROTOR + 4] = rotor_speeds
    return x
