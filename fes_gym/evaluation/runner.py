"""The runner: plan the runs of an experiment, run each episode, store and resume results.

One run is one episode of one policy on one env, subject, task and seed (and, for model-based
policies, one model subject). :func:`run_experiment` plans every run of a config, skips the ones
finished by an earlier call (same spec: their ``metrics.json`` exists; metrics are recomputed from
the stored trajectory if only the metric choices changed), runs the others with a progress bar and
writes the experiment's results, plots and summary.
"""

from __future__ import annotations

import json
import math
import random
import sys
import time
import traceback
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import gymnasium as gym
import numpy as np

from ..errors import ConfigError
from . import results as rs
from .config import ExperimentConfig, experiment_kinds, load_config, run_metrics, task_label
from .config_paths import shipped_path
from .executors import Executor
from .metric_common import MetricParams
from .metrics import compute_metrics, env_metric_kind, env_plant, metric_conventions, with_kind
from .policies import PolicySpec, build_policy, inapplicable_reason, make_model, policy_class, unavailable_reason

if TYPE_CHECKING:
    from ..envs import EnvDescription

Log = Callable[[str], None]


def default_log(msg: str) -> None:
    """Write a harness message to stderr without breaking the progress bars."""
    from tqdm import tqdm

    tqdm.write(msg, file=sys.stderr)


@dataclass(frozen=True)
class RunSpec:
    """Everything that determines one episode (and the metric choices applied to it).

    ``subject``/``task``/``model_subject`` are the config values (``None``: env default / same as the
    plant); ``subject_id``, ``task_name`` and ``model_subject_id`` are the resolved names results use.
    ``metrics`` are the experiment's metrics of the env's ``metric_kind`` (knee, cycle, split_cycle).
    """

    sweep: str
    env_id: str
    env_kwargs: Mapping[str, Any]
    subject: str | None
    subject_id: str
    task: Any
    task_name: str
    policy: PolicySpec
    model_subject: str | None
    model_subject_id: str | None
    model_kwargs: Mapping[str, Any]
    seed: int
    metric_params: MetricParams
    metrics: tuple[str, ...]
    metric_kind: str

    @property
    def run_id(self) -> str:
        """Folder name under ``runs/``: readable and unique within an experiment."""
        parts = [self.sweep, self.env_id.split("/")[-1], self.task_name, self.subject_id, self.policy.label]
        if self.model_subject_id is not None:
            parts.append(f"model-{self.model_subject_id}")
        parts.append(f"seed{self.seed}")
        return "__".join(rs.slug(p) for p in parts)

    def sim_spec(self) -> dict[str, Any]:
        """The fields that determine the simulated episode (compared on resume)."""
        return rs.jsonable({
            "sweep": self.sweep, "env": self.env_id, "env_kwargs": dict(self.env_kwargs),
            "subject": self.subject, "task": self.task, "policy": self.policy.to_dict(),
            "model_subject": self.model_subject, "model_kwargs": dict(self.model_kwargs), "seed": self.seed,
        })


@dataclass
class Plan:
    """The runs of an experiment, plus the policies skipped (not importable, not applicable)."""

    runs: list[RunSpec]
    skipped: list[dict[str, Any]]
    envs: EnvCache


class EnvCache:
    """One env per (env id, subject, task, env kwargs), reused across policies and seeds.

    Reuse is safe: ``reset(seed=...)`` restores the initial state and reseeds the env.
    """

    def __init__(self) -> None:
        self._envs: dict[str, gym.Env] = {}

    @staticmethod
    def _key(env_id: str, subject: Any, task: Any, env_kwargs: Mapping[str, Any]) -> str:
        return json.dumps(rs.jsonable([env_id, subject, task, dict(env_kwargs)]), sort_keys=True)

    def get(self, env_id: str, subject: Any, task: Any, env_kwargs: Mapping[str, Any], where: str = "") -> gym.Env:
        key = self._key(env_id, subject, task, env_kwargs)
        if key not in self._envs:
            kwargs = dict(env_kwargs)
            if subject is not None:
                kwargs["subject"] = subject
            if task is not None:
                kwargs["task"] = task
            try:
                self._envs[key] = gym.make(env_id, **kwargs)
            except (ValueError, TypeError) as exc:
                raise ConfigError(f"{where}: env {env_id!r} rejects this setup: {exc}") from exc
        return self._envs[key]

    def close(self) -> None:
        for env in self._envs.values():
            env.close()
        self._envs.clear()


