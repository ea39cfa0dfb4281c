"""The vehicle: :class:`Vehicle`, a quadrotor's parameters as typed SI data, and its facts.

A Vehicle is built from a vehicle file by :mod:`rotorlab.vehicle.build` (the file's
schema is :mod:`rotorlab.vehicle.schema`); the mixer comes from rotor geometry
(:mod:`rotorlab.vehicle.mixer`), the inertia may come from components
(:mod:`rotorlab.vehicle.inertia`). Everything inside is SI; RPM, degrees and % exist only
in the file and in printed facts. The kernel's parameter row of a vehicle is
:func:`rotorlab.params.vehicle_params`: a Vehicle knows no array offsets.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from .mixer import allocation_matrix, inverse_allocation, throttle_mixer

#: the rotor-aerodynamics coefficients of Vehicle.aero, in order (the vehicle file's [aero] keys)
AERO_KEYS = ("k_d", "k_z", "k_h", "k_flap", "c_dx", "c_dy", "c_dz")

#: the default leg height of the landing gear, as a share of the arm length (feet under the rotors)
LEG_HEIGHT_PER_ARM = 0.25
#: Chen and Rincon-Mora's open-circuit voltage of a lithium-ion polymer cell [V] at state of
#: charge s (IEEE Trans. Energy Conversion 21(2), 2006, their fit to a TCL PL-383562 cell):
#: a0 exp(a1 s) + a2 + a3 s + a4 s^2 + a5 s^3, these (a0, .., a5); 4.10 V full, 2.65 V empty
CHEN_OCV = (-1.031, -35.0, 3.685, 0.2156, -0.1178, 0.3201)

if TYPE_CHECKING:
    from .inertia import InertiaReport


def readonly_array(a) -> np.ndarray:
    """A read-only float64 copy of ``a`` (the arrays of a Vehicle)."""
    arr = np.array(a, dtype=float)
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class Battery:
    """A battery pack as a Thevenin circuit (docs/model.md section 12), SI throughout.

    cells in series; capacity_ah Q [Ah]; r0_ohm the pack's series resistance, r1_ohm and
    c1_f [F] its RC pair (c1_f 0 when r1_ohm is 0); initial_soc 0..1; cutoff_v_per_cell and
    nominal_v_per_cell [V]; efficiency of motors and ESCs (shaft power / electrical power);
    avionics_w a constant load [W]; ocv_table (n, 2) (state of charge, volts per cell)
    points, or None for Chen and Rincon-Mora's curve (:data:`CHEN_OCV`)."""

    cells: int
    capacity_ah: float
    r0_ohm: float
    efficiency: float
    r1_ohm: float = 0.0
    c1_f: float = 0.0
    initial_soc: float = 1.0
    cutoff_v_per_cell: float = 3.3
    nominal_v_per_cell: float = 3.7
    avionics_w: float = 0.0
    ocv_table: np.ndarray | None = None

    @property
    def nominal_v(self) -> float:
        """The pack's nominal voltage [V], at which the motor's speed range holds."""
        return self.cells * self.nominal_v_per_cell

    @property
    def cutoff_v(self) -> float:
        """The pack's cut-off voltage [V] (the endurance metric's end)."""
        return self.cells * self.cutoff_v_per_cell

    @property
    def tau_s(self) -> float:
        """The RC pair's time constant R1 C1 [s]."""
        return self.r1_ohm * self.c1_f

    def cell_ocv(self, soc: np.ndarray | float) -> np.ndarray:
        """The cell's open-circuit voltage [V] at state(s) of charge soc: linear in the
        table (held beyond its ends) or Chen and Rincon-Mora's curve."""
        s = np.asarray(soc, dtype=float)
        if self.ocv_table is None:
            a = CHEN_OCV
            return a[0] * np.exp(a[1] * s) + a[2] + a[3] * s + a[4] * s**2 + a[5] * s**3
        return np.interp(s, self.ocv_table[:, 0], self.ocv_table[:, 1])

    def ocv(self, soc: np.ndarray | float) -> np.ndarray:
        """The pack's open-circuit voltage [V]: cells x the cell's."""
        return self.cells * self.cell_ocv(soc)


