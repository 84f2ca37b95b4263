"""Reference trajectories: each returns angle, rate and acceleration at time ``t`` (rad, s).

All references accept a float or a numpy array of times and return ``(r, r_dot, r_ddot)``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

Number = float | np.ndarray


class Reference:
    """Base class: ``ref(t) -> (r, r_dot, r_ddot)``."""

    def __call__(self, t: Number) -> tuple[Number, Number, Number]:
        raise NotImplementedError


@dataclass(frozen=True)
class Setpoints(Reference):
    """Piecewise-constant setpoints: ``values[k]`` from ``times[k]`` (``values[0]`` before).

    ``Setpoints(times=(5,), values=(0, 40deg))`` is the ch. 4 step (4.17).
    """

    times: tuple[float, ...]
    values: tuple[float, ...]

    def __post_init__(self) -> None:
        if len(self.values) != len(self.times) + 1:
            raise ValueError("Setpoints: 'values' must have one more entry than 'times' "
                             f"(got {len(self.values)} values, {len(self.times)} times)")
        if any(b <= a for a, b in zip(self.times, self.times[1:])):
            raise ValueError(f"Setpoints: 'times' must increase strictly, got {self.times}")

    def __call__(self, t: Number) -> tuple[Number, Number, Number]:
        idx = np.searchsorted(np.asarray(self.times), t, side="right")
        r = np.asarray(self.values)[idx]
        zero = np.zeros_like(r, dtype=float)
        if np.ndim(t) == 0:
            return float(r), 0.0, 0.0
        return r.astype(float), zero, zero


@dataclass(frozen=True)
class Sinusoid(Reference):
    """``low + (high - low) (1 - cos(2 pi (t - start) / period)) / 2``: starts at ``low`` at rest.

    Before ``start`` the reference stays at ``low``.
    """

    low: float
    high: float
    period: float
    start: float = 0.0

    def __post_init__(self) -> None:
        if not self.period > 0:
            raise ValueError(f"Sinusoid: 'period' must be > 0 s, got {self.period}")

    def __call__(self, t: Number) -> tuple[Number, Number, Number]:
        w = 2.0 * math.pi / self.period
        amp = 0.5 * (self.high - self.low)
        tau = np.maximum(np.asarray(t, dtype=float) - self.start, 0.0)
        on = np.asarray(t) >= self.start
        r = self.low + amp * (1.0 - np.cos(w * tau))
        rd = np.where(on, amp * w * np.sin(w * tau), 0.0)
        rdd = np.where(on, amp * w * w * np.cos(w * tau), 0.0)
        if np.ndim(t) == 0:
            return float(r), float(rd), float(rdd)
        return r, rd, rdd


@dataclass(frozen=True)
class Samples(Reference):
    """A user trajectory given as samples, linearly interpolated (rate by finite differences)."""

    times: tuple[float, ...]
    values: tuple[float, ...]

    def __post_init__(self) -> None:
        if len(self.times) != len(self.values) or len(self.times) < 2:
            raise ValueError("Samples: 'times' and 'values' need the same length, at least 2")
        if any(b <= a for a, b in zip(self.times, self.times[1:])):
            raise ValueError("Samples: 'times' must increase strictly")

    def __call__(self, t: Number) -> tuple[Number, Number, Number]:
        ts, vs = np.asarray(self.times), np.asarray(self.values)
        r = np.interp(t, ts, vs)
        slopes = np.diff(vs) / np.diff(ts)
        k = np.clip(np.searchsorted(ts, t, side="right") - 1, 0, len(slopes) - 1)
        rd = np.where((np.asarray(t) >= ts[0]) & (np.asarray(t) <= ts[-1]), slopes[k], 0.0)
        if np.ndim(t) == 0:
            return float(r), float(rd), 0.0
        return r, rd, np.zeros_like(r)


@dataclass(frozen=True)
class RepeatedHolds(Reference):
    """Holds at ``high`` separated by rests at ``low``, joined by cosine ramps (a training protocol).

    Cycle ``k`` starts at ``start + k * (ramp + hold + ramp + rest)``: a ramp up over ``ramp`` s,
    the hold, a ramp down, the rest. Before ``start`` the reference stays at ``low``. The ramps are
    ``low + (high - low) (1 - cos(pi s / ramp)) / 2``, so rate and acceleration are finite.
    """

    low: float
    high: float
    hold: float
    rest: float
    ramp: float = 2.0
    start: float = 2.0

    def __post_init__(self) -> None:
        for name in ("hold", "rest", "ramp"):
            if not getattr(self, name) > 0:
                raise ValueError(f"RepeatedHolds: {name!r} must be > 0 s, got {getattr(self, name)}")
        if not self.start >= 0:
            raise ValueError(f"RepeatedHolds: 'start' must be >= 0 s, got {self.start}")

    def __call__(self, t: Number) -> tuple[Number, Number, Number]:
        ts = np.asarray(t, dtype=float)
        period = 2.0 * self.ramp + self.hold + self.rest
        s = np.mod(ts - self.start, period)
        up, down = s < self.ramp, (s >= self.ramp + self.hold) & (s < 2.0 * self.ramp + self.hold)
        phase = np.where(up, s, np.where(down, s - self.ramp - self.hold, 0.0))
        w = math.pi / self.ramp
        amp = 0.5 * (self.high - self.low)
        sign = np.where(up, 1.0, np.where(down, -1.0, 0.0))
        ramp_r = np.where(up, self.low + amp * (1.0 - np.cos(w * phase)), self.high - amp * (1.0 - np.cos(w * phase)))
        held = np.where(s < 2.0 * self.ramp + self.hold, self.high, self.low)
        before = ts < self.start
        r = np.where(before, self.low, np.where(up | down, ramp_r, held))
        rd = np.where(before, 0.0, sign * amp * w * np.sin(w * phase))
        rdd = np.where(before, 0.0, sign * amp * w * w * np.cos(w * phase) * (up | down))
        if np.ndim(t) == 0:
            return float(r), float(rd), float(rdd)
        return r, rd, rdd


@dataclass(frozen=True)
class FunctionReference(Reference):
    """Wrap a user function ``f(t) -> r`` or ``f(t) -> (r, r_dot, r_ddot)`` (rad, rad/s, rad/s^2).

    The function is evaluated per time: it is first called on the whole array of times (envs
    evaluate the reference on their time grid); a function that fails on an array (``lambda t:
    0.3 * math.sin(t)``) or returns one value for it (``lambda t: 0.5``) is called once per time
    instead, so a scalar-only function and a constant both work. Rates left out are 0.
    """

    fn: Callable[[Number], Any]

    def __call__(self, t: Number) -> tuple[Number, Number, Number]:
        if np.ndim(t) == 0:
            r, rd, rdd = self._parts(self.fn(t))
            return float(r), float(rd), float(rdd)
        ts = np.asarray(t, dtype=float)
        try:
            r, rd, rdd = self._parts(self.fn(ts))
            if np.shape(r) != ts.shape:
                raise ValueError("not one value per time")
            rd, rdd = np.broadcast_to(rd, ts.shape), np.broadcast_to(rdd, ts.shape)  # constant rates
        except (TypeError, ValueError):
            per_time = np.array([[float(v) for v in self._parts(self.fn(float(x)))] for x in ts.ravel()],
                                dtype=float).reshape(ts.size, 3)
            r, rd, rdd = (per_time[:, j].reshape(ts.shape) for j in range(3))
        return np.asarray(r, dtype=float), np.asarray(rd, dtype=float), np.asarray(rdd, dtype=float)

    @staticmethod
    def _parts(out: Any) -> tuple[Any, Any, Any]:
        if isinstance(out, tuple):
            if len(out) != 3:
                raise ValueError("a reference function must return r or (r, r_dot, r_ddot)")
            return out
        return out, np.zeros_like(out, dtype=float), np.zeros_like(out, dtype=float)


_REFERENCE_TYPES = {"setpoints": Setpoints, "sinusoid": Sinusoid, "samples": Samples, "repeated_holds": RepeatedHolds}
_ANGLE_FIELDS = {"setpoints": ("values",), "sinusoid": ("low", "high"), "samples": ("values",),
                 "repeated_holds": ("low", "high")}


def reference_from_mapping(spec: Any, where: str = "reference") -> Reference:
    """Build a reference from ``{"type": ..., <fields>}``; angles given in degrees with ``*_deg``.

    Example: ``{"type": "sinusoid", "low_deg": 10, "high_deg": 50, "period": 4}``.
    """
    if not isinstance(spec, Mapping):
        raise ValueError(f"{where} must be a Reference, a function t -> theta (rad) or a mapping "
                         f"{{'type': one of {sorted(_REFERENCE_TYPES)}, <its fields>}}, got {spec!r}")
    spec = dict(spec)
    kind = spec.pop("type", None)
    if kind not in _REFERENCE_TYPES:
        raise ValueError(f"{where}: field 'type' must be one of {sorted(_REFERENCE_TYPES)}, got {kind!r}")
    form = [f.name for f in fields(_REFERENCE_TYPES[kind])] + [f"{n}_deg" for n in _ANGLE_FIELDS[kind]]
    try:
        for name in _ANGLE_FIELDS[kind]:
            if f"{name}_deg" in spec:
                v = spec.pop(f"{name}_deg")
                spec[name] = tuple(math.radians(x) for x in v) if isinstance(v, Sequence) else math.radians(v)
        for k in ("times", "values"):
            if k in spec:
                spec[k] = tuple(float(x) for x in spec[k])
        return _REFERENCE_TYPES[kind](**spec)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{where}: a {kind!r} reference takes numbers in the fields {form}: {exc}") from exc
