"""How walker subjects vary (the records' ``subject_spread``): log-normal factors around the
three-link subjects (``biped``) and around RABBIT (``biped5``).

Body segments 10 % (adult anthropometry of one height varies by about that), muscle peak torques
30 % (FES strength varies more between people than anatomy), fatigue and recovery time constants
30 % (seed 002 Table 5 spans 17.9-25.2 s and 38.6-50.8 s over three people and two legs);
the torque-curve shapes, gravity, friction and the link count are held. Centres of mass are held
(they must stay on their segments).
"""

from ..subjects.sampler import ABS, REL, SubjectSpread
from .walker_subject import walker_parameters


def _sigma(name: str) -> tuple[str, float]:
    if name.endswith(("mass_kg", "length_m", "inertia_kgm2")):
        return REL, 0.1
    if name.endswith("_c1") or name in ("T_f", "T_r"):
        return REL, 0.3
    return ABS, 0.0


WALKER_SPREAD = SubjectSpread(
    default={name: _sigma(name) for name in walker_parameters(3)},
    bases=("grizzle2001/walker3", "winter2009/walker3"),
)

WALKER5_SPREAD = SubjectSpread(
    default={name: _sigma(name) for name in walker_parameters(5)},
    bases=("chevallereau2003/walker5", "westervelt2003/walker5"),
)