def _env_description(env: gym.Env) -> EnvDescription:
    """The description a policy is reset with: that of the fes_gym env under ``gym.make``'s wrappers."""
    from ..envs import PlantEnv  # imported already: ``env`` is one of its envs

    base = env.unwrapped
    assert isinstance(base, PlantEnv), f"{type(base).__name__} is not a fes_gym env"
    return base.description


def _subject_id(subject: Any) -> str:
    return str(getattr(subject, "id", subject))


def metric_params_for(task: Any, dt: float, ss_window: Sequence[float] | None = None,
                      failure_bound_deg: float = 5.0, failure_hold_s: float = 2.0) -> tuple[MetricParams, bool]:
    """The metric parameters of an episode of ``task`` (control period ``dt``), and whether its
    steady-state window is reached.

    The window is ``ss_window`` (default: the task's), its end clipped to the episode's duration
    so that the window actually evaluated is stated; a window starting at or after the end is kept
    as given, and an empty one (a task whose window was cut to a shorter episode) becomes
    ``[duration + dt, inf)``: no sample lies in either, so the window metrics are ``None``.
    """
    start, end = ss_window or tuple(getattr(task, "ss_window", (0.0, math.inf)))
    duration = float(getattr(task, "duration", end))
    reached = start < duration
    if reached:
        end = min(end, duration)
    elif not end > start:
        start, end = max(start, duration) + dt, math.inf
    return MetricParams(ss_window=(start, end), failure_bound_deg=failure_bound_deg,
                        failure_hold_s=failure_hold_s), reached


