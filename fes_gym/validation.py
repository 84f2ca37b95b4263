"""Checks of user-supplied values: one place that says what a field accepts.

Every check raises :class:`~fes_gym.errors.ConfigError` naming the field and the allowed range or
form. Numbers may be Python or numpy scalars; ``bool`` is not a number here (``duration=True`` is
a typo, not one second) and strings are never converted (``fatigue="false"`` is refused, not read
as true).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from numbers import Integral, Real
from typing import Any

import numpy as np

from .errors import ConfigError


def _is_bool(value: Any) -> bool:
    return isinstance(value, (bool, np.bool_))


def range_text(low: float | None, high: float | None, low_open: bool, high_open: bool) -> str:
    """An interval as error messages write it, e.g. ``[0, 1)`` or ``(-inf, 2]``."""
    lo = "(-inf" if low is None else f"{'(' if low_open else '['}{low:g}"
    hi = "inf)" if high is None else f"{high:g}{')' if high_open else ']'}"
    return f"{lo}, {hi}"


def check_number(value: Any, name: str, low: float | None = None, high: float | None = None, *,
                 low_open: bool = False, high_open: bool = False, unit: str = "") -> float:
    """``value`` as a finite float inside the range; else ``ConfigError`` naming ``name``.

    ``low``/``high`` are inclusive unless ``low_open``/``high_open``; ``None`` leaves a side open.
    ``unit`` is only for the message.
    """
    rng = range_text(low, high, low_open, high_open)
    where = f"{name} must be a number in {rng}{' ' + unit if unit else ''}"
    if _is_bool(value) or not isinstance(value, Real):
        raise ConfigError(f"{where}, got {value!r} ({type(value).__name__})")
    v = float(value)
    if not math.isfinite(v):
        raise ConfigError(f"{where}, got {value!r}")
    if low is not None and (v < low or (low_open and v == low)):
        raise ConfigError(f"{where}, got {value!r}")
    if high is not None and (v > high or (high_open and v == high)):
        raise ConfigError(f"{where}, got {value!r}")
    return v


def check_int(value: Any, name: str, low: int | None = None, high: int | None = None) -> int:
    """``value`` as an int inside ``[low, high]`` (Python or numpy integers; no bool, no float)."""
    if _is_bool(value) or not isinstance(value, Integral):
        raise ConfigError(f"{_int_form(name, low, high)}, got {value!r} ({type(value).__name__})")
    v = int(value)
    if (low is not None and v < low) or (high is not None and v > high):
        raise ConfigError(f"{_int_form(name, low, high)}, got {value!r}")
    return v


def _int_form(name: str, low: int | None, high: int | None) -> str:
    # written only on failure: check_int guards hot paths (the planar core's step)
    return f"{name} must be an integer in {range_text(low, high, False, False)}"


def check_numbers(value: Any, name: str, ndims: tuple[int, ...] = (0, 1)) -> np.ndarray:
    """``value`` as a float array of finite numbers with ``ndim`` in ``ndims`` (a number or a
    sequence of numbers; no bool, no str, no None anywhere); else ``ConfigError`` naming ``name``."""
    form = " or ".join({0: "a number", 1: "a sequence of numbers", 2: "a table of numbers"}.get(d, f"{d}-d numbers")
                       for d in ndims)
    where = f"{name} must be {form}, finite"
    items = value if isinstance(value, (list, tuple, np.ndarray)) else [value]
    flat = np.asarray(items, dtype=object).ravel().tolist() if len(items) else []
    if any(_is_bool(v) or not isinstance(v, Real) for v in flat):
        raise ConfigError(f"{where}, got {value!r}")
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"{where}, got {value!r}") from exc
    if a.ndim not in ndims or not np.all(np.isfinite(a)):
        raise ConfigError(f"{where}, got {value!r}")
    return a


def check_window(value: Any, name: str, unit: str = "s") -> tuple[float, float]:
    """``value`` as ``(start, end)`` floats with ``0 <= start <= end``, ``start`` finite and ``end``
    possibly ``inf`` (a window to the end of the episode); else ``ConfigError`` naming ``name``."""
    where = f"{name} must be (start, end) {unit} with 0 <= start <= end (end may be inf)"
    if (not isinstance(value, (tuple, list, np.ndarray)) or len(value) != 2
            or any(_is_bool(v) or not isinstance(v, Real) for v in value)):
        raise ConfigError(f"{where}, got {value!r}")
    start, end = float(value[0]), float(value[1])
    if not (math.isfinite(start) and 0.0 <= start <= end):  # also refuses a NaN end
        raise ConfigError(f"{where}, got {value!r}")
    return start, end


def check_bool(value: Any, name: str) -> bool:
    """``value`` as a bool (Python or numpy bool only: ``"false"`` and ``0`` are refused)."""
    if not _is_bool(value):
        raise ConfigError(f"{name} must be True or False, got {value!r} ({type(value).__name__})")
    return bool(value)


def check_choice(value: Any, name: str, choices: Iterable[Any]) -> Any:
    """``value`` if it is one of ``choices``; else ``ConfigError`` listing them."""
    allowed = list(choices)
    if not any(value is c or (type(value) is type(c) and value == c) for c in allowed):
        raise ConfigError(f"{name} must be one of {allowed}, got {value!r}")
    return value


def check_keys(mapping: Any, name: str, allowed: Iterable[str]) -> dict[str, Any]:
    """``mapping`` as a dict whose keys are all in ``allowed``; else ``ConfigError`` listing them."""
    allowed = list(allowed)
    if not isinstance(mapping, dict) and not hasattr(mapping, "keys"):
        raise ConfigError(f"{name} must be a mapping with keys from {allowed}, got {mapping!r}")
    unknown = sorted(str(k) for k in mapping if k not in allowed)
    if unknown:
        raise ConfigError(f"{name}: unknown key(s) {unknown}; allowed: {allowed}")
    return dict(mapping)


def check_parameter_names(values: Mapping[str, Any], names: Sequence[str], where: str, what: str) -> None:
    """A subject's parameters are exactly ``names``: ``ConfigError`` naming the unknown ones (and
    what they are unknown for, e.g. ``"plant 'sit_to_stand'"``) or the missing ones."""
    unknown = sorted(set(values) - set(names))
    if unknown:
        raise ConfigError(f"{where}: unknown parameter(s) {unknown} for {what}; allowed: {list(names)}")
    missing = [k for k in names if k not in values]
    if missing:
        raise ConfigError(f"{where}: missing parameter(s) {missing}")
