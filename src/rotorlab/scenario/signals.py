"""Command and disturbance signals: step, ramp, sine, square, table and their sums.

A scenario file gives each command or disturbance channel a signal, e.g. in TOML::

    roll_deg = { kind = "step", time_s = 1.0, final = 10.0 }
    thrust_N = 9.81                                    # a bare number is a constant
    gust_N   = { kind = "sum", terms = [ { kind = "sine", amplitude = 0.5,
                 frequency_hz = 2.0 }, { kind = "step", time_s = 3.0, final = 1.0 } ] }

Signals are evaluated on the whole time grid with :meth:`sample` (vectorised numpy) or
:func:`sample_channels` before the compiled simulation kernel runs, so the kernel only
sees a ``(n_steps, n_channels)`` float64 array. :meth:`rate` (and :func:`sample_channel_rates`)
gives each signal's time derivative, worked out from its definition (a ramp's slope, a
sine's cosine, a linear table's segment slopes); a jump (a step, a square wave's edge, a
held table's point) has no finite derivative and counts as zero.

Units: times are always seconds and frequencies hertz. Values carry the unit of the
channel they drive (N, rad, m, ...); a channel written in edge units (e.g. degrees) is
converted with :meth:`scaled` (values are multiplied, times are not).

Every model is frozen and forbids unknown keys; validation rejects non-finite numbers,
booleans and strings where numbers are expected, ``frequency_hz <= 0``, ``duty`` outside
``(0, 1)``, an empty table and table times that are not strictly increasing.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Annotated, Any, Literal, Self

import numpy as np
from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    TypeAdapter,
    field_validator,
    model_validator,
)

__all__ = [
    "Constant",
    "Ramp",
    "Signal",
    "SignalField",
    "Sine",
    "Square",
    "Step",
    "Sum",
    "Table",
    "as_signal",
    "parse_signal",
    "sample_channel_rates",
    "sample_channels",
]

#: A finite float; ints are accepted, booleans, strings, NaN and infinities are not.
FiniteFloat = Annotated[float, Field(strict=True, allow_inf_nan=False)]
#: A finite, strictly positive frequency in Hz.
PositiveHz = Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0.0)]
#: A duty fraction strictly between 0 and 1.
DutyFraction = Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0.0, lt=1.0)]


def _as_time_array(t_s: np.ndarray | Sequence[float] | float) -> np.ndarray:
    """Times in s as a float64 array (any shape, 0-d allowed)."""
    return np.asarray(t_s, dtype=np.float64)


def _check_factor(factor: float) -> float:
    factor = float(factor)
    if not math.isfinite(factor):
        raise ValueError(f"scale factor must be a finite number, got {factor!r}")
    return factor


class _SignalBase(BaseModel):
    """Common base: frozen, no unknown keys; subclasses implement sample and scaled."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    def sample(self, t_s: np.ndarray) -> np.ndarray:
        """Signal values at times ``t_s`` (s); float64 array of the same shape."""
        raise NotImplementedError

    def scaled(self, factor: float) -> Self:
        """A new signal whose values are ``factor`` times these; times are unchanged."""
        raise NotImplementedError

    def rate(self, t_s: np.ndarray) -> np.ndarray:
        """The time derivative [value units / s] at times ``t_s`` (s): zero for a signal that
        is piecewise constant (jumps count as zero); float64 array shaped like ``t_s``."""
        return np.zeros(_as_time_array(t_s).shape, dtype=np.float64)


class Constant(_SignalBase):
    """``value`` at all times."""

    kind: Literal["constant"] = "constant"
    value: FiniteFloat

    def sample(self, t_s: np.ndarray) -> np.ndarray:
        """``value`` everywhere; float64 array shaped like ``t_s`` (s)."""
        t = _as_time_array(t_s)
        return np.full(t.shape, self.value, dtype=np.float64)

    def scaled(self, factor: float) -> Constant:
        """``Constant(value * factor)``."""
        f = _check_factor(factor)
        return Constant(value=self.value * f)


