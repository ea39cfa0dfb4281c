"""Tests for rotorlab.scenario.wind: constant wind, the 1-cosine gust, Dryden turbulence, parsing."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydantic import BaseModel, ValidationError
from scipy.signal import welch

from rotorlab.scenario.wind import WindField, WindSum, parse_wind, sample_wind
from rotorlab.scenario.wind.dryden import DrydenTurbulence, dryden_psd, low_altitude_turbulence
from rotorlab.scenario.wind.gust import ConstantWind, DiscreteGust

FS_HZ = 100.0
N_LONG = 2**20  # 1 048 576 samples at 100 Hz = 10 486 s

#: explicit parameters of the long statistical run: corners V/(2 pi L) of 0.8, 1.1 and 1.6 Hz
LONG = dict(
    kind="dryden",
    seed=2024,
    airspeed_m_s=10.0,
    sigma_u_m_s=1.5,
    sigma_v_m_s=1.0,
    sigma_w_m_s=0.5,
    L_u_m=2.0,
    L_v_m=1.5,
    L_w_m=1.0,
)


def grid(n: int, dt: float = 1.0 / FS_HZ, t0: float = 0.0) -> np.ndarray:
    return t0 + dt * np.arange(n, dtype=np.float64)


@pytest.fixture(scope="module")
def long_run() -> tuple[DrydenTurbulence, np.ndarray]:
    model = parse_wind(LONG)
    assert isinstance(model, DrydenTurbulence)
    return model, model.sample_uvw(grid(N_LONG))


# ---------------------------------------------------------------- constant and gust


def test_constant_wind() -> None:
    w = parse_wind({"kind": "constant", "velocity_m_s": [3, -1.5, 0.25]})
    y = w.sample(grid(5))
    assert y.shape == (5, 3) and y.dtype == np.float64
    np.testing.assert_array_equal(y, np.tile([3.0, -1.5, 0.25], (5, 1)))
    assert w.sample(np.zeros(0)).shape == (0, 3)


def test_gust_shape_peak_and_zero_outside() -> None:
    g = DiscreteGust(start_s=2.0, duration_s=1.5, amplitude_m_s=(0.0, 4.0, -2.0))
    t = np.array([0.0, 1.999, 2.0, 2.75, 3.5, 3.501, 10.0])
    y = g.sample(t)
    np.testing.assert_allclose(y[3], [0.0, 4.0, -2.0], rtol=0, atol=1e-12)  # peak at the middle
    for i in (0, 1, 2, 4, 5, 6):
        np.testing.assert_allclose(y[i], 0.0, atol=1e-12)
    # the textbook profile at a quarter of the window: A/2 (1 - cos(pi/2)) = A/2
    np.testing.assert_allclose(g.sample([2.375])[0], [0.0, 2.0, -1.0], atol=1e-12)
    # symmetric about the middle, within [0, A]
    x = np.linspace(0.0, 0.75, 31)
    np.testing.assert_allclose(g.sample(2.75 - x), g.sample(2.75 + x), atol=1e-12)
    s = g.shape(np.linspace(0.0, 5.0, 1001))
    assert s.min() >= 0.0 and s.max() <= 1.0


def test_gust_first_derivative_is_continuous_at_the_ends() -> None:
    D, A = 0.8, 3.0
    g = DiscreteGust(start_s=1.0, duration_s=D, amplitude_m_s=(A, 0.0, 0.0))
    peak_slope = A * math.pi / D  # max |dv/dt| = A/2 * 2 pi / D
    eps = 1e-5 * D
    for edge in (1.0, 1.0 + D):
        for side in (-1.0, 1.0):  # outside and inside the window
            t = np.array([edge + side * eps, edge + side * 2 * eps])
            slope = np.diff(g.sample(t)[:, 0])[0] / eps
            assert abs(slope) < 1e-3 * peak_slope
    # and the derivative really is zero at the edges (analytic derivative)
    tau = np.array([0.0, 1.0])
    assert np.allclose(A / 2 * 2 * np.pi / D * np.sin(2 * np.pi * tau), 0.0, atol=1e-12)


def test_gust_from_length_and_airspeed() -> None:
    g = parse_wind({"kind": "gust", "start_s": 0.5, "length_m": 30.0, "airspeed_m_s": 12.0,
                    "amplitude_m_s": [0, 0, 5]})  # fmt: skip
    assert isinstance(g, DiscreteGust)
    assert g.window_s == pytest.approx(2.5)
    np.testing.assert_allclose(g.sample([0.5 + 1.25])[0], [0, 0, 5], atol=1e-12)
    np.testing.assert_allclose(g.sample([3.0 + 1e-9])[0], 0.0)


def test_sum_adds_terms_and_none_is_calm() -> None:
    c = {"kind": "constant", "velocity_m_s": [1, 2, 3]}
    g = {"kind": "gust", "start_s": 0.0, "duration_s": 1.0, "amplitude_m_s": [2, 0, 0]}
    s = parse_wind({"kind": "sum", "terms": [c, g]})
    assert isinstance(s, WindSum)
    t = grid(101, 0.01)
    np.testing.assert_allclose(s.sample(t), parse_wind(c).sample(t) + parse_wind(g).sample(t))
    np.testing.assert_array_equal(sample_wind(None, t), np.zeros((101, 3)))


def test_windfield_as_a_model_field() -> None:
    class Holder(BaseModel):
        wind: WindField

    h = Holder.model_validate({"wind": {"kind": "constant", "velocity_m_s": [0, 1, 0]}})
    assert isinstance(h.wind, ConstantWind)


# ---------------------------------------------------------------- Dryden: determinism


def test_dryden_reproducible_per_seed() -> None:
    t = grid(2000)
    a = parse_wind(LONG).sample(t)
    b = parse_wind(LONG).sample(t)
    np.testing.assert_array_equal(a, b)
    c = parse_wind({**LONG, "seed": LONG["seed"] + 1}).sample(t)
    assert a.shape == c.shape == (2000, 3)
    for i in range(3):
        assert not np.allclose(a[:, i], c[:, i])
        assert abs(np.corrcoef(a[:, i], c[:, i])[0, 1]) < 0.3


def test_dryden_longer_grid_extends_series_and_axes_independent() -> None:
    m = parse_wind(LONG)
    short, longer = m.sample_uvw(grid(500)), m.sample_uvw(grid(1500))
    np.testing.assert_array_equal(short, longer[:500])
    # changing the w parameters leaves u and v untouched
    other = parse_wind({**LONG, "sigma_w_m_s": 2.0, "L_w_m": 7.0}).sample_uvw(grid(500))
    np.testing.assert_array_equal(other[:, :2], short[:, :2])
    assert not np.allclose(other[:, 2], short[:, 2])


def test_dryden_heading_mean_and_zero_sigma() -> None:
    m = parse_wind({**LONG, "heading_deg": 90.0, "mean_m_s": [1.0, 2.0, -0.5]})
    t = grid(300)
    uvw = m.sample_uvw(t)
    world = m.sample(t)
    # u -> +y, v -> -x, w -> +z, plus the mean
    np.testing.assert_allclose(world[:, 0], -uvw[:, 1] + 1.0, atol=1e-12)
    np.testing.assert_allclose(world[:, 1], uvw[:, 0] + 2.0, atol=1e-12)
    np.testing.assert_allclose(world[:, 2], uvw[:, 2] - 0.5, atol=1e-12)
    calm = parse_wind({**LONG, "sigma_u_m_s": 0, "sigma_v_m_s": 0.0, "sigma_w_m_s": 0, "mean_m_s": [3, 0, 0]})
    np.testing.assert_array_equal(calm.sample(t), np.tile([3.0, 0.0, 0.0], (300, 1)))


def test_dryden_rejects_a_non_uniform_grid() -> None:
    m = parse_wind(LONG)
    with pytest.raises(ValueError, match="uniform"):
        m.sample(np.array([0.0, 0.01, 0.03, 0.04]))
    with pytest.raises(ValueError, match="increasing"):
        m.sample(np.array([0.0, 0.0]))
    assert m.sample(np.zeros(0)).shape == (0, 3)
    assert m.sample(np.array([5.0])).shape == (1, 3)


# ---------------------------------------------------------------- Dryden: statistics


def test_dryden_starts_stationary() -> None:
    """Across seeds the first sample has variance sigma^2; the lag-1 correlation of u is exp(-V T / L)."""
    n_seeds = 4000
    t = grid(2)
    first = np.empty((n_seeds, 3))
    second = np.empty((n_seeds, 3))
    for s in range(n_seeds):
        x = parse_wind({**LONG, "seed": s}).sample_uvw(t)
        first[s], second[s] = x[0], x[1]
    sig2 = np.array([LONG["sigma_u_m_s"], LONG["sigma_v_m_s"], LONG["sigma_w_m_s"]]) ** 2
    np.testing.assert_allclose(first.var(axis=0) / sig2, 1.0, atol=0.1)  # rel. std ~2 %
    np.testing.assert_allclose(second.var(axis=0) / sig2, 1.0, atol=0.1)
    rho_u = np.corrcoef(first[:, 0], second[:, 0])[0, 1]
    assert rho_u == pytest.approx(math.exp(-LONG["airspeed_m_s"] / FS_HZ / LONG["L_u_m"]), abs=0.02)


def test_dryden_variance_long_run(long_run) -> None:
    model, x = long_run
    ratios = x.var(axis=0) / np.square(model.sigma_uvw_m_s)
    # measured for seed 2024: 0.987 / 0.995 / 1.000 (sampling std of u ~0.6 %)
    np.testing.assert_allclose(ratios, 1.0, atol=0.03)
    np.testing.assert_allclose(x.mean(axis=0) / np.asarray(model.sigma_uvw_m_s), 0.0, atol=0.03)


def test_dryden_spectrum_matches_analytic_psd(long_run) -> None:
    """Welch estimate vs the analytic one-sided PSD in 1/5-decade bands from 0.1 Hz to Nyquist/4.

    Bands: 0.1 * 10^(k/5) Hz for k = 0..10, plus 10..12.5 Hz (12.5 Hz = Nyquist / 4). The
    tolerance is 15 % per band and 6 % rms over the bands. The random scatter of a band
    mean is about 1/sqrt(T_run * bandwidth), 4 % in the lowest band; the sampled process
    is exact, so the only systematic error is aliasing, about +4.5 % in the top band.
    Measured for seed 2024: worst band 4.9 / 4.7 / 7.3 %, rms 2.7 / 2.5 / 2.8 % (u/v/w).
    """
    model, x = long_run
    edges = np.append(0.1 * 10.0 ** (np.arange(11) / 5.0), FS_HZ / 8.0)
    for i, axis in enumerate("uvw"):
        f, pxx = welch(x[:, i], fs=FS_HZ, nperseg=8192)
        target = 2.0 * np.pi * model.psd(2.0 * np.pi * f, axis)  # per Hz, one-sided
        band_err = []
        for lo, hi in zip(edges[:-1], edges[1:], strict=True):
            sel = (f >= lo) & (f < hi)
            assert sel.sum() >= 4
            band_err.append(np.mean(pxx[sel]) / np.mean(target[sel]) - 1.0)
        err = np.asarray(band_err)
        assert np.abs(err).max() < 0.15, f"{axis}: band errors {np.round(err, 3)}"
        assert np.sqrt(np.mean(err**2)) < 0.06, f"{axis}: band errors {np.round(err, 3)}"
        # the integral of the one-sided PSD per Hz up to Nyquist is (almost) the variance
        assert np.trapezoid(target, f) == pytest.approx(model.sigma_uvw_m_s[i] ** 2, rel=0.1)


def test_dryden_psd_normalisation_and_forms() -> None:
    w = np.linspace(0.0, 2e4, 2_000_001)
    for axis in "uvw":
        var = np.trapezoid(dryden_psd(w, 2.0, 3.0, 4.0, axis), w)
        # tail beyond 2e4 rad/s is ~ (2 or 3) sigma^2 V / (pi L omega_max) ~ 1e-4 relative
        assert var == pytest.approx(4.0, rel=2e-4)
    sigma, L, V, om = 1.3, 20.0, 8.0, 0.7
    x = L * om / V
    assert dryden_psd(om, sigma, L, V, "u") == pytest.approx(sigma**2 * 2 * L / (math.pi * V) / (1 + x**2))
    assert dryden_psd(om, sigma, L, V, "w") == pytest.approx(
        sigma**2 * L / (math.pi * V) * (1 + 3 * x**2) / (1 + x**2) ** 2
    )
    # |H(j omega)|^2 of the MIL-F-8785C shaping filter
    H = (
        sigma
        * math.sqrt(L / (math.pi * V))
        * (1 + math.sqrt(3) * L / V * 1j * om)
        / (1 + L / V * 1j * om) ** 2
    )
    assert dryden_psd(om, sigma, L, V, "v") == pytest.approx(abs(H) ** 2)
    with pytest.raises(ValueError):
        dryden_psd(1.0, 1.0, 0.0, 1.0, "u")
    with pytest.raises(ValueError):
        dryden_psd(1.0, 1.0, 1.0, 1.0, "x")  # type: ignore[arg-type]


# ---------------------------------------------------------------- low altitude


def test_low_altitude_parameters_by_hand() -> None:
    # h = 100 ft = 30.48 m, W20 = 10 m/s:
    #   0.177 + 0.000823 * 100 = 0.2593
    #   L_u = L_v = 100 / 0.2593^1.2 ft = 505.15 ft = 153.97 m, L_w = 100 ft = 30.48 m
    #   sigma_w = 1.0 m/s, sigma_u = sigma_v = 1.0 / 0.2593^0.4 = 1.7159 m/s
    base = 0.2593
    l_uv = 100.0 / base**1.2 * 0.3048
    s_uv = 1.0 / base**0.4
    assert l_uv == pytest.approx(153.97, abs=0.01)
    assert s_uv == pytest.approx(1.7159, abs=1e-4)
    (su, sv, sw), (lu, lv, lw) = low_altitude_turbulence(30.48, 10.0)
    assert (su, sv, sw) == pytest.approx((s_uv, s_uv, 1.0), rel=1e-12)
    assert (lu, lv, lw) == pytest.approx((l_uv, l_uv, 30.48), rel=1e-12)
    m = parse_wind({"kind": "dryden", "seed": 3, "airspeed_m_s": 15.0, "altitude_m": 30.48,
                    "wind_speed_at_6m_m_s": 10.0})  # fmt: skip
    assert m.sigma_uvw_m_s == pytest.approx((s_uv, s_uv, 1.0))
    assert m.length_scales_uvw_m == pytest.approx((l_uv, l_uv, 30.48))
    assert m.sample(grid(1000)).shape == (1000, 3)
    # at 1000 ft the horizontal and vertical values meet: 0.177 + 0.823 = 1
    (su, _, sw), (lu, _, lw) = low_altitude_turbulence(304.8, 7.0)
    assert su == pytest.approx(sw) and lu == pytest.approx(lw) == pytest.approx(304.8)


# ---------------------------------------------------------------- rejected inputs

BAD = [
    ({"kind": "constant", "velocity_m_s": [1.0, float("nan"), 0.0]}, "velocity_m_s"),
    ({"kind": "constant", "velocity_m_s": [1.0, 2.0]}, "velocity_m_s"),
    ({"kind": "constant", "velocity_m_s": [1.0, True, 0.0]}, "velocity_m_s"),
    ({"kind": "constant", "velocity_m_s": [1, 2, 3], "speed": 1}, "speed"),
    ({"kind": "breeze", "velocity_m_s": [1, 2, 3]}, "kind"),
    ({"kind": "gust", "duration_s": 0.0, "amplitude_m_s": [1, 0, 0]}, "duration_s"),
    (
        {"kind": "gust", "duration_s": 1.0, "length_m": 5.0, "airspeed_m_s": 2.0, "amplitude_m_s": [1, 0, 0]},
        "duration_s",
    ),
    ({"kind": "gust", "length_m": 5.0, "amplitude_m_s": [1, 0, 0]}, "airspeed_m_s"),
    ({"kind": "gust", "amplitude_m_s": [1, 0, 0]}, "duration_s"),
    ({**LONG, "sigma_v_m_s": -0.1}, "sigma_v_m_s"),
    ({**LONG, "L_u_m": 0.0}, "L_u_m"),
    ({**LONG, "airspeed_m_s": 0.0}, "airspeed_m_s"),
    ({**LONG, "airspeed_m_s": float("inf")}, "airspeed_m_s"),
    ({**LONG, "seed": True}, "seed"),
    ({**LONG, "seed": -1}, "seed"),
    ({**LONG, "seed": 1.5}, "seed"),
    ({k: v for k, v in LONG.items() if k != "seed"}, "seed"),
    ({k: v for k, v in LONG.items() if k != "L_w_m"}, "L_w_m"),
    ({**LONG, "altitude_m": 10.0, "wind_speed_at_6m_m_s": 5.0}, "altitude_m"),
    ({"kind": "dryden", "seed": 1, "airspeed_m_s": 5.0, "altitude_m": 10.0}, "wind_speed_at_6m_m_s"),
    (
        {"kind": "dryden", "seed": 1, "airspeed_m_s": 5.0, "altitude_m": 400.0, "wind_speed_at_6m_m_s": 5.0},
        "altitude_m",
    ),
    ({"kind": "dryden", "seed": 1, "airspeed_m_s": 5.0}, "sigma_u_m_s"),
    ({"kind": "sum", "terms": []}, "terms"),
    ({"kind": "sum", "terms": [{"kind": "constant", "velocity_m_s": "north"}]}, "velocity_m_s"),
]


@pytest.mark.parametrize(("data", "field"), BAD, ids=[f"{i}-{f}" for i, (_, f) in enumerate(BAD)])
def test_rejected_inputs_name_the_field(data, field) -> None:
    with pytest.raises(ValidationError) as info:
        parse_wind(data)
    err = info.value.errors()[0]
    named = [str(x) for x in err["loc"]] + [err["msg"]]
    assert any(field in part for part in named), (field, err)
