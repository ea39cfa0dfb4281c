"""Jacobians of a model's dynamics about a trim point, by central differences.

:func:`jacobians` returns A = d(c_dot)/dc (12, 12) and B = d(c_dot)/d(Omega) (12, 4),
where c is the **canonical** 12-state of :mod:`rotorlab.output.result`
(x y z [m], phi theta psi [rad], u v w [m/s, body], p q r [rad/s, body]) and Omega
the four rotor speeds [rad/s], whatever coordinates the chosen model integrates in.

How: the canonical state is turned into the model's own state
(:func:`rotorlab.dynamics.coordinates.from_canonical`), the model's derivative is evaluated
(:func:`rotorlab.dynamics.api.state_derivative`), and that derivative is mapped exactly
(no second finite difference) to the time derivative of the canonical state:

- position: the models all store world position, so X_dot is taken as it is;
- attitude: Euler models give Theta_dot directly; the quaternion model's Euler rates
  are T(Theta) omega_b (lecture eq 7), exact because q_dot = q (x) [0, omega_b] / 2;
- velocity: models with world velocity (hybrid, simplified, hover-linear) give
  V_w_dot, and V_b = R^T V_w so V_b_dot = R^T V_w_dot - omega_b x V_b;
- rates: models with Euler rates (simplified, hover-linear) give Theta_dd, and
  omega_b = W(Theta) Theta_dot (W = T^-1) so omega_b_dot = W Theta_dd + W_dot Theta_dot.

A and B are therefore the same objects for every model and can be compared across
models; for the body-frame and hybrid models at hover (Theta = 0, omega = 0) the
canonical coordinates coincide with Euler-rate coordinates to first order. The motors
are taken as instantaneous: the rotor speeds are inputs and the motor-lag slots of the
model state are ignored.

Steps are relative: each coordinate is perturbed by eps * max(1, |value|).
"""

from __future__ import annotations

import numpy as np

from .dynamics.registry import MODELS, ModelEntry, model_entry
from .layout import NC, S_ATT, S_POS, S_RATE, S_VEL
from .params import vehicle_params
from .rotation import euler_rate_matrix, euler_rate_matrix_inverse, euler_to_rotation

__all__ = [
    "canonical_derivative", "input_names", "jacobians", "state_names", "state_space",
    "state_space_matrices",
]  # fmt: skip

#: the canonical state, in order (units: m, rad, m/s body, rad/s body)
state_names: tuple[str, ...] = ("x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r")
#: the inputs, in order: rotor speeds [rad/s]
input_names: tuple[str, ...] = ("omega1", "omega2", "omega3", "omega4")


def _entry(model: str | int) -> ModelEntry:
    if isinstance(model, str):
        return model_entry(model)
    for e in MODELS.values():
        if e.id == int(model):
            return e
    ids = ", ".join(str(e.id) for e in MODELS.values())
    raise ValueError(f"model: got id {model!r}, expected one of {ids}")


def canonical_derivative(
    model: str | int, c: np.ndarray, rotor_speed: np.ndarray, params: np.ndarray
) -> np.ndarray:
    """c_dot (12,) of the canonical state c (12,) under model ``model``.

    rotor_speed (4,) [rad/s] held (instantaneous motors); params (NP,) from
    :func:`rotorlab.params.vehicle_params`; no disturbance.
    """
    from .dynamics.api import state_derivative
    from .dynamics.coordinates import from_canonical

    e = _entry(model)
    dtype = np.result_type(np.asarray(c).dtype, np.asarray(rotor_speed).dtype, float)
    c = np.ascontiguousarray(c, dtype=dtype)
    om = np.ascontiguousarray(rotor_speed, dtype=dtype)
    x = from_canonical(
        c, om, quaternion=e.quaternion, world_velocity=e.world_velocity, euler_rates=e.euler_rates
    )
    f = state_derivative(e.name, x, om, params)
    phi, theta, psi = c[3], c[4], c[5]
    v_b = c[6:9]
    w_b = c[9:12]
    out = np.empty(NC, dtype=dtype)
    out[0:3] = f[S_POS : S_POS + 3]
    if e.quaternion:
        out[3:6] = euler_rate_matrix(phi, theta) @ w_b
    else:
        out[3:6] = f[S_ATT : S_ATT + 3]
    if e.world_velocity:
        R = euler_to_rotation(phi, theta, psi)
        out[6:9] = R.T @ f[S_VEL : S_VEL + 3] - np.cross(w_b, v_b)
    else:
        out[6:9] = f[S_VEL : S_VEL + 3]
    if e.euler_rates:
        theta_dot = x[S_RATE : S_RATE + 3]
        theta_dd = f[S_RATE : S_RATE + 3]
        cf, sf = np.cos(phi), np.sin(phi)
        ct, st = np.cos(theta), np.sin(theta)
        zero = 0.0 * cf
        dW_dphi = np.array([[zero, zero, zero], [zero, -sf, cf * ct], [zero, -cf, -sf * ct]])
        dW_dtheta = np.array([[zero, zero, -ct], [zero, zero, -sf * st], [zero, zero, -cf * st]])
        W_dot = dW_dphi * theta_dot[0] + dW_dtheta * theta_dot[1]
        out[9:12] = euler_rate_matrix_inverse(phi, theta) @ theta_dd + W_dot @ theta_dot
    else:
        out[9:12] = f[S_RATE : S_RATE + 3]
    return out


