"""Oracles 6 and 10 of docs/model.md section 8: the vehicle's mixer and inertia against their sources."""

from __future__ import annotations

import math

import numpy as np

from ..dynamics.api import wrench_to_speed
from ..params import vehicle_params
from ..vehicle import Vehicle
from ..vehicle.build import PRESETS, load_vehicle, parse_vehicle
from ..vehicle.inertia import point_mass_inertia
from ..vehicle.mixer import to_frd
from .common import SOURCE, OracleResult, oracle_result

# --------------------------------------------------------------------------- 6. mixer


def _canal_vehicle() -> Vehicle:
    """Canal's '+' (eq 5-9), rotor positions written in FRD axes, Quad-Sim numbers."""
    d = 0.22225
    return parse_vehicle(
        {
            "name": "canal-plus-frd",
            "mass_kg": 1.023,
            "inertia": {"diagonal_kg_m2": [0.0095, 0.0095, 0.018576]},
            "rotors": {
                "frame": "frd",
                "list": [
                    {"position_m": [d, 0.0, 0.0], "spin": "ccw"},
                    {"position_m": [0.0, d, 0.0], "spin": "cw"},
                    {"position_m": [-d, 0.0, 0.0], "spin": "ccw"},
                    {"position_m": [0.0, -d, 0.0], "spin": "cw"},
                ],
                "thrust_coefficient": 1.4865e-7,
                "thrust_coefficient_unit": "N/RPM^2",
                "torque_coefficient": 2.925e-9,
                "torque_coefficient_unit": "N m/RPM^2",
            },
            "motor": {"time_constant_s": 0.076, "max_speed_rpm": 9034.6},
        },
        SOURCE,
    )


def source_matrices() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """(rotorlab's matrix, the source's matrix) per source, both [Omega^2] to U.

    quadsim-plus: Okten eq 4; quadsim-x: Okten eq 5; qball-x4: lecture eq 47 (thrust
    form, times C_T); canal: Canal eq 5-9 in FRD torques (through :func:`to_frd`).
    """
    out = {}
    v = load_vehicle("quadsim-plus")
    cT, cQ, d = v.thrust_coeff, v.torque_coeff, 0.22225
    out["quadsim-plus (Okten eq 4)"] = (v.mixer, np.array([
        [cT, cT, cT, cT], [0, d * cT, 0, -d * cT], [-d * cT, 0, d * cT, 0], [-cQ, cQ, -cQ, cQ]]))
    v = load_vehicle("quadsim-x")
    dx = d * math.sin(math.pi / 4)
    out["quadsim-x (Okten eq 5)"] = (v.mixer, np.array([
        [cT, cT, cT, cT], [-dx * cT, dx * cT, dx * cT, -dx * cT],
        [-dx * cT, -dx * cT, dx * cT, dx * cT], [-cQ, cQ, -cQ, cQ]]))
    v = load_vehicle("qball-x4")
    L, K = 0.2, 0.02
    thrust_form = np.array([[1, 1, 1, 1], [0, 0, L, -L], [L, -L, 0, 0], [K, K, -K, -K]], dtype=float)
    out["qball-x4 (lecture eq 47)"] = (v.mixer, thrust_form * v.thrust_coeff)
    v = _canal_vehicle()
    cT, cQ = v.thrust_coeff, v.torque_coeff
    out["canal (Canal eq 5-9, FRD)"] = (to_frd(v.mixer), np.array([
        [cT, cT, cT, cT], [0, -d * cT, 0, d * cT], [d * cT, 0, -d * cT, 0], [cQ, -cQ, cQ, -cQ]]))
    return out


def mixer_presets_match_sources() -> OracleResult:
    """Oracle 6: every preset's allocation matrix equals its source's."""
    worst = 0.0
    parts = []
    for label, (ours, theirs) in source_matrices().items():
        dev = float(np.max(np.abs(ours - theirs)) / np.max(np.abs(theirs)))
        parts.append(f"{label} {dev:.1e}")
        worst = max(worst, dev)
    return oracle_result(
        "mixer-presets-match-sources",
        "max |A_preset - A_source| / max |A_source| over Okten eq 4, eq 5, lecture eq 47 and Canal "
        "eq 5-9 (through to_frd); passes when <= tolerance",
        worst, 1e-12, "; ".join(parts),
    )


def mixer_round_trip() -> OracleResult:
    """Oracle 6: A applied to A^-1 U returns U (through the motor stage) when nothing saturates."""
    rng = np.random.default_rng(8)
    worst = 0.0
    n = 0
    saturated = 0
    for name in PRESETS:
        v = load_vehicle(name)
        p = vehicle_params(v)
        A = v.mixer
        w0 = v.hover_speed_rad_s
        for _ in range(50):
            omega = w0 * rng.uniform(0.6, 1.3, 4)
            U = A @ omega**2
            out = np.zeros(4)
            sat = np.zeros(4, dtype=np.uint8)
            wrench_to_speed(U, p, out, sat)
            saturated += int(np.count_nonzero(sat))
            back = A @ out**2
            dev = np.abs(back - U) / np.abs(A).max(axis=1) / w0**2
            worst = max(worst, float(np.max(dev)))
            n += 1
    return oracle_result(
        "mixer-round-trip",
        "max |A Omega^2 - U| per row (scaled by the row's size at hover) with Omega from "
        "rotorlab.dynamics.api.wrench_to_speed(U), random unsaturated U on every preset; passes when <= "
        "tolerance",
        worst, 1e-12, f"{n} wrenches, {saturated} saturation flags (expected 0)",
        passed=saturated == 0,
    )


# --------------------------------------------------------------------------- 10. inertia

