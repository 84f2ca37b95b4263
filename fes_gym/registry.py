"""The plant registry: one record per plant, the one place where the rest of fes-gym learns what a
plant offers.

A :class:`PlantRecord` names the plant's env ids and their variants (registry kwargs such as
``hybrid`` or ``split``), its tasks, subject schema, metric sets and headline metrics, the model
factory for model-based controllers, the allocator of the learned-allocation wrapper, its plots
and its conventions. Code outside the records never asks "is this the knee?": it asks the record
(``plant_of_env(env_id).model_factory``), and a new plant is its plant core, its tasks, its
subject data and one :func:`register_plant` call.

Entries that live above ``fes_gym`` in the layer order (allocators in :mod:`agents`) and heavy
modules are ``"module:attribute"`` strings, imported on first use by :func:`load_entry`, so that
``import fes_gym`` stays light and ``fes_gym`` never imports ``baselines`` or ``agents``.
Gymnasium's ``EnvSpec`` kwargs and safe-control-gym's ``register(..., config_entry_point=...)``
are the models.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib import import_module
from typing import Any

from gymnasium.envs.registration import register, registry

from .errors import ConfigError


@dataclass(frozen=True)
class EnvVariant:
    """One registered env id of a plant.

    Attributes:
        id: the Gymnasium id (``"fes_gym/KneeHybrid-v0"``).
        summary: one line for listings.
        kwargs: the registry kwargs that choose this variant (``{"hybrid": True}``).
        metric_kind: the metric set of this variant (a key of :attr:`PlantRecord.metric_sets`).
    """

    id: str
    summary: str
    kwargs: Mapping[str, Any] = field(default_factory=dict)
    metric_kind: str = ""


@dataclass(frozen=True)
class SpeedGoals:
    """What ``benchmarks/env_speed.py`` holds a plant's envs to, in one process.

    ``single``: single-env steps/s over the ``baseline`` Gymnasium env's (``Pendulum-v1`` for the
    ODE plants, ``Hopper-v5`` for the MuJoCo plants); ``vector``: the native vector env at
    ``native_envs`` sub-envs over Gymnasium's ``SyncVectorEnv`` of 8, in env steps per second.
    """

    baseline: str = "Pendulum-v1"
    single: float = 1.0
    native_envs: int = 1024
    vector: float = 50.0


@dataclass(frozen=True)
class PlantRecord:
    """What a plant offers to the envs, the harness, the controllers and the agents.

    Every ``str`` entry point is ``"module:attribute"``, resolved by :func:`load_entry`.

    Attributes:
        name: the plant kind; subject files declare it as ``plant``.
        summary: one line for listings.
        env: entry point of the single env class (receives the variant kwargs).
        vector_env: entry point of the native vector env class.
        variants: the registered env ids.
        tasks: entry point of the plant's task table (name -> task).
        make_task: entry point of ``make_task(task, duration) -> task`` (names, tasks, mappings).
        metric_sets: metric kind -> entry point of its metric table (name -> function).
        headline_metrics: metric kind -> entry point of its headline metric names.
        subject_schema: entry point of ``validate(values, muscle_form, where) -> dict[str, float]``,
            which checks a subject's parameters for this plant (names, types, ranges, muscle form)
            and raises ``ValueError`` naming the field and the allowed range.
        model_factory: entry point of ``factory(subject, description, env_kwargs, **kw) -> model``
            for model-based controllers; ``None`` if the plant has none.
        allocator: entry point of the plant's ``agents.allocation_base.AllocationKind`` (config,
            allocator and wrapper classes of learned allocation, in :mod:`agents`); ``None`` if none.
        plots: entry point of ``plot_trajectories(trajs, path, ...)``; ``None`` if none.
        subject_data: folder of the plant's subject files ``<source>/<name>.yaml`` (ids
            ``"<source>/<name>"``) when they do not live in ``fes_gym/subjects/data/``; ``None`` if none.
        subject_spread: entry point of the plant's
            :class:`~fes_gym.subjects.sampler.SubjectSpread` (how its subjects vary, for
            :class:`~fes_gym.subjects.SubjectSampler`); ``None`` if its subjects cannot be sampled.
        conventions: quantity -> unit/convention text, reported with results.
        speed_goals: the env speed targets of ``benchmarks/env_speed.py``.
    """

    name: str
    summary: str
    env: str
    vector_env: str
    variants: tuple[EnvVariant, ...]
    tasks: str
    make_task: str
    metric_sets: Mapping[str, str]
    headline_metrics: Mapping[str, str]
    subject_schema: str
    model_factory: str | None = None
    allocator: str | None = None
    plots: str | None = None
    subject_spread: str | None = None
    subject_data: str | None = None
    conventions: Mapping[str, str] = field(default_factory=dict)
    speed_goals: SpeedGoals = field(default_factory=SpeedGoals)

    def variant(self, env_id: str) -> EnvVariant:
        for v in self.variants:
            if v.id == env_id:
                return v
        raise ConfigError(f"plant {self.name!r} has no env {env_id!r}; its envs: {[v.id for v in self.variants]}")


POLICY_LIBRARY = "baselines"
"""The module of the reference policies (``POLICIES``, ``policy_class``, ``make_policy``). It sits
above ``fes_gym`` in the layer order, so the harness reaches it by this name (:func:`policy_library`)."""

PLANTS: dict[str, PlantRecord] = {}
"""Registered plants by name."""

_ENV_PLANT: dict[str, str] = {}


def load_entry(spec: str) -> Any:
    """Import ``"module:attribute"`` and return the attribute."""
    module, _, attr = spec.partition(":")
    if not module or not attr:
        raise ConfigError(f"entry point must be 'module:attribute', got {spec!r}")
    obj: Any = import_module(module)
    for part in attr.split("."):
        obj = getattr(obj, part)
    return obj


def policy_library() -> Any:
    """The reference-policy module :data:`POLICY_LIBRARY` (imported on first use)."""
    return import_module(POLICY_LIBRARY)


def register_plant(record: PlantRecord) -> PlantRecord:
    """Add ``record`` and register its env ids with Gymnasium (idempotent for the same record)."""
    if record.name in PLANTS and PLANTS[record.name] != record:
        raise ConfigError(f"plant {record.name!r} is registered already with another record")
    for v in record.variants:
        owner = _ENV_PLANT.get(v.id)
        if owner is not None and owner != record.name:
            raise ConfigError(f"env {v.id!r} belongs to plant {owner!r} already")
        if v.metric_kind and v.metric_kind not in record.metric_sets:
            raise ConfigError(f"env {v.id!r}: metric kind {v.metric_kind!r} not in the plant's metric sets "
                              f"{sorted(record.metric_sets)}")
    PLANTS[record.name] = record
    for v in record.variants:
        _ENV_PLANT[v.id] = record.name
        if v.id not in registry:
            register(id=v.id, entry_point=record.env, vector_entry_point=record.vector_env,
                     kwargs=dict(v.kwargs), disable_env_checker=False)
    return record


def plant(name: str) -> PlantRecord:
    """The record of plant ``name``; unknown names raise with the known ones."""
    if name not in PLANTS:
        raise ConfigError(f"unknown plant {name!r}; registered plants: {sorted(PLANTS)}")
    return PLANTS[name]


def plant_of_env(env_id: str) -> PlantRecord:
    """The record of the plant behind a registered env id."""
    if env_id not in _ENV_PLANT:
        raise ConfigError(f"env {env_id!r} is not a fes-gym env; registered: {sorted(_ENV_PLANT)}")
    return PLANTS[_ENV_PLANT[env_id]]


def env_variant(env_id: str) -> EnvVariant:
    """The variant record of a registered env id."""
    return plant_of_env(env_id).variant(env_id)


def variant_with(plant_name: str, flags: Mapping[str, Any]) -> EnvVariant:
    """The variant of plant ``plant_name`` whose registry kwargs hold ``flags`` (``{"hybrid": True}``).

    An env class built from variant flags finds its env id this way.
    """
    record = plant(plant_name)
    for v in record.variants:
        if all(k in v.kwargs and v.kwargs[k] == value for k, value in flags.items()):
            return v
    raise ConfigError(f"plant {plant_name!r} registers no env with {dict(flags)}; "
                      f"its envs: {[(v.id, dict(v.kwargs)) for v in record.variants]}")


def env_ids() -> list[str]:
    """Every registered fes-gym env id, in registration order."""
    return list(_ENV_PLANT)