def jacobians(
    vehicle,
    model: str = "body",
    x_trim: np.ndarray | None = None,
    rotor_trim: np.ndarray | None = None,
    eps: float = 1e-6,
    *,
    drag: bool = True,
    gyroscopic: bool = True,
    method: str = "central",
) -> tuple[np.ndarray, np.ndarray]:
    """Linearise ``model`` of ``vehicle`` about a trim point: c_dot ~ A dc + B dOmega.

    Args:
        vehicle: a :class:`rotorlab.vehicle.Vehicle`.
        model: a model name of :data:`rotorlab.dynamics.registry.MODELS` ("body", "hybrid",
            "simplified", "hover-linear", "quaternion").
        x_trim: (12,) canonical trim state (x y z [m], phi theta psi [rad], u v w [m/s,
            body], p q r [rad/s, body]); default: at rest, level, at the origin.
        rotor_trim: (4,) trim rotor speeds [rad/s]; default: the hover speed Omega_0 on
            every rotor.
        eps: relative step of the central differences.
        drag, gyroscopic: switch the drag terms and the rotor gyroscopic torque on or
            off (as :func:`rotorlab.params.vehicle_params`).
        method: "central" differences (error O(eps^2)) or "complex-step" (the compiled
            model evaluated at c + i h: no subtractive cancellation, exact to rounding
            for h = 1e-30).

    Returns:
        A (12, 12) [1/s, or per unit of the column's state], rows and columns ordered
        as :data:`state_names`; B (12, 4) in state-rate units per rad/s, columns
        ordered as :data:`input_names`. Both are derivatives of the canonical state's
        rate (see the module notes); the trim need not be an equilibrium.
    """
    c0 = np.zeros(NC) if x_trim is None else np.array(x_trim, dtype=float).reshape(NC)
    if rotor_trim is None:
        om0 = np.full(4, vehicle.hover_speed_rad_s)
    else:
        om0 = np.array(rotor_trim, dtype=float).reshape(4)
    p = vehicle_params(vehicle, drag=drag, gyroscopic=gyroscopic)
    if method not in ("central", "complex-step"):
        raise ValueError(f"method: got {method!r}, expected 'central' or 'complex-step'")

    def column(f, x0: np.ndarray, j: int) -> np.ndarray:
        if method == "complex-step":
            h = 1e-30
            xc = x0.astype(complex)
            xc[j] += 1j * h
            return f(xc).imag / h
        h = eps * max(1.0, abs(x0[j]))
        xp, xm = x0.copy(), x0.copy()
        xp[j] += h
        xm[j] -= h
        return (f(xp) - f(xm)) / (2.0 * h)

    A = np.empty((NC, NC))
    for j in range(NC):
        A[:, j] = column(lambda c: canonical_derivative(model, c, om0.astype(c.dtype), p), c0, j)
    B = np.empty((NC, 4))
    for j in range(4):
        B[:, j] = column(lambda om: canonical_derivative(model, c0.astype(om.dtype), om, p), om0, j)
    return A, B


def state_space_matrices(
    vehicle,
    model: str = "body",
    *,
    inputs: str = "rotor",
    method: str = "central",
    x_trim: np.ndarray | None = None,
    rotor_trim: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
    """A (12, 12), B (12, 4) and the input names of :func:`state_space`, as plain arrays
    (no python-control).

    inputs: "rotor" (Omega_1..4 [rad/s]) or "wrench" (U1 [N], U2..U4 [N m] through the
    inverse mixer at the trim speeds).
    """
    A, B = jacobians(vehicle, model, x_trim, rotor_trim, method=method)
    names_in = input_names
    if inputs == "wrench":
        om = np.full(4, vehicle.hover_speed_rad_s) if rotor_trim is None else np.asarray(rotor_trim)
        B = B @ (vehicle.mixer_inverse / (2.0 * om[:, None]))
        names_in = ("U1", "U2", "U3", "U4")
    elif inputs != "rotor":
        raise ValueError(f"inputs: got {inputs!r}, expected 'rotor' or 'wrench'")
    return A, B, names_in


def state_space(
    vehicle,
    model: str = "body",
    *,
    inputs: str = "rotor",
    method: str = "central",
    x_trim: np.ndarray | None = None,
    rotor_trim: np.ndarray | None = None,
):
    """The linearisation as a python-control StateSpace with named states and inputs.

    inputs: "rotor" (Omega_1..4 [rad/s]) or "wrench" (U1 [N], U2..U4 [N m] through the
    inverse mixer at the trim speeds). Outputs are the twelve states.
    """
    A, B, names_in = state_space_matrices(
        vehicle, model, inputs=inputs, method=method, x_trim=x_trim, rotor_trim=rotor_trim
    )
    import control  # analysis output only: 1.5 s to import

    return control.ss(
        A, B, np.eye(NC), np.zeros((NC, 4)), states=list(state_names), inputs=list(names_in),
        outputs=list(state_names), name=f"{vehicle.name}-{model}",
    )  # fmt: skip
