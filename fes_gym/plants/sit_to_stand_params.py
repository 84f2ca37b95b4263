"""Subject parameters of the sit-to-stand plant (seed 002 ch. 4-5, ``shared/spec/sit_to_stand.md``).

The mechanics are one lumped sagittal chain (both legs together, spec sec. 2-3); the actuators and
the quadriceps are per leg (spec sec. 6-7: the tables are per leg and M20 Table 5 gives left and
right fatigue constants), so the per-leg quantities below are one leg's and the plant adds the two
legs. Units: SI, angles in rad, currents in mA, pulse width in us.

:func:`validate_sit_to_stand_parameters` is the registry's ``subject_schema``: exact names, finite
numbers, physical ranges, and the couplings a chain must satisfy (centres of mass on their links,
stimulation saturation above threshold, a base of support that contains the ankle).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from ..validation import check_parameter_names, range_text

MUSCLE_FORMS = ("quadratic_capped",)
"""Quadriceps family of spec sec. 6.2: K16's quadratic torque-angle with the eccentric cap ``c4``."""

SEGMENT_PARAMETERS = (
    # lumped links (both legs), spec sec. 3 (Winter Table 4.1)
    "m_shank", "L_shank", "com_shank", "I_shank",
    "m_thigh", "L_thigh", "com_thigh", "I_thigh",
    "m_hat", "L_hat", "com_hat", "I_hat",
    # feet (not simulated): ankle height and base of support relative to the ankle, spec sec. 3, 5.1
    "h_ankle", "bos_back", "bos_front",
    # ankle-foot orthosis holding the pinned ankle (spec sec. 5.1 leaves the ankle passive)
    "k_afo", "b_afo",
)
SEAT_PARAMETERS = ("h_seat", "k_seat", "v_seat", "mu_seat", "v_slip")
"""Compliant seat at the hip point (spec sec. 5.2)."""
HANDLE_PARAMETERS = ("handle_x", "handle_z", "arm_length", "k_arm", "c_arm", "handle_cap_bw")
"""Virtual arm from the shoulder to the walker handle (spec sec. 5.3 model b)."""
MUSCLE_PARAMETERS = ("c0", "c1", "c2", "c3", "c4", "T_a", "I_t", "I_s")
"""Quadriceps of one leg (spec sec. 6.2)."""
FATIGUE_PARAMETERS = ("T_f_L", "T_r_L", "T_f_R", "T_r_R", "mu_min")
"""Fatigue per leg (spec sec. 7, M20 Table 5)."""
PASSIVE_JOINTS = ("knee", "hip", "ankle")
PASSIVE_PARAMETERS = tuple(f"{j}_{p}" for j in PASSIVE_JOINTS for p in ("phi0", "d1", "d2", "d3", "d4", "d5", "d6"))
"""Passive moments of one leg, d-form of M20 eq. 4.2 (spec sec. 6.3)."""
MOTOR_PARAMETERS = ("hip_Km", "hip_i_max", "hip_omega_max", "knee_tau_max", "motor_efficiency")
"""Exoskeleton motors of one leg (spec sec. 6.1)."""
STIMULATOR_PARAMETERS = ("stim_frequency", "stim_pulse_width", "skin_resistance")
"""Stimulator settings for the electrical power of spec sec. 8."""

NAMES = (SEGMENT_PARAMETERS + SEAT_PARAMETERS + HANDLE_PARAMETERS + MUSCLE_PARAMETERS + FATIGUE_PARAMETERS
         + PASSIVE_PARAMETERS + MOTOR_PARAMETERS + STIMULATOR_PARAMETERS)

_Range = tuple[float | None, float | None, bool, bool]  # low, high, low inclusive, high inclusive


def _passive_ranges() -> dict[str, _Range]:
    out: dict[str, _Range] = {}
    for j in PASSIVE_JOINTS:
        out |= {f"{j}_phi0": (-math.pi / 2, math.pi, True, True), f"{j}_d1": (0.0, 500.0, True, True),
                f"{j}_d2": (0.0, 50.0, True, True), f"{j}_d3": (0.0, 100.0, True, True),
                f"{j}_d4": (0.0, 100.0, True, True), f"{j}_d5": (0.0, 1000.0, True, True),
                f"{j}_d6": (-500.0, 0.0, True, True)}
    return out


