"""The controller's gains as the kernel's gain row (layout.G_*), defaults filled in.

Gains a file leaves out take the controller's defaults: the Quad-Sim kit's PID gains
(:data:`QUADSIM_GAINS`), Canal's PD with no integral action, LQR weights by Bryson's rule
(the gain itself from :func:`rotorlab.control.design.hover_lqr_gain`), SE(3) and cascade
gains scaled to the vehicle.
"""

from __future__ import annotations

import numpy as np

from .. import units
from ..errors import key_error
from ..layout import (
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
from ..vehicle import Vehicle
from .schema import CascadeSpec, ControllerSpec, LoopGains, LqrSpec, PositionGains, Se3Spec, Vec3

# Quad-Sim kit (MODEL.md appendix A): outputs in % throttle, integrators limited to +-1
QUADSIM_GAINS = {
    "roll": LoopGains(kp=2.0, ki=1.1, kd=1.2, integrator_limit=1.0),
    "pitch": LoopGains(kp=2.0, ki=1.1, kd=1.2, integrator_limit=1.0),
    "yaw": LoopGains(kp=4.0, ki=0.5, kd=3.5, integrator_limit=1.0),
    "altitude": LoopGains(kp=2.0, ki=1.1, kd=3.3, integrator_limit=1.0),
}

CANAL_DEFAULTS = LoopGains(ki=0.0, integrator_limit=1.0)


def _vec3(v: Vec3 | None, default: np.ndarray) -> np.ndarray:
    if v is None:
        return default
    return np.broadcast_to(np.asarray(v, dtype=float), (3,)).copy()


def _tracking_gains(spec: ControllerSpec, vehicle: Vehicle, model: str, g: np.ndarray) -> np.ndarray:
    """Gains of the lqr, se3 and cascade position controllers (layout.G_*)."""
    if spec.type == "lqr":
        from ..control.design import hover_lqr_gain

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


def gain_row(spec: ControllerSpec, vehicle: Vehicle, file: str, model: str = "body") -> np.ndarray:
    """The gain row (NG,) (layout.G_*) of a validated [controller] table for ``vehicle``;
    a gain neither given nor defaulted is an InputError naming its key in ``file``."""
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
                raise key_error(
                    file, f"controller.{name}.{field_name}", None,
                    f"a gain: {spec.type} has no default {field_name} for the {name} loop",
                )  # fmt: skip
            g[base + slot] = value
    if spec.type in ("quadsim-pid", "quadsim-position"):
        if spec.hover == "auto":
            if not vehicle.has_throttle_map:
                raise key_error(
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