class Step(_SignalBase):
    """``initial`` for ``t < time_s``, ``final`` for ``t >= time_s`` (inclusive)."""

    kind: Literal["step"] = "step"
    time_s: FiniteFloat = 0.0
    initial: FiniteFloat = 0.0
    final: FiniteFloat

    def sample(self, t_s: np.ndarray) -> np.ndarray:
        """Step values at ``t_s`` (s); float64 array of the same shape."""
        t = _as_time_array(t_s)
        return np.where(t >= self.time_s, self.final, self.initial).astype(np.float64)

    def scaled(self, factor: float) -> Step:
        """Both levels multiplied by ``factor``; ``time_s`` unchanged."""
        f = _check_factor(factor)
        return Step(time_s=self.time_s, initial=self.initial * f, final=self.final * f)


class Ramp(_SignalBase):
    """``initial`` until ``start_s``, then rising at ``slope`` (units/s), held after ``stop_s``.

    ``value(t) = initial + slope * (clip(t, start_s, stop_s) - start_s)``; with
    ``stop_s = None`` the ramp never stops. ``stop_s`` must be ``>= start_s``.
    """

    kind: Literal["ramp"] = "ramp"
    start_s: FiniteFloat = 0.0
    slope: FiniteFloat
    initial: FiniteFloat = 0.0
    stop_s: FiniteFloat | None = None

    @model_validator(mode="after")
    def _stop_after_start(self) -> Ramp:
        if self.stop_s is not None and self.stop_s < self.start_s:
            raise ValueError(
                f"stop_s must be >= start_s ({self.start_s!r} s), got stop_s={self.stop_s!r}"
            )
        return self

    def sample(self, t_s: np.ndarray) -> np.ndarray:
        """Ramp values at ``t_s`` (s); float64 array of the same shape."""
        t = _as_time_array(t_s)
        hi = np.inf if self.stop_s is None else self.stop_s
        elapsed = np.clip(t, self.start_s, hi) - self.start_s
        return (self.initial + self.slope * elapsed).astype(np.float64)

    def rate(self, t_s: np.ndarray) -> np.ndarray:
        """``slope`` from ``start_s`` until ``stop_s`` (exclusive), zero elsewhere."""
        t = _as_time_array(t_s)
        hi = np.inf if self.stop_s is None else self.stop_s
        return np.where((t >= self.start_s) & (t < hi), self.slope, 0.0).astype(np.float64)

    def scaled(self, factor: float) -> Ramp:
        """``slope`` and ``initial`` multiplied by ``factor``; times unchanged."""
        f = _check_factor(factor)
        return Ramp(
            start_s=self.start_s,
            slope=self.slope * f,
            initial=self.initial * f,
            stop_s=self.stop_s,
        )


class Sine(_SignalBase):
    """``offset + amplitude * sin(2 pi frequency_hz (t - start_s) + phase_rad)`` from ``start_s``.

    Before ``start_s`` the value is ``offset`` (a nonzero phase thus jumps at ``start_s``).
    """

    kind: Literal["sine"] = "sine"
    amplitude: FiniteFloat
    frequency_hz: PositiveHz
    phase_rad: FiniteFloat = 0.0
    offset: FiniteFloat = 0.0
    start_s: FiniteFloat = 0.0

    def sample(self, t_s: np.ndarray) -> np.ndarray:
        """Sine values at ``t_s`` (s); float64 array of the same shape."""
        t = _as_time_array(t_s)
        arg = 2.0 * np.pi * self.frequency_hz * (t - self.start_s) + self.phase_rad
        wave = self.offset + self.amplitude * np.sin(arg)
        return np.where(t >= self.start_s, wave, self.offset).astype(np.float64)

    def rate(self, t_s: np.ndarray) -> np.ndarray:
        """``2 pi frequency_hz amplitude cos(...)`` from ``start_s``, zero before."""
        t = _as_time_array(t_s)
        w = 2.0 * np.pi * self.frequency_hz
        arg = w * (t - self.start_s) + self.phase_rad
        return np.where(t >= self.start_s, self.amplitude * w * np.cos(arg), 0.0).astype(np.float64)

    def scaled(self, factor: float) -> Sine:
        """``amplitude`` and ``offset`` multiplied by ``factor``; frequency, phase unchanged."""
        f = _check_factor(factor)
        return Sine(
            amplitude=self.amplitude * f,
            frequency_hz=self.frequency_hz,
            phase_rad=self.phase_rad,
            offset=self.offset * f,
            start_s=self.start_s,
        )