_PUBLISHED = {"correct": (0.010349, 0.010349, 0.020275), "kit": (0.0094999, 0.0094999, 0.018576)}


def _digits_off(value: np.ndarray, published: tuple[float, ...]) -> tuple[float, str]:
    """Max |value - published| in units of each published figure's last digit."""
    worst = 0.0
    parts = []
    for v, pub in zip(value, published, strict=True):
        text = repr(pub)
        ulp = 10.0 ** -(len(text.split(".")[1])) if "." in text else 1.0
        off = abs(v - pub) / ulp
        parts.append(f"{v:.7g} vs {pub}")
        worst = max(worst, off)
    return worst, ", ".join(parts)


def _inertia_against(kind: str) -> OracleResult:
    v = load_vehicle("quadsim-plus")
    rep = v.inertia_components
    J = rep.correct if kind == "correct" else rep.kit
    off_diag = float(np.max(np.abs(J - np.diag(np.diag(J)))))
    worst, text = _digits_off(np.diag(J), _PUBLISHED[kind])
    return oracle_result(
        f"inertia-components-{kind}",
        f"max |J - J_published| of the Quad-Sim components ({kind} arm formula, docs/model.md section 6) "
        f"in units of the published figure's last digit; passes when <= tolerance (rounding)",
        worst, 0.5, text + f"; off-diagonal {off_diag:.1e}",
        passed=off_diag == 0.0,
    )


def inertia_components_correct() -> OracleResult:
    """Oracle 10: correct formula gives 0.010349 / 0.020275 kg m^2."""
    return _inertia_against("correct")


def inertia_components_kit() -> OracleResult:
    """Oracle 10: the kit's arm formula gives 0.0094999 / 0.018576 kg m^2."""
    return _inertia_against("kit")


def _mid(lo: float, hi: float, n: int) -> np.ndarray:
    return lo + (np.arange(n) + 0.5) * (hi - lo) / n


def _cylinder(radius: float, z0: float, z1: float, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Solid cylinder (axis z) as point masses: weights summing to 1, points (k, 3).

    Rings of equal radial width, each weighted by its exact area, sampled on its
    centroid radius, so the polar second moment of each ring is exact.
    """
    edges = np.linspace(0.0, radius, n + 1)
    area = edges[1:] ** 2 - edges[:-1] ** 2
    rho = np.sqrt((edges[1:] ** 2 + edges[:-1] ** 2) / 2.0)  # exact r^2 mean of a ring
    ang = _mid(0.0, 2.0 * math.pi, 4 * n)
    z = _mid(z0, z1, n)
    Rr, Aa, Zz = np.meshgrid(rho, ang, z, indexing="ij")
    W = np.broadcast_to(area[:, None, None], Rr.shape)
    pts = np.column_stack([(Rr * np.cos(Aa)).ravel(), (Rr * np.sin(Aa)).ravel(), Zz.ravel()])
    w = W.ravel()
    return w / w.sum(), pts


def _plate(a: float, b: float, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Flat plate, b along x, a along y, z = 0."""
    X, Y = np.meshgrid(_mid(-b / 2, b / 2, n), _mid(-a / 2, a / 2, n), indexing="ij")
    return np.full(X.size, 1.0 / X.size), np.column_stack([X.ravel(), Y.ravel(), np.zeros(X.size)])


def _on_four_arms(mass: float, w: np.ndarray, pts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    rots = [np.array([[math.cos(k * math.pi / 2), -math.sin(k * math.pi / 2), 0.0],
                      [math.sin(k * math.pi / 2), math.cos(k * math.pi / 2), 0.0],
                      [0.0, 0.0, 1.0]]) for k in range(4)]
    return np.tile(mass * w, 4), np.vstack([pts @ R.T for R in rots])


def quadsim_point_cloud(n: int = 24) -> tuple[np.ndarray, np.ndarray]:
    """The Quad-Sim components (appendix A) as point masses: masses (k,) kg, points (k, 3) m."""
    # motor: cylinder standing on the arm at d, base at arm level
    w, p = _cylinder(0.0140335, 0.0, 0.03175, n)
    motors = _on_four_arms(0.073, w, p + [0.22225, 0.0, 0.0])
    # ESC: plate a x b (b along the arm) centred at ds
    w, p = _plate(0.0254, 0.05715, n)
    escs = _on_four_arms(0.03, w, p + [0.08255, 0.0, 0.0])
    # hub: cylinder centred on the origin
    w, p = _cylinder(0.056388, -0.0428625 / 2, 0.0428625 / 2, n)
    hub = (0.431 * w, p)
    # arm: rod along +x from da to da + L
    w, p = _cylinder(0.0325374, 0.0508, 0.0508 + 0.185738, n)
    arms = _on_four_arms(0.045, w, p[:, [2, 0, 1]])
    parts = (motors, escs, hub, arms)
    return np.concatenate([m for m, _ in parts]), np.vstack([x for _, x in parts])


def inertia_point_masses() -> OracleResult:
    """Oracle 10: the vehicle split into many point masses gives the same J as its formula."""
    masses, pts = quadsim_point_cloud()
    J_pts = point_mass_inertia(masses, pts, about=np.zeros(3))
    J_formula = load_vehicle("quadsim-plus").inertia_components.correct
    dev = float(np.max(np.abs(J_pts - J_formula)) / np.max(np.abs(J_formula)))
    return oracle_result(
        "inertia-point-masses",
        "max |J_points - J_formula| / max J of the Quad-Sim components split into point masses "
        "(midpoint grids) against the component formulas (correct arm formula); passes when <= "
        "tolerance",
        dev, 5e-4,
        f"{len(masses)} points, total {masses.sum():.6f} kg; J_points diag "
        + ", ".join(f"{x:.6g}" for x in np.diag(J_pts)),
    )
