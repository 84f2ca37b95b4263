"""Virtual subjects drawn around identified ones (domain randomization, held-out tests), for any plant.

:class:`SubjectSampler` picks one of its base subjects uniformly, perturbs every parameter
independently, and keeps the draw only if the result is plausible for its plant. What "spread"
and "plausible" mean is the plant's: a :class:`SubjectSpread` reached through the plant's
registry record (``PlantRecord.subject_spread``; the knee's table and its reasons are in
:mod:`fes_gym.plants.knee_spread`, the cycle's in :mod:`fes_gym.plants.cycle_spread`).

Spread kinds: ``rel`` is a median-preserving log-normal factor ``exp(sigma z)``, which keeps the
sign of every coefficient; ``abs`` is ``+ sigma z``; ``z ~ N(0, 1)``. ``spread`` entries given
to the sampler replace the plant's defaults one by one; a value is a sigma (of the parameter's
default kind) or a ``(kind, sigma)`` pair; sigma 0 holds the parameter at the base value. A name
that a base's muscle form does not use is ignored for that base.

The sampler is a callable of a ``numpy.random.Generator`` (environments pass their ``np_random``
each episode); the same generator state gives the same subject bit for bit.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .registry import SubjectLike, load_subject
from .schema import Subject

REL, ABS = "rel", "abs"
SpreadValue = float | tuple[str, float]


@dataclass(frozen=True)
class SubjectSpread:
    """How one plant's subjects vary.

    Attributes:
        default: parameter -> ``(kind, sigma)`` for every parameter of the plant's subjects.
        bases: the subject ids sampled around when the sampler names none.
        clip: parameter -> ``(low, high)`` a draw is clipped to.
        implausibility: ``(subject, sampler) -> reason or None``; ``None`` accepts every draw that
            validates.
    """

    default: Mapping[str, tuple[str, float]]
    bases: tuple[str, ...]
    clip: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    implausibility: Callable[[Subject, Any], str | None] | None = None


def plant_spread(plant_name: str) -> SubjectSpread:
    """The :class:`SubjectSpread` of a registered plant (``ValueError`` if it has none)."""
    from ..registry import load_entry, plant

    entry = plant(plant_name).subject_spread
    if entry is None:
        raise ValueError(f"plant {plant_name!r} has no subject spread table: its subjects cannot be sampled")
    return load_entry(entry)


def _parse_spread(defaults: Mapping[str, tuple[str, float]], spread: Mapping[str, SpreadValue]
                  ) -> dict[str, tuple[str, float]]:
    if not isinstance(spread, Mapping):
        raise ValueError(f"spread must be a mapping of parameter name -> sigma, got {type(spread).__name__}")
    out = dict(defaults)
    for name, value in spread.items():
        if name not in defaults:
            raise ValueError(f"spread: unknown parameter {name!r}; allowed: {list(defaults)}")
        kind = defaults[name][0]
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


_KNEE_BASES = ("kirsch2016/P1", "kirsch2016/P2", "kirsch2016/P3")


@dataclass
class SubjectSampler:
    """Draws plausible virtual subjects around ``bases`` (see the module docstring).

    Args:
        bases: subject ids, paths, mappings or :class:`Subject` objects of one plant to sample
            around, picked uniformly. Default: the knee participants P1-P3 of Table 2.1, whose
            variation the knee's default spread is sized on. ``("kirsch2016/SCI",)`` samples
            SCI-like legs, ``("cousin2019/AB",)`` cycle riders.
        spread: per-parameter sigmas that replace the plant's defaults.
        hold_angle: knee: the angle (theta, rad) a plausible subject's rested muscle must hold.
        max_hold_stimulation: knee: the most stimulation that hold may need.
        max_tries: draws before :meth:`sample` gives up with a ``RuntimeError``.
    """

    bases: Sequence[SubjectLike] = _KNEE_BASES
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
        plants = sorted({b.plant for b in self._bases})
        if len(plants) != 1:
            raise ValueError(f"bases must be subjects of one plant, got plants {plants}")
        self.plant = plants[0]
        self._table = plant_spread(self.plant)
        self._spread = _parse_spread(self._table.default, self.spread)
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
        for name, (lo, hi) in self._table.clip.items():
            values[name] = min(max(values[name], lo), hi)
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
        """Why ``subject`` is not plausible for its plant, or ``None`` if it is."""
        check = self._table.implausibility
        return None if check is None else check(subject, self)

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
