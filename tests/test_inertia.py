"""Inertia from components: docs/model.md section 6 and oracle 8.10."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rotorlab.vehicle.inertia import (
    ArmPart,
    EscPart,
    HubPart,
    InertiaReport,
    MotorPart,
    arm_inertia,
    component_inertias,
    inertia_from_components,
    inertia_report,
    point_mass_inertia,
    total_mass,
)

# Quad-Sim components, docs/model.md appendix A.
MOTOR = MotorPart(mass_kg=0.073, radius_m=0.0140335, height_m=0.03175, distance_m=0.22225)
ESC = EscPart(mass_kg=0.03, width_m=0.0254, length_m=0.05715, distance_m=0.08255)
HUB = HubPart(mass_kg=0.431, radius_m=0.056388, height_m=0.0428625)
ARM = ArmPart(mass_kg=0.045, radius_m=0.0325374, length_m=0.185738, start_m=0.0508)
PARTS = (MOTOR, ESC, HUB, ARM)

# ---------------------------------------------------------------------------
# Discretisation of the solids into point masses (midpoint rule).
# ---------------------------------------------------------------------------

ROT90 = [
    np.array([[math.cos(k * math.pi / 2), -math.sin(k * math.pi / 2), 0.0],
              [math.sin(k * math.pi / 2), math.cos(k * math.pi / 2), 0.0],
              [0.0, 0.0, 1.0]])
    for k in range(4)
]


def _midpoints(lo: float, hi: float, n: int) -> np.ndarray:
    return lo + (np.arange(n) + 0.5) * (hi - lo) / n


def cylinder_points(
    radius: float, z0: float, z1: float, nr: int, nt: int, nz: int
) -> tuple[np.ndarray, np.ndarray]:
    """Solid cylinder, axis z from z0 to z1: (weights summing to 1, (n, 3) points)."""
    r = _midpoints(0.0, radius, nr)
    t = _midpoints(0.0, 2.0 * math.pi, nt)
    z = _midpoints(z0, z1, nz)
    R, T, Z = np.meshgrid(r, t, z, indexing="ij")
    w = R.ravel()  # cylindrical volume element r dr dtheta dz
    pts = np.column_stack([(R * np.cos(T)).ravel(), (R * np.sin(T)).ravel(), Z.ravel()])
    return w / w.sum(), pts


def plate_points(a: float, b: float, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Flat plate centred on the origin, b along x, a along y, z = 0."""
    X, Y = np.meshgrid(_midpoints(-b / 2, b / 2, n), _midpoints(-a / 2, a / 2, n), indexing="ij")
    pts = np.column_stack([X.ravel(), Y.ravel(), np.zeros(X.size)])
    return np.full(X.size, 1.0 / X.size), pts


