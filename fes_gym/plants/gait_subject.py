"""Subject parameters of the four-link gait plant (seed 000 ch. 7; ``shared/spec/gait.md`` sec. 3-10).

A gait subject is one person: the HAT point mass, the swing leg's thigh, shank and foot (mass,
length, centre of mass from the proximal joint, inertia about the centre of mass; spec sec. 3), the
step length, the ground model (sec. 6), the passive moments of hip, knee and ankle (sec. 7), the six
stimulated muscle groups (sec. 8.2), their fatigue (sec. 9) and the stimulation's threshold,
saturation and skin resistance (sec. 8.2, 10). The stance leg is the other leg of the same person
with its knee locked, so its row is derived from the thigh and shank (:func:`stance_leg`), never
stored twice.

Angles are the anatomical ones of spec sec. 2: hip flexion ``phi_h``, knee flexion ``phi_k`` and
ankle dorsiflexion ``phi_a`` (all positive in the ``+phi`` direction that ``J = dphi/dq`` defines).
The muscle group ``<joint>f`` pulls toward ``+phi`` (hip flexors, hamstrings, dorsiflexors), the
group ``<joint>e`` toward ``-phi`` (glutei, quadriceps, plantarflexors).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, NamedTuple

from ..validation import check_keys, check_number

JOINTS = ("h", "k", "a")
"""Hip, knee, ankle (swing leg)."""
GROUPS = ("hf", "he", "kf", "ke", "af", "ae")
"""The six stimulated muscle groups, in the order of the stimulation input (K16 eq. 7.2)."""
GROUP_JOINT = tuple(JOINTS.index(g[0]) for g in GROUPS)
"""The joint (index into :data:`JOINTS`) each group acts on."""
GROUP_SIGN = tuple(1.0 if g[1] == "f" else -1.0 for g in GROUPS)
"""+1 for a group pulling toward +phi (flexor / dorsiflexor), -1 toward -phi."""
MUSCLE_FORM = "quadratic_capped"
"""The gait's torque family (:mod:`fes_gym.physiology.torque`)."""

SEGMENTS = ("thigh", "shank", "foot")

# name -> (low, high, low_open, unit); each range is what an adult could have, with room for the
# sampler's spread (fes_gym/plants/gait_spread.py) around the shipped subjects; a value outside is
# a unit or typing error, not a person.
_RANGES: dict[str, tuple[float, float, bool, str]] = {
    "m_hat": (5.0, 200.0, False, "kg"),            # shipped 61.7
    "step_length": (0.1, 1.5, False, "m"),          # shipped 0.80
    "heel_m": (0.0, 0.2, False, "m"),               # heel behind the ankle point (shipped 0)
    "k_ground": (1e3, 5e5, False, "N/m"),           # shipped 89.3 kN/m; 5e5 = 100 kg on 2 mm
    "v_ground_max": (1e-3, 1.0, False, "m/s"),      # shipped 0.03
    "mu_ground": (0.0, 2.0, False, "1"),            # shipped 0.8
    "I_t": (0.0, 250.0, False, "mA"),
    "I_s": (0.0, 300.0, True, "mA"),
    "R_s": (1.0, 1e5, False, "ohm"),                # shipped 1 kOhm
}
for _seg, (_m, _L) in {"thigh": (40.0, 1.0), "shank": (20.0, 1.0), "foot": (5.0, 0.5)}.items():
    _RANGES |= {f"m_{_seg}": (0.1, _m, False, "kg"), f"L_{_seg}": (0.05, _L, False, "m"),
                f"com_{_seg}": (0.0, _L, True, "m"), f"I_{_seg}": (0.0, 2.0, True, "kg m^2")}
for _j in JOINTS:  # passive moments (spec sec. 7): shipped d1 <= 17, d2 <= 0.6, |d4|, |d6| <= 40
    _RANGES |= {f"phi0_{_j}": (-math.pi, math.pi, False, "rad"), f"d1_{_j}": (0.0, 500.0, False, "N m/rad"),
                f"d2_{_j}": (0.0, 50.0, False, "N m s/rad"), f"d3_{_j}": (0.0, 100.0, False, "N m"),
                f"d4_{_j}": (0.0, 100.0, False, "1/rad"), f"d5_{_j}": (0.0, 1000.0, False, "N m"),
                f"d6_{_j}": (-100.0, 0.0, False, "1/rad")}
for _g in GROUPS:  # muscles (spec sec. 8.2): peak torques up to ~300 N m; fatigue (sec. 9)
    _RANGES |= {f"c0_{_g}": (-1000.0, 1000.0, False, "N m"), f"c1_{_g}": (-2000.0, 2000.0, False, "N m/rad"),
                f"c2_{_g}": (-2000.0, 0.0, False, "N m/rad^2"), f"c3_{_g}": (0.0, 10.0, False, "s/rad"),
                f"c4_{_g}": (1.0, 3.0, False, "1"),
                f"T_f_{_g}": (0.0, 3600.0, True, "s"), f"T_r_{_g}": (0.0, 3600.0, True, "s"),
                f"mu_min_{_g}": (0.0, 0.99, False, "1")}

