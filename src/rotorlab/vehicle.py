"""Vehicle files (TOML) into validated, frozen :class:`Vehicle` objects; presets; facts.

A vehicle file holds mass, inertia (diagonal, full SPD matrix, or components), the
rotors (a + / X layout or an explicit list), thrust and torque coefficients (SI, RPM
units with an explicit unit key, or the aerodynamic form), the motor (time constant,
speed range, throttle-to-RPM fit, cut-off) and drag coefficients k1..k6. Everything
inside is SI; RPM, degrees and % exist only in the file and in printed facts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import Field, field_validator, model_validator

from . import units
from .config import StrictModel, read_toml, validate
from .errors import InputError
from .inertia import ArmPart, EscPart, HubPart, InertiaReport, MotorPart, inertia_report
from .layout import (
    NP,
    P_ARM,
    P_B,
    P_CR,
    P_CT,
    P_CUTOFF,
    P_DESAT,
    P_DRAG,
    P_G,
    P_GROUND,
    P_INV_MASS,
    P_INV_TAU,
    P_J,
    P_JINV,
    P_JTP,
    P_MASS,
    P_MIX,
    P_MIXINV,
    P_SPIN,
    P_TAU,
    P_THRMIX,
    P_WMAX,
    P_WMIN,
)
from .mixer import allocation_matrix, inverse_allocation, throttle_mixer

# --------------------------------------------------------------------------- schema


class _Positive(StrictModel):
    @field_validator("*", mode="after")
    @classmethod
    def _finite(cls, v):
        if isinstance(v, float) and not math.isfinite(v):
            raise ValueError("a finite number")
        return v


class MotorComponent(_Positive):
    mass_kg: float = Field(gt=0)
    radius_m: float = Field(gt=0)
    height_m: float = Field(gt=0)
    distance_m: float = Field(gt=0)


class EscComponent(_Positive):
    mass_kg: float = Field(gt=0)
    width_m: float = Field(gt=0)
    length_m: float = Field(gt=0)
    distance_m: float = Field(ge=0)


class HubComponent(_Positive):
    mass_kg: float = Field(gt=0)
    radius_m: float = Field(gt=0)
    height_m: float = Field(gt=0)


class ArmComponent(_Positive):
    mass_kg: float = Field(gt=0)
    radius_m: float = Field(gt=0)
    length_m: float = Field(gt=0)
    start_m: float = Field(ge=0)


class ComponentsSpec(StrictModel):
    motor: MotorComponent | None = None
    esc: EscComponent | None = None
    hub: HubComponent | None = None
    arm: ArmComponent | None = None


class InertiaSpec(StrictModel):
    diagonal_kg_m2: tuple[float, float, float] | None = None
    matrix_kg_m2: tuple[
        tuple[float, float, float], tuple[float, float, float], tuple[float, float, float]
    ] | None = None
    components: ComponentsSpec | None = None
    use: Literal["correct", "kit"] = "correct"

    @field_validator("diagonal_kg_m2")
    @classmethod
    def _diag_positive(cls, v):
        if v is not None and not all(math.isfinite(x) and x > 0 for x in v):
            raise ValueError("three positive moments of inertia in kg m^2")
        return v

    @field_validator("matrix_kg_m2")
    @classmethod
    def _spd(cls, v):
        if v is None:
            return v
        J = np.array(v, dtype=float)
        if not np.all(np.isfinite(J)) or not np.allclose(J, J.T, rtol=1e-9, atol=1e-12):
            raise ValueError("a symmetric 3x3 matrix in kg m^2")
        if np.min(np.linalg.eigvalsh(J)) <= 0:
            raise ValueError("a positive definite 3x3 matrix in kg m^2")
        return v

    @model_validator(mode="after")
    def _one_source(self):
        given = [self.diagonal_kg_m2 is not None, self.matrix_kg_m2 is not None]
        if sum(given) > 1:
            raise ValueError("only one of diagonal_kg_m2 and matrix_kg_m2")
        if sum(given) == 0 and self.components is None:
            raise ValueError("one of diagonal_kg_m2, matrix_kg_m2 or a [components] table")
        return self


class RotorEntry(StrictModel):
    position_m: tuple[float, float, float]
    spin: Literal["ccw", "cw"]


class AeroSpec(StrictModel):
    """Thrust T = c_T rho A r^2 Omega^2 (Okten eq 2), torque Q = c_Q rho A r^3 Omega^2."""

    thrust_coefficient: float = Field(gt=0)
    air_density_kg_m3: float = Field(gt=0, default=1.225)
    radius_m: float = Field(gt=0)
    torque_coefficient: float | None = Field(default=None, gt=0)


ThrustUnit = Literal["N/(rad/s)^2", "N/RPM^2"]
TorqueUnit = Literal["N m/(rad/s)^2", "N m/RPM^2"]


class RotorsSpec(StrictModel):
    layout: Literal["plus", "x"] | None = None
    arm_length_m: float | None = Field(default=None, gt=0)
    first_rotor_angle_deg: float | None = None
    numbering: Literal["ccw", "cw"] = "ccw"
    first_rotor_spin: Literal["ccw", "cw"] = "ccw"
    list: tuple[RotorEntry, ...] | None = None
    frame: Literal["flu", "frd"] = "flu"
    thrust_coefficient: float | None = Field(default=None, gt=0)
    thrust_coefficient_unit: ThrustUnit = "N/(rad/s)^2"
    torque_coefficient: float | None = Field(default=None, gt=0)
    torque_coefficient_unit: TorqueUnit = "N m/(rad/s)^2"
    torque_per_thrust_m: float | None = Field(default=None, gt=0)
    aerodynamic: AeroSpec | None = None
    rotor_inertia_kg_m2: float = Field(default=0.0, ge=0)

    @model_validator(mode="after")
    def _consistent(self):
        if (self.layout is None) == (self.list is None):
            raise ValueError("exactly one of 'layout' (with arm_length_m) or a rotor 'list'")
        if self.layout is not None and self.arm_length_m is None:
            raise ValueError("arm_length_m with a layout")
        if self.list is not None and len(self.list) != 4:
            raise ValueError("a list of exactly 4 rotors (rotorlab models quadrotors)")
        if (self.thrust_coefficient is None) == (self.aerodynamic is None):
            raise ValueError("exactly one of thrust_coefficient or an [aerodynamic] table")
        torque_sources = [
            self.torque_coefficient is not None,
            self.torque_per_thrust_m is not None,
            self.aerodynamic is not None and self.aerodynamic.torque_coefficient is not None,
        ]
        if sum(torque_sources) != 1:
            raise ValueError(
                "exactly one of torque_coefficient, torque_per_thrust_m or "
                "aerodynamic.torque_coefficient"
            )
        return self


class MotorSpec(StrictModel):
    time_constant_s: float = Field(ge=0)
    min_speed_rad_s: float | None = Field(default=None, ge=0)
    min_speed_rpm: float | None = Field(default=None, ge=0)
    max_speed_rad_s: float | None = Field(default=None, gt=0)
    max_speed_rpm: float | None = Field(default=None, gt=0)
    throttle_to_rpm_slope: float | None = Field(default=None, gt=0)
    throttle_to_rpm_offset: float | None = None
    cutoff_throttle_pct: float = Field(default=0.0, ge=0, lt=100)

    @model_validator(mode="after")
    def _speeds(self):
        if self.min_speed_rad_s is not None and self.min_speed_rpm is not None:
            raise ValueError("only one of min_speed_rad_s and min_speed_rpm")
        if self.max_speed_rad_s is not None and self.max_speed_rpm is not None:
            raise ValueError("only one of max_speed_rad_s and max_speed_rpm")
        fit = [self.throttle_to_rpm_slope is not None, self.throttle_to_rpm_offset is not None]
        if any(fit) and not all(fit):
            raise ValueError("both throttle_to_rpm_slope and throttle_to_rpm_offset, or neither")
        has_max = self.max_speed_rad_s is not None or self.max_speed_rpm is not None
        if not has_max and not all(fit):
            raise ValueError("a maximum speed (max_speed_rad_s or max_speed_rpm) or a throttle fit")
        return self


class DragSpec(StrictModel):
    k1: float = Field(default=0.0, ge=0)
    k2: float = Field(default=0.0, ge=0)
    k3: float = Field(default=0.0, ge=0)
    k4: float = Field(default=0.0, ge=0)
    k5: float = Field(default=0.0, ge=0)
    k6: float = Field(default=0.0, ge=0)


class VehicleFile(StrictModel):
    name: str
    description: str = ""
    assumptions: tuple[str, ...] = ()
    mass_kg: float = Field(gt=0)
    gravity_m_s2: float = Field(default=9.81, ge=0)
    inertia: InertiaSpec
    rotors: RotorsSpec
    motor: MotorSpec
    drag: DragSpec = DragSpec()

    @field_validator("mass_kg", "gravity_m_s2")
    @classmethod
    def _finite(cls, v):
        if not math.isfinite(v):
            raise ValueError("a finite positive number")
        return v


# --------------------------------------------------------------------------- vehicle


def _readonly(a) -> np.ndarray:
    arr = np.array(a, dtype=float)
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class Vehicle:
    """A quadrotor's parameters, SI throughout. Arrays are read-only.

    inertia_kg_m2 (3, 3); rotor_positions_b (4, 3) [m]; rotor_spin (4,) +1 CCW seen
    from above; thrust_coeff N/(rad/s)^2; torque_coeff N m/(rad/s)^2; motor speeds
    rad/s; throttle_slope rad/s per %, throttle_offset rad/s; drag (6,) k1..k6.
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
    throttle_slope: float | None = None
    throttle_offset: float | None = None
    cutoff_throttle_pct: float = 0.0
    drag: np.ndarray = field(default_factory=lambda: _readonly(np.zeros(6)))
    layout: str = "custom"
    description: str = ""
    assumptions: tuple[str, ...] = ()
    inertia_components: InertiaReport | None = None
    source: str = ""

    # -- derived facts ------------------------------------------------------------
    @property
    def arm_length_m(self) -> float:
        """Mean horizontal distance of the rotors from the centre of mass [m]."""
        return float(np.mean(np.hypot(self.rotor_positions_b[:, 0], self.rotor_positions_b[:, 1])))

    @property
    def mixer(self) -> np.ndarray:
        """Allocation matrix A (4, 4): [Omega_i^2] to [U1 N, U2..U4 N m]."""
        return allocation_matrix(
            self.rotor_positions_b, self.rotor_spin, self.thrust_coeff, self.torque_coeff
        )

    @property
    def mixer_inverse(self) -> np.ndarray:
        """A^-1 (4, 4)."""
        return inverse_allocation(self.mixer)

    @property
    def throttle_mixer(self) -> np.ndarray:
        """The % throttle mixer (4, 4): [mc_i] = M [Z, phi, theta, psi]."""
        return throttle_mixer(self.mixer)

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

    def to_params(
        self,
        *,
        drag: bool = True,
        gyroscopic: bool = True,
        ground: bool = False,
        desaturation: str = "clip",
    ) -> np.ndarray:
        """The kernel's parameter row (NP,) (layout.P_*); drag, gyroscopic torque, the
        ground at z = 0 and the inverse mixer's desaturation ("clip" or
        "attitude-priority") are scenario choices."""
        p = np.zeros(NP)
        p[P_MASS] = self.mass_kg
        p[P_G] = self.gravity_m_s2
        p[P_J : P_J + 9] = self.inertia_kg_m2.ravel()
        p[P_JINV : P_JINV + 9] = np.linalg.inv(self.inertia_kg_m2).ravel()
        p[P_JTP] = self.rotor_inertia_kg_m2 if gyroscopic else 0.0
        p[P_MIX : P_MIX + 16] = self.mixer.ravel()
        p[P_MIXINV : P_MIXINV + 16] = self.mixer_inverse.ravel()
        p[P_SPIN : P_SPIN + 4] = self.rotor_spin
        p[P_TAU] = self.motor_time_constant_s
        p[P_WMIN] = self.min_speed_rad_s
        p[P_WMAX] = self.max_speed_rad_s
        p[P_CR] = self.throttle_slope if self.throttle_slope is not None else 0.0
        p[P_B] = self.throttle_offset if self.throttle_offset is not None else 0.0
        p[P_CUTOFF] = self.cutoff_throttle_pct
        p[P_DRAG : P_DRAG + 6] = self.drag if drag else 0.0
        p[P_ARM] = self.arm_length_m
        p[P_THRMIX : P_THRMIX + 16] = self.throttle_mixer.ravel()
        p[P_CT] = self.thrust_coeff
        p[P_GROUND] = 1.0 if ground else 0.0
        p[P_DESAT] = 1.0 if desaturation == "attitude-priority" else 0.0
        p[P_INV_MASS] = 1.0 / self.mass_kg
        tau = self.motor_time_constant_s
        p[P_INV_TAU] = 1.0 / tau if tau > 0.0 else 0.0
        return p


