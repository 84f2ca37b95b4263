"""The knee rig's model factory for model-based controllers (the registry record's ``model_factory``)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from .knee import DEFAULT_K_M, KneePlant


def knee_model(subject: Any, description: Any, env_kwargs: Mapping[str, Any], K_m: float | None = None,
               fatigue: bool | None = None) -> KneePlant:
    """The controller's :class:`~fes_gym.plants.KneePlant` of ``subject``.

    ``K_m`` defaults to the env's motor constant (``description.K_m``; the plant default without
    motor) and ``fatigue`` to the env's ``fatigue`` setting, so the only mismatch is the one the
    config asks for. A task's added load is not part of the model (the controller does not know it).
    """
    K_m = K_m if K_m is not None else (description.K_m or DEFAULT_K_M)
    fatigue = fatigue if fatigue is not None else bool(env_kwargs.get("fatigue", True))
    return KneePlant(subject, K_m=float(K_m), fatigue=bool(fatigue))