def plan(config: ExperimentConfig, log: Log = default_log, envs: EnvCache | None = None) -> Plan:
    """Expand the sweeps into runs, validating every env setup (raises :class:`ConfigError`).

    A policy whose module cannot be imported yet is skipped (recorded with the reason), as is a
    policy on an env it does not run on (:func:`~.policies.inapplicable_reason`, asked with the
    env's description before any run); a policy that runs on none of its sweep's envs is a config
    error.
    """
    from ..subjects import load_subject

    envs = envs or EnvCache()
    runs: list[RunSpec] = []
    skipped: list[dict[str, Any]] = []
    for sw in config.sweeps:
        where = f"sweep {sw.name!r}"
        available: dict[str, Any] = {}  # label -> the class (or, for prefixed specs, an instance) to ask
        specs: list[PolicySpec] = []
        for spec in sw.policies:
            reason = unavailable_reason(spec)
            if reason is not None:
                skipped.append({"sweep": sw.name, "policy": spec.label, "reason": reason})
                log(f"[fes-gym] skipping {spec.label!r} in {where}: {reason}")
                continue
            cls = policy_class(spec)
            available[spec.label] = cls if cls is not None else build_policy(spec)
            specs.append(spec)
        reasons: dict[str, dict[str, str]] = {spec.label: {} for spec in specs}  # label -> env -> why not
        for env_id in sw.envs:
            kind = env_metric_kind(env_id)
            for subject in sw.subjects:
                for task in sw.tasks:
                    env = envs.get(env_id, subject, task, sw.env_kwargs, where)
                    env.reset(seed=0)
                    desc = _env_description(env)
                    task_obj = desc.task
                    params, reached = metric_params_for(task_obj, float(desc.dt), sw.ss_window,
                                                        sw.failure_bound_deg, sw.failure_hold_s)
                    if not reached:
                        log(f"[fes-gym] {where}: steady-state window {list(params.ss_window)} s lies beyond the "
                            f"{float(getattr(task_obj, 'duration', 0.0)):g} s episode of "
                            f"{getattr(task_obj, 'name', task)!r}; its window metrics will be None "
                            "(set the sweep's ss_window)")
                    for spec in specs:
                        policy = available[spec.label]
                        reason = inapplicable_reason(policy, env_id, desc)
                        if reason is not None:
                            reasons[spec.label].setdefault(env_id, reason)
                            continue
                        model_based = bool(getattr(policy, "model_based", False))
                        for model_subject in (sw.model_subjects if model_based else (None,)):
                            for seed in sw.seeds:
                                runs.append(RunSpec(
                                    sweep=sw.name, env_id=env_id, env_kwargs=dict(sw.env_kwargs),
                                    subject=subject, subject_id=_subject_id(desc.subject), task=task,
                                    task_name=task_label(task) or str(getattr(task_obj, "name", "default")),
                                    policy=spec, model_subject=model_subject,
                                    model_subject_id=(load_subject(model_subject).id
                                                      if model_subject is not None else None),
                                    model_kwargs=dict(sw.model_kwargs), seed=seed, metric_params=params,
                                    metrics=run_metrics(config.metrics, kind), metric_kind=kind))
        for spec in specs:
            why = reasons[spec.label]
            if not any(r.sweep == sw.name and r.policy.label == spec.label for r in runs):
                raise ConfigError(f"{where}: policy {spec.label!r} applies to none of {list(sw.envs)}: "
                                  + "; ".join(f"{env}: {text}" for env, text in why.items()))
            for env_id, reason in why.items():
                skipped.append({"sweep": sw.name, "policy": spec.label, "env": env_id, "reason": reason})
                log(f"[fes-gym] skipping {spec.label!r} on {env_id} in {where}: {reason}")
    ids = [r.run_id for r in runs]
    dup = sorted({i for i in ids if ids.count(i) > 1})
    if dup:
        raise ConfigError(f"runs with identical names {dup[:3]}: give the policies distinct labels")
    return Plan(runs=runs, skipped=skipped, envs=envs)


# --- one episode ----------------------------------------------------------------------------------
def _is_number(v: Any) -> bool:
    if isinstance(v, (bool, int, float, np.number, np.bool_)):
        return True
    return isinstance(v, np.ndarray) and v.dtype.kind in "biuf"


def _stack_infos(infos: Sequence[Mapping[str, Any]]) -> dict[str, np.ndarray]:
    """Every numeric info key over time (missing samples as NaN; ragged arrays left out)."""
    keys = dict.fromkeys(k for info in infos for k, v in info.items() if _is_number(v))
    out = {}
    for key in keys:
        values = [info.get(key) for info in infos]
        try:
            out[key] = np.array([v if _is_number(v) else np.nan for v in values], dtype=float)
        except ValueError:  # per-sample arrays of different shapes
            continue
    return out


def _policy_stats(policy: Any) -> dict[str, Any]:
    stats = getattr(policy, "stats", {})
    stats = stats() if callable(stats) else stats
    return dict(stats or {})


