"""How knee subjects vary: the spread and plausibility table of :class:`~fes_gym.subjects.SubjectSampler`
for plant ``"knee"`` (reached through the knee's registry record, ``subject_spread``).

The variation *between* people is carried by the mixture over bases; the spread below is a
neighbourhood around each base, about as wide as the identification uncertainty and the
day-to-day / leg-to-leg variation that seed 000 reports, so that a virtual subject resembles a
person who could have sat in the rig rather than an arbitrary parameter vector.

Default spread (``rel``: median-preserving log-normal factor ``exp(sigma z)``, which keeps the sign
of every coefficient, e.g. ``c2 < 0`` and ``d6 < 0``; ``abs``: ``+ sigma z``; ``z ~ N(0, 1)``):

==================  ==========  ================================================================
parameter           sigma       why (seed 000 Table 2.1 P1-P3, Table 3.1 right/left legs)
==================  ==========  ================================================================
alpha, beta         rel 0.10    1/J and m g l_c / J differ by about +-6 % and +-3 % across P1-P3;
                                10 % covers that and the anthropometry of other adults.
theta_eq            abs 0.03    0.264-0.416 rad across P1-P3, but it is mostly how the leg sits in
                                the rig; +-0.03 rad (1.7 deg) keeps tasks stated in ``theta``
                                comparable to the base subject's.
phi0                abs 0.05    ~0 rad for P1-P3, 0.5 rad for the SCI subject; a few degrees of
                                slack-angle uncertainty (its torque effect is d1 * 0.05 <= 1 N m).
d1, d2, d5          rel 0.30    stiffness, damping and extension-wall gain vary by 2x-100x across
                                P1-P3 and are poorly identified (pendulum fits); 30 % locally.
d3                  rel 0.50    1e-12-1e-10 N m across P1-P3: the flexion wall's scale is barely
                                identified, only its exponent matters in the usual range.
d4, d6              rel 0.10    exponents act on the torque exponentially (d4 phi ~ 25 at full
                                flexion: 10 % moves the wall by ~0.15 rad), so they move less.
muscle c0..c5       rel 0.15    c0 41.9-58.1 N m (+-16 %) across P1-P3; c1, c2, c3 vary more but
                                covary; 15 % per coefficient changes the 40 deg gain by ~15 %.
T_a                 rel 0.20    0.18-0.24 s in Table 2.1; 2/w of Table 3.1 spans 0.16-0.30 s.
T_f, T_r            rel 0.30    T_f 19.7-101.7 s, T_r 72-183 s; left and right legs of one subject
                                differ by up to 4x (101.7 vs 26.0 s).
mu_min              abs 0.05    0-0.383 across legs; the draw is clipped to [0, 0.6].
I_t, I_s            rel 0.15    I_t 23.2-39.0 mA, I_s 76.8-80 mA; draws need I_s > I_t + 5 mA.
==================  ==========  ================================================================

``spread`` entries given to the sampler replace these defaults one by one (the rest keep their
default); a value is a sigma (of the parameter's default kind) or a ``(kind, sigma)`` pair with
kind ``"rel"`` or ``"abs"``; sigma 0 holds the parameter at the base value. A name that a base's
muscle form does not use (``c0`` for ``gaussian``, ``c4``/``c5`` for ``quadratic``) is ignored for
that base.

*Plausibility* (otherwise the draw is rejected and redrawn, at most ``max_tries`` times):
the subject validates (:class:`~fes_gym.subjects.Subject`), ``I_s > I_t + 5 mA``, the rested muscle
alone holds ``theta = 40 deg`` at rest with stimulation ``<= 0.9``
(:meth:`~fes_gym.plants.knee.KneePlant.equilibrium_input`), and the leg has a passive equilibrium
(:meth:`~fes_gym.plants.knee.KneePlant.equilibrium_angle`).

"""


from __future__ import annotations

from typing import TYPE_CHECKING

from ..subjects.sampler import ABS, REL, SubjectSpread
from ..subjects.schema import KNEE_COMMON, KNEE_MUSCLE, Subject

if TYPE_CHECKING:
    from ..subjects.sampler import SubjectSampler

DEFAULT_SPREAD: dict[str, tuple[str, float]] = {
    "alpha": (REL, 0.10), "beta": (REL, 0.10),
    "theta_eq": (ABS, 0.03), "phi0": (ABS, 0.05),
    "d1": (REL, 0.30), "d2": (REL, 0.30), "d3": (REL, 0.50), "d4": (REL, 0.10),
    "d5": (REL, 0.30), "d6": (REL, 0.10),
    **{f"c{j}": (REL, 0.15) for j in range(6)},
    "T_a": (REL, 0.20), "I_t": (REL, 0.15), "I_s": (REL, 0.15),
    "T_f": (REL, 0.30), "T_r": (REL, 0.30), "mu_min": (ABS, 0.05),
}
"""Parameter -> (kind, sigma); see the module docstring for the reasons."""

SPREAD_NAMES = tuple(DEFAULT_SPREAD)
MU_MIN_RANGE = (0.0, 0.6)
MIN_RECRUITMENT_RANGE_MA = 5.0
DEFAULT_BASES = ("kirsch2016/P1", "kirsch2016/P2", "kirsch2016/P3")

assert set(SPREAD_NAMES) == set(KNEE_COMMON) | {n for names in KNEE_MUSCLE.values() for n in names}


def knee_implausibility(subject: Subject, sampler: SubjectSampler) -> str | None:
    """Why ``subject`` is not a plausible leg, or ``None`` if it is (see module docstring)."""
    from .knee import InfeasibleTargetError, KneePlant

    v = subject.values
    if not v["I_s"] > v["I_t"] + MIN_RECRUITMENT_RANGE_MA:
        return (f"I_s = {v['I_s']:.2f} mA is not above I_t + {MIN_RECRUITMENT_RANGE_MA:g} mA "
                f"= {v['I_t'] + MIN_RECRUITMENT_RANGE_MA:.2f} mA")
    plant = KneePlant(subject)
    try:
        plant.equilibrium_input(sampler.hold_angle, u_max=sampler.max_hold_stimulation)
    except InfeasibleTargetError as exc:
        return str(exc)
    try:
        plant.equilibrium_angle()
    except InfeasibleTargetError as exc:
        return f"no passive equilibrium: {exc}"
    return None


KNEE_SPREAD = SubjectSpread(default=DEFAULT_SPREAD, bases=DEFAULT_BASES, clip={"mu_min": MU_MIN_RANGE},
                            implausibility=knee_implausibility)
"""The knee's entry of the plant registry (``PlantRecord.subject_spread``)."""
