"""How example elbows vary (the record's ``subject_spread``): a 10 % log-normal neighbourhood of
every parameter around the two example subjects (illustrative, like the subjects themselves)."""

from fes_gym.subjects.sampler import REL, SubjectSpread

from .plant import NAMES

ELBOW_SPREAD = SubjectSpread(
    default={name: (REL, 0.1) for name in NAMES if name != "theta_p"} | {"theta_p": ("abs", 0.05)},
    bases=("example/elbow-demo", "example/elbow-small"),
    clip={"mu_min": (0.05, 0.9)},
)