def run_episode(env: gym.Env, policy: Any, seed: int, model: Any = None,
                model_factory: Callable[[Any], Any] | None = None,
                on_step: Callable[[], None] | None = None) -> tuple[dict[str, Any], dict[str, Any]]:
    """Run one episode; returns ``(trajectory, extras)``.

    The policy is reset with the env's description after ``env.reset(seed=seed)`` and with
    ``model``, or ``model_factory(description)`` if given (built after the reset, so it sees the
    episode's description). The trajectory follows :mod:`fes_gym.evaluation.metrics`; each
    ``policy.act`` call is timed (``act_ms``) and ``policy.stats["solve_ms"]``, if the policy
    reports it, is stored as ``solve_ms``. ``extras`` holds the termination reason and the
    policy's scalar and mapping stats (array stats go to the trajectory as ``stats__<key>``).
    """
    obs, info = env.reset(seed=seed)
    description = _env_description(env)
    if model_factory is not None:
        model = model_factory(description)
    policy.reset(description, model)
    infos, actions, rewards, act_ns = [info], [], [], []
    terminated = truncated = False
    while not (terminated or truncated):
        t0 = time.perf_counter_ns()
        action = policy.act(obs, info)
        act_ns.append(time.perf_counter_ns() - t0)
        obs, reward, terminated, truncated, info = env.step(action)
        infos.append(info)
        actions.append(np.asarray(action, dtype=float))
        rewards.append(float(reward))
        if on_step is not None:
            on_step()
    traj: dict[str, Any] = _stack_infos(infos)
    dt = float(description.dt)
    traj.setdefault("time", np.arange(len(infos)) * dt)
    traj.update(action=np.array(actions), reward=np.array(rewards), act_ms=np.array(act_ns) / 1e6,
                dt=dt, terminated=bool(terminated), truncated=bool(truncated))
    extras: dict[str, Any] = {"termination_reason": info.get("termination_reason"), "policy_stats": {}}
    for key, value in _policy_stats(policy).items():
        if isinstance(value, Mapping):  # e.g. counts per limit: kept in metrics.json
            extras["policy_stats"][key] = rs.jsonable(value)
            continue
        arr = np.asarray(value)
        if key == "solve_ms":
            traj["solve_ms"] = arr.astype(float).ravel()
        elif arr.ndim == 0 and _is_number(arr):
            extras["policy_stats"][key] = arr.item()
        elif arr.dtype.kind in "biufU":  # numeric or text traces (e.g. controller modes)
            traj[f"stats__{key}"] = arr
    return traj, extras


def _record(spec: RunSpec, traj: Mapping[str, Any], extras: Mapping[str, Any], wall_s: float) -> dict[str, Any]:
    return {
        "run_id": spec.run_id, "spec": spec.sim_spec(), "plant": env_plant(spec.env_id),
        "metric_kind": spec.metric_kind, "metric_params": spec.metric_params.to_dict(),
        "subject": spec.subject_id, "model_subject": spec.model_subject_id, "task": spec.task_name,
        "metrics": compute_metrics(traj, spec.metric_params, spec.metrics, kind=spec.metric_kind),
        "termination_reason": extras.get("termination_reason"), "policy_stats": extras.get("policy_stats", {}),
        "steps": int(len(traj["reward"])), "wall_s": wall_s,
    }


def simulate_run(spec: RunSpec, envs: EnvCache,
                 on_step: Callable[[], None] | None = None) -> tuple[dict[str, Any], dict[str, Any]]:
    """Run the episode of ``spec``; returns its trajectory and record (nothing is written)."""
    env = envs.get(spec.env_id, spec.subject, spec.task, spec.env_kwargs)
    # Controllers that draw from the global RNGs (e.g. random NN weights) become reproducible.
    random.seed(spec.seed)
    np.random.seed(spec.seed)
    t0 = time.perf_counter()
    policy = build_policy(spec.policy)
    reason = inapplicable_reason(policy, spec.env_id, _env_description(env))
    if reason is not None:
        raise ConfigError(f"policy {spec.policy.label!r} does not run on {spec.env_id!r}: {reason}")
    factory = None
    if getattr(policy, "model_based", False):
        def factory(desc: Any) -> Any:
            return make_model(spec.env_id, spec.model_subject or desc.subject, desc, spec.env_kwargs,
                              spec.model_kwargs)
    traj, extras = run_episode(env, policy, spec.seed, model_factory=factory, on_step=on_step)
    traj = with_kind(traj, spec.env_id)
    return traj, rs.jsonable(_record(spec, traj, extras, time.perf_counter() - t0))


