"""Episode metrics: pure functions of a recorded trajectory, chosen per env from the plant registry.

Which metrics a run gets is its env's *metric kind* (``EnvVariant.metric_kind`` of
:mod:`fes_gym.registry`); the plant record maps each of its kinds to a metric table
(``metric_sets``) and to the headline metrics of the summary table (``headline_metrics``). The
built-in tables live next to each other: :mod:`.metric_common` (the trajectory format, sample
convention and plant-independent metrics), :mod:`.knee_metrics` (kind ``"knee"``) and
:mod:`.cycle_metrics` (kinds ``"cycle"`` and ``"split_cycle"``).

A stored trajectory carries its ``plant`` and ``metric_kind`` (:func:`trajectory_kind` reads them);
nothing here infers the plant from the info keys.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from importlib import import_module
from typing import Any

import numpy as np

from ..errors import ConfigError
from ..registry import PLANTS, env_variant, load_entry, plant_of_env
from .metric_common import MetricFn, MetricParams, Trajectory

PLANT_KEY = "plant"
KIND_KEY = "metric_kind"
"""Trajectory keys naming the plant and the metric kind of a stored run."""


def metric_kinds() -> dict[str, tuple[str, str]]:
    """Every registered metric kind -> ``(plant name, metric table entry point)``, in registration order."""
    return {kind: (rec.name, entry) for rec in PLANTS.values() for kind, entry in rec.metric_sets.items()}


def _kind_entry(kind: str) -> tuple[str, str]:
    kinds = metric_kinds()
    if kind not in kinds:
        raise ConfigError(f"unknown metric kind {kind!r}; allowed: {list(kinds)}")
    return kinds[kind]


def metric_table(kind: str) -> dict[str, MetricFn]:
    """The metrics of ``kind`` by name, in report order (the record's ``metric_sets`` entry)."""
    return dict(load_entry(_kind_entry(kind)[1]))


def headline_metrics(kind: str) -> tuple[str, ...]:
    """The summary-table metrics of ``kind`` (the record's ``headline_metrics`` entry)."""
    plant = _kind_entry(kind)[0]
    return tuple(load_entry(PLANTS[plant].headline_metrics[kind]))


def metric_conventions(kind: str) -> dict[str, str]:
    """The conventions stated by the module of ``kind``'s metric table (its ``METRIC_CONVENTIONS``)."""
    module = _kind_entry(kind)[1].partition(":")[0]
    return dict(getattr(import_module(module), "METRIC_CONVENTIONS", {}))


def env_metric_kind(env_id: str) -> str:
    """The metric kind of a registered env id (its registry variant's ``metric_kind``)."""
    kind = env_variant(env_id).metric_kind
    if not kind:
        raise ConfigError(f"env {env_id!r} declares no metric kind in its plant record")
    return kind


def env_plant(env_id: str) -> str:
    """The registry plant name of an env id."""
    return plant_of_env(env_id).name


def trajectory_kind(traj: Trajectory) -> str:
    """The metric kind stored with a trajectory (``traj["metric_kind"]``); never guessed."""
    if KIND_KEY not in traj:
        raise ConfigError(f"trajectory has no {KIND_KEY!r}: pass kind= (the env's metric kind, env_metric_kind)")
    return str(np.asarray(traj[KIND_KEY]))


def all_metrics() -> list[str]:
    """Names of the metrics of every kind (first registered plant first), without duplicates."""
    return list(dict.fromkeys(name for kind in metric_kinds() for name in metric_table(kind)))


def list_metrics(kind: str | None = None) -> list[str]:
    """Names of the metrics of ``kind`` (default: the first registered kind)."""
    return list(metric_table(kind if kind is not None else next(iter(metric_kinds()))))


def check_metric_names(names: Sequence[str], where: str = "metrics") -> tuple[str, ...]:
    """Validate metric names against every kind; unknown ones raise :class:`~fes_gym.errors.ConfigError`."""
    if isinstance(names, str) or not isinstance(names, Sequence):
        raise ConfigError(f"{where} must be a list of metric names, got {names!r}; allowed: {all_metrics()}")
    known = set(all_metrics())
    unknown = [n for n in names if n not in known]
    if unknown:
        raise ConfigError(f"{where}: unknown metric(s) {unknown}; allowed: {all_metrics()}")
    return tuple(names)


def compute_metrics(traj: Trajectory, params: MetricParams | None = None,
                    names: Sequence[str] | None = None, kind: str | None = None) -> dict[str, Any]:
    """Evaluate the metrics ``names`` (default: all of the kind's) on ``traj``.

    ``kind`` defaults to the kind stored with the trajectory (:func:`trajectory_kind`); a name of
    another kind raises :class:`~fes_gym.errors.ConfigError` naming the kind's metrics.
    """
    params = params or MetricParams()
    kind = kind or trajectory_kind(traj)
    table = metric_table(kind)
    selected = check_metric_names(names) if names is not None else tuple(table)
    foreign = [n for n in selected if n not in table]
    if foreign:
        raise ConfigError(f"metric(s) {foreign} do not apply to {kind} trajectories; allowed: {list(table)}")
    return {name: table[name](traj, params) for name in selected}


def with_kind(traj: Mapping[str, Any], env_id: str) -> dict[str, Any]:
    """``traj`` with the env's ``plant`` and ``metric_kind`` added (what the runner stores)."""
    return {**traj, PLANT_KEY: env_plant(env_id), KIND_KEY: env_metric_kind(env_id)}


__all__ = [
    "KIND_KEY", "PLANT_KEY", "MetricFn", "MetricParams", "Trajectory", "all_metrics", "check_metric_names",
    "compute_metrics", "env_metric_kind", "env_plant", "headline_metrics", "list_metrics", "metric_conventions", "metric_kinds",
    "metric_table", "trajectory_kind", "with_kind",
]