# What an adult in an exoskeleton could have (spec sec. 3 for 1.75 m / 75 kg, with room for other
# builds); a value outside is a unit or typing error.
RANGES: dict[str, _Range] = {
    "m_shank": (1.0, 40.0, True, True), "L_shank": (0.2, 0.7, True, True),
    "com_shank": (0.0, 0.7, False, True), "I_shank": (0.0, 5.0, False, True),
    "m_thigh": (2.0, 80.0, True, True), "L_thigh": (0.2, 0.7, True, True),
    "com_thigh": (0.0, 0.7, False, True), "I_thigh": (0.0, 5.0, False, True),
    "m_hat": (10.0, 200.0, True, True), "L_hat": (0.2, 1.0, True, True),
    "com_hat": (0.0, 1.0, False, True), "I_hat": (0.0, 30.0, False, True),
    "h_ankle": (0.0, 0.2, True, True), "bos_back": (-0.3, 0.0, True, False), "bos_front": (0.0, 0.5, False, True),
    "k_afo": (0.0, 1e5, True, True), "b_afo": (0.0, 1e3, True, True),
    "h_seat": (0.2, 1.0, True, True), "k_seat": (1e3, 5e5, True, True), "v_seat": (1e-3, 10.0, True, True),
    "mu_seat": (0.0, 2.0, True, True), "v_slip": (1e-4, 1.0, True, True),
    "handle_x": (-1.0, 1.5, True, True), "handle_z": (0.0, 2.0, True, True),
    "arm_length": (0.0, 1.2, False, True), "k_arm": (0.0, 1e5, True, True), "c_arm": (0.0, 1e4, True, True),
    "handle_cap_bw": (0.0, 2.0, True, True),
    # quadriceps: as the knee's schema (fes_gym.subjects.schema), plus the eccentric cap c4 >= 1
    "c0": (-1000.0, 1000.0, True, True), "c1": (-2000.0, 2000.0, True, True),
    "c2": (-2000.0, 2000.0, True, True), "c3": (0.0, 10.0, True, True), "c4": (1.0, 5.0, True, True),
    "T_a": (1e-3, 2.0, True, True), "I_t": (0.0, 250.0, True, True), "I_s": (0.0, 250.0, False, True),
    "T_f_L": (0.0, 3600.0, False, True), "T_r_L": (0.0, 3600.0, False, True),
    "T_f_R": (0.0, 3600.0, False, True), "T_r_R": (0.0, 3600.0, False, True),
    "mu_min": (0.0, 1.0, True, False),
    **_passive_ranges(),
    "hip_Km": (0.0, 100.0, False, True), "hip_i_max": (0.0, 100.0, True, True),
    "hip_omega_max": (0.0, 50.0, False, True), "knee_tau_max": (0.0, 500.0, True, True),
    "motor_efficiency": (0.0, 1.0, False, True),
    "stim_frequency": (1.0, 200.0, True, True), "stim_pulse_width": (1.0, 1000.0, True, True),
    "skin_resistance": (1.0, 1e5, True, True),
}
assert set(RANGES) == set(NAMES)


def validate_sit_to_stand_parameters(values: Mapping[str, Any], muscle_form: str, where: str) -> dict[str, float]:
    """Check names, types, ranges and couplings; return the values as floats in :data:`NAMES` order.

    Raises ``ValueError`` naming the field and its allowed range (the registry's ``subject_schema``).
    """
    if muscle_form not in MUSCLE_FORMS:
        raise ValueError(f"{where}: field 'muscle_form' must be one of {MUSCLE_FORMS} for plant "
                         f"'sit_to_stand', got {muscle_form!r}")
    check_parameter_names(values, NAMES, where, "plant 'sit_to_stand'")
    out: dict[str, float] = {}
    for name in NAMES:
        v = values[name]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(float(v)):
            raise ValueError(f"{where}: parameter '{name}' must be a finite number, got {v!r}")
        lo, hi, lo_in, hi_in = RANGES[name]
        v = float(v)
        if (lo is not None and not (v >= lo if lo_in else v > lo)) or (hi is not None and not (v <= hi if hi_in else v < hi)):
            raise ValueError(f"{where}: parameter '{name}' = {v!r} is outside the allowed range "
                             f"{range_text(lo, hi, not lo_in, not hi_in)}")
        out[name] = v
    for com, link in (("com_shank", "L_shank"), ("com_thigh", "L_thigh"), ("com_hat", "L_hat")):
        if not out[com] <= out[link]:
            raise ValueError(f"{where}: parameter '{com}' = {out[com]!r} must be in (0, {link} = {out[link]!r}] "
                             "(centre of mass on the link)")
    if not out["I_s"] > out["I_t"]:
        raise ValueError(f"{where}: parameter 'I_s' = {out['I_s']!r} must exceed 'I_t' = {out['I_t']!r} "
                         "(saturation above threshold)")
    return out