def write_run(run_dir: Path, traj: Mapping[str, Any], record: Mapping[str, Any]) -> None:
    """Store a finished run: the trajectory first, then ``metrics.json``, which marks it finished."""
    rs.save_trajectory(run_dir / rs.TRAJECTORY_FILE, traj)
    rs.write_json(run_dir / rs.RECORD_FILE, record)


def execute_run(spec: RunSpec, envs: EnvCache, run_dir: Path,
                on_step: Callable[[], None] | None = None) -> dict[str, Any]:
    """Run ``spec`` and write its trajectory and metrics; returns the record."""
    traj, record = simulate_run(spec, envs, on_step)
    write_run(run_dir, traj, record)
    return record


_WORKER_ENVS = EnvCache()
"""The envs of a worker process (:func:`simulate_in_worker`), reused across the runs it is given."""


def simulate_in_worker(spec: RunSpec) -> tuple[dict[str, Any], dict[str, Any]]:
    """:func:`simulate_run` in an executor's worker process (the driver writes the files)."""
    return simulate_run(spec, _WORKER_ENVS)


# --- an experiment --------------------------------------------------------------------------------
@dataclass
class ExperimentResult:
    """What :func:`run_experiment` did and wrote.

    Attributes:
        config: the experiment that ran.
        out_dir: the experiment folder.
        records: one record per finished run (the contents of its ``metrics.json``).
        ran, reused: run ids simulated now / taken from an earlier call.
        skipped: policies not run, with the reason.
        failed: runs that raised (only with ``keep_going``), with the error.
        files: the aggregate files written (results, summary, plots).
    """

    config: ExperimentConfig
    out_dir: Path
    records: list[dict[str, Any]]
    ran: list[str] = field(default_factory=list)
    reused: list[str] = field(default_factory=list)
    skipped: list[dict[str, Any]] = field(default_factory=list)
    failed: list[dict[str, Any]] = field(default_factory=list)
    files: dict[str, Any] = field(default_factory=dict)

    @property
    def summary_path(self) -> Path:
        return self.out_dir / "summary.md"


def conventions(config: ExperimentConfig) -> dict[str, Any]:
    """The stated sample and aggregation conventions (written to results.json and summary.md).

    Besides the common ones, each metric kind of the experiment adds the ``METRIC_CONVENTIONS``
    of its metric table's module (:func:`~.metrics.metric_conventions`).
    """
    out: dict[str, Any] = {
        "samples": "metrics use the step samples k = 1..N (state after each action; reset sample excluded)",
        "integrals": "rectangle rule: dt * sum_{k=1..N} x_k"}
    for kind in experiment_kinds(config.sweeps):
        out.update(metric_conventions(kind))
    if "time_to_failure_s" in config.metrics:
        out["time_to_failure"] += (f"; experiment default {config.failure_bound_deg} deg for "
                                   f"{config.failure_hold_s} s")
    out["solve_ms"] = "from policy.stats['solve_ms'] (optimizing controllers only); act_ms times policy.act"
    out["aggregation"] = "mean +/- sample std (ddof = 1) over seeds"
    return out


def _load_or_reuse(spec: RunSpec, run_dir: Path, force: bool) -> dict[str, Any] | None:
    """The finished record for ``spec`` if an earlier call ran the same episode, else ``None``."""
    if force:
        return None
    record = rs.read_record(run_dir)
    if record is None or record.get("spec") != spec.sim_spec():
        return None
    params = spec.metric_params.to_dict()
    kinds = {"plant": env_plant(spec.env_id), "metric_kind": spec.metric_kind}
    if record.get("metric_params") != rs.jsonable(params) or list(record.get("metrics", {})) != list(spec.metrics):
        # Same episode, other metric choices: recompute from the stored trajectory.
        traj = rs.load_trajectory(run_dir)
        record["metric_params"] = params
        record["metrics"] = compute_metrics(traj, spec.metric_params, spec.metrics, kind=spec.metric_kind)
        rs.write_json(run_dir / rs.RECORD_FILE, {**record, **kinds})
    elif any(record.get(k) != v for k, v in kinds.items()):  # stored before runs carried their kinds
        rs.write_json(run_dir / rs.RECORD_FILE, {**record, **kinds})
    return rs.jsonable({**record, **kinds})


