"""The FES cycle's model factory for model-based controllers (the registry record's ``model_factory``)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from .cycle import DEFAULT_REGION_FRACTION, DEFAULT_T_LEAD, CyclePlant


def cycle_model(subject: Any, description: Any, env_kwargs: Mapping[str, Any], fatigue: bool | None = None,
                t_lead: float | None = None, region_fraction: float | None = None) -> CyclePlant:
    """The controller's :class:`~fes_gym.plants.cycle.CyclePlant` of ``subject`` (seed 001 ch. 2).

    Split crank when the env drives one motor per crank (two motor actuators); ``fatigue``,
    ``t_lead`` and ``region_fraction`` default to the env's settings (``env_kwargs``, else the
    plant defaults), so the model's stimulation regions match the env's unless the config asks for
    a mismatch.
    """
    def pick(value: Any, key: str, default: Any) -> Any:
        return value if value is not None else env_kwargs.get(key, default)

    motors = sum(a.kind == "motor" for a in description.actuators)
    return CyclePlant(subject, split=motors == 2, fatigue=bool(pick(fatigue, "fatigue", True)),
                      t_lead=float(pick(t_lead, "t_lead", DEFAULT_T_LEAD)),
                      region_fraction=float(pick(region_fraction, "region_fraction", DEFAULT_REGION_FRACTION)))
