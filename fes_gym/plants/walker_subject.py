"""Subject schema of the N-link planar walkers (seed 002 ch. 2-4, spec ``gait.md`` Appendix A).

A walker subject is its rigid-body data (torso, legs; a hip point mass), gravity, the foot's
friction coefficient (for the impact admissibility check of spec A.1), the torque-length and
torque-velocity coefficients ``c1..c5`` of each FES group (eqs. 2.6-2.7, the ``gaussian`` family of
:mod:`fes_gym.physiology.torque`) and the fatigue constants of eq. 2.8.

* ``n_links = 3`` (Grizzle-Abba-Plestan): a ``leg_*`` segment per leg (the whole leg), groups
  ``hip_flexor`` and ``hip_extensor`` (at both hips).
* ``n_links = 5`` (RABBIT): ``thigh_*`` and ``shank_*`` segments, groups ``hip_*`` and ``knee_*``.

Centres of mass are measured from the segment's proximal joint (torso: from the hip upward; leg,
thigh: from the hip; shank: from the knee); inertias are about the centre of mass.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from ..errors import ConfigError
from ..validation import check_number, check_parameter_names

WALKER_LINKS = (3, 5)
MUSCLE_COEFFICIENTS = ("c1", "c2", "c3", "c4", "c5")

_SEGMENT_FIELDS = ("mass_kg", "length_m", "com_m", "inertia_kgm2")
_COMMON = ("n_links",) + tuple(f"torso_{f}" for f in _SEGMENT_FIELDS) + ("hip_mass_kg", "gravity_mps2",
                                                                          "friction_coefficient")
_FATIGUE = ("T_f", "T_r", "mu_min")


def walker_segments(n_links: int) -> tuple[str, ...]:
    """The leg segments of a walker with ``n_links`` links (each leg has them, top down)."""
    return ("leg",) if n_links == 3 else ("thigh", "shank")


def walker_groups(n_links: int) -> tuple[str, ...]:
    """The FES group kinds (flexor, extensor per joint kind) of a walker with ``n_links`` links."""
    joints = ("hip",) if n_links == 3 else ("hip", "knee")
    return tuple(f"{j}_{side}" for j in joints for side in ("flexor", "extensor"))


def walker_parameters(n_links: int) -> tuple[str, ...]:
    """Names a walker subject with ``n_links`` links defines, in canonical order."""
    segments = tuple(f"{s}_{f}" for s in walker_segments(n_links) for f in _SEGMENT_FIELDS)
    muscles = tuple(f"{g}_{c}" for g in walker_groups(n_links) for c in MUSCLE_COEFFICIENTS)
    return _COMMON + segments + muscles + _FATIGUE


# (low, high, low_open) per field suffix: a human-scale or robot-scale biped, not a unit error.
_RANGES: dict[str, tuple[float, float, bool]] = {
    "mass_kg": (0.0, 200.0, False),
    "length_m": (0.0, 3.0, True),
    "inertia_kgm2": (0.0, 20.0, False),
    "_c1": (0.0, 1000.0, True),        # peak torque, N m (M20: c1 > 0)
    "_c2": (0.0, math.pi, False),      # optimal anatomical angle, rad (M20: c2 >= 0)
    "_c3": (0.0, 10.0, True),          # width, rad^2
    "_c4": (0.0, 10.0, True),          # velocity-factor scale
    "_c5": (0.0, 100.0, True),         # velocity-factor slope, s/rad
}


def validate_walker_subject(values: Mapping[str, Any], muscle_form: str, where: str) -> dict[str, float]:
    """The registry's ``subject_schema`` of the walker: names, numbers, ranges, geometry.

    Raises ``ValueError`` (:class:`~fes_gym.errors.ConfigError`) naming the field and its range.
    """
    if muscle_form != "gaussian":
        raise ConfigError(f"{where}: field 'muscle_form' must be 'gaussian' for plant 'biped' (seed 002 "
                         f"eqs. 2.6-2.7), got {muscle_form!r}")
    if "n_links" not in values:
        raise ConfigError(f"{where}: missing parameter 'n_links' (one of {WALKER_LINKS})")
    n = values["n_links"]
    if isinstance(n, bool) or n not in WALKER_LINKS:
        raise ConfigError(f"{where}: parameter 'n_links' must be one of {WALKER_LINKS}, got {n!r}")
    names = walker_parameters(int(n))
    check_parameter_names(values, names, where, f"a {n}-link walker")
    out = {"n_links": float(n)}
    for name in names[1:]:
        lo, hi, lo_open = next((r for suffix, r in _RANGES.items() if name.endswith(suffix)), (None, None, False))
        if name.endswith("com_m"):
            lo, hi = 0.0, out[name[:-len("com_m")] + "length_m"]  # on the segment (checked before it)
        elif name == "gravity_mps2":
            lo, hi, lo_open = 0.0, 30.0, True
        elif name == "friction_coefficient":
            lo, hi, lo_open = 0.0, 5.0, True
        elif name in ("T_f", "T_r"):
            lo, hi, lo_open = 0.0, 3600.0, True
        elif name == "mu_min":
            lo, hi = 0.0, 1.0
        out[name] = check_number(values[name], f"{where}: parameter {name!r}", lo, hi, low_open=lo_open,
                                 high_open=name == "mu_min")
    moving = [s for s in ("torso",) + walker_segments(int(n))
              if out[f"{s}_mass_kg"] == 0.0 and out[f"{s}_inertia_kgm2"] == 0.0]
    if moving:
        raise ConfigError(f"{where}: segment(s) {moving} have neither mass nor inertia; every link needs one")
    return out


def validate_walker5_subject(values: Mapping[str, Any], muscle_form: str, where: str) -> dict[str, float]:
    """The five-link plant's (``biped5``) ``subject_schema``: :func:`validate_walker_subject` with
    ``n_links = 5``."""
    if values.get("n_links") != 5:
        raise ConfigError(f"{where}: parameter 'n_links' must be 5 for plant 'biped5', got {values.get('n_links')!r}")
    return validate_walker_subject(values, muscle_form, where)
