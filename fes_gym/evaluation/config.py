"""Experiment configs: YAML files or CLI flags, validated into :class:`ExperimentConfig`.

An experiment is a list of *sweeps*; each sweep is the cross product
``envs x subjects x tasks x policies x seeds x model_subjects`` with shared ``env_kwargs``.

.. code-block:: yaml

    name: my_experiment            # output folder name and report title (default "experiment")
    description: free text shown in summary.md
    seeds: [0, 1]                  # default seeds of every sweep (default [0])
    metrics: [rmse_deg, ...]       # metrics to compute (default: all of the envs' kinds, see fes-gym list)
    summary_metrics: [rmse_deg]    # columns of summary.md (default: the headline metrics of those kinds)
    failure_bound_deg: 5           # time_to_failure_s: error bound (deg) ...
    failure_hold_s: 2              # ... held for at least this long (s)
    sweeps:
      - name: ch4_step             # unique; default sweep1, sweep2, ...
        envs: fes_gym/KneeFES-v0   # one id or a list (required)
        subjects: [kirsch2016/P1]  # ids or subject files (default: the env's default subject)
        tasks: [ch4_step]          # task names or task mappings (default: the env's default task)
        policies:                  # required
          - pd
          - {name: nmpc, config: {horizon: 0.5}, label: NMPC}
          - ppo:runs/knee/model.zip
        seeds: [0]                 # overrides the experiment's seeds
        model_subjects: [null, kirsch2016/P2]  # model of model-based policies; null = plant subject
        model_kwargs: {K_m: 6}     # passed to the env's model factory
        env_kwargs: {fatigue: false, duration: 20}
        ss_window: [10, 30]        # seconds; default: the task's window
        failure_bound_deg: 5       # override the experiment's value for this sweep
        failure_hold_s: 2
        quick: {env_kwargs: {duration: 10}, ss_window: [5, 10]}  # overrides under --quick
    paper: {title: ..., source: ..., kind: experiment, rows: [...]}  # optional: the published numbers

Metrics depend on the env's metric kind in the plant registry
(:func:`~fes_gym.evaluation.metrics.env_metric_kind`): the knee envs get the knee metrics (angle
errors in deg), the cycle envs the cycling metrics (cadence in RPM, power, motor current, six
muscles; split crank also per side). Each run computes the listed metrics of its own kind; a
listed metric that applies to none of the experiment's envs is an error. Tasks are validated
against the tasks of the plant record of each of the sweep's envs (``tasks``, ``make_task``).

``paper`` (optional) holds the numbers a dissertation prints for this experiment and the
explanations of where ours differ; ``fes-gym reproduce`` renders them beside the results (schema:
:mod:`fes_gym.evaluation.paper`). It does not change what is simulated.

Unknown keys and bad values raise :class:`~fes_gym.errors.ConfigError` naming the field and the
allowed values.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypedDict

import yaml

from ..errors import ConfigError
from ..registry import load_entry, plant, plant_of_env
from .config_paths import repository_root, resolve_config_paths
from .metrics import check_metric_names, env_metric_kind, headline_metrics, metric_table
from .paper import PaperSection, parse_paper_section
from .policies import PolicySpec, parse_policy_spec

EXPERIMENT_KEYS = ("name", "description", "seeds", "metrics", "summary_metrics", "failure_bound_deg",
                   "failure_hold_s", "sweeps", "paper")
SWEEP_KEYS = ("name", "envs", "subjects", "tasks", "policies", "seeds", "model_subjects", "model_kwargs",
              "env_kwargs", "ss_window", "failure_bound_deg", "failure_hold_s", "quick")
QUICK_KEYS = tuple(k for k in SWEEP_KEYS if k not in ("name", "quick"))
RESERVED_ENV_KWARGS = ("subject", "task")


def _known_envs() -> list[str]:
    import fes_gym

    return fes_gym.env_ids()


def _as_list(value: Any, where: str) -> list:
    if value is None:
        return [None]
    if isinstance(value, (list, tuple)):
        if not value:
            raise ConfigError(f"{where} must not be empty")
        return list(value)
    return [value]


def _check_unknown(data: Mapping[str, Any], allowed: Sequence[str], where: str) -> None:
    if not isinstance(data, Mapping):
        raise ConfigError(f"{where} must be a mapping, got {type(data).__name__}")
    unknown = sorted(set(data) - set(allowed))
    if unknown:
        raise ConfigError(f"{where}: unknown key(s) {unknown}; allowed: {list(allowed)}")


def _seeds(value: Any, where: str) -> tuple[int, ...]:
    seeds = _as_list(value, where)
    if not all(isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in seeds):
        raise ConfigError(f"{where} must be non-negative integers, got {value!r}")
    if len(set(seeds)) != len(seeds):
        raise ConfigError(f"{where} has duplicates: {value!r}")
    return tuple(seeds)


def _positive(value: Any, where: str, allow_zero: bool = False) -> float:
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if not ok or value < 0 or (value == 0 and not allow_zero):
        raise ConfigError(f"{where} must be a {'non-negative' if allow_zero else 'positive'} number, got {value!r}")
    return float(value)


def _subject(value: Any, where: str) -> str | None:
    if value is None:
        return None
    from ..subjects import load_subject

    if not isinstance(value, str):
        raise ConfigError(f"{where}: a subject is a registered id or a path to a subject file, got {value!r}")
    try:
        load_subject(value)
    except ValueError as exc:
        raise ConfigError(f"{where}: {exc}") from exc
    return value


def _task_registry(plant_name: str) -> tuple[list[str], Any]:
    """Task names and the task factory of a registered plant (its record's ``tasks`` and ``make_task``)."""
    record = plant(plant_name)
    return list(load_entry(record.tasks)), load_entry(record.make_task)


def _task(value: Any, where: str, duration: float | None, plants: Sequence[str]) -> None | str | dict:
    """Validate a task spec for every plant of the sweep's envs (registry plant names)."""
    if value is None:
        return None
    for plant_name in dict.fromkeys(plants):
        names, make = _task_registry(plant_name)
        if isinstance(value, str):
            if value not in names:
                raise ConfigError(f"{where}: unknown task {value!r}; built-in tasks: {names} "
                                  f"(or a {plant_name} task mapping)")
        elif isinstance(value, Mapping):
            try:
                make(value, duration)
            except (ValueError, TypeError) as exc:
                raise ConfigError(f"{where}: {exc}") from exc
        else:
            raise ConfigError(f"{where}: a task is a name of {names} or a task mapping, got {value!r}")
    return dict(value) if isinstance(value, Mapping) else value


def task_label(task: None | str | Mapping[str, Any]) -> str | None:
    """The name results use for a task spec (a mapping's ``name``, default ``"custom"``)."""
    if isinstance(task, Mapping):
        return str(task.get("name", "custom"))
    return task


@dataclass(frozen=True)
class SweepConfig:
    """One cross product of runs (see the module docstring for the fields)."""

    name: str
    envs: tuple[str, ...]
    policies: tuple[PolicySpec, ...]
    seeds: tuple[int, ...] = (0,)
    subjects: tuple[str | None, ...] = (None,)
    tasks: tuple[None | str | dict, ...] = (None,)
    model_subjects: tuple[str | None, ...] = (None,)
    model_kwargs: Mapping[str, Any] = field(default_factory=dict)
    env_kwargs: Mapping[str, Any] = field(default_factory=dict)
    ss_window: tuple[float, float] | None = None
    failure_bound_deg: float = 5.0
    failure_hold_s: float = 2.0
    quick: Mapping[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name, "envs": list(self.envs), "subjects": list(self.subjects),
            "tasks": list(self.tasks), "policies": [p.to_dict() for p in self.policies],
            "seeds": list(self.seeds), "model_subjects": list(self.model_subjects),
            "model_kwargs": dict(self.model_kwargs), "env_kwargs": dict(self.env_kwargs),
            "ss_window": ([self.ss_window[0], self.ss_window[1] if math.isfinite(self.ss_window[1]) else None]
                          if self.ss_window else None),
            "failure_bound_deg": self.failure_bound_deg, "failure_hold_s": self.failure_hold_s,
        }


@dataclass(frozen=True)
class ExperimentConfig:
    """A validated experiment: sweeps plus the metric choices (and, optionally, the paper's numbers).

    ``paper`` is a :class:`~fes_gym.evaluation.paper.PaperSection` or ``None``.
    """

    sweeps: tuple[SweepConfig, ...]
    name: str = "experiment"
    description: str = ""
    metrics: tuple[str, ...] = ()
    summary_metrics: tuple[str, ...] = ()
    failure_bound_deg: float = 5.0
    failure_hold_s: float = 2.0
    paper: PaperSection | None = None

    def quick(self) -> ExperimentConfig:
        """The config with every sweep's ``quick`` overrides applied (``env_kwargs`` merged)."""
        sweeps = []
        for sw in self.sweeps:
            data = sw.to_dict()
            for key, value in sw.quick.items():
                data[key] = {**data["env_kwargs"], **value} if key == "env_kwargs" else value
            sweeps.append(data)
        raw = {"name": self.name, "description": self.description, "metrics": list(self.metrics),
               "summary_metrics": list(self.summary_metrics), "failure_bound_deg": self.failure_bound_deg,
               "failure_hold_s": self.failure_hold_s, "sweeps": sweeps}
        if self.paper is not None:
            raw["paper"] = self.paper.to_dict()
        return config_from_mapping(raw, where="quick config")

    def to_dict(self) -> dict[str, Any]:
        out = {"name": self.name, "description": self.description, "metrics": list(self.metrics),
               "summary_metrics": list(self.summary_metrics), "failure_bound_deg": self.failure_bound_deg,
               "failure_hold_s": self.failure_hold_s, "sweeps": [s.to_dict() for s in self.sweeps]}
        if self.paper is not None:
            out["paper"] = self.paper.to_dict()
        return out


class _SweepDefaults(TypedDict):
    """The experiment-level values a sweep falls back to."""

    seeds: tuple[int, ...]
    failure_bound_deg: float
    failure_hold_s: float


def _sweep(data: Mapping[str, Any], index: int, defaults: _SweepDefaults) -> SweepConfig:
    where = f"sweeps[{index}]"
    _check_unknown(data, SWEEP_KEYS, where)
    name = data.get("name", f"sweep{index + 1}")
    if not isinstance(name, str) or not name:
        raise ConfigError(f"{where}.name must be a non-empty string, got {name!r}")
    where = f"sweep {name!r}"
    if "envs" not in data:
        raise ConfigError(f"{where}: missing 'envs'; registered envs: {_known_envs()}")
    envs = _as_list(data["envs"], f"{where}.envs")
    for env in envs:
        if env not in _known_envs():
            raise ConfigError(f"{where}.envs: unknown env {env!r}; registered envs: {_known_envs()}")
    if "policies" not in data:
        raise ConfigError(f"{where}: missing 'policies'")
    policies = tuple(parse_policy_spec(p, f"{where}.policies[{i}]")
                     for i, p in enumerate(_as_list(data["policies"], f"{where}.policies")))
    labels = [p.label for p in policies]
    dup = sorted({lab for lab in labels if labels.count(lab) > 1})
    if dup:
        raise ConfigError(f"{where}.policies: duplicate label(s) {dup}; give each a distinct 'label'")
    subjects = tuple(_subject(s, f"{where}.subjects") for s in _as_list(data.get("subjects"), f"{where}.subjects"))
    model_subjects = tuple(None if s in (None, "same") else _subject(s, f"{where}.model_subjects")
                           for s in _as_list(data.get("model_subjects"), f"{where}.model_subjects"))
    env_kwargs = data.get("env_kwargs") or {}
    if not isinstance(env_kwargs, Mapping):
        raise ConfigError(f"{where}.env_kwargs must be a mapping of env keyword arguments, got {env_kwargs!r}")
    reserved = sorted(set(env_kwargs) & set(RESERVED_ENV_KWARGS))
    if reserved:
        raise ConfigError(f"{where}.env_kwargs: {reserved} are set by the sweep's 'subjects'/'tasks', not env_kwargs")
    duration = env_kwargs.get("duration")
    plants = [plant_of_env(env).name for env in envs]
    tasks = tuple(_task(t, f"{where}.tasks", duration, plants) for t in _as_list(data.get("tasks"), f"{where}.tasks"))
    names = [task_label(t) for t in tasks]
    if len(set(names)) != len(names):
        raise ConfigError(f"{where}.tasks: duplicate task names {names}; name each task mapping")
    model_kwargs = data.get("model_kwargs") or {}
    if not isinstance(model_kwargs, Mapping):
        raise ConfigError(f"{where}.model_kwargs must be a mapping, got {model_kwargs!r}")
    from .policies import check_model_kwargs

    for env in envs:
        check_model_kwargs(env, model_kwargs, where)
    ss_window = data.get("ss_window")
    if ss_window is not None:
        if not (isinstance(ss_window, (list, tuple)) and len(ss_window) == 2):
            raise ConfigError(f"{where}.ss_window must be [start, end] in seconds, got {ss_window!r}")
        end = math.inf if ss_window[1] is None else ss_window[1]
        ss_window = (_positive(ss_window[0], f"{where}.ss_window start", allow_zero=True),
                     _positive(end, f"{where}.ss_window end") if end != math.inf else math.inf)
        if not ss_window[1] > ss_window[0]:
            raise ConfigError(f"{where}.ss_window must have start < end, got {list(ss_window)}")
    quick = data.get("quick") or {}
    _check_unknown(quick, QUICK_KEYS, f"{where}.quick")
    return SweepConfig(
        name=name, envs=tuple(envs), policies=policies,
        seeds=_seeds(data["seeds"], f"{where}.seeds") if "seeds" in data else defaults["seeds"],
        subjects=subjects, tasks=tasks, model_subjects=tuple(dict.fromkeys(model_subjects)),
        model_kwargs=dict(model_kwargs), env_kwargs=dict(env_kwargs), ss_window=ss_window,
        failure_bound_deg=_positive(data.get("failure_bound_deg", defaults["failure_bound_deg"]),
                                    f"{where}.failure_bound_deg"),
        failure_hold_s=_positive(data.get("failure_hold_s", defaults["failure_hold_s"]),
                                 f"{where}.failure_hold_s", allow_zero=True),
        quick=dict(quick),
    )


def experiment_kinds(sweeps: Sequence[SweepConfig]) -> list[str]:
    """The metric kinds of the sweeps' envs, in order of first appearance."""
    return list(dict.fromkeys(env_metric_kind(env) for sw in sweeps for env in sw.envs))


def run_metrics(metrics: Sequence[str], kind: str) -> tuple[str, ...]:
    """The experiment's metrics that a run of ``kind`` computes (in the experiment's order)."""
    table = metric_table(kind)
    return tuple(m for m in metrics if m in table)


def _metric_choices(data: Mapping[str, Any], sweeps: Sequence[SweepConfig],
                    where: str) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """``(metrics, summary_metrics)``: the given ones checked against the experiment's metric kinds,
    else every metric / the headline metrics of those kinds."""
    kinds = experiment_kinds(sweeps)
    applicable = list(dict.fromkeys(m for k in kinds for m in metric_table(k)))
    if "metrics" in data:
        metrics = tuple(data["metrics"])
        foreign = [m for m in metrics if m not in applicable]
        if foreign:
            raise ConfigError(f"{where}.metrics: {foreign} apply to none of the experiment's envs (metric kinds "
                              f"{kinds}); allowed: {applicable}")
        for sw in sweeps:
            for env in sw.envs:
                if not run_metrics(metrics, env_metric_kind(env)):
                    kind = env_metric_kind(env)
                    raise ConfigError(f"{where}.metrics: none applies to env {env!r} of sweep {sw.name!r} "
                                      f"({kind} metrics: {list(metric_table(kind))})")
    else:
        metrics = tuple(applicable)
    headline = [m for k in kinds for m in headline_metrics(k)]
    summary = tuple(data["summary_metrics"]) if "summary_metrics" in data else \
        tuple(dict.fromkeys(m for m in headline if m in metrics))
    missing = [m for m in summary if m not in metrics]
    if missing:
        raise ConfigError(f"{where}.summary_metrics {missing} are not among the computed metrics {list(metrics)}")
    return metrics, summary


def config_from_mapping(data: Mapping[str, Any], where: str = "config", *,
                        require_sweeps: bool = True) -> ExperimentConfig:
    """Validate a parsed YAML mapping (see the module docstring for the schema).

    ``require_sweeps=False`` accepts an empty (or missing) ``sweeps`` list: a reproduce config whose
    numbers all come from its ``paper`` section's analyses.
    """
    _check_unknown(data, EXPERIMENT_KEYS, where)
    name = data.get("name", "experiment")
    if not isinstance(name, str) or not name or "/" in name:
        raise ConfigError(f"{where}.name must be a non-empty string without '/', got {name!r}")
    defaults = _SweepDefaults(
        seeds=_seeds(data.get("seeds", [0]), f"{where}.seeds"),
        failure_bound_deg=_positive(data.get("failure_bound_deg", 5.0), f"{where}.failure_bound_deg"),
        failure_hold_s=_positive(data.get("failure_hold_s", 2.0), f"{where}.failure_hold_s", allow_zero=True),
    )
    if "metrics" in data:
        check_metric_names(data["metrics"], f"{where}.metrics")
    if "summary_metrics" in data:
        check_metric_names(data["summary_metrics"], f"{where}.summary_metrics")
    raw_sweeps = data.get("sweeps", None if require_sweeps else [])
    if not isinstance(raw_sweeps, (list, tuple)) or (require_sweeps and not raw_sweeps):
        raise ConfigError(f"{where}.sweeps must be a non-empty list of sweeps (keys: {list(SWEEP_KEYS)})")
    sweeps = tuple(_sweep(s, i, defaults) for i, s in enumerate(raw_sweeps))
    metrics, summary = _metric_choices(data, sweeps, where)
    names = [s.name for s in sweeps]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ConfigError(f"{where}.sweeps: duplicate sweep name(s) {dup}")
    description = data.get("description", "")
    if not isinstance(description, str):
        raise ConfigError(f"{where}.description must be a string")
    paper = None
    if data.get("paper") is not None:
        paper = parse_paper_section(data["paper"], sweeps, where)
    return ExperimentConfig(sweeps=sweeps, name=name, description=description, metrics=metrics,
                            summary_metrics=summary, failure_bound_deg=defaults["failure_bound_deg"],
                            failure_hold_s=defaults["failure_hold_s"], paper=paper)


def load_config(path: str | Path) -> ExperimentConfig:
    """Read and validate a YAML experiment file (relative paths: :mod:`.config_paths`)."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"config file {path} does not exist")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise ConfigError(f"config file {path}: not valid YAML: {exc}") from exc
    if data is None:
        raise ConfigError(f"config file {path} is empty")
    return config_from_mapping(resolve_config_paths(data, repository_root(path)), where=f"config {path.name}")


def _seq(value: Any) -> list:
    return list(value) if isinstance(value, (list, tuple)) else [value]


def single_sweep_config(envs: Any, policies: Any, *, subjects: Any = None, tasks: Any = None, seeds: Any = 0,
                        model_subjects: Any = None, env_kwargs: Mapping[str, Any] | None = None,
                        ss_window: Sequence[float] | None = None, name: str = "evaluate",
                        **experiment: Any) -> ExperimentConfig:
    """An experiment of one sweep from plain arguments (each a value or a list; what the CLI builds).

    ``experiment`` takes the experiment-level keys (``metrics``, ``summary_metrics``,
    ``failure_bound_deg``, ``failure_hold_s``, ``description``).
    """
    sweep: dict[str, Any] = {"name": name, "envs": _seq(envs), "policies": _seq(policies),
                             "subjects": _seq(subjects), "tasks": _seq(tasks), "seeds": _seq(seeds),
                             "model_subjects": _seq(model_subjects), "env_kwargs": dict(env_kwargs or {})}
    if ss_window is not None:
        sweep["ss_window"] = list(ss_window)
    return config_from_mapping({"name": name, **experiment, "sweeps": [sweep]}, where="arguments")


__all__ = [
    "EXPERIMENT_KEYS", "SWEEP_KEYS", "ExperimentConfig", "SweepConfig", "config_from_mapping",
    "experiment_kinds", "load_config", "run_metrics", "single_sweep_config", "task_label",
]
