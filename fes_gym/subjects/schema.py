"""Subject parameter sets: schema, validation and provenance.

A subject is data: a mapping of named parameters, each with a value, unit and source (dissertation,
table, row) or an explicit ``assumed:`` note. :func:`validate_knee_parameters` rejects anything a
plant could not simulate meaningfully, naming the field and the allowed range.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any, Mapping

from ..physiology.torque import MUSCLE_FORMS

# Parameters of the knee plant (seed 000, ch. 2/4/6; ch. 5 for the gaussian muscle form).
KNEE_COMMON = (
    "alpha", "beta", "theta_eq", "phi0",
    "d1", "d2", "d3", "d4", "d5", "d6",
    "T_a", "I_t", "I_s", "T_f", "T_r", "mu_min",
)
KNEE_MUSCLE = {"quadratic": ("c0", "c1", "c2", "c3"), "gaussian": ("c1", "c2", "c3", "c4", "c5")}

# (low, high, low_inclusive, high_inclusive); None = unbounded.
_RANGES: dict[str, tuple[float | None, float | None, bool, bool]] = {
    "alpha": (0.0, None, False, False),
    "beta": (0.0, None, False, False),
    "theta_eq": (-math.pi / 2, math.pi / 2, False, False),
    "d2": (0.0, None, True, False),
    "d3": (0.0, None, True, False),
    "d5": (0.0, None, True, False),
    "T_a": (0.0, None, False, False),
    "I_t": (0.0, None, True, False),
    "I_s": (0.0, None, False, False),
    "T_f": (0.0, None, False, False),
    "T_r": (0.0, None, False, False),
    "mu_min": (0.0, 1.0, True, False),
}
_GAUSSIAN_RANGES = {
    "c1": (0.0, None, False, False),
    "c2": (0.0, None, True, False),
    "c3": (0.0, None, False, False),
    "c4": (0.0, None, False, False),
    "c5": (0.0, None, False, False),
}


def _range_text(lo: float | None, hi: float | None, lo_in: bool, hi_in: bool) -> str:
    left = "(-inf" if lo is None else ("[" if lo_in else "(") + f"{lo:g}"
    right = "inf)" if hi is None else f"{hi:g}" + ("]" if hi_in else ")")
    return f"{left}, {right}"


def _check_range(where: str, name: str, value: float, rng: tuple) -> None:
    lo, hi, lo_in, hi_in = rng
    ok = True
    if lo is not None:
        ok &= value >= lo if lo_in else value > lo
    if hi is not None:
        ok &= value <= hi if hi_in else value < hi
    if not ok:
        raise ValueError(f"{where}: parameter '{name}' = {value!r} is outside the allowed range "
                         f"{_range_text(*rng)}")


def required_knee_parameters(muscle_form: str) -> tuple[str, ...]:
    """Names a knee subject of the given muscle form must define, in canonical order."""
    if muscle_form not in KNEE_MUSCLE:
        raise ValueError(f"muscle_form must be one of {MUSCLE_FORMS}, got {muscle_form!r}")
    return KNEE_COMMON[:10] + KNEE_MUSCLE[muscle_form] + KNEE_COMMON[10:]


def validate_knee_parameters(values: Mapping[str, Any], muscle_form: str, where: str) -> dict[str, float]:
    """Check names, types and physical ranges; return the values as floats in canonical order."""
    required = required_knee_parameters(muscle_form)
    unknown = sorted(set(values) - set(required))
    if unknown:
        raise ValueError(f"{where}: unknown parameter(s) {unknown} for muscle_form "
                         f"'{muscle_form}'; allowed: {list(required)}")
    missing = [k for k in required if k not in values]
    if missing:
        raise ValueError(f"{where}: missing parameter(s) {missing}")
    out: dict[str, float] = {}
    for name in required:
        v = values[name]
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ValueError(f"{where}: parameter '{name}' must be a number, got "
                             f"{type(v).__name__} {v!r}")
        v = float(v)
        if not math.isfinite(v):
            raise ValueError(f"{where}: parameter '{name}' must be finite, got {v!r}")
        out[name] = v
    for name, rng in _RANGES.items():
        _check_range(where, name, out[name], rng)
    if muscle_form == "gaussian":
        for name, rng in _GAUSSIAN_RANGES.items():
            _check_range(where, name, out[name], rng)
    if not out["I_s"] > out["I_t"]:
        raise ValueError(f"{where}: parameter 'I_s' = {out['I_s']!r} must exceed "
                         f"'I_t' = {out['I_t']!r} (saturation above threshold)")
    return out


@dataclass(frozen=True)
class Subject:
    """A validated parameter set for one plant.

    Attributes:
        id: identifier, e.g. ``"kirsch2016/P1"``.
        plant: the plant the parameters belong to (``"knee"``).
        muscle_form: torque-length/velocity family (see :mod:`fes_gym.physiology.torque`).
        values: parameter name -> value (SI units except currents in mA).
        sources: parameter name -> provenance (table and row, or ``assumed: ...``).
        description: who or what the subject is.
        assumptions: statements the data rests on that the source does not make.
    """

    id: str
    plant: str
    muscle_form: str
    values: Mapping[str, float]
    sources: Mapping[str, str] = field(default_factory=dict)
    description: str = ""
    assumptions: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if self.plant != "knee":
            raise ValueError(f"subject {self.id!r}: field 'plant' must be 'knee', got {self.plant!r}")
        object.__setattr__(self, "values",
                           validate_knee_parameters(self.values, self.muscle_form, f"subject {self.id!r}"))

    def __getitem__(self, name: str) -> float:
        return self.values[name]

    def with_values(self, id: str | None = None, **changes: float) -> "Subject":
        """A copy with some parameters replaced (re-validated); provenance marks the change."""
        sources = dict(self.sources)
        for k in changes:
            sources[k] = f"modified from {self.id}"
        return replace(self, id=id or f"{self.id}*", values={**self.values, **changes}, sources=sources)

    def to_mapping(self) -> dict[str, Any]:
        """The subject in the file schema (round-trips through :func:`~fes_gym.subjects.load_subject`)."""
        return {
            "id": self.id,
            "plant": self.plant,
            "muscle_form": self.muscle_form,
            "description": self.description,
            "assumptions": list(self.assumptions),
            "parameters": {k: {"value": v, "source": self.sources.get(k, "")} for k, v in self.values.items()},
        }
