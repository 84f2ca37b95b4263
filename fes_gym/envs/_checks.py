"""Validation shared by the environments' configurations (every plant)."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from ..errors import ConfigError
from ..plants.stability import max_rk4_step
from ..subjects import Subject, load_subject
from ..validation import check_choice, check_int, check_keys, check_number

MAX_SUBSTEPS = 100


def check_env_kwargs(kwargs: Mapping[str, Any], allowed: list[str], env: str,
                     also: tuple[str, ...] = ("render_mode", "backend")) -> None:
    """Refuse a keyword argument of the ``env`` env outside ``allowed`` (its config fields),
    naming it and listing those plus ``also`` (the template's own keywords)."""
    unknown = sorted(set(kwargs) - set(allowed))
    if unknown:
        raise ConfigError(f"unknown keyword argument(s) {unknown} for the {env} env; "
                          f"allowed: {allowed + list(also)}")


def check_timing_and_reward(duration: Any, dt: Any, dt_max: float, substeps: Any, observe: Any,
                            reward_weights: Mapping[str, Any], terms: tuple[str, ...],
                            defaults: Mapping[str, float]) -> tuple[float | None, float, int, dict[str, float]]:
    """Check the settings every env shares; return ``(duration, dt, substeps, weights)`` as Python
    numbers, the reward weights merged over the defaults."""
    if duration is not None:
        duration = check_number(duration, "duration", 0.0, low_open=True, unit="s")
    dt = check_number(dt, "dt", 1e-4, dt_max, unit="s")
    if duration is not None and duration < dt:
        raise ConfigError(f"duration must be at least one control step dt = {dt:g} s, got {duration!r}")
    substeps = check_int(substeps, "substeps", 1, MAX_SUBSTEPS)
    check_choice(observe, "observe", ("measured", "full"))
    given = check_keys(reward_weights, "reward_weights", terms)
    weights = {**defaults, **{k: check_number(v, f"reward_weights[{k!r}]", 0.0) for k, v in given.items()}}
    return duration, dt, substeps, weights


def resolve_subject(subject: Any, plant: str, examples: str = "") -> tuple[Callable[[Any], Any] | None, Subject | None]:
    """``(sampler, fixed_subject)`` of an env's ``subject`` kwarg: a callable ``rng -> subject``
    (drawn per episode, e.g. a :class:`~fes_gym.subjects.SubjectSampler`) or anything
    :func:`~fes_gym.subjects.load_subject` reads (an id, a path, a mapping, a Subject), which must
    be a subject of ``plant`` (``examples`` names some in the message)."""
    if callable(subject) and not isinstance(subject, (str, Subject)):
        return subject, None
    try:
        fixed = load_subject(subject)
    except ValueError as exc:
        raise ConfigError(f"subject: {exc}") from exc
    if fixed.plant != plant:
        raise ConfigError(f"subject: {fixed.id!r} is a {fixed.plant!r} subject; the {plant} needs plant "
                          f"{plant!r}{f' (e.g. {examples})' if examples else ''}")
    return None, fixed


def subjects_to_check(fixed_subject: Subject | None, sampler: Any, plant: str) -> list[Subject]:
    """The subjects of ``plant`` a config checks at construction: the fixed subject, or a sampler's
    ``bases`` (:class:`~fes_gym.subjects.SubjectSampler`). Subjects drawn per episode and
    ``reset(options={"subject": ...})`` are not checked: a draw at the edge of the spread must not
    end a training run."""
    if fixed_subject is not None:
        subjects = [fixed_subject]
    else:
        try:
            subjects = [load_subject(b) for b in getattr(sampler, "bases", ())]
        except ValueError as exc:
            raise ConfigError(f"subject: {exc}") from exc
    return [s for s in subjects if s.plant == plant]


def check_interval(value: Any, name: str, unit: str) -> tuple[float, float]:
    """``(low, high)`` with ``low < high``, both finite numbers; else ``ConfigError`` naming ``name``."""
    try:
        lo, hi = value
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"{name} must be (low, high) in {unit}, got {value!r}") from exc
    lo, hi = check_number(lo, f"{name} low", unit=unit), check_number(hi, f"{name} high", unit=unit)
    if not lo < hi:
        raise ConfigError(f"{name} must be (low, high) with low < high ({unit}), got {value!r}")
    return lo, hi


def check_rk4_step(rates: Callable[[np.ndarray, np.ndarray], np.ndarray], X: np.ndarray, U: np.ndarray,
                   dt: float, substeps: int, subject_id: str, describe: Callable[[int], str]) -> None:
    """Refuse an RK4 step ``h = dt / substeps`` beyond the stability limit of the plant's linearized
    dynamics at the states ``X`` (columns) with inputs ``U`` (:func:`~fes_gym.plants.stability.max_rk4_step`);
    ``describe(k)`` names state ``k`` in the message."""
    h = dt / substeps
    h_max, k, rate = max_rk4_step(rates, X, U)
    if h <= h_max:
        return
    if h_max == 0.0:
        raise ConfigError(f"subject {subject_id!r}: the dynamics are not finite at {describe(k)}")
    fix = f"dt <= {h_max * substeps:.3g} s"
    if math.ceil(dt / h_max) <= MAX_SUBSTEPS:
        fix = f"substeps >= {math.ceil(dt / h_max)} or " + fix
    raise ConfigError(
        f"dt = {dt:g} s with substeps = {substeps} gives an RK4 step dt/substeps = {h:.3g} s, beyond the "
        f"RK4 stability limit {h_max:.3g} s of subject {subject_id!r} (its fastest mode, {rate:.3g} 1/s at "
        f"{describe(k)}, would oscillate or diverge): use {fix}")
