"""How gait subjects vary: the spread table of :class:`~fes_gym.subjects.SubjectSampler` for plant
``"gait"`` (the gait's registry record, ``subject_spread``).

The spreads are assumptions sized for domain randomization around the shipped subjects (K16 ch. 7
simulates one person); kinds as for the knee (``rel``: log-normal factor ``exp(sigma z)``; ``abs``:
``+ sigma z``; ``z ~ N(0, 1)``).

==============================================  ==========  ===============================================
parameter                                       sigma       why (all assumed)
==============================================  ==========  ===============================================
L_*, com_*, step_length                         rel 0.05    adult segment lengths vary by a few per cent
m_*, I_*, m_hat                                 rel 0.10    masses and inertias vary more than lengths
heel_m, k_ground, v_ground_max, mu_ground       0           the ground model, not the person
phi0_*                                          abs 0.05    passive slack angles (rad), ~3 deg
d1_*, d2_*, d3_*, d5_*                          rel 0.30    passive moments are poorly identified
d4_*, d6_*                                      rel 0.10    the walls' steepness
c0_*, c1_*, c2_*                                rel 0.20    stimulated strength differs between sessions
c3_*, c4_*                                      rel 0.10    torque-velocity shape
T_f_*, T_r_*                                    rel 0.30    fatigue and recovery, as for the knee
mu_min_*                                        abs 0.05    clipped to [0, 0.6], as for the knee
I_t, I_s, R_s                                   0           the stimulator's calibration, the pads
==============================================  ==========  ===============================================

A ``rel`` factor keeps every coefficient's sign; a parabola ``c2 phi^2 + c1 phi + c0`` keeps its
shape only roughly, which is what a strength spread means here. *Plausibility*: the draw validates
(the legs still reach both feet of a step).
"""

from __future__ import annotations

from ..subjects.sampler import ABS, REL, SubjectSpread
from .gait_subject import GROUPS, PARAMETERS


def _kind(name: str) -> tuple[str, float]:
    head = name.split("_")[0]
    if name in ("heel_m", "k_ground", "v_ground_max", "mu_ground", "I_t", "I_s", "R_s"):
        return REL, 0.0
    if head in ("L", "com") or name == "step_length":
        return REL, 0.05
    if head in ("m", "I"):
        return REL, 0.10
    if head == "phi0":
        return ABS, 0.05
    if head in ("d1", "d2", "d3", "d5", "T"):
        return REL, 0.30
    if head in ("d4", "d6", "c3", "c4"):
        return REL, 0.10
    if head in ("c0", "c1", "c2"):
        return REL, 0.20
    if name.startswith("mu_min"):
        return ABS, 0.05
    raise KeyError(name)


GAIT_SPREAD = SubjectSpread(
    default={name: _kind(name) for name in PARAMETERS},
    bases=("kirsch2016/gait", "kirsch2016/gait-APknee"),
    clip={f"mu_min_{g}": (0.0, 0.6) for g in GROUPS} | {f"c4_{g}": (1.0, 3.0) for g in GROUPS},
)