def run_experiment(config: ExperimentConfig | str | Path, out_dir: str | Path, *, force: bool = False,
                   keep_going: bool = False, progress: bool = True, plots: bool = True,
                   log: Log = default_log, executor: Executor | None = None) -> ExperimentResult:
    """Run (or resume) every run of ``config`` and write results, summary and plots under ``out_dir``.

    Args:
        config: an :class:`ExperimentConfig` or a path to a YAML file.
        out_dir: experiment folder (created).
        force: rerun finished runs instead of reusing them.
        keep_going: record a run that raises under ``failed`` and go on; by default the error
            propagates (finished runs keep their files, a rerun resumes after them).
        progress: show tqdm progress bars (runs, and in this process the steps of the current run).
        plots: write the PNG figures.
        log: where skip and failure messages go (stderr by default).
        executor: where the runs not finished yet execute (:mod:`.executors`: local worker
            processes, Ray tasks); ``None`` runs them here, one after the other. Each finished run
            is written by this process as it arrives, to the same files, and the records keep the
            plan's order, so the results are those of the serial path.
    """
    from tqdm import tqdm

    if not isinstance(config, ExperimentConfig):
        config = load_config(config)
    out_dir = Path(out_dir)
    the_plan = plan(config, log)
    runs = the_plan.runs
    result = ExperimentResult(config=config, out_dir=out_dir, records=[], skipped=the_plan.skipped)
    records: dict[int, dict[str, Any]] = {}
    failed: dict[int, dict[str, Any]] = {}
    ran: set[int] = set()

    def fail(i: int, exc: BaseException, trace: str) -> None:
        if not keep_going:
            raise exc
        failed[i] = {"run_id": runs[i].run_id, "error": f"{type(exc).__name__}: {exc}", "traceback": trace}
        log(f"[fes-gym] run {runs[i].run_id} failed: {type(exc).__name__}: {exc}")

    try:
        with tqdm(total=len(runs), desc=config.name, unit="run", disable=not progress, file=sys.stderr) as bar:
            todo = []
            for i, spec in enumerate(runs):
                record = _load_or_reuse(spec, out_dir / "runs" / spec.run_id, force)
                if record is None:
                    todo.append(i)
                else:
                    records[i] = record
                    bar.update()
            if executor is None:
                for i in todo:
                    spec = runs[i]
                    bar.set_postfix_str(spec.run_id, refresh=True)
                    env = the_plan.envs.get(spec.env_id, spec.subject, spec.task, spec.env_kwargs)
                    desc = _env_description(env)
                    total = int(round(getattr(desc.task, "duration", 0.0) / desc.dt)) or None
                    with tqdm(total=total, unit="step", leave=False, disable=not progress, file=sys.stderr) as steps:
                        try:
                            records[i] = execute_run(spec, the_plan.envs, out_dir / "runs" / spec.run_id,
                                                     on_step=lambda: steps.update())
                            ran.add(i)
                        except Exception as exc:
                            fail(i, exc, traceback.format_exc(limit=5))
                    bar.update()
            else:
                the_plan.envs.close()  # the workers build their own
                for outcome in executor.imap_unordered(simulate_in_worker, [runs[i] for i in todo]):
                    i = todo[outcome.index]
                    if outcome.error is not None:
                        fail(i, outcome.error, outcome.trace)
                    else:
                        traj, records[i] = outcome.value
                        write_run(out_dir / "runs" / runs[i].run_id, traj, records[i])
                        ran.add(i)
                    bar.set_postfix_str(runs[i].run_id, refresh=False)
                    bar.update()
    finally:
        the_plan.envs.close()
    result.records = [records[i] for i in sorted(records)]
    result.ran = [runs[i].run_id for i in sorted(ran)]
    result.reused = [runs[i].run_id for i in sorted(records) if i not in ran]
    result.failed = [failed[i] for i in sorted(failed)]
    _write_outputs(result, plots)
    return result


