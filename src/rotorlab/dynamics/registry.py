"""The model family and the motor forms: one entry each, the one place that says what a
model or a motor is.

Importing this module imports no compiled code: an entry names the module that holds
the compiled block functions (a model's ``derivative``, ``to_canonical``, ``project``,
``status``, and the lane forms the flight kernel inlines, ``lane_derivative_trig`` and
``lane_canonical``, with ``EULER_TRIG``; a motor's
``rotor_speed``, ``state_of_speed``, ``lane_view`` and ``lane_rows``), which the simulator
imports when it flies that shape.
"""

from __future__ import annotations

import importlib
import math
from dataclasses import dataclass
from types import ModuleType

import numpy as np


@dataclass(frozen=True)
class ModelEntry:
    """A model: its file name, kernel id, the module of its compiled functions, its
    coordinates (quaternion or Euler attitude, world or body velocity, Euler or body rates)
    and, for a simplification, its range: the largest tilt (angle between body z and world
    z) [rad] and the largest |psi| [rad] it is documented for (None: no bound), with what it
    assumes there (docs/model.md section 3)."""

    name: str
    id: int
    module: str
    quaternion: bool
    world_velocity: bool
    euler_rates: bool
    summary: str
    max_tilt_rad: float | None = None
    max_abs_psi_rad: float | None = None
    assumes: str = ""

    @property
    def euler(self) -> bool:
        """True for Euler-angle attitude (singular at theta = +-90 deg)."""
        return not self.quaternion

    def compiled(self) -> ModuleType:
        """The module of the model's compiled block functions (imports numba)."""
        return importlib.import_module(self.module)


MODELS: dict[str, ModelEntry] = {
    e.name: e
    for e in (
        ModelEntry("body", 0, "rotorlab.dynamics.body", False, False, False,
                   "body-frame Newton-Euler (lecture eq 35-37)"),
        ModelEntry("hybrid", 1, "rotorlab.dynamics.hybrid", False, True, False,
                   "H-frame: world translation, body rotation (lecture eq 38-44)"),
        ModelEntry("simplified", 2, "rotorlab.dynamics.simplified", False, True, True,
                   "Euler accelerations J^-1 U (lecture eq 45)",
                   max_tilt_rad=math.radians(10.0), assumes="small roll and pitch, T(Theta) = I"),
        ModelEntry("hover-linear", 3, "rotorlab.dynamics.hover_linear", False, True, True,
                   "linearised about hover (lecture eq 46)",
                   max_tilt_rad=math.radians(10.0), max_abs_psi_rad=math.radians(5.0),
                   assumes="psi = 0 and small angles, body-axis forces taken as world-axis ones"),
        ModelEntry("quaternion", 4, "rotorlab.dynamics.quaternion", True, False, False,
                   "body-frame physics with a unit quaternion attitude"),
    )
}  # fmt: skip

MODEL_NAMES: tuple[str, ...] = tuple(MODELS)


@dataclass(frozen=True)
class MotorEntry:
    """A motor form: its name (``[motor] form`` of a vehicle file), the module of its
    compiled functions, what its four state slots hold (``speed``: rotor speed [rad/s],
    ``thrust``: rotor thrust [N]) and a summary. With a ``speed`` state the models' own
    motor rows (the speed lag of rotorlab.dynamics.common) are the motor's; a ``thrust``
    motor gives the model a view of its state in rotor speeds and writes its own rows."""

    name: str
    module: str
    state: str
    summary: str

    def compiled(self) -> ModuleType:
        """The module of the motor's compiled functions (imports numba)."""
        return importlib.import_module(self.module)

    def state_of_speed(self, omega_rad_s: np.ndarray, thrust_coeff: float) -> np.ndarray:
        """The motor state (4,) of rotor speeds omega (4,) [rad/s] (C_T [N/(rad/s)^2])."""
        om = np.asarray(omega_rad_s)
        return thrust_coeff * om * om if self.state == "thrust" else om.copy()

    def speed_of_state(self, state: np.ndarray, thrust_coeff: float) -> np.ndarray:
        """Rotor speeds [rad/s] of motor states (any shape)."""
        s = np.asarray(state, dtype=float)
        return np.sqrt(np.maximum(s, 0.0) / thrust_coeff) if self.state == "thrust" else s.copy()


MOTORS: dict[str, MotorEntry] = {
    e.name: e
    for e in (
        MotorEntry("speed-lag", "rotorlab.dynamics.speed_lag", "speed",
                   "lag on rotor speed, Omega_dot = (Omega_cmd - Omega) / tau_m (Quad-Sim, RotorPy)"),
        MotorEntry("thrust-lag", "rotorlab.dynamics.thrust_lag", "thrust",
                   "lag on thrust, T_i = K w/(s + w) u_i (lecture eq 48, 51)"),
    )
}  # fmt: skip

MOTOR_NAMES: tuple[str, ...] = tuple(MOTORS)


def motor_entry(name: str) -> MotorEntry:
    """The entry of a motor form by name (ValueError naming the choices otherwise)."""
    try:
        return MOTORS[name]
    except KeyError:
        raise ValueError(f"motor form: got {name!r}, expected one of {', '.join(MOTORS)}") from None


def model_entry(name: str) -> ModelEntry:
    """The entry of a model by name (ValueError naming the choices otherwise)."""
    try:
        return MODELS[name]
    except KeyError:
        raise ValueError(f"model: got {name!r}, expected one of {', '.join(MODELS)}") from None
