"""The allocation (mixer) matrix, derived from rotor geometry for every layout.

A rotor at body position r_i = (x_i, y_i, z_i) [m] with spin s_i (+1 counter-clockwise
seen from above) gives thrust C_T Omega_i^2 along +z_b and a reaction torque
-s_i C_Q Omega_i^2 about +z_b, so its column of A ([U1..U4] = A [Omega_i^2]) is

    [C_T,  y_i C_T,  -x_i C_T,  -s_i C_Q].

Presets reproduce Okten eq 4/5, lecture eq 47 and (through :func:`to_frd`) Canal eq 5-9.
"""

from __future__ import annotations

import numpy as np

from ..rotation import enu_flu_to_ned_frd_matrix


def allocation_matrix(
    positions_b: np.ndarray, spin: np.ndarray, thrust_coeff: float, torque_coeff: float
) -> np.ndarray:
    """A (4, 4): rotor speeds squared [(rad/s)^2] to [U1 N, U2 U3 U4 N m].

    positions_b (4, 3) rotor hubs in body axes [m]; spin (4,) +1 / -1; C_T N/(rad/s)^2;
    C_Q N m/(rad/s)^2.
    """
    pos = np.asarray(positions_b, dtype=float)
    s = np.asarray(spin, dtype=float)
    A = np.empty((4, pos.shape[0]))
    A[0] = thrust_coeff
    A[1] = pos[:, 1] * thrust_coeff
    A[2] = -pos[:, 0] * thrust_coeff
    A[3] = -s * torque_coeff
    return A + 0.0  # no negative zeros in printed matrices


def inverse_allocation(A: np.ndarray) -> np.ndarray:
    """A^-1 (4, 4); raises ValueError when the layout cannot control all four axes."""
    if np.linalg.matrix_rank(A) < 4:
        raise ValueError("the rotor layout cannot produce thrust, roll, pitch and yaw independently")
    return np.linalg.inv(A)


def throttle_mixer(A: np.ndarray) -> np.ndarray:
    """The Quad-Sim % throttle mixer M (4, 4): [mc_i %] = M [Z, phi, theta, psi].

    Each torque row of A is scaled so that its largest entry is 1: the kit's "+"
    (mc1 = Z - theta - psi, ...) and "X" (mc1 = Z - phi - theta - psi, ...) mixers.
    """
    M = np.empty((A.shape[1], 4))
    M[:, 0] = 1.0
    for k in range(1, 4):
        row = A[k]
        peak = np.max(np.abs(row))
        M[:, k] = np.round(row / peak, 12) if peak > 0 else 0.0
    return M


def to_frd(A: np.ndarray) -> np.ndarray:
    """A mixer's rows in x forward / y right / z down body axes (Canal's torques).

    U1 stays the thrust magnitude; the torque rows are conjugated by the FLU-to-FRD
    matrix diag(1, -1, -1).
    """
    T = np.eye(4)
    T[1:, 1:] = enu_flu_to_ned_frd_matrix()
    return T @ A
