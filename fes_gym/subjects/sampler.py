"""Virtual knee subjects drawn around the identified ones (domain randomization, held-out tests).

:class:`SubjectSampler` picks one of its base subjects uniformly, perturbs every parameter
independently, and keeps the draw only if the result is a plausible leg (see *Plausibility*).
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

The sampler is a callable of a ``numpy.random.Generator`` (environments pass their ``np_random``
each episode); the same generator state gives the same subject bit for bit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Mapping, Sequence, Union

import numpy as np

from .registry import SubjectLike, load_subject
from .schema import KNEE_COMMON, KNEE_MUSCLE, Subject

REL, ABS = "rel", "abs"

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

SpreadValue = Union[float, tuple[str, float]]


def _parse_spread(spread: Mapping[str, SpreadValue]) -> dict[str, tuple[str, float]]:
    if not isinstance(spread, Mapping):
        raise ValueError(f"spread must be a mapping of parameter name -> sigma, got {type(spread).__name__}")
    out = dict(DEFAULT_SPREAD)
    for name, value in spread.items():
        if name not in DEFAULT_SPREAD:
            raise ValueError(f"spread: unknown parameter {name!r}; allowed: {list(SPREAD_NAMES)}")
        kind = DEFAULT_SPREAD[name][0]
        sigma = value
        if isinstance(value, (tuple, list)):
            if len(value) != 2 or value[0] not in (REL, ABS):
                raise ValueError(f"spread: parameter {name!r} must be a sigma or a (kind, sigma) pair "
                                 f"with kind 'rel' or 'abs', got {value!r}")
            kind, sigma = value
        if isinstance(sigma, bool) or not isinstance(sigma, (int, float)) or not (
                math.isfinite(sigma) and sigma >= 0):
            raise ValueError(f"spread: parameter {name!r} needs a finite sigma >= 0, got {sigma!r}")
        out[name] = (kind, float(sigma))
    return out


def _spread_text(kind: str, sigma: float) -> str:
    return f"log-normal sigma {sigma:g}" if kind == REL else f"normal sigma {sigma:g} absolute"


@dataclass
class SubjectSampler:
    """Draws plausible virtual knee subjects around ``bases`` (see the module docstring).

    Args:
        bases: subject ids, paths, mappings or :class:`Subject` objects to sample around, picked
            uniformly. Default: the able-bodied participants P1-P3 of Table 2.1, whose variation
            the default spread is sized on. ``("kirsch2016/SCI",)`` samples SCI-like legs.
        spread: per-parameter sigmas that replace the defaults (:data:`DEFAULT_SPREAD`).
        hold_angle: the angle (theta, rad) a plausible subject's rested muscle must hold.
        max_hold_stimulation: the most stimulation that hold may need.
        max_tries: draws before :meth:`sample` gives up with a ``RuntimeError``.
    """

    bases: Sequence[SubjectLike] = DEFAULT_BASES
    spread: Mapping[str, SpreadValue] = field(default_factory=dict)
    hold_angle: float = math.radians(40.0)
    max_hold_stimulation: float = 0.9
    max_tries: int = 100

    def __post_init__(self) -> None:
        if isinstance(self.bases, (str, Subject)) or isinstance(self.bases, Mapping):
            self.bases = (self.bases,)
        self.bases = tuple(self.bases)
        if not self.bases:
            raise ValueError("bases must name at least one subject")
        self._bases: tuple[Subject, ...] = tuple(load_subject(b) for b in self.bases)
        self._spread = _parse_spread(self.spread)
        self.spread = dict(self._spread)
        if not (isinstance(self.max_tries, int) and self.max_tries >= 1):
            raise ValueError(f"max_tries must be an int >= 1, got {self.max_tries!r}")
        if not 0.0 < self.max_hold_stimulation <= 1.0:
            raise ValueError(f"max_hold_stimulation must be in (0, 1], got {self.max_hold_stimulation!r}")

    def __call__(self, rng: np.random.Generator) -> Subject:
        return self.sample(rng)

    # --- drawing ----------------------------------------------------------------------------
    def _perturb(self, base: Subject, rng: np.random.Generator) -> dict[str, float]:
        names = list(base.values)  # canonical order (validated), so the draw order is fixed
        z = rng.standard_normal(len(names))
        values: dict[str, float] = {}
        for name, zi in zip(names, z):
            v = base.values[name]
            kind, sigma = self._spread[name]
            values[name] = float(v * math.exp(sigma * zi)) if kind == REL else float(v + sigma * zi)
        values["mu_min"] = min(max(values["mu_min"], MU_MIN_RANGE[0]), MU_MIN_RANGE[1])
        return values

    def _build(self, base: Subject, values: dict[str, float], tag: str) -> Subject:
        short = base.id.rsplit("/", 1)[-1]
        sources = {}
        for name in values:
            kind, sigma = self._spread[name]
            origin = base.sources.get(name, "")
            sources[name] = (f"sampled around {base.id} (spread {_spread_text(kind, sigma)}); base value "
                             f"{base.values[name]:g}" + (f" from {origin}" if origin else ""))
        return Subject(
            id=f"sampled/{short}-{tag}",
            plant=base.plant,
            muscle_form=base.muscle_form,
            values=values,
            sources=sources,
            description=f"Virtual subject sampled around {base.id}. Base: {base.description}",
            assumptions=tuple(base.assumptions) + (
                "Parameters are drawn independently around the base subject "
                "(fes_gym.subjects.sampler); they were not identified on a person.",),
        )

    def implausibility(self, subject: Subject) -> str | None:
        """Why ``subject`` is not a plausible leg, or ``None`` if it is (see module docstring)."""
        from ..plants.knee import InfeasibleTargetError, KneePlant  # plants import subjects

        v = subject.values
        if not v["I_s"] > v["I_t"] + MIN_RECRUITMENT_RANGE_MA:
            return (f"I_s = {v['I_s']:.2f} mA is not above I_t + {MIN_RECRUITMENT_RANGE_MA:g} mA "
                    f"= {v['I_t'] + MIN_RECRUITMENT_RANGE_MA:.2f} mA")
        plant = KneePlant(subject)
        try:
            plant.equilibrium_input(self.hold_angle, u_max=self.max_hold_stimulation)
        except InfeasibleTargetError as exc:
            return str(exc)
        try:
            plant.equilibrium_angle()
        except InfeasibleTargetError as exc:
            return f"no passive equilibrium: {exc}"
        return None

    def sample(self, rng: np.random.Generator) -> Subject:
        """One plausible virtual subject drawn with ``rng`` (deterministic in its state)."""
        if not isinstance(rng, np.random.Generator):
            raise TypeError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
        last = ""
        for _ in range(self.max_tries):
            base = self._bases[int(rng.integers(len(self._bases)))]
            values = self._perturb(base, rng)
            tag = f"{int(rng.integers(0, 2**32)):08x}"
            try:
                subject = self._build(base, values, tag)
            except ValueError as exc:  # outside a validated range
                last = str(exc)
                continue
            reason = self.implausibility(subject)
            if reason is None:
                return subject
            last = f"{subject.id}: {reason}"
        raise RuntimeError(f"SubjectSampler: no plausible subject in {self.max_tries} draws around "
                           f"{[b.id for b in self._bases]}; last rejection: {last}")


def held_out_subjects(n: int = 8, seed: int = 20161, sampler: SubjectSampler | None = None) -> list[Subject]:
    """A fixed set of ``n`` virtual subjects (same ``seed`` and sampler, same subjects)."""
    if not (isinstance(n, int) and n >= 0):
        raise ValueError(f"n must be an int >= 0, got {n!r}")
    sampler = SubjectSampler() if sampler is None else sampler
    rng = np.random.default_rng(seed)
    return [sampler.sample(rng) for _ in range(n)]