@dataclass(frozen=True, eq=False)
class Vehicle:
    """A quadrotor's parameters, SI throughout. Arrays are read-only.

    inertia_kg_m2 (3, 3); rotor_positions_b (4, 3) [m]; rotor_spin (4,) +1 CCW seen
    from above; thrust_coeff N/(rad/s)^2; torque_coeff N m/(rad/s)^2; motor speeds
    rad/s; throttle_slope rad/s per %, throttle_offset rad/s; drag (6,) k1..k6; battery: the
    pack (a :class:`Battery`, flown with the scenario's battery = true) or None.
    motor_form: "speed-lag" (Omega lags its command by motor_time_constant_s) or
    "thrust-lag" (thrust lags K u_i with 1/w = motor_time_constant_s; pwm_gain_n is K [N],
    the thrust of full PWM, and max_speed_rad_s = sqrt(K / C_T)).
    """

    name: str
    mass_kg: float
    gravity_m_s2: float
    inertia_kg_m2: np.ndarray
    rotor_positions_b: np.ndarray
    rotor_spin: np.ndarray
    thrust_coeff: float
    torque_coeff: float
    rotor_inertia_kg_m2: float
    motor_time_constant_s: float
    min_speed_rad_s: float
    max_speed_rad_s: float
    motor_form: str = "speed-lag"
    pwm_gain_n: float | None = None
    throttle_slope: float | None = None
    throttle_offset: float | None = None
    cutoff_throttle_pct: float = 0.0
    drag: np.ndarray = field(default_factory=lambda: readonly_array(np.zeros(6)))
    rotor_radius_m: float | None = None
    aero: np.ndarray = field(default_factory=lambda: readonly_array(np.zeros(len(AERO_KEYS))))
    leg_height_m: float | None = None  # the feet under the rotors this far below the centre of mass [m]
    landing_points_b: np.ndarray | None = None  # (n, 3) contact points given instead of the feet [m]
    battery: Battery | None = None
    layout: str = "custom"
    description: str = ""
    assumptions: tuple[str, ...] = ()
    inertia_components: InertiaReport | None = None
    source: str = ""

    # -- derived facts ------------------------------------------------------------
    @property
    def contact_points_b(self) -> np.ndarray:
        """(n, 3) where the vehicle touches the floor of the ground contact model, body axes [m]:
        the landing gear's points, or a foot under each rotor hub (its x, y) at z = -leg height
        (default LEG_HEIGHT_PER_ARM times the arm length)."""
        if self.landing_points_b is not None:
            return self.landing_points_b
        h = self.leg_height_m if self.leg_height_m is not None else LEG_HEIGHT_PER_ARM * self.arm_length_m
        feet = np.array(self.rotor_positions_b, dtype=float)
        feet[:, 2] = -h
        return readonly_array(feet)

    @property
    def arm_length_m(self) -> float:
        """Mean horizontal distance of the rotors from the centre of mass [m]."""
        return float(np.mean(np.hypot(self.rotor_positions_b[:, 0], self.rotor_positions_b[:, 1])))

    # the three mixers are computed once per vehicle (read-only; a frozen vehicle's fields
    # never change, and dataclasses.replace makes a new vehicle with its own)
    @cached_property
    def mixer(self) -> np.ndarray:
        """Allocation matrix A (4, 4), read-only: [Omega_i^2] to [U1 N, U2..U4 N m]."""
        return readonly_array(
            allocation_matrix(self.rotor_positions_b, self.rotor_spin, self.thrust_coeff, self.torque_coeff)
        )

    @cached_property
    def mixer_inverse(self) -> np.ndarray:
        """A^-1 (4, 4), read-only."""
        return readonly_array(inverse_allocation(self.mixer))

    @cached_property
    def throttle_mixer(self) -> np.ndarray:
        """The % throttle mixer (4, 4), read-only: [mc_i] = M [Z, phi, theta, psi]."""
        return readonly_array(throttle_mixer(self.mixer))

    @property
    def weight_n(self) -> float:
        return self.mass_kg * self.gravity_m_s2

    @property
    def hover_speed_rad_s(self) -> float:
        """Omega_0 = sqrt(M g / (4 C_T)) (Canal eq 17-19)."""
        return math.sqrt(self.weight_n / (self.mixer[0].sum()))

    @property
    def has_throttle_map(self) -> bool:
        return self.throttle_slope is not None

    def throttle_for_speed(self, omega_rad_s: float) -> float:
        """% throttle whose steady speed is omega (inverse of Okten eq 6)."""
        if self.throttle_slope is None or self.throttle_offset is None:
            raise ValueError(f"vehicle '{self.name}' has no throttle-to-RPM fit")
        return (omega_rad_s - self.throttle_offset) / self.throttle_slope

    @property
    def hover_throttle_pct(self) -> float | None:
        if not self.has_throttle_map:
            return None
        return self.throttle_for_speed(self.hover_speed_rad_s)

    @property
    def max_thrust_per_rotor_n(self) -> float:
        return self.thrust_coeff * self.max_speed_rad_s**2

    @property
    def thrust_to_weight(self) -> float:
        return self.mixer[0].sum() * self.max_speed_rad_s**2 / self.weight_n
