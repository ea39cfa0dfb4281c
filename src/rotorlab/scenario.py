"""Scenario files (TOML) into a validated, frozen :class:`Scenario`.

A scenario names the vehicle (preset or path), the model, the integrator and its step,
the duration, the initial conditions (the Quad-Sim fields; degrees and RPM allowed
where the key names the unit), the controller and its gains, the command signals per
channel, an optional position path, and disturbances. Units sit in the key names
(``phi_deg``, ``z_m``, ``omega1_rpm``); everything is SI inside.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import Field, ValidationError, field_validator, model_validator

from . import units
from .config import StrictModel, read_toml, validate, validation_to_input_error
from .control.registry import CONTROLLER_NAMES, POSITION_CONTROLLERS, controller_entry
from .dynamics.registry import MODEL_NAMES
from .errors import InputError
from .layout import (
    G_CAS_AMAX,
    G_CAS_ATT,
    G_CAS_POS,
    G_CAS_RATE_KP,
    G_CAS_RATE_MAX,
    G_CAS_VEL,
    G_CAS_VMAX,
    G_HOVER,
    G_ILIM,
    G_KD,
    G_KI,
    G_KP,
    G_LQR,
    G_POS_KD,
    G_POS_KP,
    G_SE3_KR,
    G_SE3_KV,
    G_SE3_KW,
    G_SE3_KX,
    G_TILT,
    NG,
)
from .signals import Constant, Signal, Table, parse_signal
from .vehicle import PRESETS, Vehicle, load_vehicle, parse_vehicle

# ----------------------------------------------------------------- channels and units

_ANGLE = {"deg": units.DEG_TO_RAD, "rad": 1.0}
_LENGTH = {"m": 1.0, "ft": units.FT_TO_M}

#: the four reference channels of each command set: (name, SI unit, {key unit: factor})
CHANNELS: dict[str, tuple[tuple[str, str, dict[str, float]], ...]] = {
    "attitude": (
        ("phi", "rad", _ANGLE),
        ("theta", "rad", _ANGLE),
        ("psi", "rad", _ANGLE),
        ("z", "m", _LENGTH),
    ),
    "position": (
        ("x", "m", _LENGTH),
        ("y", "m", _LENGTH),
        ("psi", "rad", _ANGLE),
        ("z", "m", _LENGTH),
    ),
    "throttle": tuple((f"throttle{i}", "pct", {"pct": 1.0}) for i in range(1, 5)),
    "speed": tuple(
        (f"omega{i}", "rad_s", {"rad_s": 1.0, "rpm": units.RPM_TO_RAD_S}) for i in range(1, 5)
    ),
    "wrench": (
        ("U1", "N", {"N": 1.0}),
        ("U2", "N_m", {"N_m": 1.0}),
        ("U3", "N_m", {"N_m": 1.0}),
        ("U4", "N_m", {"N_m": 1.0}),
    ),
}

_KEY = re.compile(r"^([A-Za-z]+[0-9]?)_(.+)$")


def command_set(controller: str, actuation: str) -> str:
    """Which CHANNELS entry the commands of a controller / actuation use (the registry's
    command set; the open loop's commands are those of its actuation)."""
    return controller_entry(controller).command_set or actuation


# ----------------------------------------------------------------- schema


class LoopGains(StrictModel):
    """Gains of one loop; a gain left out takes the controller's default (Quad-Sim: the
    kit's; canal-pd: ki 0, integrator limit 1, and kp, kd required)."""

    kp: float | None = Field(default=None, ge=0)
    ki: float | None = Field(default=None, ge=0)
    kd: float | None = Field(default=None, ge=0)
    integrator_limit: float | None = Field(default=None, ge=0)


class PositionGains(StrictModel):
    kp: float = Field(default=0.32, ge=0)
    kd: float = Field(default=0.1, ge=0)
    tilt_limit_deg: float = Field(default=12.0, gt=0, lt=90)


# Quad-Sim kit (MODEL.md appendix A): outputs in % throttle, integrators limited to +-1
QUADSIM_GAINS = {
    "roll": LoopGains(kp=2.0, ki=1.1, kd=1.2, integrator_limit=1.0),
    "pitch": LoopGains(kp=2.0, ki=1.1, kd=1.2, integrator_limit=1.0),
    "yaw": LoopGains(kp=4.0, ki=0.5, kd=3.5, integrator_limit=1.0),
    "altitude": LoopGains(kp=2.0, ki=1.1, kd=3.3, integrator_limit=1.0),
}


Vec3 = float | tuple[float, float, float]


class LqrSpec(StrictModel):
    """Diagonal LQR weights: q of [x y z phi theta psi vx vy vz p q r], r of U1..U4."""

    q: tuple[float, float, float, float, float, float, float, float, float, float, float, float] | None = None
    r: tuple[float, float, float, float] | None = None

    @field_validator("q", "r")
    @classmethod
    def _positive(cls, v):
        if v is not None and not all(math.isfinite(x) and x > 0 for x in v):
            raise ValueError("positive finite weights")
        return v


class Se3Spec(StrictModel):
    """Gains of the geometric controller; per axis or one number. Defaults scale with the
    vehicle: kx = 6 m, kv = 4 m [N/m, N s/m], kR = 60 J_ii, kW = 12 J_ii."""

    kx: Vec3 | None = None
    kv: Vec3 | None = None
    kR: Vec3 | None = None
    kW: Vec3 | None = None


class CascadeSpec(StrictModel):
    position_kp_xy: float = Field(default=1.0, gt=0)
    position_kp_z: float = Field(default=1.5, gt=0)
    velocity_kp_xy: float = Field(default=3.0, gt=0)
    velocity_ki_xy: float = Field(default=0.5, ge=0)
    velocity_kp_z: float = Field(default=4.0, gt=0)
    velocity_ki_z: float = Field(default=1.0, ge=0)
    max_speed_xy_m_s: float = Field(default=3.0, gt=0)
    max_speed_z_m_s: float = Field(default=2.0, gt=0)
    max_accel_xy_m_s2: float = Field(default=5.0, gt=0)
    max_tilt_deg: float = Field(default=30.0, gt=0, lt=90)
    attitude_kp: tuple[float, float, float] = (6.0, 6.0, 3.0)
    rate_kp: tuple[float, float, float] = (20.0, 20.0, 10.0)
    max_rate_deg_s: tuple[float, float, float] = (200.0, 200.0, 100.0)


class ControllerSpec(StrictModel):
    type: Literal[CONTROLLER_NAMES] = "none"  # the registry (rotorlab.control.registry)
    actuation: Literal["throttle", "speed", "wrench"] | None = None
    rate_hz: float | None = Field(default=None, gt=0)
    hover: float | Literal["auto"] = "auto"
    # None: attitude priority for the wrench-output position controllers, clipping otherwise
    desaturation: Literal["clip", "attitude-priority"] | None = None
    roll: LoopGains | None = None
    pitch: LoopGains | None = None
    yaw: LoopGains | None = None
    altitude: LoopGains | None = None
    position: PositionGains | None = None
    lqr: LqrSpec | None = None
    se3: Se3Spec | None = None
    cascade: CascadeSpec | None = None

    @model_validator(mode="after")
    def _consistent(self):
        if self.type != "none" and self.actuation is not None:
            raise ValueError(
                f"no 'actuation' with controller '{self.type}' (it drives the motors itself)"
            )
        if self.type == "canal-pd":
            missing = [k for k in ("roll", "pitch", "yaw", "altitude") if getattr(self, k) is None]
            if missing:
                raise ValueError(
                    "gains for every loop of canal-pd (the paper gives none): missing "
                    + ", ".join(missing)
                )
        if self.position is not None and self.type != "quadsim-position":
            raise ValueError("[controller.position] only with type = 'quadsim-position'")
        for name in ("lqr", "se3", "cascade"):
            if getattr(self, name) is not None and self.type != name:
                raise ValueError(f"[controller.{name}] only with type = '{name}'")
        return self


class AdaptiveSpec(StrictModel):
    method: Literal["RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA"] = "DOP853"
    rtol: float = Field(default=1e-9, gt=0, lt=1)
    atol: float = Field(default=1e-11, gt=0)


class InitialSpec(StrictModel):
    x_m: float = 0.0
    y_m: float = 0.0
    z_m: float = 0.0
    phi_deg: float | None = None
    phi_rad: float | None = None
    theta_deg: float | None = None
    theta_rad: float | None = None
    psi_deg: float | None = None
    psi_rad: float | None = None
    u_m_s: float = 0.0
    v_m_s: float = 0.0
    w_m_s: float = 0.0
    p_deg_s: float | None = None
    p_rad_s: float | None = None
    q_deg_s: float | None = None
    q_rad_s: float | None = None
    r_deg_s: float | None = None
    r_rad_s: float | None = None
    rotor_speed: Literal["hover", "off"] | None = None
    rotor_speed_rpm: tuple[float, float, float, float] | None = None
    rotor_speed_rad_s: tuple[float, float, float, float] | None = None

    @model_validator(mode="after")
    def _one_unit(self):
        for name in ("phi", "theta", "psi"):
            if getattr(self, f"{name}_deg") is not None and getattr(self, f"{name}_rad") is not None:
                raise ValueError(f"only one of {name}_deg and {name}_rad")
        for name in ("p", "q", "r"):
            if (
                getattr(self, f"{name}_deg_s") is not None
                and getattr(self, f"{name}_rad_s") is not None
            ):
                raise ValueError(f"only one of {name}_deg_s and {name}_rad_s")
        given = [
            self.rotor_speed is not None,
            self.rotor_speed_rpm is not None,
            self.rotor_speed_rad_s is not None,
        ]
        if sum(given) > 1:
            raise ValueError("only one of rotor_speed, rotor_speed_rpm and rotor_speed_rad_s")
        for key, val in self:
            vals = val if isinstance(val, tuple) else (val,)
            for v in vals:
                if isinstance(v, float) and not math.isfinite(v):
                    raise ValueError(f"a finite number for {key}")
        for key in ("rotor_speed_rpm", "rotor_speed_rad_s"):
            if any(s < 0 for s in getattr(self, key) or ()):
                raise ValueError(f"non-negative rotor speeds in {key}")
        return self

    def angle(self, name: str) -> float:
        deg = getattr(self, f"{name}_deg")
        rad = getattr(self, f"{name}_rad")
        return units.deg_to_rad(deg) if deg is not None else (rad or 0.0)

    def rate(self, name: str) -> float:
        deg = getattr(self, f"{name}_deg_s")
        rad = getattr(self, f"{name}_rad_s")
        return units.deg_to_rad(deg) if deg is not None else (rad or 0.0)


class PathPoint(StrictModel):
    t_s: float = Field(ge=0)
    x_m: float
    y_m: float
    z_m: float
    psi_deg: float = 0.0


class PathSpec(StrictModel):
    interpolation: Literal["hold", "linear"] = "hold"
    points: tuple[PathPoint, ...] = Field(min_length=1)

    @field_validator("points")
    @classmethod
    def _increasing(cls, pts):
        times = [p.t_s for p in pts]
        if any(b <= a for a, b in zip(times, times[1:], strict=False)):
            raise ValueError("path points with strictly increasing t_s")
        return pts


class DisturbanceSpec(StrictModel):
    force_frame: Literal["world", "body"] = "world"
    fx_N: Any = None
    fy_N: Any = None
    fz_N: Any = None
    tx_N_m: Any = None
    ty_N_m: Any = None
    tz_N_m: Any = None


class OutputSpec(StrictModel):
    every: int = Field(default=1, ge=1)


class ScenarioFile(StrictModel):
    name: str = ""
    description: str = ""
    vehicle: str | dict[str, Any]
    model: str = "body"
    drag: bool = False
    gyroscopic: bool = True
    ground: bool = False
    integrator: Literal["rk4", "euler", "adaptive"] = "rk4"
    adaptive: AdaptiveSpec = AdaptiveSpec()
    dt_s: float = Field(gt=0)
    duration_s: float = Field(gt=0)
    initial: InitialSpec = InitialSpec()
    controller: ControllerSpec = ControllerSpec()
    commands: dict[str, Any] = {}
    path: PathSpec | None = None
    trajectory: dict[str, Any] | None = None
    wind: dict[str, Any] | None = None
    disturbance: DisturbanceSpec = DisturbanceSpec()
    output: OutputSpec = OutputSpec()

    @field_validator("model")
    @classmethod
    def _model(cls, v):
        if v not in MODEL_NAMES:
            raise ValueError("one of " + ", ".join(MODEL_NAMES))
        return v

    @field_validator("dt_s", "duration_s")
    @classmethod
    def _finite(cls, v):
        if not math.isfinite(v):
            raise ValueError("a finite positive number of seconds")
        return v


# ----------------------------------------------------------------- scenario


@dataclass(frozen=True, eq=False)
class Scenario:
    """A validated scenario, SI throughout.

    x0 (12,) canonical initial state; rotor0_rad_s (4,); gains (NG,) (layout.G_*);
    commands: the four reference signals of ``command_names`` in SI units;
    disturbance: nine signals (world force N, body force N, body torque N m).
    """

    name: str
    source: str
    vehicle: Vehicle
    model: str
    drag: bool
    gyroscopic: bool
    ground: bool
    integrator: str
    adaptive: AdaptiveSpec
    dt_s: float
    duration_s: float
    x0: np.ndarray
    rotor0_rad_s: np.ndarray
    controller: str
    actuation: str
    ctrl_every: int
    gains: np.ndarray
    command_set: str
    commands: tuple[Signal, ...]
    commanded: tuple[bool, ...]
    disturbance: tuple[Signal | None, ...]
    record_every: int = 1
    description: str = ""
    desaturation: str = "clip"
    trajectory: Any = None  # rotorlab.trajectory spec: position, velocity, acceleration, yaw
    wind: Any = None  # rotorlab.wind spec: wind velocity in world axes
    raw: dict[str, Any] | None = None  # the parsed file, for per-run overrides (rotorlab.batch)
    base_dir: str = "."

    @property
    def n_steps(self) -> int:
        return int(round(self.duration_s / self.dt_s))

    @property
    def command_names(self) -> tuple[str, ...]:
        return tuple(c[0] for c in CHANNELS[self.command_set])

    @property
    def control_period_s(self) -> float:
        return self.ctrl_every * self.dt_s

    def replace(self, **changes: Any) -> Scenario:
        """A copy with some fields changed (used by compare-models and tests)."""
        from dataclasses import replace

        return replace(self, **changes)


def _err(file: str, key: str, value: Any, expected: str) -> InputError:
    return InputError(
        f"{file}: key '{key}': got {value!r}, expected {expected}",
        file=file,
        key=key,
        value=value,
        expected=expected,
    )


CANAL_DEFAULTS = LoopGains(ki=0.0, integrator_limit=1.0)


def _vec3(v: Vec3 | None, default: np.ndarray) -> np.ndarray:
    if v is None:
        return default
    return np.broadcast_to(np.asarray(v, dtype=float), (3,)).copy()


def _tracking_gains(spec: ControllerSpec, vehicle: Vehicle, model: str, g: np.ndarray) -> np.ndarray:
    """Gains of the lqr, se3 and cascade position controllers (layout.G_*)."""
    if spec.type == "lqr":
        from .control.design import hover_lqr_gain

        lq = spec.lqr or LqrSpec()
        K, _ = hover_lqr_gain(vehicle, lq.q, lq.r, model="body" if model == "quaternion" else model)
        g[G_LQR : G_LQR + 48] = K.ravel()
    elif spec.type == "se3":
        se = spec.se3 or Se3Spec()
        m = vehicle.mass_kg
        Jd = np.diag(vehicle.inertia_kg_m2)
        g[G_SE3_KX : G_SE3_KX + 3] = _vec3(se.kx, np.full(3, 6.0 * m))
        g[G_SE3_KV : G_SE3_KV + 3] = _vec3(se.kv, np.full(3, 4.0 * m))
        g[G_SE3_KR : G_SE3_KR + 3] = _vec3(se.kR, 60.0 * Jd)
        g[G_SE3_KW : G_SE3_KW + 3] = _vec3(se.kW, 12.0 * Jd)
    else:
        c = spec.cascade or CascadeSpec()
        g[G_CAS_POS : G_CAS_POS + 2] = (c.position_kp_xy, c.position_kp_z)
        g[G_CAS_VEL : G_CAS_VEL + 4] = (c.velocity_kp_xy, c.velocity_ki_xy, c.velocity_kp_z, c.velocity_ki_z)
        g[G_CAS_VMAX : G_CAS_VMAX + 2] = (c.max_speed_xy_m_s, c.max_speed_z_m_s)
        g[G_CAS_AMAX] = c.max_accel_xy_m_s2
        g[G_TILT] = units.deg_to_rad(c.max_tilt_deg)
        g[G_CAS_ATT : G_CAS_ATT + 3] = c.attitude_kp
        g[G_CAS_RATE_KP : G_CAS_RATE_KP + 3] = c.rate_kp
        g[G_CAS_RATE_MAX : G_CAS_RATE_MAX + 3] = units.deg_to_rad(np.array(c.max_rate_deg_s))
    return g


def _gains(spec: ControllerSpec, vehicle: Vehicle, file: str, model: str = "body") -> np.ndarray:
    g = np.zeros(NG)
    if spec.type == "none":
        return g
    if spec.type in ("lqr", "se3", "cascade"):
        return _tracking_gains(spec, vehicle, model, g)
    quadsim = spec.type in ("quadsim-pid", "quadsim-position")
    for loop, name in enumerate(("roll", "pitch", "yaw", "altitude")):
        given = getattr(spec, name) or LoopGains()
        default = QUADSIM_GAINS[name] if quadsim else CANAL_DEFAULTS
        base = 4 * loop
        for slot, field_name in ((G_KP, "kp"), (G_KI, "ki"), (G_KD, "kd"), (G_ILIM, "integrator_limit")):
            value = getattr(given, field_name)
            if value is None:
                value = getattr(default, field_name)
            if value is None:
                raise _err(
                    file, f"controller.{name}.{field_name}", None,
                    f"a gain: {spec.type} has no default {field_name} for the {name} loop",
                )  # fmt: skip
            g[base + slot] = value
    if spec.type in ("quadsim-pid", "quadsim-position"):
        if spec.hover == "auto":
            if not vehicle.has_throttle_map:
                raise _err(
                    file, "controller.type", spec.type,
                    "a vehicle with a throttle-to-RPM fit (the Quad-Sim PID outputs % throttle)",
                )  # fmt: skip
            g[G_HOVER] = vehicle.hover_throttle_pct
        else:
            g[G_HOVER] = spec.hover
    elif spec.type == "canal-pd":
        g[G_HOVER] = vehicle.hover_speed_rad_s if spec.hover == "auto" else spec.hover
    pos = spec.position or PositionGains()
    g[G_POS_KP] = pos.kp
    g[G_POS_KD] = pos.kd
    g[G_TILT] = units.deg_to_rad(pos.tilt_limit_deg)
    return g


def _trajectory(spec: ScenarioFile, cset: str, file: str) -> Any:
    if spec.trajectory is None:
        return None
    if cset != "position":
        raise _err(
            file, "trajectory", "{...}",
            "a trajectory only with a position controller (" + ", ".join(POSITION_CONTROLLERS) + ")",
        )  # fmt: skip
    if spec.path is not None:
        raise _err(file, "trajectory", "{...}", "either a [path] or a [trajectory], not both")
    from .trajectory import parse_trajectory

    try:
        return parse_trajectory(spec.trajectory)
    except ValidationError as exc:
        raise validation_to_input_error(exc, file, "trajectory") from None


def _wind(spec: ScenarioFile, file: str) -> Any:
    if spec.wind is None:
        return None
    from .wind import parse_wind

    try:
        return parse_wind(spec.wind)
    except ValidationError as exc:
        raise validation_to_input_error(exc, file, "wind") from None


def _command_signals(
    spec: ScenarioFile, cset: str, vehicle: Vehicle, x0: np.ndarray, file: str, trajectory: Any = None
) -> tuple[tuple[Signal, ...], tuple[bool, ...]]:
    channels = CHANNELS[cset]
    names = [c[0] for c in channels]
    signals: list[Signal | None] = [None] * 4
    given: dict[int, tuple[str, Any]] = {}  # channel -> (key, value) as the file wrote them
    for key, raw in spec.commands.items():
        m = _KEY.match(key)
        name, unit = (m.group(1), m.group(2)) if m else (key, "")
        if name not in names:
            raise _err(
                file, f"commands.{key}", raw,
                f"a command of the {cset} channels: "
                + ", ".join(f"{n}_{next(iter(c[2]))}" for n, c in zip(names, channels, strict=True)),
            )  # fmt: skip
        idx = names.index(name)
        factors = channels[idx][2]
        if unit not in factors:
            raise _err(
                file, f"commands.{key}", raw,
                f"a unit suffix for {name}: one of " + ", ".join(f"_{u}" for u in factors),
            )  # fmt: skip
        if signals[idx] is not None:
            raise _err(file, f"commands.{key}", raw, f"one command for channel {name}")
        if raw == "hover":
            if cset == "speed":
                raw = vehicle.hover_speed_rad_s / factors[unit]
            elif cset == "throttle" and vehicle.has_throttle_map:
                raw = vehicle.hover_throttle_pct
            else:
                raise _err(file, f"commands.{key}", raw, "a number or signal table")
        try:
            sig = parse_signal(raw)
        except ValidationError as exc:
            raise validation_to_input_error(exc, file, f"commands.{key}", data=raw) from None
        signals[idx] = sig.scaled(factors[unit])
        given[idx] = (key, spec.commands[key])
    commanded = [s is not None for s in signals]
    if trajectory is not None:
        for idx in range(4):
            if signals[idx] is not None:
                key, raw = given[idx]
                raise _err(file, f"commands.{key}", raw, "either a trajectory or a command, not both")
            # placeholders: the trajectory itself fills these channels (simulate.prepare)
            signals[idx] = Constant(value=0.0)
            commanded[idx] = True
    if spec.path is not None:
        if cset != "position":
            expected = "a position controller (" + ", ".join(POSITION_CONTROLLERS) + ") with a [path]"
            raise InputError(
                f"{file}: key 'path': given with controller.type = {spec.controller.type!r}, "
                f"expected {expected}",
                file=file, key="path", value=spec.controller.type, expected=expected,
            )  # fmt: skip
        pts = spec.path.points
        columns = {
            0: [p.x_m for p in pts],
            1: [p.y_m for p in pts],
            2: [units.deg_to_rad(p.psi_deg) for p in pts],
            3: [p.z_m for p in pts],
        }
        for idx, vals in columns.items():
            if signals[idx] is not None:
                key, raw = given[idx]
                raise _err(file, f"commands.{key}", raw, "either a path or a command, not both")
            signals[idx] = Table(
                points=[(p.t_s, v) for p, v in zip(pts, vals, strict=True)],
                interpolation=spec.path.interpolation,
            )
            commanded[idx] = True
    # unset channels hold the initial condition (closed loops) or are zero (open loop)
    hold = {"attitude": (x0[3], x0[4], x0[5], x0[2]), "position": (x0[0], x0[1], x0[5], x0[2])}
    for idx in range(4):
        if signals[idx] is None:
            value = hold[cset][idx] if cset in hold else 0.0
            signals[idx] = Constant(value=float(value))
    return tuple(signals), tuple(commanded)


def _disturbances(spec: DisturbanceSpec, file: str) -> tuple[Signal | None, ...]:
    out: list[Signal | None] = [None] * 9
    force_base = 0 if spec.force_frame == "world" else 3
    for j, key in enumerate(("fx_N", "fy_N", "fz_N", "tx_N_m", "ty_N_m", "tz_N_m")):
        raw = getattr(spec, key)
        if raw is None:
            continue
        try:
            sig = parse_signal(raw)
        except ValidationError as exc:
            raise validation_to_input_error(exc, file, f"disturbance.{key}", data=raw) from None
        out[(force_base + j) if j < 3 else (6 + j - 3)] = sig
    return tuple(out)


def parse_scenario(data: dict[str, Any], source: str, base_dir: Path | None = None) -> Scenario:
    """A Scenario from an already-parsed TOML table; errors name ``source`` and the key."""
    spec = validate(ScenarioFile, data, source)
    base_dir = base_dir if base_dir is not None else Path(source).parent
    if isinstance(spec.vehicle, dict):
        vehicle = parse_vehicle(spec.vehicle, source, prefix="vehicle")
    else:
        vpath = Path(spec.vehicle)
        if spec.vehicle not in PRESETS and not vpath.is_absolute():
            vpath = base_dir / vpath
        if spec.vehicle not in PRESETS and not vpath.is_file():
            raise _err(
                source, "vehicle", spec.vehicle,
                f"a preset ({', '.join(PRESETS)}) or an existing vehicle file",
            )  # fmt: skip
        vehicle = load_vehicle(spec.vehicle if spec.vehicle in PRESETS else vpath)

    ctrl = spec.controller
    entry = controller_entry(ctrl.type)
    actuation = entry.actuation or ctrl.actuation or "throttle"
    if actuation == "throttle" and not vehicle.has_throttle_map:
        if ctrl.type != "none":
            raise _err(
                source, "controller.type", ctrl.type,
                f"a controller that does not output % throttle: vehicle '{vehicle.name}' has no "
                "throttle-to-RPM fit",
            )  # fmt: skip
        raise _err(
            source, "controller.actuation", actuation if ctrl.actuation else "throttle (the default)",
            f"'speed' or 'wrench': vehicle '{vehicle.name}' has no throttle-to-RPM fit",
        )  # fmt: skip

    n_steps = spec.duration_s / spec.dt_s
    if n_steps < 1:
        raise _err(source, "duration_s", spec.duration_s, f"at least one step of dt_s = {spec.dt_s}")
    if abs(round(n_steps) * spec.dt_s - spec.duration_s) > 1e-9 * spec.duration_s:
        raise _err(
            source, "duration_s", spec.duration_s,
            f"a whole number of steps dt_s = {spec.dt_s:g} s (the run would end at "
            f"{round(n_steps) * spec.dt_s:g} s)",
        )  # fmt: skip
    ctrl_every = 1
    if ctrl.rate_hz is not None:
        period = 1.0 / ctrl.rate_hz
        if period < spec.dt_s * (1 - 1e-9):
            raise _err(
                source, "controller.rate_hz", ctrl.rate_hz,
                f"a control period (1/rate_hz = {period:g} s) no shorter than dt_s = {spec.dt_s:g} s",
            )  # fmt: skip
        ctrl_every = int(round(period / spec.dt_s))
        if abs(ctrl_every * spec.dt_s - period) > 1e-9 * period:
            raise _err(
                source, "controller.rate_hz", ctrl.rate_hz,
                f"a control period that is a whole number of steps dt_s = {spec.dt_s:g} s",
            )  # fmt: skip

    ini = spec.initial
    x0 = np.array(
        [
            ini.x_m, ini.y_m, ini.z_m,
            ini.angle("phi"), ini.angle("theta"), ini.angle("psi"),
            ini.u_m_s, ini.v_m_s, ini.w_m_s,
            ini.rate("p"), ini.rate("q"), ini.rate("r"),
        ],
        dtype=float,
    )  # fmt: skip
    if (abs(math.cos(x0[4])) < 1e-2 or abs(x0[4]) > math.pi / 2) and spec.model != "quaternion":
        key = "initial.theta_rad" if ini.theta_rad is not None else "initial.theta_deg"
        raise _err(
            source, key, ini.theta_rad if ini.theta_rad is not None else ini.theta_deg,
            "a pitch angle away from +-90 deg (Euler singularity); use model = 'quaternion'",
        )  # fmt: skip
    if ini.rotor_speed_rpm is not None:
        rotor0 = units.rpm_to_rad_s(np.array(ini.rotor_speed_rpm, dtype=float))
    elif ini.rotor_speed_rad_s is not None:
        rotor0 = np.array(ini.rotor_speed_rad_s, dtype=float)
    elif ini.rotor_speed == "off":
        rotor0 = np.zeros(4)
    else:
        rotor0 = np.full(4, vehicle.hover_speed_rad_s)

    cset = command_set(ctrl.type, actuation)
    trajectory = _trajectory(spec, cset, source)
    commands, commanded = _command_signals(spec, cset, vehicle, x0, source, trajectory)
    return Scenario(
        name=spec.name or Path(source).stem,
        source=source,
        vehicle=vehicle,
        model=spec.model,
        drag=spec.drag,
        gyroscopic=spec.gyroscopic,
        ground=spec.ground,
        integrator=spec.integrator,
        adaptive=spec.adaptive,
        dt_s=spec.dt_s,
        duration_s=spec.duration_s,
        x0=x0,
        rotor0_rad_s=rotor0,
        controller=ctrl.type,
        actuation=actuation,
        ctrl_every=ctrl_every,
        gains=_gains(ctrl, vehicle, source, spec.model),
        command_set=cset,
        commands=commands,
        commanded=commanded,
        disturbance=_disturbances(spec.disturbance, source),
        record_every=spec.output.every,
        description=spec.description,
        desaturation=ctrl.desaturation or entry.desaturation,
        trajectory=trajectory,
        wind=_wind(spec, source),
        raw=data,
        base_dir=str(base_dir),
    )


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario TOML file (vehicle paths relative to the file)."""
    p = Path(path)
    return parse_scenario(read_toml(p), str(p), p.parent)