# --------------------------------------------------------------------------- building

PRESETS = ("quadsim-plus", "quadsim-x", "crazyflie", "qball-x4")


def _layout_positions(spec: RotorsSpec) -> tuple[np.ndarray, np.ndarray]:
    """Rotor positions (4, 3) and spins (4,) of a + / X layout."""
    a0 = spec.first_rotor_angle_deg
    if a0 is None:
        a0 = 0.0 if spec.layout == "plus" else -45.0
    step = 90.0 if spec.numbering == "ccw" else -90.0
    ang = units.deg_to_rad(a0 + step * np.arange(4))
    d = spec.arm_length_m
    pos = np.stack([d * np.cos(ang), d * np.sin(ang), np.zeros(4)], axis=1)
    pos[np.abs(pos) < 1e-15] = 0.0
    first = 1.0 if spec.first_rotor_spin == "ccw" else -1.0
    spin = first * np.array([1.0, -1.0, 1.0, -1.0])
    return pos, spin


def _coefficients(spec: RotorsSpec) -> tuple[float, float]:
    if spec.aerodynamic is not None:
        a = spec.aerodynamic
        area = math.pi * a.radius_m**2
        ct = a.thrust_coefficient * a.air_density_kg_m3 * area * a.radius_m**2
        cq = (
            a.torque_coefficient * a.air_density_kg_m3 * area * a.radius_m**3
            if a.torque_coefficient is not None
            else None
        )
    else:
        ct = spec.thrust_coefficient
        if spec.thrust_coefficient_unit == "N/RPM^2":
            ct = units.per_rpm2_to_per_rad_s2(ct)
        cq = None
    if spec.torque_coefficient is not None:
        cq = spec.torque_coefficient
        if spec.torque_coefficient_unit == "N m/RPM^2":
            cq = units.per_rpm2_to_per_rad_s2(cq)
    elif spec.torque_per_thrust_m is not None:
        cq = spec.torque_per_thrust_m * ct
    return float(ct), float(cq)


