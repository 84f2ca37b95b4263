"""How sit-to-stand subjects vary: the spread of :class:`~fes_gym.subjects.SubjectSampler` for plant
``"sit_to_stand"`` (the record's ``subject_spread``).

The bases are the three able-bodied participants of seed 002 (their fatigue constants are M20's
Table 5, their muscles seed 000's Table 2.1 participants). Around each (``rel``: log-normal factor
``exp(sigma z)``; ``abs``: ``+ sigma z``):

======================================  ===========  ============================================
parameters                              sigma        why
======================================  ===========  ============================================
segment masses, lengths, COMs, inertia  rel 0.05     adults of about the same build (Winter's
                                                     tables are one 75 kg, 1.75 m person); the
                                                     seat and handles stay where they are
quadriceps c0..c3                       rel 0.15     as the knee's spread (c0 differs +-16 % across
                                                     seed 000's participants)
T_a                                     rel 0.20     0.18-0.24 s across seed 000 Table 2.1
T_f_L .. T_r_R                          rel 0.20     Table 5 spans 17.9-25.2 s (T_f), 38.6-50.8 s (T_r)
mu_min                                  abs 0.05     0.125-0.383 in seed 000 Table 3.1
passive d1, d2, d5                      rel 0.30     poorly identified pendulum fits (knee spread)
everything else                         0            device, seat, handle, stimulator settings
======================================  ===========  ============================================

Every draw must validate as a subject (:func:`~.sit_to_stand_params.validate_sit_to_stand_parameters`).
"""

from fes_gym.subjects.sampler import ABS, REL, SubjectSpread

from .sit_to_stand_params import NAMES, SEGMENT_PARAMETERS

_SPREAD = {name: (REL, 0.0) for name in NAMES}
_SPREAD |= {name: (REL, 0.05) for name in SEGMENT_PARAMETERS[:12]}
_SPREAD |= {name: (REL, 0.15) for name in ("c0", "c1", "c2", "c3")}
_SPREAD |= {"T_a": (REL, 0.2), "mu_min": (ABS, 0.05)}
_SPREAD |= {name: (REL, 0.2) for name in ("T_f_L", "T_r_L", "T_f_R", "T_r_R")}
_SPREAD |= {f"{j}_{d}": (REL, 0.3) for j in ("knee", "hip", "ankle") for d in ("d1", "d2", "d5")}

STS_SPREAD = SubjectSpread(
    default=_SPREAD,
    bases=("molazadeh2020/S1", "molazadeh2020/S2", "molazadeh2020/S3"),
    clip={"mu_min": (0.0, 0.6)},
)
