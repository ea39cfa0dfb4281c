"""Controller design outside the kernel: LQR on the hover linearisation (scipy's CARE).

The plant is the model linearised at hover (rotorlab.linearize) with the wrench
U = [U1 N, U2..U4 N m] as input (rotor speeds through the inverse mixer, motors taken
as instantaneous), in the coordinates of control.lqr: position, Euler angles, world
velocity, body rates (at hover these coincide with the canonical state to first order).
"""

from __future__ import annotations

import numpy as np

from ..linearize import state_space_matrices
from ..vehicle import Vehicle

#: default LQR weights, Bryson's rule: 1 / (acceptable deviation)^2
DEFAULT_Q = (1.0, 1.0, 4.0, 10.0, 10.0, 4.0, 0.5, 0.5, 1.0, 0.2, 0.2, 0.1)


def hover_wrench_linearisation(vehicle: Vehicle, model: str = "body") -> tuple[np.ndarray, np.ndarray]:
    """A (12, 12), B (12, 4) at hover with the wrench as input."""
    A, B, _ = state_space_matrices(vehicle, model, inputs="wrench", method="complex-step")
    return A, B


def default_r(vehicle: Vehicle) -> tuple[float, float, float, float]:
    """Input weights from the vehicle's authority: 1 / (a tenth of the hover thrust and of the
    largest torque each axis can make at hover)^2."""
    A = vehicle.mixer
    w2 = vehicle.hover_speed_rad_s**2
    thrust = 0.1 * A[0].sum() * w2
    torque = [0.1 * np.abs(A[k]).sum() * w2 for k in (1, 2, 3)]
    return tuple(float(1.0 / x**2) for x in (thrust, *torque))  # type: ignore[return-value]


def hover_lqr_gain(
    vehicle: Vehicle,
    q: tuple[float, ...] | None = None,
    r: tuple[float, ...] | None = None,
    model: str = "body",
) -> tuple[np.ndarray, np.ndarray]:
    """LQR gain K (4, 12) and closed-loop eigenvalues (12,) for diagonal weights.

    q (12,) weights of [x y z phi theta psi vx vy vz p q r] errors; r (4,) of U1..U4.
    K = R^-1 B^T P with P the stabilising solution of the continuous algebraic Riccati
    equation A^T P + P A - P B R^-1 B^T P + Q = 0 (``scipy.linalg.solve_continuous_are``)
    on the hover linearisation with the wrench input; the eigenvalues are those of A - B K.
    """
    from scipy.linalg import solve_continuous_are

    A, B = hover_wrench_linearisation(vehicle, model)
    Q = np.diag(np.asarray(q if q is not None else DEFAULT_Q, dtype=float))
    R = np.diag(np.asarray(r if r is not None else default_r(vehicle), dtype=float))
    P = solve_continuous_are(A, B, Q, R)
    K = np.linalg.solve(R, B.T @ P)
    poles, _ = np.linalg.eig(A - B @ K)
    return K, poles