class Square(_SignalBase):
    """A square wave starting at ``start_s``.

    Within each period ``1 / frequency_hz`` counted from ``start_s`` the value is
    ``offset + amplitude`` for the first ``duty`` fraction (the period start included)
    and ``offset - amplitude`` for the rest (the edge at ``duty`` belongs to the low part).
    Before ``start_s`` the value is ``offset``.
    """

    kind: Literal["square"] = "square"
    amplitude: FiniteFloat
    frequency_hz: PositiveHz
    offset: FiniteFloat = 0.0
    duty: DutyFraction = 0.5
    start_s: FiniteFloat = 0.0

    def sample(self, t_s: np.ndarray) -> np.ndarray:
        """Square-wave values at ``t_s`` (s); float64 array of the same shape."""
        t = _as_time_array(t_s)
        cycles = (t - self.start_s) * self.frequency_hz
        frac = cycles - np.floor(cycles)
        wave = np.where(
            frac < self.duty, self.offset + self.amplitude, self.offset - self.amplitude
        )
        return np.where(t >= self.start_s, wave, self.offset).astype(np.float64)

    def scaled(self, factor: float) -> Square:
        """``amplitude`` and ``offset`` multiplied by ``factor``; timing unchanged."""
        f = _check_factor(factor)
        return Square(
            amplitude=self.amplitude * f,
            frequency_hz=self.frequency_hz,
            offset=self.offset * f,
            duty=self.duty,
            start_s=self.start_s,
        )


class Table(_SignalBase):
    """A table of ``[t_s, value]`` points, linearly interpolated or held.

    ``interpolation = "linear"`` joins the points with straight lines; ``"hold"`` keeps
    each value until the next point's time (zero-order hold, the new value applies at
    its time inclusive). Before the first time the value is the first value, after the
    last time the last value. Times must be strictly increasing; at least one point.
    """

    kind: Literal["table"] = "table"
    points: tuple[tuple[FiniteFloat, FiniteFloat], ...]
    interpolation: Literal["linear", "hold"] = "linear"

    @field_validator("points")
    @classmethod
    def _check_points(
        cls, points: tuple[tuple[float, float], ...]
    ) -> tuple[tuple[float, float], ...]:
        if len(points) == 0:
            raise ValueError("expected at least one [t_s, value] point, got an empty table")
        for i in range(1, len(points)):
            if not points[i][0] > points[i - 1][0]:
                raise ValueError(
                    "expected strictly increasing times, but point "
                    f"{i} has t_s={points[i][0]!r} after t_s={points[i - 1][0]!r}"
                )
        return points

    @property
    def times_s(self) -> np.ndarray:
        """Knot times in s, shape ``(n_points,)``."""
        return np.array([p[0] for p in self.points], dtype=np.float64)

    @property
    def values(self) -> np.ndarray:
        """Knot values, shape ``(n_points,)``."""
        return np.array([p[1] for p in self.points], dtype=np.float64)

    def sample(self, t_s: np.ndarray) -> np.ndarray:
        """Table values at ``t_s`` (s); float64 array of the same shape."""
        t = _as_time_array(t_s)
        times, values = self.times_s, self.values
        n = len(values)
        idx = np.searchsorted(times, t, side="right") - 1
        if self.interpolation == "hold" or n == 1:
            return values[np.clip(idx, 0, n - 1)].astype(np.float64)
        # Linear: convex combination of the two neighbouring knots. Unlike np.interp this
        # never overflows (tiny knot spacing, huge values) and is exact at the knots.
        i = np.clip(idx, 0, n - 2)
        t0, t1 = times[i], times[i + 1]
        w = (np.clip(t, t0, t1) - t0) / (t1 - t0)  # in [0, 1], no overflow
        return ((1.0 - w) * values[i] + w * values[i + 1]).astype(np.float64)

    def rate(self, t_s: np.ndarray) -> np.ndarray:
        """Linear: the slope of the segment holding t (a knot starts its segment), zero
        before the first and from the last knot on; held: zero."""
        t = _as_time_array(t_s)
        times, values = self.times_s, self.values
        n = len(values)
        if self.interpolation == "hold" or n == 1:
            return np.zeros(t.shape, dtype=np.float64)
        idx = np.searchsorted(times, t, side="right") - 1
        i = np.clip(idx, 0, n - 2)
        slope = (values[i + 1] - values[i]) / (times[i + 1] - times[i])
        inside = (idx >= 0) & (idx <= n - 2)
        return np.where(inside, slope, 0.0).astype(np.float64)

    def scaled(self, factor: float) -> Table:
        """Every point's value multiplied by ``factor``; times unchanged."""
        f = _check_factor(factor)
        return Table(
            points=tuple((t, v * f) for t, v in self.points),
            interpolation=self.interpolation,
        )