PARAMETERS: tuple[str, ...] = (
    "m_hat", *(f"{k}_{s}" for s in SEGMENTS for k in ("m", "L", "com", "I")), "heel_m", "step_length",
    "k_ground", "v_ground_max", "mu_ground",
    *(f"{k}_{j}" for j in JOINTS for k in ("phi0", "d1", "d2", "d3", "d4", "d5", "d6")),
    *(f"{k}_{g}" for g in GROUPS for k in ("c0", "c1", "c2", "c3", "c4")),
    *(f"{k}_{g}" for g in GROUPS for k in ("T_f", "T_r", "mu_min")),
    "I_t", "I_s", "R_s",
)
"""Every parameter of a gait subject, in canonical order (units in :data:`UNITS`)."""
assert set(PARAMETERS) == set(_RANGES)
UNITS: dict[str, str] = {name: _RANGES[name][3] for name in PARAMETERS}


def validate_gait_subject(values: Mapping[str, Any], muscle_form: str, where: str) -> dict[str, float]:
    """The registry's ``subject_schema`` of the gait plant: every parameter present, a number in
    its range, the centres of mass on their segments, the feet apart by less than the legs reach
    (``step_length < 2 (L_thigh + L_shank)``) and saturation above threshold; floats in canonical
    order. Raises ``ValueError`` naming the field and the allowed range."""
    if muscle_form != MUSCLE_FORM:
        raise ValueError(f"{where}: field 'muscle_form' must be {MUSCLE_FORM!r} for plant 'gait', got {muscle_form!r}")
    try:
        given = check_keys(values, f"{where} parameters", PARAMETERS)
        missing = [n for n in PARAMETERS if n not in given]
        if missing:
            raise ValueError(f"{where}: missing parameter(s) {missing}")
        out = {n: check_number(given[n], f"{where}: parameter {n!r}", lo, hi, low_open=lo_open, unit=unit)
               for n, (lo, hi, lo_open, unit) in ((n, _RANGES[n]) for n in PARAMETERS)}
    except ValueError as exc:  # ConfigError is a ValueError; the schema contract is ValueError
        raise ValueError(str(exc)) from None
    for seg in SEGMENTS:
        if not out[f"com_{seg}"] <= out[f"L_{seg}"]:
            raise ValueError(f"{where}: parameter 'com_{seg}' = {out[f'com_{seg}']!r} must be in (0, L_{seg} = "
                             f"{out[f'L_{seg}']!r}] m (centre of mass on the segment)")
    reach = 2.0 * (out["L_thigh"] + out["L_shank"])
    if not out["step_length"] < reach:
        raise ValueError(f"{where}: parameter 'step_length' = {out['step_length']!r} m must be below "
                         f"2 (L_thigh + L_shank) = {reach:g} m (the legs must reach both feet)")
    if not out["I_s"] > out["I_t"]:
        raise ValueError(f"{where}: parameter 'I_s' = {out['I_s']!r} must exceed 'I_t' = {out['I_t']!r} mA "
                         "(saturation above threshold)")
    return out


class Link(NamedTuple):
    """One rigid link: mass (kg), length (m), centre of mass from the proximal end (m), inertia about
    the centre of mass (kg m^2)."""

    mass_kg: float
    length_m: float
    com_m: float
    inertia_kgm2: float


def segment(p: Mapping[str, float], name: str) -> Link:
    """The swing-leg segment ``name`` (thigh, shank, foot) of subject values ``p``."""
    return Link(p[f"m_{name}"], p[f"L_{name}"], p[f"com_{name}"], p[f"I_{name}"])


def stance_leg(p: Mapping[str, float]) -> Link:
    """The stance leg, thigh and shank welded at a straight knee (spec sec. 3, [DER]); its proximal
    end is the ankle, so its centre of mass is measured from the ankle."""
    th, sh = segment(p, "thigh"), segment(p, "shank")
    m = th.mass_kg + sh.mass_kg
    r_th = sh.length_m + th.length_m - th.com_m  # thigh COM from the ankle
    r_sh = sh.length_m - sh.com_m
    r = (th.mass_kg * r_th + sh.mass_kg * r_sh) / m
    inertia = (th.inertia_kgm2 + th.mass_kg * (r_th - r) ** 2 + sh.inertia_kgm2 + sh.mass_kg * (r_sh - r) ** 2)
    return Link(m, th.length_m + sh.length_m, r, inertia)


def step_angle(p: Mapping[str, float]) -> float:
    """``alpha = asin(step_length / (2 L_l))`` of K16 eq. 7.7 (rad)."""
    return math.asin(p["step_length"] / (2.0 * (p["L_thigh"] + p["L_shank"])))