def _write_outputs(result: ExperimentResult, plots: bool) -> None:
    from .report import write_summary

    config, out = result.config, result.out_dir
    rs.write_results(out, config=config.to_dict(), conventions=conventions(config), records=result.records,
                     metric_names=config.metrics, skipped=result.skipped, failed=result.failed)
    result.files = {"results_json": out / "results.json", "results_csv": out / "results.csv"}
    figures: list[Path] = []
    if plots and result.records:
        from .allocation_front import plot_fronts
        from .plots import plot_experiment, plot_populations

        figures = plot_experiment(out, result.records) + plot_fronts(out, result.records)
        if config.summary_metrics:
            figures += plot_populations(out, result.records, config.summary_metrics[0])
    result.files["plots"] = figures
    result.files["summary"] = write_summary(out, config, result, figures, conventions(config))


# --- the benchmark --------------------------------------------------------------------------------
BENCHMARK_CONFIG = "configs/benchmark.yaml"


def default_benchmark_config() -> Path:
    """``configs/benchmark.yaml`` in the working directory, else in the fes-gym source tree."""
    return shipped_path(BENCHMARK_CONFIG, directory=False, flag="--config FILE")


def run_benchmark(out_dir: str | Path | None = None, config: str | Path | None = None, *,
                  quick: bool = False, force: bool = False, progress: bool = True,
                  log: Log = default_log, executor: Executor | None = None) -> ExperimentResult:
    """Run the paper-controller benchmark (``configs/benchmark.yaml``) and write its report.

    ``quick`` applies each sweep's ``quick`` overrides (shorter episodes). Runs that raise are
    recorded as failed rather than stopping the report; controllers not importable yet are skipped.
    Default folder: ``results/benchmark`` (``results/benchmark-quick`` with ``quick``). ``executor``:
    as for :func:`run_experiment`.
    """
    cfg = load_config(config or default_benchmark_config())
    if quick:
        cfg = cfg.quick()
    out = Path(out_dir) if out_dir is not None else Path("results") / (f"{cfg.name}-quick" if quick else cfg.name)
    return run_experiment(cfg, out, force=force, keep_going=True, progress=progress, log=log, executor=executor)


def evaluate(envs: Any, policies: Any, out_dir: str | Path, *, subjects: Any = None, tasks: Any = None,
             seeds: Any = 0, model_subjects: Any = None, env_kwargs: Mapping[str, Any] | None = None,
             ss_window: Sequence[float] | None = None, name: str = "evaluate", force: bool = False,
             keep_going: bool = False, progress: bool = True, plots: bool = True, log: Log = default_log,
             executor: Executor | None = None, **experiment: Any) -> ExperimentResult:
    """Evaluate ``policies x envs x subjects x tasks x seeds x model_subjects`` (each a value or a list).

    The Python twin of ``fes-gym evaluate``; see :func:`~fes_gym.evaluation.config.single_sweep_config`
    and :func:`run_experiment` for the arguments.
    """
    from .config import single_sweep_config

    cfg = single_sweep_config(envs, policies, subjects=subjects, tasks=tasks, seeds=seeds,
                              model_subjects=model_subjects, env_kwargs=env_kwargs, ss_window=ss_window,
                              name=name, **experiment)
    return run_experiment(cfg, out_dir, force=force, keep_going=keep_going, progress=progress, plots=plots, log=log,
                          executor=executor)
