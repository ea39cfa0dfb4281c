"""Oracle 7 of docs/model.md section 8: the hover linearisation is lecture eq 46."""

from __future__ import annotations

import numpy as np

from ..linearize import jacobians
from ..vehicle import Vehicle
from ..vehicle.build import PRESETS, load_vehicle
from .common import OracleResult, oracle_result

# --------------------------------------------------------------------------- 7. linearisation


def _eq46_expected(v: Vehicle) -> tuple[np.ndarray, np.ndarray]:
    """A, B of lecture eq 46 in the canonical coordinates at hover."""
    g, m = v.gravity_m_s2, v.mass_kg
    A = np.zeros((12, 12))
    A[0:3, 6:9] = np.eye(3)
    A[3:6, 9:12] = np.eye(3)
    A[6, 4] = g
    A[7, 3] = -g
    w0 = v.hover_speed_rad_s
    dU = v.mixer * (2.0 * w0)  # dU/dOmega at hover
    B = np.zeros((12, 4))
    B[8] = dU[0] / m
    B[9:12] = np.linalg.inv(v.inertia_kg_m2) @ dU[1:]
    return A, B


def linearisation_structure() -> OracleResult:
    """Oracle 7: the full model linearised at hover is lecture eq 46 (x_dd = g theta, ...)."""
    worst = 0.0
    parts = []
    for name in PRESETS:
        v = load_vehicle(name)
        A0, B0 = _eq46_expected(v)
        for model in ("body", "hybrid", "quaternion"):
            A, B = jacobians(v, model)
            A2 = A @ A
            dev = max(
                float(np.max(np.abs(A - A0))) / v.gravity_m_s2,
                float(np.max(np.abs(B - B0)) / np.max(np.abs(B0))),
                abs(A2[0, 4] - v.gravity_m_s2) / v.gravity_m_s2,
                abs(A2[1, 3] + v.gravity_m_s2) / v.gravity_m_s2,
            )
            worst = max(worst, dev)
        parts.append(f"{name} xdd/theta = {A2[0, 4]:.9f}, ydd/phi = {A2[1, 3]:.9f}")
    return oracle_result(
        "linearisation-structure",
        "max relative deviation of the hover Jacobians (A, B; body, hybrid and quaternion models, "
        "every preset) from lecture eq 46: x_dd = g theta, y_dd = -g phi, z_dd = U1/M, "
        "Theta_dd = J^-1 U; passes when <= tolerance",
        worst, 1e-6, "; ".join(parts),
    )


def linearisation_eigenvalues() -> OracleResult:
    """Oracle 7: every open-loop eigenvalue at hover is zero."""
    worst = 0.0
    nilpotent = 0.0
    for name in PRESETS:
        v = load_vehicle(name)
        for model in ("body", "hybrid", "quaternion"):
            A, _ = jacobians(v, model)
            worst = max(worst, float(np.max(np.abs(np.linalg.eigvals(A)))))
            nilpotent = max(nilpotent, float(np.max(np.abs(np.linalg.matrix_power(A, 12)))))
    return oracle_result(
        "linearisation-eigenvalues",
        "max |eigenvalue| [1/s] of the hover Jacobian A (body, hybrid, quaternion; every preset); "
        "passes when <= tolerance",
        worst, 1e-6, f"max |A^12| entry {nilpotent:.1e} (A nilpotent)",
    )
