"""The one attitude convention of rotorlab (docs/model.md section 1).

World frame z up, body frame x forward / y left / z up. ZYX Euler angles
(phi roll, theta pitch, psi yaw), ``R = Rz(psi) Ry(theta) Rx(phi)`` maps body vectors
to world. Quaternions are scalar-first ``[q0, q1, q2, q3]`` and describe the same R.
NED / FRD is a conversion at the edges (:func:`enu_flu_to_ned_frd_matrix`).

Plain numpy, no compiled code (the kernel has its own, in rotorlab.dynamics); the
functions take the dtype of their arguments (complex for complex-step differentiation).
"""

from __future__ import annotations

import numpy as np


def euler_rotation_entries(phi: float, theta: float, psi: float):
    """The nine entries of R (row-major tuple) for ZYX Euler angles in radians.

    A tuple, complex-safe (complex-step differentiation of the initial state).
    """
    cf, sf = np.cos(phi), np.sin(phi)
    ct, st = np.cos(theta), np.sin(theta)
    cp, sp = np.cos(psi), np.sin(psi)
    return (
        cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf,
        sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf,
        -st, ct * sf, ct * cf,
    )  # fmt: skip


def euler_to_rotation(phi: float, theta: float, psi: float) -> np.ndarray:
    """R (3, 3) mapping body vectors to world for ZYX Euler angles in radians."""
    return np.array(euler_rotation_entries(phi, theta, psi)).reshape(3, 3)


def euler_rate_matrix(phi: float, theta: float) -> np.ndarray:
    """T (3, 3) with Theta_dot = T omega_b (lecture eq 7); singular at theta = +-90 deg.

    Takes the dtype of its arguments (complex for complex-step differentiation).
    """
    cf, sf = np.cos(phi), np.sin(phi)
    ct, tt = np.cos(theta), np.tan(theta)
    zero = 0.0 * cf
    one = zero + 1.0
    return np.array(
        ((one, sf * tt, cf * tt), (zero, cf, -sf), (zero, sf / ct, cf / ct))
    )


def euler_rate_matrix_inverse(phi: float, theta: float) -> np.ndarray:
    """T^-1 (3, 3) with omega_b = T^-1 Theta_dot; defined at every attitude."""
    cf, sf = np.cos(phi), np.sin(phi)
    ct, st = np.cos(theta), np.sin(theta)
    zero = 0.0 * cf
    one = zero + 1.0
    return np.array(
        ((one, zero, -st), (zero, cf, sf * ct), (zero, -sf, cf * ct))
    )


def quaternion_rotation_entries(q0: float, q1: float, q2: float, q3: float):
    """The nine entries of R (row-major tuple) of a scalar-first quaternion, normalised."""
    n = np.sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
    w, x, y, z = q0 / n, q1 / n, q2 / n, q3 / n
    return (
        1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y),
        2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x),
        2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y),
    )  # fmt: skip


def quaternion_to_rotation(q: np.ndarray) -> np.ndarray:
    """R (3, 3) from a scalar-first quaternion (4,), normalised on the way."""
    return np.array(quaternion_rotation_entries(q[0], q[1], q[2], q[3])).reshape(3, 3)


def euler_to_quaternion(phi: float, theta: float, psi: float) -> np.ndarray:
    """Scalar-first unit quaternion (4,) of the ZYX Euler angles, q0 >= 0."""
    cf, sf = np.cos(phi / 2), np.sin(phi / 2)
    ct, st = np.cos(theta / 2), np.sin(theta / 2)
    cp, sp = np.cos(psi / 2), np.sin(psi / 2)
    q0 = cf * ct * cp + sf * st * sp
    q1 = sf * ct * cp - cf * st * sp
    q2 = cf * st * cp + sf * ct * sp
    q3 = cf * ct * sp - sf * st * cp
    sign = 1.0 if q0.real >= 0.0 else -1.0
    return np.array((sign * q0, sign * q1, sign * q2, sign * q3))


def quaternion_to_euler(q: np.ndarray) -> np.ndarray:
    """ZYX Euler angles (3,) [phi, theta, psi] in radians of a quaternion (4,)."""
    R = quaternion_to_rotation(q)
    return rotation_to_euler(R)


def rotation_to_euler(R: np.ndarray) -> np.ndarray:
    """ZYX Euler angles (3,) of a rotation matrix; theta in [-pi/2, pi/2]."""
    out = np.empty(3)
    s = -R[2, 0]
    if s > 1.0:
        s = 1.0
    elif s < -1.0:
        s = -1.0
    out[1] = np.arcsin(s)
    out[0] = np.arctan2(R[2, 1], R[2, 2])
    out[2] = np.arctan2(R[1, 0], R[0, 0])
    return out


def quaternion_rate(q: np.ndarray, omega_b: np.ndarray) -> np.ndarray:
    """q_dot (4,) = 1/2 q (x) [0, omega_b] for a body-rate vector (3,) in rad/s."""
    w, x, y, z = q[0], q[1], q[2], q[3]
    p, qq, r = omega_b[0], omega_b[1], omega_b[2]
    out = np.empty(4)
    out[0] = 0.5 * (-x * p - y * qq - z * r)
    out[1] = 0.5 * (w * p + y * r - z * qq)
    out[2] = 0.5 * (w * qq + z * p - x * r)
    out[3] = 0.5 * (w * r + x * qq - y * p)
    return out


def enu_flu_to_ned_frd_matrix() -> np.ndarray:
    """The (3, 3) matrix taking z-up world / body vectors to NED / FRD ones (and back).

    It flips y and z: x North stays, y West becomes y East, z Up becomes z Down; a body
    x forward / y left / z up becomes x forward / y right / z down. The same matrix
    maps rotor positions and torques, so a source written in FRD axes is reproduced by
    conjugating with it; it is its own inverse.
    """
    return np.diag([1.0, -1.0, -1.0])