def build_vehicle(spec: VehicleFile, source: str = "", prefix: str = "") -> Vehicle:
    """A :class:`Vehicle` from a validated vehicle file (``prefix``: its key in the file)."""
    pre = f"{prefix}." if prefix else ""
    report = None
    if spec.inertia.components is not None:
        c = spec.inertia.components
        report = inertia_report(
            MotorPart(**c.motor.model_dump()) if c.motor else None,
            EscPart(**c.esc.model_dump()) if c.esc else None,
            HubPart(**c.hub.model_dump()) if c.hub else None,
            ArmPart(**c.arm.model_dump()) if c.arm else None,
        )
    if spec.inertia.diagonal_kg_m2 is not None:
        J = np.diag(spec.inertia.diagonal_kg_m2)
    elif spec.inertia.matrix_kg_m2 is not None:
        J = np.array(spec.inertia.matrix_kg_m2, dtype=float)
    else:
        J = report.correct if spec.inertia.use == "correct" else report.kit
    r = spec.rotors
    if r.layout is not None:
        pos, spin = _layout_positions(r)
        layout = r.layout
    else:
        pos = np.array([e.position_m for e in r.list], dtype=float)
        spin = np.array([1.0 if e.spin == "ccw" else -1.0 for e in r.list])
        if r.frame == "frd":
            pos = pos * np.array([1.0, -1.0, -1.0])
        layout = "custom"
    ct, cq = _coefficients(r)
    m = spec.motor
    slope = offset = None
    if m.throttle_to_rpm_slope is not None:
        slope = units.rpm_to_rad_s(m.throttle_to_rpm_slope)
        offset = units.rpm_to_rad_s(m.throttle_to_rpm_offset)
    if m.max_speed_rad_s is not None:
        wmax = m.max_speed_rad_s
    elif m.max_speed_rpm is not None:
        wmax = units.rpm_to_rad_s(m.max_speed_rpm)
    else:
        wmax = slope * 100.0 + offset
    if m.min_speed_rad_s is not None:
        wmin = m.min_speed_rad_s
    elif m.min_speed_rpm is not None:
        wmin = units.rpm_to_rad_s(m.min_speed_rpm)
    else:
        wmin = 0.0
    if wmin >= wmax:
        field_ = "min_speed_rpm" if m.min_speed_rpm is not None else "min_speed_rad_s"
        given = getattr(m, field_)
        key = f"{pre}motor.{field_}"
        expected = (
            f"a minimum speed below the maximum {wmax:.6g} rad/s = {units.rad_s_to_rpm(wmax):.6g} RPM"
        )
        raise InputError(
            f"{source}: key '{key}': got {given!r}, expected {expected}",
            file=source, key=key, value=given, expected=expected,
        )  # fmt: skip
    d = spec.drag
    try:
        inverse_allocation(allocation_matrix(pos, spin, ct, cq))
    except ValueError as exc:
        raise InputError(f"{source}: key '{pre}rotors': {exc}", file=source, key=f"{pre}rotors") from None
    return Vehicle(
        name=spec.name,
        mass_kg=spec.mass_kg,
        gravity_m_s2=spec.gravity_m_s2,
        inertia_kg_m2=_readonly(J),
        rotor_positions_b=_readonly(pos),
        rotor_spin=_readonly(spin),
        thrust_coeff=ct,
        torque_coeff=cq,
        rotor_inertia_kg_m2=r.rotor_inertia_kg_m2,
        motor_time_constant_s=m.time_constant_s,
        min_speed_rad_s=float(wmin),
        max_speed_rad_s=float(wmax),
        throttle_slope=slope,
        throttle_offset=offset,
        cutoff_throttle_pct=m.cutoff_throttle_pct,
        drag=_readonly([d.k1, d.k2, d.k3, d.k4, d.k5, d.k6]),
        layout=layout,
        description=spec.description,
        assumptions=spec.assumptions,
        inertia_components=report,
        source=source,
    )


def parse_vehicle(data: dict, source: str, prefix: str = "") -> Vehicle:
    """A Vehicle from an already-parsed TOML table (errors name ``source`` and key)."""
    return build_vehicle(validate(VehicleFile, data, source, prefix), source, prefix)


def preset_path(name: str) -> Path:
    """Path of a shipped preset file."""
    return Path(str(resources.files("rotorlab") / "presets" / f"{name}.toml"))


def load_vehicle(name_or_path: str | Path, *, relative_to: Path | None = None) -> Vehicle:
    """A preset by name (see PRESETS) or a vehicle TOML file by path."""
    s = str(name_or_path)
    if s in PRESETS:
        path = preset_path(s)
    else:
        path = Path(s)
        if relative_to is not None and not path.is_absolute():
            path = relative_to / path
        if not path.is_file() and path.suffix != ".toml":
            raise InputError(
                f"unknown vehicle {s!r}: expected a preset ({', '.join(PRESETS)}) or a "
                "path to a .toml file",
                value=s,
            )
    return parse_vehicle(read_toml(path), str(path))
