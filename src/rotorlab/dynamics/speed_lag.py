"""The speed-lag motor (the default): its four state slots hold the rotor speeds.

Omega_i_dot = (Omega_cmd_i - Omega_i) / tau_m (Quad-Sim, RotorPy); the models write these
rows themselves (rotorlab.dynamics.common.motor_lag), so this module only says how the
state and the rotor speed map (one to one), and its lane_view and lane_rows change
nothing. x a motor state [rad/s], om a rotor speed [rad/s], P (NP, L) parameters, j the lane.
"""

from __future__ import annotations

from .common import inline


@inline
def rotor_speed(x, P, j):
    """Rotor speed [rad/s] of a motor state: the state itself."""
    return x


@inline
def state_of_speed(om, P, j):
    """Motor state of a rotor speed [rad/s]: the speed itself."""
    return om


@inline
def lane_view(s, P, j):
    """The lane state s (NX-tuple) as the model sees it: as it is."""
    return s


@inline
def lane_rows(s, u, P, j, k):
    """The model's derivative k (NX-tuple) of the lane: its motor rows are this motor's."""
    return k
