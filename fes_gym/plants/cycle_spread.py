"""How cycle riders vary: the spread and plausibility table of :class:`~fes_gym.subjects.SubjectSampler`
for plant ``"cycle"`` (reached through the cycle's registry record, ``subject_spread``).

The spreads below are assumptions, sized for domain randomization around one identified rider
(seed 001 identifies two riders, too few to measure a spread): a neighbourhood in which a virtual
rider still resembles the base, not a population model. Kinds as for the knee (``rel``:
log-normal factor ``exp(sigma z)``; ``abs``: ``+ sigma z``; ``z ~ N(0, 1)``).

==================================  ==========  =======================================================
parameter                           sigma       why (all assumed)
==================================  ==========  =======================================================
l_t, l_s, r_t, r_s                  rel 0.05    adult segment lengths vary by a few per cent around a
                                                rider of the same build
m_t, m_s, I_t, I_s                  rel 0.10    segment masses and inertias vary more than lengths
l_c, x_c, y_c, psi, J_c, b_c, b_e   0           the trike and its seat setting, not the rider
k_P, kappa_H                        0           model conventions (elastic scale, hamstring hip share)
b_h, b_k                            rel 0.30    passive joint damping is poorly identified
tau_max_Q, tau_max_H, tau_max_G     rel 0.20    stimulated strength differs widely between sessions
strength_L                          abs 0.05    left/right asymmetry
pd0, pdt                            rel 0.10    recruitment curve of the electrode placement
theta_opt_*                         abs 0.05    optimum angles (rad), ~3 deg
width_*, c_v, f_v_max               rel 0.10    torque-angle widths and torque-velocity shape
T_act, T_deact                      rel 0.20    activation dynamics, as for the knee's T_a
t_emd                               0           every sub-env of a vector env shares one delay
T_f, T_r                            rel 0.30    fatigue and recovery, as for the knee
mu_min                              abs 0.05    clipped to [0, 0.6], as for the knee
==================================  ==========  =======================================================

*Plausibility*: the draw validates as a cycle subject and :class:`~fes_gym.plants.cycle.CyclePlant`
builds from it (coupled and split crank).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..subjects.sampler import ABS, REL, SubjectSpread
from ..subjects.schema import CYCLE_PARAMETERS, Subject

if TYPE_CHECKING:
    from ..subjects.sampler import SubjectSampler

DEFAULT_SPREAD: dict[str, tuple[str, float]] = {
    **{k: (REL, 0.05) for k in ("l_t", "l_s", "r_t", "r_s")},
    **{k: (REL, 0.10) for k in ("m_t", "m_s", "I_t", "I_s")},
    **{k: (REL, 0.0) for k in ("l_c", "x_c", "y_c", "psi", "J_c", "b_c", "b_e", "k_P", "kappa_H", "t_emd")},
    "b_h": (REL, 0.30), "b_k": (REL, 0.30),
    "tau_max_Q": (REL, 0.20), "tau_max_H": (REL, 0.20), "tau_max_G": (REL, 0.20),
    "strength_L": (ABS, 0.05), "pd0": (REL, 0.10), "pdt": (REL, 0.10),
    "theta_opt_Q": (ABS, 0.05), "theta_opt_H": (ABS, 0.05), "theta_opt_G": (ABS, 0.05),
    "width_Q": (REL, 0.10), "width_H": (REL, 0.10), "width_G": (REL, 0.10),
    "c_v": (REL, 0.10), "f_v_max": (REL, 0.10),
    "T_act": (REL, 0.20), "T_deact": (REL, 0.20), "T_f": (REL, 0.30), "T_r": (REL, 0.30),
    "mu_min": (ABS, 0.05),
}
"""Parameter -> (kind, sigma); see the module docstring for the reasons."""

assert set(DEFAULT_SPREAD) == set(CYCLE_PARAMETERS)


def cycle_implausibility(subject: Subject, sampler: SubjectSampler) -> str | None:
    """Why ``subject`` is not a plausible rider, or ``None`` if it is (see module docstring)."""
    from .cycle import CyclePlant

    for split in (False, True):
        try:
            CyclePlant(subject, split=split)
        except ValueError as exc:
            return str(exc)
    return None


CYCLE_SPREAD = SubjectSpread(default=DEFAULT_SPREAD, bases=("cousin2019/AB",), clip={"mu_min": (0.0, 0.6)},
                             implausibility=cycle_implausibility)
"""The cycle's entry of the plant registry (``PlantRecord.subject_spread``)."""