def _four_copies(m: float, w: np.ndarray, pts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Place a part built on the +x arm on all four arms (+x, +y, -x, -y)."""
    return np.tile(m * w, 4), np.vstack([pts @ R.T for R in ROT90])


def motor_cloud(p: MotorPart, n: int = 48) -> tuple[np.ndarray, np.ndarray]:
    w, pts = cylinder_points(p.radius_m, 0.0, p.height_m, n, 32, n)
    return _four_copies(p.mass_kg, w, pts + [p.distance_m, 0.0, 0.0])


def esc_cloud(p: EscPart, n: int = 40) -> tuple[np.ndarray, np.ndarray]:
    w, pts = plate_points(p.width_m, p.length_m, n)
    return _four_copies(p.mass_kg, w, pts + [p.distance_m, 0.0, 0.0])


def hub_cloud(p: HubPart, n: int = 48) -> tuple[np.ndarray, np.ndarray]:
    w, pts = cylinder_points(p.radius_m, -p.height_m / 2, p.height_m / 2, n, 32, n)
    return p.mass_kg * w, pts


def arm_cloud(p: ArmPart, n: int = 48) -> tuple[np.ndarray, np.ndarray]:
    w, local = cylinder_points(p.radius_m, p.start_m, p.start_m + p.length_m, n, 32, n)
    pts = local[:, [2, 0, 1]]  # rod axis (local z) along x
    return _four_copies(p.mass_kg, w, pts)


def vehicle_cloud(motor, esc, hub, arm, n: int = 48) -> tuple[np.ndarray, np.ndarray]:
    clouds = [motor_cloud(motor, n), esc_cloud(esc), hub_cloud(hub, n), arm_cloud(arm, n)]
    return np.concatenate([c[0] for c in clouds]), np.vstack([c[1] for c in clouds])


ORIGIN = np.zeros(3)

# ---------------------------------------------------------------------------
# Oracle 8.10: the published figures.
# ---------------------------------------------------------------------------


def test_quadsim_correct_formula_matches_model_md():
    J = inertia_from_components(*PARTS)
    assert J.shape == (3, 3)
    assert np.array_equal(J, np.diag(np.diag(J)))
    np.testing.assert_allclose(np.diag(J), [0.010349, 0.010349, 0.020275], rtol=1e-4)


def test_quadsim_kit_formula_matches_published_kit_values():
    J = inertia_from_components(*PARTS, formula="kit")
    np.testing.assert_allclose(np.diag(J), [0.0094999, 0.0094999, 0.018576], rtol=1e-4)


def test_difference_is_the_dropped_cross_term():
    cross = ARM.mass_kg * ARM.start_m * ARM.length_m
    diff = np.diag(inertia_from_components(*PARTS)) - np.diag(
        inertia_from_components(*PARTS, formula="kit")
    )
    np.testing.assert_allclose(diff, [2 * cross, 2 * cross, 4 * cross], rtol=1e-12)


def test_report_holds_both_and_a_breakdown():
    rep = inertia_report(*PARTS)
    assert isinstance(rep, InertiaReport)
    np.testing.assert_array_equal(rep.correct, inertia_from_components(*PARTS))
    np.testing.assert_array_equal(rep.kit, inertia_from_components(*PARTS, formula="kit"))
    assert list(rep.breakdown) == ["motors", "escs", "hub", "arms"]
    np.testing.assert_allclose(sum(rep.breakdown.values()), np.diag(rep.correct), rtol=1e-14)
    np.testing.assert_allclose(sum(rep.breakdown_kit.values()), np.diag(rep.kit), rtol=1e-14)
    for name in ("motors", "escs", "hub"):
        np.testing.assert_array_equal(rep.breakdown[name], rep.breakdown_kit[name])
    cross = ARM.mass_kg * ARM.start_m * ARM.length_m
    np.testing.assert_allclose(rep.difference, [2 * cross, 2 * cross, 4 * cross], rtol=1e-12)
    assert rep.mass_kg == pytest.approx(1.023, rel=1e-12)
    with pytest.raises(ValueError):
        rep.correct[0, 0] = 1.0
    with pytest.raises(TypeError):
        rep.breakdown["hub"] = np.zeros(3)  # type: ignore[index]


def test_breakdown_figures():
    """Each component against a hand computation from docs/model.md section 6."""
    parts = component_inertias(*PARTS)
    m, r, h, d = 0.073, 0.0140335, 0.03175, 0.22225
    np.testing.assert_allclose(
        parts["motors"][[0, 2]],
        [4 * m * (r**2 / 4 + h**2 / 3) + 2 * m * d**2, 4 * (m * r**2 / 2 + m * d**2)],
        rtol=1e-14,
    )
    m, a, b, ds = 0.03, 0.0254, 0.05715, 0.08255
    np.testing.assert_allclose(
        parts["escs"][[0, 2]],
        [2 * m * a**2 / 12 + 2 * (m * b**2 / 12 + m * ds**2),
         4 * (m * (a**2 + b**2) / 12 + m * ds**2)],
        rtol=1e-14,
    )
    m, r, H = 0.431, 0.056388, 0.0428625
    np.testing.assert_allclose(parts["hub"], [m * r**2 / 4 + m * H**2 / 12] * 2 + [m * r**2 / 2])


def test_parts_may_be_omitted():
    J_hub = inertia_from_components(None, None, HUB, None)
    np.testing.assert_allclose(np.diag(J_hub), component_inertias(None, None, HUB, None)["hub"])
    total = sum(
        inertia_from_components(*(p if i == j else None for j, p in enumerate(PARTS)))
        for i in range(4)
    )
    np.testing.assert_allclose(total, inertia_from_components(*PARTS), rtol=1e-14)
    assert total_mass(MOTOR, None, None, None) == pytest.approx(4 * 0.073)


# ---------------------------------------------------------------------------
# Oracle 8.10: a body split into many point masses gives the same J.
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "cloud", "part"),
    [("motors", motor_cloud, MOTOR), ("escs", esc_cloud, ESC), ("hub", hub_cloud, HUB),
     ("arms", arm_cloud, ARM)],
)
def test_each_component_point_cloud_matches_its_formula(name, cloud, part):
    m, pts = cloud(part)
    J = point_mass_inertia(m, pts, about=ORIGIN)
    expected = component_inertias(*(p if p is part else None for p in PARTS))[name]
    np.testing.assert_allclose(np.diag(J), expected, rtol=1e-3)
    off = J - np.diag(np.diag(J))
    assert np.max(np.abs(off)) < 1e-3 * expected.max()


def test_vehicle_point_cloud_matches_correct_not_kit():
    m, pts = vehicle_cloud(*PARTS)
    assert m.sum() == pytest.approx(1.023, rel=1e-12)
    J = point_mass_inertia(m, pts, about=ORIGIN)
    correct = inertia_from_components(*PARTS)
    kit = inertia_from_components(*PARTS, formula="kit")
    np.testing.assert_allclose(J, correct, rtol=1e-3, atol=1e-3 * correct.max())
    rel_kit = np.abs(np.diag(J) - np.diag(kit)) / np.diag(J)
    assert np.all(rel_kit > 0.05)  # the kit is 8 % low, far outside the discretisation error


def test_point_cloud_error_is_discretisation_only():
    """Midpoint-rule error falls as 1/n^2 towards the correct formula, not towards the kit's."""
    correct = np.diag(inertia_from_components(*PARTS))
    errs = []
    for n in (12, 24, 48):
        m, pts = vehicle_cloud(*PARTS, n=n)
        errs.append(np.diag(point_mass_inertia(m, pts, about=ORIGIN)) - correct)
    ratios = np.array(errs[:-1]) / np.array(errs[1:])
    np.testing.assert_allclose(ratios, 4.0, rtol=0.05)


def test_point_cloud_about_true_centre_of_mass():
    """About the mass-weighted centre (motors raise it by z_c), Jxx, Jyy drop by M z_c^2."""
    m, pts = vehicle_cloud(*PARTS)
    M = m.sum()
    z_c = 4 * MOTOR.mass_kg * (MOTOR.height_m / 2) / M
    J_origin = point_mass_inertia(m, pts, about=ORIGIN)
    J_com = point_mass_inertia(m, pts)
    shift = np.diag([M * z_c**2, M * z_c**2, 0.0])
    np.testing.assert_allclose(J_origin - J_com, shift, atol=1e-12)
    np.testing.assert_allclose(J_com, inertia_from_components(*PARTS) - shift, rtol=1e-3,
                               atol=1e-6)


# ---------------------------------------------------------------------------
# Properties.
# ---------------------------------------------------------------------------

pos = st.floats(min_value=1e-3, max_value=0.5, allow_nan=False, allow_infinity=False)
mass = st.floats(min_value=1e-3, max_value=2.0, allow_nan=False, allow_infinity=False)
motors = st.builds(MotorPart, mass, pos, pos, pos)
escs = st.builds(EscPart, mass, pos, pos, pos)
hubs = st.builds(HubPart, mass, pos, pos)
arms = st.builds(ArmPart, mass, pos, pos, pos)


def _assert_physical(J: np.ndarray) -> None:
    np.testing.assert_allclose(J, J.T, rtol=0, atol=0)
    assert np.all(np.linalg.eigvalsh(J) > 0)
    jx, jy, jz = np.diag(J)
    tol = 1e-12 * (jx + jy + jz)
    assert jx + jy >= jz - tol
    assert jy + jz >= jx - tol
    assert jz + jx >= jy - tol


@given(motors, escs, hubs, arms, st.sampled_from(["correct", "kit"]))
def test_component_inertia_is_physical(motor, esc, hub, arm, formula):
    _assert_physical(inertia_from_components(motor, esc, hub, arm, formula=formula))


@given(arms)
def test_kit_arm_is_short_by_the_cross_term(arm):
    cross = arm.mass_kg * arm.start_m * arm.length_m
    diff = arm_inertia(arm) - arm_inertia(arm, formula="kit")
    np.testing.assert_allclose(diff, [2 * cross, 2 * cross, 4 * cross], rtol=1e-9, atol=1e-300)


@settings(max_examples=25, deadline=None)
@given(motors, escs, hubs, arms)
def test_random_vehicle_point_cloud_matches_formula(motor, esc, hub, arm):
    m, pts = vehicle_cloud(motor, esc, hub, arm, n=16)
    J = point_mass_inertia(m, pts, about=ORIGIN)
    expected = inertia_from_components(motor, esc, hub, arm)
    np.testing.assert_allclose(J, expected, rtol=5e-3, atol=5e-3 * expected.max())


@given(
    st.integers(min_value=1, max_value=30).flatmap(
        lambda n: st.tuples(
            st.lists(mass, min_size=n, max_size=n),
            st.lists(st.tuples(*[st.floats(-2.0, 2.0)] * 3), min_size=n, max_size=n),
        )
    ),
    st.tuples(*[st.floats(-5.0, 5.0)] * 3),
)
def test_point_mass_tensor_properties(cloud, offset):
    masses, positions = np.array(cloud[0]), np.array(cloud[1])
    J = point_mass_inertia(masses, positions)
    assert np.array_equal(J, J.T)
    scale = 1e-9 * max(np.trace(J), 1e-12)
    eig = np.linalg.eigvalsh(J)
    assert eig.min() >= -scale
    e1, e2, e3 = eig
    assert e1 + e2 >= e3 - scale
    jx, jy, jz = np.diag(J)
    assert jx + jy >= jz - scale and jy + jz >= jx - scale and jz + jx >= jy - scale
    # About the mass-weighted centre, J does not depend on where the cloud sits.
    J_moved = point_mass_inertia(masses, positions + np.array(offset))
    np.testing.assert_allclose(J_moved, J, atol=1e-9 * (1.0 + np.abs(J).max()))


def test_point_mass_single_known_values():
    J = point_mass_inertia(np.array([2.0, 2.0]), np.array([[1.0, 0, 0], [-1.0, 0, 0]]))
    np.testing.assert_allclose(J, np.diag([0.0, 4.0, 4.0]))
    J = point_mass_inertia(np.array([1.0]), np.array([[1.0, 2.0, 0.0]]), about=ORIGIN)
    np.testing.assert_allclose(J, [[4.0, -2.0, 0.0], [-2.0, 1.0, 0.0], [0.0, 0.0, 5.0]])


# ---------------------------------------------------------------------------
# Bad inputs.
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("cls", "args"),
    [
        (MotorPart, (-0.073, 0.01, 0.03, 0.2)),
        (MotorPart, (0.073, -0.01, 0.03, 0.2)),
        (MotorPart, (0.073, 0.01, float("nan"), 0.2)),
        (EscPart, (0.03, 0.02, 0.05, -0.08)),
        (EscPart, (0.03, float("inf"), 0.05, 0.08)),
        (HubPart, (0.4, 0.05, -0.04)),
        (HubPart, ("heavy", 0.05, 0.04)),
        (HubPart, (True, 0.05, 0.04)),
        (ArmPart, (0.045, 0.03, -0.18, 0.05)),
        (ArmPart, (0.045, 0.03, 0.18, -0.05)),
    ],
)
def test_bad_part_raises(cls, args):
    with pytest.raises(ValueError, match=cls.__name__):
        cls(*args)


