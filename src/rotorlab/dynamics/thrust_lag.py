"""The lecture's thrust-lag motor: T_i = K w/(s + w) u_i (lecture eq 48, 51).

Its four state slots hold the rotor thrusts T_i [N]: T_i_dot = w (K u_i - T_i), with w the
actuator bandwidth (P[P_INV_TAU]) and K u_i the thrust the PWM input u_i holds in steady
state. The actuation stage gives a rotor speed command Omega_cmd_i; the PWM input that
holds its thrust is u_i = C_T Omega_cmd_i^2 / K (in [0, 1] over the speed range, whose top
is that of full PWM), so K u_i = C_T Omega_cmd_i^2. The rotor speed the models see (thrust
and reaction torque, gyroscopic torque) is Omega_i = sqrt(T_i / C_T).

The flight kernel gives the model the lane's state with the thrusts seen as rotor speeds
(:func:`lane_view`) and puts the thrust lag into the model's motor rows (:func:`lane_rows`);
x a motor state [N], om a rotor speed [rad/s], s, u, k a lane's state, rotor speed commands
[rad/s] and derivative (rotorlab.dynamics.lane), P (NP, L) parameters, j the lane.
"""

from __future__ import annotations

import numpy as np

from ..layout import P_CT, P_INV_CT, P_INV_TAU, S_ROTOR
from .common import inline
from .lane import with_rotors


@inline
def rotor_speed(x, P, j):
    """Rotor speed sqrt(T / C_T) [rad/s] of a thrust [N] (negative thrusts read as zero)."""
    return np.sqrt(max(x, 0.0) * P[P_INV_CT, j])


@inline
def state_of_speed(om, P, j):
    """Thrust C_T Omega^2 [N] of a rotor speed [rad/s]."""
    return P[P_CT, j] * om * om


@inline
def lane_view(s, P, j):
    """The lane state s (NX-tuple) as the model sees it: its motor slots' thrusts as rotor speeds."""
    inv_ct = P[P_INV_CT, j]
    return with_rotors(
        s,
        np.sqrt(max(s[S_ROTOR], 0.0) * inv_ct),
        np.sqrt(max(s[S_ROTOR + 1], 0.0) * inv_ct),
        np.sqrt(max(s[S_ROTOR + 2], 0.0) * inv_ct),
        np.sqrt(max(s[S_ROTOR + 3], 0.0) * inv_ct),
    )


@inline
def lane_rows(s, u, P, j, k):
    """The model's derivative k (NX-tuple) of the lane with the thrust lag in its motor rows:
    T_i_dot = w (C_T Omega_cmd_i^2 - T_i) (s the lane state, u its rotor speed commands)."""
    w = P[P_INV_TAU, j]
    ct = P[P_CT, j]
    return with_rotors(
        k,
        (ct * u[0] * u[0] - s[S_ROTOR]) * w,
        (ct * u[1] * u[1] - s[S_ROTOR + 1]) * w,
        (ct * u[2] * u[2] - s[S_ROTOR + 2]) * w,
        (ct * u[3] * u[3] - s[S_ROTOR + 3]) * w,
    )