class Sum(_SignalBase):
    """The sum of one or more signals (bare numbers allowed as terms)."""

    kind: Literal["sum"] = "sum"
    terms: tuple[SignalField, ...] = Field(min_length=1)

    def sample(self, t_s: np.ndarray) -> np.ndarray:
        """Sum of the terms' values at ``t_s`` (s); float64 array of the same shape."""
        t = _as_time_array(t_s)
        total = np.zeros(t.shape, dtype=np.float64)
        for term in self.terms:
            total = total + term.sample(t)
        return total

    def rate(self, t_s: np.ndarray) -> np.ndarray:
        """Sum of the terms' derivatives at ``t_s`` (s)."""
        t = _as_time_array(t_s)
        total = np.zeros(t.shape, dtype=np.float64)
        for term in self.terms:
            total = total + term.rate(t)
        return total

    def scaled(self, factor: float) -> Sum:
        """Every term scaled by ``factor``."""
        f = _check_factor(factor)
        return Sum(terms=tuple(term.scaled(f) for term in self.terms))


#: Any signal, discriminated by its ``kind`` key; usable as a pydantic field type.
Signal = Annotated[
    Constant | Step | Ramp | Sine | Square | Table | Sum,
    Field(discriminator="kind"),
]


def _number_to_constant(data: Any) -> Any:
    """A bare int/float (not a bool) becomes ``{"kind": "constant", "value": data}``.

    Anything that is neither a number, a mapping nor a signal is rejected here with a
    message saying what a signal may be.
    """
    if isinstance(data, bool):
        raise ValueError("a number or a signal table with a 'kind' key, not true/false")
    if isinstance(data, int | float):
        return {"kind": "constant", "value": data}
    if isinstance(data, Mapping | _SignalBase):
        return data
    raise ValueError("a number or a signal table with a 'kind' key")


#: Field type for files: a :data:`Signal` table, or a bare number meaning a :class:`Constant`.
SignalField = Annotated[Signal, BeforeValidator(_number_to_constant)]

Sum.model_rebuild()

_SIGNAL_ADAPTER: TypeAdapter[Any] = TypeAdapter(SignalField, config=ConfigDict(title="signal"))


def parse_signal(data: Any) -> Signal:
    """Validate plain data (a dict from TOML, or a number) into a signal.

    Raises ``pydantic.ValidationError`` on bad input; the error locations name the
    offending key.
    """
    return _SIGNAL_ADAPTER.validate_python(data)


def as_signal(value: Signal | float | int) -> Signal:
    """``value`` if it already is a signal, else a :class:`Constant` (for code, not files)."""
    if isinstance(value, _SignalBase):
        return value  # type: ignore[return-value]
    return parse_signal(value)


def sample_channels(signals: Sequence[Signal | None], t_s: np.ndarray,
                    out: np.ndarray | None = None) -> np.ndarray:  # fmt: skip
    """Sample one signal per channel on a time grid.

    Args:
        signals: one signal per channel, ``None`` meaning zero on that channel.
        t_s: time grid in s, shape ``(n_steps,)``.
        out: where to write, ``(n_steps, len(signals))`` and zero already (a view of a larger
            array, say); a fresh zero array when ``None``.

    Returns:
        float64 array of shape ``(n_steps, len(signals))`` (``out`` if given); column ``j``
        is channel ``j``.
    """
    return _fill_channels(signals, t_s, out, rates=False)


def sample_channel_rates(signals: Sequence[Signal | None], t_s: np.ndarray,
                         out: np.ndarray | None = None) -> np.ndarray:  # fmt: skip
    """The time derivative of one signal per channel on a time grid (as
    :func:`sample_channels`; :meth:`rate` of each signal, zero for ``None``)."""
    return _fill_channels(signals, t_s, out, rates=True)


def _fill_channels(signals: Sequence[Signal | None], t_s: np.ndarray, out: np.ndarray | None,
                   rates: bool) -> np.ndarray:  # fmt: skip
    t = _as_time_array(t_s).reshape(-1)
    if out is None:
        out = np.zeros((t.shape[0], len(signals)), dtype=np.float64)
    for j, sig in enumerate(signals):
        if sig is not None:
            out[:, j] = sig.rate(t) if rates else sig.sample(t)
    return out