def test_parts_store_floats():
    hub = HubPart(1, 2, 3)
    assert all(isinstance(x, float) for x in (hub.mass_kg, hub.radius_m, hub.height_m))


def test_bad_calls_raise():
    with pytest.raises(ValueError, match="formula"):
        inertia_from_components(*PARTS, formula="exact")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="at least one"):
        inertia_from_components(None, None, None, None)
    with pytest.raises(ValueError, match="hub"):
        inertia_from_components(MOTOR, ESC, ARM, None)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="shape"):
        point_mass_inertia(np.ones(3), np.ones((3, 2)))
    with pytest.raises(ValueError, match="shape"):
        point_mass_inertia(np.ones((3, 1)), np.ones((3, 3)))
    with pytest.raises(ValueError, match="masses_kg"):
        point_mass_inertia(np.array([1.0, -1.0]), np.ones((2, 3)))
    with pytest.raises(ValueError, match="total mass"):
        point_mass_inertia(np.zeros(2), np.ones((2, 3)))
    with pytest.raises(ValueError, match="positions_m"):
        point_mass_inertia(np.ones(1), np.array([[0.0, np.nan, 0.0]]))
    with pytest.raises(ValueError, match="about"):
        point_mass_inertia(np.ones(1), np.ones((1, 3)), about=np.ones(2))
