"""Validation shared by the environments' configurations (knee and cycle)."""

from __future__ import annotations

import math
from typing import Any, Mapping

from ..errors import ConfigError


def check_timing_and_reward(duration: Any, dt: Any, dt_max: float, substeps: Any, observe: Any,
                            reward_weights: Mapping[str, Any], terms: tuple[str, ...],
                            defaults: Mapping[str, float]) -> dict[str, float]:
    """Check the settings every env shares; return the reward weights merged over the defaults."""
    if duration is not None and not (isinstance(duration, (int, float)) and duration > 0):
        raise ConfigError(f"duration must be a positive number of seconds, got {duration!r}")
    if not (isinstance(dt, (int, float)) and 1e-4 <= dt <= dt_max):
        raise ConfigError(f"dt must be in [0.0001, {dt_max:g}] s, got {dt!r}")
    if not (isinstance(substeps, int) and 1 <= substeps <= 100):
        raise ConfigError(f"substeps must be an integer in [1, 100], got {substeps!r}")
    if observe not in ("measured", "full"):
        raise ConfigError(f"observe must be 'measured' or 'full', got {observe!r}")
    unknown = sorted(set(reward_weights) - set(terms))
    if unknown:
        raise ConfigError(f"reward_weights: unknown term(s) {unknown}; allowed: {list(terms)}")
    weights = {**defaults, **{k: float(v) for k, v in reward_weights.items()}}
    if any(not (math.isfinite(w) and w >= 0) for w in weights.values()):
        raise ConfigError(f"reward_weights must be finite and >= 0, got {weights}")
    return weights
