"""Inertia of a '+' quadrotor from its components (docs/model.md section 6, Canal eq 24-40).

The vehicle is split into simple solids of constant density, each placed with the
parallel-axis theorem J = J_com + m d^2 (Canal eq 24) and summed:

- four motors: solid cylinders (m, r, h) standing on the arms at distance d, base at
  arm level;
- four ESCs: flat plates a x b lying on the arms (b along the arm) at distance ds;
- one hub: a solid cylinder (m, r, H) centred on the origin, axis z;
- four arms: solid rods (m, r, L) along the arm from distance da to da + L.

The arms lie on +x, +y, -x, -y. Body frame: x forward, y left, z up; the origin is the
geometric centre of the frame at arm level, which the sources (and hence this module)
take as the centre of mass. The motors sit above the arm plane, so the true centre of
mass is slightly higher (4.5 mm for the Quad-Sim vehicle, lowering Jxx and Jyy about it
by M z_c^2, 0.2 %); like the sources, the formulas here ignore that shift. The result is
diagonal because the '+' layout is symmetric about the x-z and y-z planes.

Two arm formulas exist. The correct one places a rod about a perpendicular axis through
its own centre and shifts it by its centre's distance, m (r^2/4 + L^2/12) + m (da + L/2)^2.
The Quad-Sim kit writes m (r^2/4 + L^2/3 + da^2), which drops the cross term m da L; it
gives the kit's published J (Jxx = Jyy = 0.0094999, Jzz = 0.018576 kg m^2) while the
correct formula gives 0.010349 / 0.020275 kg m^2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from types import MappingProxyType
from typing import Literal

import numpy as np

__all__ = [
    "ArmPart",
    "EscPart",
    "Formula",
    "HubPart",
    "InertiaReport",
    "MotorPart",
    "arm_inertia",
    "component_inertias",
    "esc_inertia",
    "hub_inertia",
    "inertia_from_components",
    "inertia_report",
    "motor_inertia",
    "point_mass_inertia",
    "total_mass",
]

Formula = Literal["correct", "kit"]
_FORMULAS: tuple[str, ...] = ("correct", "kit")


def _check_fields(part: object) -> None:
    """Coerce every field of a frozen part to float; raise ValueError if negative or not finite."""
    name = type(part).__name__
    for f in fields(part):  # type: ignore[arg-type]
        raw = getattr(part, f.name)
        if isinstance(raw, bool):
            raise ValueError(f"{name}.{f.name}: got {raw!r}, expected a number >= 0")
        try:
            value = float(raw)
        except (TypeError, ValueError):
            raise ValueError(f"{name}.{f.name}: got {raw!r}, expected a number >= 0") from None
        if not math.isfinite(value) or value < 0.0:
            raise ValueError(f"{name}.{f.name}: got {raw!r}, expected a finite number >= 0")
        object.__setattr__(part, f.name, value)


@dataclass(frozen=True)
class MotorPart:
    """One of four motors: a solid cylinder standing on its arm, base at arm level.

    Attributes:
        mass_kg: mass of one motor (kg).
        radius_m: cylinder radius r (m).
        height_m: cylinder height h above the arm (m).
        distance_m: distance d from the vehicle centre to the motor axis (m).
    """

    mass_kg: float
    radius_m: float
    height_m: float
    distance_m: float

    def __post_init__(self) -> None:
        _check_fields(self)


@dataclass(frozen=True)
class EscPart:
    """One of four ESCs: a flat plate lying on its arm.

    Attributes:
        mass_kg: mass of one ESC (kg).
        width_m: plate width a, across the arm (m).
        length_m: plate length b, along the arm (m).
        distance_m: distance ds from the vehicle centre to the plate centre (m).
    """

    mass_kg: float
    width_m: float
    length_m: float
    distance_m: float

    def __post_init__(self) -> None:
        _check_fields(self)


@dataclass(frozen=True)
class HubPart:
    """The central hub: a solid cylinder centred on the origin, axis along z.

    Attributes:
        mass_kg: hub mass (kg).
        radius_m: cylinder radius r (m).
        height_m: cylinder height H, centred on the arm plane (m).
    """

    mass_kg: float
    radius_m: float
    height_m: float

    def __post_init__(self) -> None:
        _check_fields(self)


@dataclass(frozen=True)
class ArmPart:
    """One of four arms: a solid rod along its arm from distance da to da + L.

    Attributes:
        mass_kg: mass of one arm (kg).
        radius_m: rod radius r (m).
        length_m: rod length L (m).
        start_m: distance da from the vehicle centre to the rod's inner end (m).
    """

    mass_kg: float
    radius_m: float
    length_m: float
    start_m: float

    def __post_init__(self) -> None:
        _check_fields(self)


def _check_formula(formula: str) -> None:
    if formula not in _FORMULAS:
        raise ValueError(f"formula: got {formula!r}, expected one of {', '.join(_FORMULAS)}")


def motor_inertia(motor: MotorPart) -> np.ndarray:
    """Diagonal inertia of the four motors about the vehicle centre (Canal eq 25-28).

    About a horizontal axis through its base a motor has m (r^2/4 + h^2/3); the two
    motors off that axis add m d^2 each. About z each has m r^2/2 + m d^2.

    Returns:
        (3,) array [Jxx, Jyy, Jzz] in kg m^2.
    """
    m, r, h, d = motor.mass_kg, motor.radius_m, motor.height_m, motor.distance_m
    own = m * (r**2 / 4.0 + h**2 / 3.0)
    jxy = 4.0 * own + 2.0 * m * d**2
    jz = 4.0 * (m * r**2 / 2.0 + m * d**2)
    return np.array([jxy, jxy, jz])


def esc_inertia(esc: EscPart) -> np.ndarray:
    """Diagonal inertia of the four ESCs about the vehicle centre (Canal eq 29-33).

    About its own arm's axis a plate has m a^2/12; about the other horizontal axis
    m b^2/12 + m ds^2; about z m (a^2 + b^2)/12 + m ds^2.

    Returns:
        (3,) array [Jxx, Jyy, Jzz] in kg m^2.
    """
    m, a, b, ds = esc.mass_kg, esc.width_m, esc.length_m, esc.distance_m
    jxy = 2.0 * m * a**2 / 12.0 + 2.0 * (m * b**2 / 12.0 + m * ds**2)
    jz = 4.0 * (m * (a**2 + b**2) / 12.0 + m * ds**2)
    return np.array([jxy, jxy, jz])


def hub_inertia(hub: HubPart) -> np.ndarray:
    """Diagonal inertia of the hub cylinder about its centre (Canal eq 34-35).

    Returns:
        (3,) array [m r^2/4 + m H^2/12, same, m r^2/2] in kg m^2.
    """
    m, r, H = hub.mass_kg, hub.radius_m, hub.height_m
    jxy = m * r**2 / 4.0 + m * H**2 / 12.0
    return np.array([jxy, jxy, m * r**2 / 2.0])


def arm_inertia(arm: ArmPart, *, formula: Formula = "correct") -> np.ndarray:
    """Diagonal inertia of the four arm rods about the vehicle centre (Canal eq 36-39).

    About its own axis a rod has m r^2/2. About a perpendicular axis through the vehicle
    centre it has m (r^2/4 + L^2/12) + m (da + L/2)^2 ("correct") or the Quad-Sim kit's
    m (r^2/4 + L^2/3 + da^2) ("kit"), which is smaller by m da L.

    Args:
        arm: the arm part.
        formula: "correct" or "kit".

    Returns:
        (3,) array [Jxx, Jyy, Jzz] in kg m^2.

    Raises:
        ValueError: for an unknown formula.
    """
    _check_formula(formula)
    m, r, L, da = arm.mass_kg, arm.radius_m, arm.length_m, arm.start_m
    if formula == "correct":
        perp = m * (r**2 / 4.0 + L**2 / 12.0) + m * (da + L / 2.0) ** 2
    else:
        perp = m * (r**2 / 4.0 + L**2 / 3.0 + da**2)
    jxy = 2.0 * (m * r**2 / 2.0) + 2.0 * perp
    jz = 4.0 * perp
    return np.array([jxy, jxy, jz])


def _check_parts(
    motor: MotorPart | None,
    esc: EscPart | None,
    hub: HubPart | None,
    arm: ArmPart | None,
) -> None:
    expected = (("motor", motor, MotorPart), ("esc", esc, EscPart), ("hub", hub, HubPart),
                ("arm", arm, ArmPart))
    for name, part, cls in expected:
        if part is not None and not isinstance(part, cls):
            raise ValueError(f"{name}: got {type(part).__name__}, expected {cls.__name__} or None")
    if motor is None and esc is None and hub is None and arm is None:
        raise ValueError(
            "inertia needs at least one component; all of motor, esc, hub, arm are None"
        )


def component_inertias(
    motor: MotorPart | None,
    esc: EscPart | None,
    hub: HubPart | None,
    arm: ArmPart | None,
    *,
    formula: Formula = "correct",
) -> dict[str, np.ndarray]:
    """Per-component diagonal inertia about the vehicle centre.

    Returns:
        dict with keys among "motors", "escs", "hub", "arms" (the parts given, in that
        order), each a (3,) array [Jxx, Jyy, Jzz] in kg m^2 summed over the copies.

    Raises:
        ValueError: if every part is None, a part has the wrong type, or the formula is
            unknown.
    """
    _check_formula(formula)
    _check_parts(motor, esc, hub, arm)
    out: dict[str, np.ndarray] = {}
    if motor is not None:
        out["motors"] = motor_inertia(motor)
    if esc is not None:
        out["escs"] = esc_inertia(esc)
    if hub is not None:
        out["hub"] = hub_inertia(hub)
    if arm is not None:
        out["arms"] = arm_inertia(arm, formula=formula)
    return out


def inertia_from_components(
    motor: MotorPart | None,
    esc: EscPart | None,
    hub: HubPart | None,
    arm: ArmPart | None,
    *,
    formula: Formula = "correct",
) -> np.ndarray:
    """Inertia of a '+' quadrotor from its components (Canal eq 40).

    Args:
        motor: one of the four motors, or None to omit motors.
        esc: one of the four ESCs, or None.
        hub: the hub, or None.
        arm: one of the four arms, or None.
        formula: "correct" (default) or "kit" (the Quad-Sim arm formula).

    Returns:
        (3, 3) diagonal inertia in kg m^2, body frame (x forward, y left, z up), about the
        geometric centre at arm level (taken as the centre of mass, see the module notes).

    Raises:
        ValueError: if every part is None, a part has the wrong type, or the formula is
            unknown.
    """
    parts = component_inertias(motor, esc, hub, arm, formula=formula)
    return np.diag(np.sum(list(parts.values()), axis=0))


def total_mass(
    motor: MotorPart | None,
    esc: EscPart | None,
    hub: HubPart | None,
    arm: ArmPart | None,
) -> float:
    """Total mass (kg) of the parts given: 4 motors + 4 ESCs + hub + 4 arms."""
    _check_parts(motor, esc, hub, arm)
    m = 0.0
    for part, count in ((motor, 4), (esc, 4), (hub, 1), (arm, 4)):
        if part is not None:
            m += count * part.mass_kg
    return m


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class InertiaReport:
    """Both inertia figures of a component model, for printing side by side.

    Attributes:
        correct: (3, 3) inertia with the correct arm formula (kg m^2).
        kit: (3, 3) inertia with the Quad-Sim kit's arm formula (kg m^2).
        breakdown: component name ("motors", "escs", "hub", "arms") -> (3,) diagonal
            [Jxx, Jyy, Jzz] (kg m^2) with the correct formula.
        breakdown_kit: the same with the kit's arm formula (only "arms" differs).
        mass_kg: total mass of the parts given (kg).
    """

    correct: np.ndarray
    kit: np.ndarray
    breakdown: MappingProxyType[str, np.ndarray] = field(repr=False)
    breakdown_kit: MappingProxyType[str, np.ndarray] = field(repr=False)
    mass_kg: float

    @property
    def difference(self) -> np.ndarray:
        """(3,) diagonal of correct - kit (kg m^2): [2 m da L, 2 m da L, 4 m da L]."""
        return np.diag(self.correct) - np.diag(self.kit)


def inertia_report(
    motor: MotorPart | None,
    esc: EscPart | None,
    hub: HubPart | None,
    arm: ArmPart | None,
) -> InertiaReport:
    """Inertia with both arm formulas plus the per-component breakdown.

    Raises:
        ValueError: as :func:`inertia_from_components`.
    """
    parts_c = component_inertias(motor, esc, hub, arm, formula="correct")
    parts_k = component_inertias(motor, esc, hub, arm, formula="kit")
    return InertiaReport(
        correct=_frozen(np.diag(np.sum(list(parts_c.values()), axis=0))),
        kit=_frozen(np.diag(np.sum(list(parts_k.values()), axis=0))),
        breakdown=MappingProxyType({k: _frozen(v) for k, v in parts_c.items()}),
        breakdown_kit=MappingProxyType({k: _frozen(v) for k, v in parts_k.items()}),
        mass_kg=total_mass(motor, esc, hub, arm),
    )


def point_mass_inertia(
    masses_kg: np.ndarray,
    positions_m: np.ndarray,
    *,
    about: np.ndarray | None = None,
) -> np.ndarray:
    """Full inertia tensor of point masses: sum m (|r|^2 I - r r^T), r from the reference.

    Args:
        masses_kg: (n,) masses (kg), each >= 0.
        positions_m: (n, 3) positions (m).
        about: (3,) reference point (m); None (default) uses the mass-weighted centre.

    Returns:
        (3, 3) symmetric inertia tensor in kg m^2.

    Raises:
        ValueError: for wrong shapes, negative or non-finite values, or (with about=None)
            a total mass of zero.
    """
    m = np.asarray(masses_kg, dtype=float)
    p = np.asarray(positions_m, dtype=float)
    if m.ndim != 1:
        raise ValueError(f"masses_kg: got shape {m.shape}, expected (n,)")
    if p.shape != (m.shape[0], 3):
        raise ValueError(f"positions_m: got shape {p.shape}, expected ({m.shape[0]}, 3)")
    if not np.all(np.isfinite(m)) or np.any(m < 0.0):
        raise ValueError("masses_kg: expected finite masses >= 0")
    if not np.all(np.isfinite(p)):
        raise ValueError("positions_m: expected finite positions")
    if about is None:
        total = m.sum()
        if not total > 0.0:
            raise ValueError("masses_kg: total mass is 0, the mass-weighted centre is undefined")
        centre = (m @ p) / total
    else:
        centre = np.asarray(about, dtype=float)
        if centre.shape != (3,) or not np.all(np.isfinite(centre)):
            raise ValueError(f"about: got {about!r}, expected a finite (3,) point")
    r = p - centre
    second = (r * m[:, None]).T @ r  # sum m r r^T, (3, 3)
    J = np.trace(second) * np.eye(3) - second
    return 0.5 * (J + J.T)
