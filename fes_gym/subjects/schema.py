"""Subject parameter sets: schema, validation and provenance.

A subject is data: a mapping of named parameters, each with a value, unit and source (dissertation,
table, row) or an explicit ``assumed:`` note. :func:`validate_knee_parameters` rejects anything a
plant could not simulate meaningfully, naming the field and the allowed range.

Which parameters a subject needs is its plant's: the plant's registry record names its validator
(:attr:`fes_gym.registry.PlantRecord.subject_schema`). The built-in ones are here: the knee (seed
000, :func:`validate_knee_parameters`) and the cycle (seed 001 and ``shared/spec/cycle.md``,
:func:`validate_cycle_subject`), whose rider geometry is also checked so that the leg chain closes
over the whole crank revolution.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any

from ..registry import PLANTS, load_entry
from ..validation import check_parameter_names, range_text

# Parameters of the knee plant (seed 000, ch. 2/4/6; ch. 5 for the gaussian muscle form).
KNEE_COMMON = (
    "alpha", "beta", "theta_eq", "phi0",
    "d1", "d2", "d3", "d4", "d5", "d6",
    "T_a", "I_t", "I_s", "T_f", "T_r", "mu_min",
)
KNEE_MUSCLE = {"quadratic": ("c0", "c1", "c2", "c3"), "gaussian": ("c1", "c2", "c3", "c4", "c5")}

# (low, high, low_inclusive, high_inclusive); None = unbounded. Each range is what a person in the
# rig could have, with room for the sampler's spread (fes_gym/plants/knee_spread.py: log-normal
# sigma <= 0.5, i.e. a factor 4.5 at 3 sigma) around the shipped subjects (seed 000 Tables 2.1,
# 3.1, 5.1, 6.1 and the held-out draws); a value outside is a unit or typing error, not a subject.
_RANGES: dict[str, tuple[float | None, float | None, bool, bool]] = {
    # 1/J: shank, foot and rig arm about the knee 0.05-5 kg m^2 (shipped 0.25-0.85)
    "alpha": (0.2, 20.0, True, True),
    # m g l_c / J = the pendulum's omega^2: small-swing periods 0.3-6 s (shipped 40-80 1/s^2)
    "beta": (1.0, 500.0, True, True),
    "theta_eq": (-math.pi / 2, math.pi / 2, False, False),
    # slack angle of the passive elastic torque, inside the joint's range (shipped 0-0.58 rad)
    "phi0": (-math.pi / 2, math.pi, True, True),
    # passive stiffness and damping: shipped d1 0.9-27 N m/rad, d2 0.4-5.5 N m s/rad
    "d1": (0.0, 500.0, True, True),
    "d2": (0.0, 50.0, True, True),
    # flexion wall d3 exp(d4 phi) and extension wall d5 exp(d6 phi): shipped d3 <= 0.012 N m,
    # d4 4.3-16 1/rad, d5 <= 177 N m, d6 -94 to -1.7 1/rad (a wall that rises into its end)
    "d3": (0.0, 100.0, True, True),
    "d4": (0.0, 50.0, False, True),
    "d5": (0.0, 1000.0, True, True),
    "d6": (-500.0, 0.0, True, False),
    # activation time constant: twitch rise 10-300 ms (shipped 0.016-0.24 s)
    "T_a": (1e-3, 2.0, True, True),
    # stimulation threshold and saturation currents within a stimulator's output (<= 150 mA)
    # with room for the spread (shipped 23-102 mA)
    "I_t": (0.0, 250.0, True, True),
    "I_s": (0.0, 250.0, False, True),
    # fatigue and recovery time constants: seconds to an hour (shipped T_f 2-102 s, T_r 19-183 s)
    "T_f": (0.0, 3600.0, False, True),
    "T_r": (0.0, 3600.0, False, True),
    "mu_min": (0.0, 1.0, True, False),
}
# Muscle coefficients: the strongest knee extensors reach ~300 N m isometric; 1000 N m (and per
# rad, per rad^2) bounds a torque-angle curve that a quadriceps could produce (shipped c0 37-58,
# c1 21-356, c2 -125 to 1.4 N m; c3 0.04-1.28 s/rad).
_QUADRATIC_RANGES = {
    "c0": (-1000.0, 1000.0, True, True),
    "c1": (-2000.0, 2000.0, True, True),
    "c2": (-2000.0, 2000.0, True, True),
    "c3": (0.0, 10.0, True, True),
}
_GAUSSIAN_RANGES = {
    "c1": (0.0, 1000.0, False, True),  # peak torque (N m)
    "c2": (0.0, math.pi, True, True),  # optimal knee angle (rad)
    "c3": (0.0, 10.0, False, True),  # width (rad^2)
    "c4": (0.0, 10.0, False, True),  # velocity-factor scale (shipped 0.59)
    "c5": (0.0, 100.0, False, True),  # velocity-factor slope (s/rad, shipped 1.1)
}


def _check_range(where: str, name: str, value: float, rng: tuple) -> None:
    lo, hi, lo_in, hi_in = rng
    ok = True
    if lo is not None:
        ok &= value >= lo if lo_in else value > lo
    if hi is not None:
        ok &= value <= hi if hi_in else value < hi
    if not ok:
        raise ValueError(f"{where}: parameter '{name}' = {value!r} is outside the allowed range "
                         f"{range_text(lo, hi, not lo_in, not hi_in)}")


def _numbers(values: Mapping[str, Any], required: tuple[str, ...], where: str, what: str) -> dict[str, float]:
    """Exactly the ``required`` names, each a finite number; floats in canonical order."""
    check_parameter_names(values, required, where, what)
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
    return out


def required_knee_parameters(muscle_form: str) -> tuple[str, ...]:
    """Names a knee subject of the given muscle form must define, in canonical order."""
    if muscle_form not in KNEE_MUSCLE:
        raise ValueError(f"muscle_form must be one of {tuple(KNEE_MUSCLE)} for the knee, got {muscle_form!r}")
    return KNEE_COMMON[:10] + KNEE_MUSCLE[muscle_form] + KNEE_COMMON[10:]


def validate_knee_parameters(values: Mapping[str, Any], muscle_form: str, where: str) -> dict[str, float]:
    """Check names, types and physical ranges; return the values as floats in canonical order."""
    out = _numbers(values, required_knee_parameters(muscle_form), where, f"muscle_form '{muscle_form}'")
    for name, rng in _RANGES.items():
        _check_range(where, name, out[name], rng)
    for name, rng in (_GAUSSIAN_RANGES if muscle_form == "gaussian" else _QUADRATIC_RANGES).items():
        _check_range(where, name, out[name], rng)
    if not out["I_s"] > out["I_t"]:
        raise ValueError(f"{where}: parameter 'I_s' = {out['I_s']!r} must exceed "
                         f"'I_t' = {out['I_t']!r} (saturation above threshold)")
    return out


# --- the FES cycle (seed 001 ch. 2, shared/spec/cycle.md sections 2-13) ----------------------------
CYCLE_MUSCLE_FORMS = ("gaussian_linear",)
"""Cycle muscle family: Gaussian torque-angle and piecewise-linear torque-velocity (spec sec. 7)."""

CYCLE_PARAMETERS = (
    # rider geometry (spec sec. 3, 13): hip at the origin, x forward, y up
    "l_t", "l_s", "l_c", "x_c", "y_c", "psi",
    # segments: thigh and shank + foot (spec sec. 5)
    "m_t", "r_t", "I_t", "m_s", "r_s", "I_s",
    # cycle side (spec sec. 9)
    "J_c", "b_c", "b_e",
    # passive rider (spec sec. 6)
    "b_h", "b_k", "k_P",
    # muscles (spec sec. 4, 7): per-leg strength of Q/H/G, left-side scale, hamstring hip share
    "tau_max_Q", "tau_max_H", "tau_max_G", "strength_L", "kappa_H",
    "pd0", "pdt",
    "theta_opt_Q", "width_Q", "theta_opt_H", "width_H", "theta_opt_G", "width_G",
    "c_v", "f_v_max",
    # activation, electromechanical delay, fatigue (spec sec. 7, 12)
    "T_act", "T_deact", "t_emd", "T_f", "T_r", "mu_min",
)

# Ranges as for the knee: what a rider on a recumbent trike could have, with room for the sampler's
# spread (fes_gym/plants/cycle_spread.py, sigma <= 0.3) around cousin2019/AB and SCI (spec cycle.md
# sec. 13: Winter's anthropometry for 1.75 m, 75 kg; sec. 7, 9, 12 for the rest).
_CYCLE_RANGES: dict[str, tuple[float | None, float | None, bool, bool]] = {
    # segment lengths of adults (thigh 0.43, knee-to-pedal 0.50 m shipped), crank 0.17 m
    "l_t": (0.1, 1.0, True, True), "l_s": (0.1, 1.0, True, True), "l_c": (0.05, 0.5, True, True),
    # crank centre from the hip (0.74, 0.08 m shipped); the chain check below binds first
    "x_c": (-2.0, 2.0, True, True), "y_c": (-2.0, 2.0, True, True),
    "psi": (0.0, math.pi / 2, True, True),
    # thigh ~10 % and shank + foot ~6 % of a body up to 200 kg (7.5, 4.58 kg shipped)
    "m_t": (0.5, 40.0, True, True), "I_t": (0.0, 2.0, True, True),
    "m_s": (0.3, 25.0, True, True), "I_s": (0.0, 2.0, True, True),
    # cycle inertia at the crank (spec sec. 9: 0.2-1.5 kg m^2), friction, motor constant (0.93 N m/A)
    "J_c": (0.01, 10.0, True, True), "b_c": (0.0, 10.0, True, True), "b_e": (0.0, 5.0, False, True),
    # passive joint damping (0.15 N m s/rad) and elastic scale (1 = able-bodied)
    "b_h": (0.0, 10.0, True, True), "b_k": (0.0, 10.0, True, True), "k_P": (0.0, 10.0, True, True),
    # per-leg muscle strength at full recruitment (12-40 N m shipped; quadriceps up to ~300 N m)
    "tau_max_Q": (0.0, 300.0, True, True), "tau_max_H": (0.0, 300.0, True, True),
    "tau_max_G": (0.0, 300.0, True, True),
    "strength_L": (0.0, 3.0, True, True), "kappa_H": (0.0, 3.0, True, True),
    # recruitment threshold and scale within the stimulator's 500 us (40-131, 194-200 us shipped)
    "pd0": (0.0, 500.0, True, True), "pdt": (0.0, 1000.0, False, True),
    "theta_opt_Q": (0.0, math.pi, True, True), "theta_opt_H": (0.0, math.pi, True, True),
    "theta_opt_G": (0.0, math.pi, True, True),
    "width_Q": (0.0, math.pi, False, True), "width_H": (0.0, math.pi, False, True),
    "width_G": (0.0, math.pi, False, True),
    # force-velocity slope (0.12 s/rad) and eccentric cap (1.3)
    "c_v": (0.0, 2.0, True, True), "f_v_max": (1.0, 3.0, True, True),
    # activation 10-300 ms, electromechanical delay 25-150 ms (0.1 s shipped), fatigue/recovery
    "T_act": (1e-3, 2.0, True, True), "T_deact": (1e-3, 2.0, True, True), "t_emd": (0.0, 0.5, True, True),
    "T_f": (0.0, 3600.0, False, True), "T_r": (0.0, 3600.0, False, True),
    "mu_min": (0.0, 1.0, True, False),
}
MIN_KNEE_FLEXION_DEG = 15.0
"""Seat rule of seed 001 sec. 3.3.2 (lines 752-753): the knee keeps at least a 15 deg bend."""


def cycle_geometry_limits(l_t: float, l_s: float, l_c: float, x_c: float, y_c: float) -> tuple[float, float]:
    """Knee flexion range (rad) over a crank revolution, or ``ValueError`` if the chain opens.

    Spec sec. 3: with ``D = |C|`` the hip-pedal distance ranges over ``[D - l_c, D + l_c]``; the
    chain (thigh ``l_t``, knee-to-pedal ``l_s``) closes for every crank angle iff
    ``D + l_c < l_t + l_s`` and ``D - l_c > |l_t - l_s|``. Returns ``(min, max)`` knee flexion.
    """
    D = math.hypot(x_c, y_c)
    fields = "'l_t', 'l_s', 'l_c', 'x_c', 'y_c'"
    if not D + l_c < l_t + l_s:
        raise ValueError(f"rider geometry ({fields}): the leg cannot reach the far pedal position: "
                         f"|C| + l_c = {D + l_c:.4f} m must be below l_t + l_s = {l_t + l_s:.4f} m")
    if not D - l_c > abs(l_t - l_s):
        raise ValueError(f"rider geometry ({fields}): the knee folds through at the near pedal "
                         f"position: |C| - l_c = {D - l_c:.4f} m must exceed |l_t - l_s| = "
                         f"{abs(l_t - l_s):.4f} m")

    def flexion(rho: float) -> float:
        return math.pi - math.acos((l_t**2 + l_s**2 - rho**2) / (2.0 * l_t * l_s))

    return flexion(D + l_c), flexion(D - l_c)


def validate_cycle_parameters(values: Mapping[str, Any], where: str) -> dict[str, float]:
    """Check names, types, ranges and the rider geometry; return floats in canonical order.

    Beyond the per-field ranges: segment centres of mass lie on their segments
    (``0 < r_t <= l_t``, ``0 < r_s <= l_s``), ``T_deact``/``T_act`` are positive, the chain closes
    over the whole revolution (:func:`cycle_geometry_limits`) and the knee keeps at least
    :data:`MIN_KNEE_FLEXION_DEG` of flexion at the far dead centre (seed 001 lines 752-753).
    """
    out = _numbers(values, CYCLE_PARAMETERS, where, "plant 'cycle'")
    for name, rng in _CYCLE_RANGES.items():
        _check_range(where, name, out[name], rng)
    for com, seg in (("r_t", "l_t"), ("r_s", "l_s")):
        if not 0.0 < out[com] <= out[seg]:
            raise ValueError(f"{where}: parameter '{com}' = {out[com]!r} must be in (0, {seg} = "
                             f"{out[seg]!r}] (centre of mass on the segment)")
    try:
        knee_min, _ = cycle_geometry_limits(out["l_t"], out["l_s"], out["l_c"], out["x_c"], out["y_c"])
    except ValueError as exc:
        raise ValueError(f"{where}: {exc}") from None
    if math.degrees(knee_min) < MIN_KNEE_FLEXION_DEG:
        raise ValueError(
            f"{where}: rider geometry ('l_t', 'l_s', 'l_c', 'x_c', 'y_c') extends the knee to "
            f"{math.degrees(knee_min):.2f} deg flexion at the far dead centre; the seat rule needs "
            f">= {MIN_KNEE_FLEXION_DEG:g} deg (move the seat closer: reduce |(x_c, y_c)|)")
    return out


def validate_cycle_subject(values: Mapping[str, Any], muscle_form: str, where: str) -> dict[str, float]:
    """:func:`validate_cycle_parameters` for a cycle subject of ``muscle_form`` (the registry's
    ``subject_schema`` of the cycle)."""
    if muscle_form not in CYCLE_MUSCLE_FORMS:
        raise ValueError(f"{where}: field 'muscle_form' must be one of {CYCLE_MUSCLE_FORMS} "
                         f"for plant 'cycle', got {muscle_form!r}")
    return validate_cycle_parameters(values, where)


@dataclass(frozen=True)
class Subject:
    """A validated parameter set for one plant.

    Attributes:
        id: identifier, e.g. ``"kirsch2016/P1"``.
        plant: the plant the parameters belong to (a registered plant, :data:`fes_gym.registry.PLANTS`).
        muscle_form: torque-length/velocity family: for ``"knee"`` see
            :mod:`fes_gym.physiology.torque`; for ``"cycle"`` one of :data:`CYCLE_MUSCLE_FORMS`.
        values: parameter name -> value (SI units and rad, except currents in mA and pulse
            widths in us).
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
        where = f"subject {self.id!r}"
        if self.plant not in PLANTS:
            raise ValueError(f"{where}: field 'plant' must be one of {tuple(PLANTS)}, got {self.plant!r}")
        validate = load_entry(PLANTS[self.plant].subject_schema)
        object.__setattr__(self, "values", validate(self.values, self.muscle_form, where))

    def __getitem__(self, name: str) -> float:
        return self.values[name]

    def with_values(self, id: str | None = None, **changes: float) -> Subject:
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
