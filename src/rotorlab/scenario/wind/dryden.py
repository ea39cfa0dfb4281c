"""Dryden turbulence: MIL-F-8785C spectra, generated exactly at the sample times.

Dryden turbulence (MIL-F-8785C forms)
    With ``V`` = ``airspeed_m_s`` (the mean speed through the frozen turbulence field) and
    ``omega = V * Omega`` (Omega the spatial frequency, rad/m), the shaping filters are
    ``H_u(s) = sigma_u sqrt(2 L_u / (pi V)) / (1 + L_u/V s)`` and
    ``H_v,w(s) = sigma sqrt(L / (pi V)) (1 + sqrt(3) L/V s) / (1 + L/V s)^2``, and the
    target spectra are :func:`dryden_psd`: ``Phi(omega) = |H(j omega)|^2``, ONE-SIDED in
    omega (rad/s) with ``integral_0^inf Phi d omega = sigma^2`` (the MIL-F-8785C
    normalisation; there is no 1/(2 pi)). Equivalently the filters are driven by white
    noise whose one-sided spectrum in this normalisation is 1, i.e. whose two-sided
    spectral intensity is ``pi`` (``E[n(t) n(t')] = pi delta(t - t')``).

    Generation is EXACT at the sample times (no discretisation error): each filter is
    written as a linear SDE ``dx = A x dt + B dn`` and stepped with the exact transition
    ``Phi = exp(A T)`` and the exact process-noise covariance
    ``Q_d = pi integral_0^T exp(A s) B B^T exp(A^T s) ds`` (closed form, see
    :func:`_noise_covariance`), for the sample period ``T`` of the grid; the state starts
    from a draw of the stationary covariance (the solution of the Lyapunov equation), so
    the series has no start-up transient. The samples are thus samples of the continuous
    Dryden process; their discrete-time spectrum is the continuous one aliased about the
    sample rate, ``sum_k Phi(omega + k omega_s)``. For the ``1/omega^2`` tails of the Dryden
    spectra that aliasing adds about ``(f / f_s)^2 pi^2 / 3`` relative to ``Phi`` well above the
    corner frequency ``V / (2 pi L)``: below 1 % up to ``f_s / 20`` and about 5 % at
    ``f_s / 8`` (Nyquist / 4). The variance of every sample is exactly ``sigma^2``.

    Axes: ``u`` lies along the mean wind / flight direction, at ``heading_deg`` from +x
    towards +y (0 = +x, 90 = +y); ``w`` is vertical, +z (up); ``v`` is horizontal, 90 deg
    counter-clockwise from ``u`` seen from above, so (u, v, w) is right-handed. ``mean_m_s``
    (world axes) is added on top of the turbulence.

    Random numbers: axis ``i`` (0 = u, 1 = v, 2 = w) draws from
    ``numpy.random.default_rng(SeedSequence(seed, spawn_key=(i,)))``, so a seed gives the
    same series for the same grid on every run with the same numpy version (NEP 19 does not
    promise the normal-variate stream across numpy releases); changing one axis's parameters
    does not change the other axes; a longer grid with the same start
    and period extends the series (the common samples are identical). A different sample
    period gives a different realisation. Several ``dryden`` terms in a ``sum`` with the
    same seed are perfectly correlated: give each its own seed.

    The frozen-field (Taylor) hypothesis behind ``omega = V Omega`` needs the turbulence
    intensities to be small compared with ``V``; the model degenerates as ``V -> 0``
    (``V > 0`` is required). For a vehicle hovering in a steady wind, ``V`` is the mean
    wind speed.

Low-altitude parameters (MIL-F-8785C / MIL-HDBK-1797, h < 1000 ft)
    Instead of the six ``sigma_*_m_s`` / ``L_*_m`` values a ``dryden`` table may give
    ``altitude_m`` (h above ground, 0 < h <= 304.8 m = 1000 ft) and
    ``wind_speed_at_6m_m_s`` (W20, the mean wind speed at 20 ft = 6.096 m). With h in
    FEET: ``L_w = h``, ``L_u = L_v = h / (0.177 + 0.000823 h)^1.2`` (ft, converted to m
    with 0.3048 m/ft), ``sigma_w = 0.1 W20`` and
    ``sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4`` (a ratio, so in the units
    of W20, here m/s). See :func:`low_altitude_turbulence`. The handbook states these
    forms for 10 ft <= h <= 1000 ft; rotorlab evaluates them as written for any
    0 < h <= 1000 ft and does not clamp (pass ``max(h, 3.048)`` for the 10 ft values).
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator
from scipy.signal import lfilter
from scipy.special import gammainc

from .base import FiniteFloat, NonNegativeFloat, PositiveFloat, Vector3, WindBase, as_grid, sample_period

#: metres per foot (exact)
FT_M = 0.3048
#: upper end of the MIL-F-8785C low-altitude model, m (1000 ft)
LOW_ALTITUDE_MAX_M = 1000.0 * FT_M

#: A seed for numpy's SeedSequence: an integer >= 0 (booleans and floats are rejected).
Seed = Annotated[int, Field(strict=True, ge=0)]

_SQRT3 = math.sqrt(3.0)
_AXES = ("u", "v", "w")


def low_altitude_turbulence(
    altitude_m: float, wind_speed_at_6m_m_s: float
) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """MIL-F-8785C low-altitude Dryden parameters.

    Args:
        altitude_m: height above ground h, 0 < h <= 304.8 m (1000 ft).
        wind_speed_at_6m_m_s: W20, the mean wind speed at 20 ft (6.096 m), m/s, >= 0.

    Returns:
        ``((sigma_u, sigma_v, sigma_w) in m/s, (L_u, L_v, L_w) in m)`` with, for h in feet,
        ``L_w = h``, ``L_u = L_v = h / (0.177 + 0.000823 h)^1.2`` ft, ``sigma_w = 0.1 W20``
        and ``sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4``.
    """
    h_m = float(altitude_m)
    w20 = float(wind_speed_at_6m_m_s)
    if not (math.isfinite(h_m) and 0.0 < h_m <= LOW_ALTITUDE_MAX_M * (1.0 + 1e-12)):
        raise ValueError(f"altitude_m must be in (0, {LOW_ALTITUDE_MAX_M}] m (1000 ft), got {altitude_m!r}")
    if not (math.isfinite(w20) and w20 >= 0.0):
        raise ValueError(f"wind_speed_at_6m_m_s must be a finite number >= 0, got {wind_speed_at_6m_m_s!r}")
    h_ft = h_m / FT_M
    base = 0.177 + 0.000823 * h_ft
    l_uv_m = h_ft / base**1.2 * FT_M
    l_w_m = h_m
    sigma_w = 0.1 * w20
    sigma_uv = sigma_w / base**0.4
    return (sigma_uv, sigma_uv, sigma_w), (l_uv_m, l_uv_m, l_w_m)


def dryden_psd(
    omega_rad_s: np.ndarray | float, sigma: float, L: float, V: float, axis: Literal["u", "v", "w"]
) -> np.ndarray:
    """The MIL-F-8785C Dryden velocity spectrum ``Phi(omega)``, ONE-SIDED in omega (rad/s).

    ``Phi_u = sigma^2 (2 L / (pi V)) / (1 + (L omega / V)^2)`` and
    ``Phi_v = Phi_w = sigma^2 (L / (pi V)) (1 + 3 (L omega / V)^2) / (1 + (L omega / V)^2)^2``,
    in (m/s)^2 per rad/s, normalised so that ``integral_0^inf Phi d omega = sigma^2``. This
    equals ``|H(j omega)|^2`` of the shaping filters used by :class:`DrydenTurbulence`. To
    compare with a one-sided PSD per Hz (e.g. ``scipy.signal.welch``, whose integral over
    ``[0, f_s/2]`` is the variance) use ``P(f) = 2 pi Phi(2 pi f)``.

    Args:
        omega_rad_s: angular frequencies, rad/s (any shape; the spectrum is even in omega).
        sigma: intensity, m/s, >= 0.
        L: scale length, m, > 0.
        V: mean speed through the turbulence, m/s, > 0.
        axis: ``"u"`` (longitudinal), ``"v"`` (lateral) or ``"w"`` (vertical).
    """
    sigma, L, V = float(sigma), float(L), float(V)
    if not (math.isfinite(sigma) and sigma >= 0.0):
        raise ValueError(f"sigma must be a finite number >= 0, got {sigma!r}")
    if not (math.isfinite(L) and L > 0.0):
        raise ValueError(f"L must be a finite number > 0, got {L!r}")
    if not (math.isfinite(V) and V > 0.0):
        raise ValueError(f"V must be a finite number > 0, got {V!r}")
    if axis not in _AXES:
        raise ValueError(f"axis must be one of 'u', 'v', 'w', got {axis!r}")
    x2 = (L * np.asarray(omega_rad_s, dtype=np.float64) / V) ** 2
    if axis == "u":
        return sigma**2 * (2.0 * L / (np.pi * V)) / (1.0 + x2)
    return sigma**2 * (L / (np.pi * V)) * (1.0 + 3.0 * x2) / (1.0 + x2) ** 2


# --------------------------------------------------------------------------- exact generator
#
# Dimensionless forms (a = V / L, h = a T, p = exp(-h)); the scales are folded into the
# output gains so the states have O(1) variance.
#
# u: x' = -a x + a n,             y = sigma sqrt(2) x     (H_u = sigma sqrt(2/(pi a)) a/(s+a))
# v, w: x1' = -a x1 + a n,  x2' = -a x2 + a x1,
#       y = sigma (sqrt(3) x1 + (1 - sqrt(3)) x2)
#       (H_v = sigma sqrt(1/(pi a)) a^2 (1 + sqrt(3) s/a) / (s+a)^2)
#
# with n of two-sided intensity pi and the output gains divided by sqrt(pi a). Then
# exp(A T) = p [[1, 0], [h, 1]] and, per unit of that scaled noise,
# Q_d = integral_0^h exp(-2 u) [[1, u], [u, u^2]] du = [[I0, I1], [I1, I2]] with
# I_n(h) = integral_0^h u^n exp(-2u) du = n! / 2^(n+1) * P(n+1, 2h) (P: regularised lower
# incomplete gamma, accurate for small h), and the stationary covariance is Q_d(inf) =
# [[1/2, 1/4], [1/4, 1/4]] (the u axis uses the [0, 0] entries).


def _noise_covariance(h: float) -> np.ndarray:
    """Exact per-step noise covariance ``[[I0, I1], [I1, I2]]`` of the scaled 2-state filter."""
    i0 = 0.5 * float(gammainc(1.0, 2.0 * h))
    i1 = 0.25 * float(gammainc(2.0, 2.0 * h))
    i2 = 0.25 * float(gammainc(3.0, 2.0 * h))
    return np.array([[i0, i1], [i1, i2]])


_STATIONARY = np.array([[0.5, 0.25], [0.25, 0.25]])


def _chol2(m: np.ndarray) -> np.ndarray:
    """Lower Cholesky factor of a 2x2 covariance (robust to round-off at the singular edge)."""
    l11 = math.sqrt(m[0, 0])
    l21 = m[1, 0] / l11 if l11 > 0.0 else 0.0
    l22 = math.sqrt(max(m[1, 1] - l21 * l21, 0.0))
    return np.array([[l11, 0.0], [l21, l22]])


def _first_order_axis(n: int, h: float, rng: np.random.Generator) -> np.ndarray:
    """Unit-variance samples of the scaled first-order (u) filter state, stationary from the start."""
    z = rng.standard_normal(n)
    e = z * math.sqrt(0.5 * float(gammainc(1.0, 2.0 * h)))
    e[0] = z[0] * math.sqrt(0.5)  # x_0 from the stationary variance 1/2 (x_-1 = 0)
    p = math.exp(-h)
    return lfilter([1.0], [1.0, -p], e) * math.sqrt(2.0)


def _second_order_axis(n: int, h: float, rng: np.random.Generator) -> np.ndarray:
    """Unit-variance samples of the scaled (1 + sqrt3 s/a)/(1 + s/a)^2 filter output, stationary."""
    z = rng.standard_normal((n, 2))
    za, zb = np.ascontiguousarray(z[:, 0]), np.ascontiguousarray(z[:, 1])
    c = _chol2(_noise_covariance(h))
    e1 = c[0, 0] * za
    drive = c[1, 0] * za + c[1, 1] * zb
    c0 = _chol2(_STATIONARY)  # x_0 from the stationary covariance (x_-1 = 0)
    e1[0] = c0[0, 0] * za[0]
    drive[0] = c0[1, 0] * za[0] + c0[1, 1] * zb[0]
    p = math.exp(-h)
    x1 = lfilter([1.0], [1.0, -p], e1)
    drive[1:] += p * h * x1[:-1]
    x2 = lfilter([1.0], [1.0, -p], drive)
    return _SQRT3 * x1 + (1.0 - _SQRT3) * x2


class DrydenTurbulence(WindBase):
    """Continuous Dryden turbulence (MIL-F-8785C) plus a mean wind, in world axes.

    Give ``seed``, ``airspeed_m_s`` and either the six ``sigma_{u,v,w}_m_s`` (>= 0) and
    ``L_{u,v,w}_m`` (> 0), or ``altitude_m`` with ``wind_speed_at_6m_m_s`` for the
    low-altitude values (:func:`low_altitude_turbulence`). ``heading_deg`` is the
    direction of ``u`` in the x-y plane (0 = +x, 90 = +y), ``w`` is +z, and ``mean_m_s``
    (world axes) is added on top. Generation and conventions: see the module docstring.
    """

    kind: Literal["dryden"] = "dryden"
    seed: Seed
    airspeed_m_s: PositiveFloat
    sigma_u_m_s: NonNegativeFloat | None = None
    sigma_v_m_s: NonNegativeFloat | None = None
    sigma_w_m_s: NonNegativeFloat | None = None
    L_u_m: PositiveFloat | None = None
    L_v_m: PositiveFloat | None = None
    L_w_m: PositiveFloat | None = None
    altitude_m: (
        Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0.0, le=LOW_ALTITUDE_MAX_M)] | None
    ) = None
    wind_speed_at_6m_m_s: NonNegativeFloat | None = None
    heading_deg: FiniteFloat = 0.0
    mean_m_s: Vector3 = (0.0, 0.0, 0.0)

    @model_validator(mode="after")
    def _one_parameter_group(self) -> DrydenTurbulence:
        explicit = ("sigma_u_m_s", "sigma_v_m_s", "sigma_w_m_s", "L_u_m", "L_v_m", "L_w_m")
        low_alt = ("altitude_m", "wind_speed_at_6m_m_s")
        given_explicit = [k for k in explicit if getattr(self, k) is not None]
        given_low = [k for k in low_alt if getattr(self, k) is not None]
        if given_explicit and given_low:
            raise ValueError(
                f"either {', '.join(explicit)}, or altitude_m with wind_speed_at_6m_m_s, not both "
                f"(got {', '.join(given_low + given_explicit)})"
            )
        if given_low:
            missing = [k for k in low_alt if k not in given_low]
            if missing:
                raise ValueError(
                    f"{missing[0]} too (low-altitude MIL-F-8785C model), since {given_low[0]} is given"
                )
            return self
        missing = [k for k in explicit if k not in given_explicit]
        if len(missing) == len(explicit):
            raise ValueError(
                "expected the intensities and scale lengths sigma_u_m_s, sigma_v_m_s, sigma_w_m_s, "
                "L_u_m, L_v_m, L_w_m, or altitude_m with wind_speed_at_6m_m_s"
            )
        if missing:
            raise ValueError(f"{', '.join(missing)} too (all six intensities and scale lengths are needed)")
        return self

    @property
    def sigma_uvw_m_s(self) -> tuple[float, float, float]:
        """The intensities ``(sigma_u, sigma_v, sigma_w)`` in m/s (given or low-altitude)."""
        if self.altitude_m is not None:
            assert self.wind_speed_at_6m_m_s is not None
            return low_altitude_turbulence(self.altitude_m, self.wind_speed_at_6m_m_s)[0]
        return (self.sigma_u_m_s, self.sigma_v_m_s, self.sigma_w_m_s)  # type: ignore[return-value]

    @property
    def length_scales_uvw_m(self) -> tuple[float, float, float]:
        """The scale lengths ``(L_u, L_v, L_w)`` in m (given or low-altitude)."""
        if self.altitude_m is not None:
            assert self.wind_speed_at_6m_m_s is not None
            return low_altitude_turbulence(self.altitude_m, self.wind_speed_at_6m_m_s)[1]
        return (self.L_u_m, self.L_v_m, self.L_w_m)  # type: ignore[return-value]

    def psd(self, omega_rad_s: np.ndarray | float, axis: Literal["u", "v", "w"]) -> np.ndarray:
        """The one-sided target spectrum of one turbulence axis (see :func:`dryden_psd`)."""
        i = _AXES.index(axis)
        return dryden_psd(
            omega_rad_s, self.sigma_uvw_m_s[i], self.length_scales_uvw_m[i], self.airspeed_m_s, axis
        )

    def axes_to_world(self) -> np.ndarray:
        """3x3 matrix whose columns are the u, v, w unit vectors in world axes."""
        psi = math.radians(self.heading_deg)
        c, s = math.cos(psi), math.sin(psi)
        return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])

    def sample_uvw(self, t_s: np.ndarray) -> np.ndarray:
        """The zero-mean turbulence in (u, v, w) axes at the uniform grid ``t_s`` (s), shape ``(K, 3)``."""
        t = as_grid(t_s)
        n = t.shape[0]
        out = np.zeros((n, 3), dtype=np.float64)
        if n == 0:
            return out
        period = sample_period(t) if n > 1 else 1.0  # one sample: any period, it is stationary
        for i, (sigma, L) in enumerate(zip(self.sigma_uvw_m_s, self.length_scales_uvw_m, strict=True)):
            if sigma == 0.0:
                continue
            rng = np.random.default_rng(np.random.SeedSequence(self.seed, spawn_key=(i,)))
            h = self.airspeed_m_s * period / L
            unit = _first_order_axis(n, h, rng) if i == 0 else _second_order_axis(n, h, rng)
            out[:, i] = sigma * unit
        return out

    def sample(self, t_s: np.ndarray) -> np.ndarray:
        """Mean wind plus turbulence in world axes at the uniform grid ``t_s`` (s), shape ``(K, 3)``."""
        uvw = self.sample_uvw(t_s)
        return uvw @ self.axes_to_world().T + np.asarray(self.mean_m_s, dtype=np.float64)
