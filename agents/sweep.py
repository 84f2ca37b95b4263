"""Training beyond one run: configs x seeds (``fes-gym train-sweep``) and a hyperparameter search
(``fes-gym search``), each training run executed where an :mod:`fes_gym.evaluation.executors`
executor puts it (this process, ``--workers N`` local processes, or Ray tasks).

A training run writes its folder (the files of :mod:`agents.train`) under a temporary name,
``<name>.partial``, cleared when a run starts, and renames it to ``<name>`` when ``train_info.json``
is written: a folder without that suffix is finished, so a sweep or search started again after its
driver died skips the finished runs and retrains the others from scratch (a run retried after its
worker died restarts the same way). On a multi-node Ray cluster the output folder must be on a
filesystem every node sees.

The search is `Optuna <https://optuna.org>`_ ask-and-tell over a study kept in a journal file
(``study.journal``, Optuna's ``JournalFileBackend``) in the output folder, as RL Baselines3 Zoo
keeps its studies in shared storage. Chosen over Ray Tune because the study is one file that
survives the driver (reopening it resumes the search, no Ray needed to read it), the trials run as
the same training tasks as the sweep on any executor, and the extra adds no Tune dependencies.
Trials left running by a driver that died are recorded from their folder where it is finished, else
marked failed (``interrupted``) and their parameters queued again, so the search ends with
``n_trials`` trials that ran to the end (finished or raised).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import shlex
import shutil
import sys
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from fes_gym.errors import ConfigError
from fes_gym.evaluation import results as rs
from fes_gym.evaluation.executors import Executor, add_executor_options, executor_from_args
from fes_gym.validation import check_int, check_keys

PARTIAL = ".partial"
STUDY_FILE, SEARCH_FILE = "study.journal", "search.json"
SPACE_KEYS = ("low", "high", "log", "choices")


@dataclass(frozen=True)
class TrainJob:
    """One training run: the resolved config mapping and its final output folder."""

    config: Mapping[str, Any]
    out_dir: str
    command: str = ""


def finished_info(out_dir: str | Path) -> dict[str, Any] | None:
    """``train_info.json`` of a finished run folder, else ``None``."""
    from .train import INFO_FILE  # .train and .config import SB3 and torch: loaded on use, so the CLI starts light

    try:
        return json.loads((Path(out_dir) / INFO_FILE).read_text())
    except (OSError, json.JSONDecodeError):
        return None


def run_train_job(job: TrainJob) -> dict[str, Any]:
    """Train ``job`` into ``<out_dir>.partial``, rename it to ``out_dir``; returns its train info.

    A folder that is finished already (a retried task whose first attempt got that far) is kept.
    """
    from .train import INFO_FILE, train

    final = Path(job.out_dir)
    info = finished_info(final)
    if info is not None:
        return info
    partial = final.with_name(final.name + PARTIAL)
    shutil.rmtree(partial, ignore_errors=True)
    train(job.config, partial, progress=False, command=job.command)
    shutil.rmtree(final, ignore_errors=True)  # an unfinished leftover of another layout
    os.replace(partial, final)
    info = finished_info(final)
    assert info is not None, f"train wrote no {INFO_FILE} in {final}"
    return info


JobOutcome = tuple[int, dict[str, Any] | None, str]


def _run_jobs(jobs: Sequence[TrainJob], executor: Executor | None) -> Iterator[JobOutcome]:
    """Run ``jobs``; ``(index, train info or None, error text)`` as each finishes."""
    if executor is None:
        for i, job in enumerate(jobs):
            try:
                yield i, run_train_job(job), ""
            except Exception as exc:  # recorded; the other runs go on, as on the executors
                yield i, None, f"{type(exc).__name__}: {exc}"
        return
    for o in executor.imap_unordered(run_train_job, list(jobs)):
        yield o.index, o.value, "" if o.error is None else f"{type(o.error).__name__}: {o.error}"


# --- configs x seeds ------------------------------------------------------------------------
@dataclass
class SweepResult:
    """What :func:`train_sweep` did: run names trained now / finished before, and failures."""

    out_dir: Path
    ran: list[str] = field(default_factory=list)
    reused: list[str] = field(default_factory=list)
    failed: dict[str, str] = field(default_factory=dict)
    infos: dict[str, dict[str, Any]] = field(default_factory=dict)


def train_sweep(configs: Sequence[str | Path], seeds: Sequence[int], out_dir: str | Path, *,
                n_timesteps: int | None = None, executor: Executor | None = None,
                command: str = "") -> SweepResult:
    """Train every config at every seed into ``out_dir/<config stem>-seed<seed>``, skipping
    finished runs (see the module docstring); ``n_timesteps`` overrides the configs'."""
    from .config import TrainConfig, load_config
    from .train import CONFIG_FILE

    out = Path(out_dir)
    stems = [Path(c).stem for c in configs]
    if len(set(stems)) != len(stems):
        raise ConfigError(f"--config: file names must differ (they name the run folders), got {stems}")
    if not seeds:
        raise ConfigError("--seeds: give at least one seed")
    jobs: dict[str, TrainJob] = {}
    for path, stem in zip(configs, stems):
        base = load_config(path).to_dict()
        for seed in seeds:
            overrides = {"seed": check_int(seed, "--seeds", 0)}
            if n_timesteps is not None:
                overrides["n_timesteps"] = n_timesteps
            cfg = TrainConfig.from_mapping({**base, **overrides}).to_dict()
            jobs[f"{stem}-seed{seed}"] = TrainJob(cfg, str(out / f"{stem}-seed{seed}"), command)
    result = SweepResult(out)
    todo = []
    for name, job in jobs.items():
        info = finished_info(job.out_dir)
        if info is None:
            todo.append(name)
        elif load_config(Path(job.out_dir) / CONFIG_FILE).to_dict() != job.config:
            raise ConfigError(f"{job.out_dir} holds a finished run of another config; give another --out "
                              "or remove that folder")
        else:
            result.reused.append(name)
            result.infos[name] = info
    for i, info, error in _run_jobs([jobs[n] for n in todo], executor):
        if info is None:
            result.failed[todo[i]] = error
        else:
            result.ran.append(todo[i])
            result.infos[todo[i]] = info
    result.ran.sort(key=list(jobs).index)
    return result


# --- hyperparameter search ------------------------------------------------------------------
def load_space(space: str | Path | Mapping[str, Any]) -> dict[str, dict[str, Any]]:
    """A search space: hyperparameter -> ``{choices: [...]}`` or ``{low, high[, log]}`` (integers
    when both bounds are); from a YAML file or a mapping."""
    if not isinstance(space, Mapping):
        space = yaml.safe_load(Path(space).read_text()) or {}
    if not isinstance(space, Mapping) or not space:
        raise ConfigError(f"search space must map hyperparameters to ranges, got {space!r}")
    out = {}
    for key, dist in space.items():
        where = f"search space {key!r}"
        dist = check_keys(dist, where, SPACE_KEYS)
        if "choices" in dist:
            if set(dist) != {"choices"} or not isinstance(dist["choices"], list) or not dist["choices"]:
                raise ConfigError(f"{where}: choices must be a non-empty list, alone")
        elif not {"low", "high"} <= set(dist) or not dist["low"] < dist["high"]:
            raise ConfigError(f"{where}: needs low < high (numbers), or choices: [...], got {dist!r}")
        out[str(key)] = dict(dist)
    return out


def _suggest(trial: Any, space: Mapping[str, Mapping[str, Any]]) -> dict[str, Any]:
    params = {}
    for key, dist in space.items():
        if "choices" in dist:
            params[key] = trial.suggest_categorical(key, dist["choices"])
        elif isinstance(dist["low"], int) and isinstance(dist["high"], int):
            params[key] = trial.suggest_int(key, dist["low"], dist["high"], log=bool(dist.get("log", False)))
        else:
            params[key] = trial.suggest_float(key, float(dist["low"]), float(dist["high"]),
                                              log=bool(dist.get("log", False)))
    return params


@dataclass
class SearchResult:
    """The study after :func:`search`: trials run now, and the best one."""

    out_dir: Path
    ran: list[int]
    best_params: dict[str, Any] | None
    best_value: float | None
    n_finished: int


def _study(out: Path, seed: int) -> Any:
    try:
        import optuna
        from optuna.storages import JournalStorage
        from optuna.storages.journal import JournalFileBackend
    except ImportError as exc:
        raise ConfigError("fes-gym search needs Optuna: pip install 'fes-gym[distributed]'") from exc
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    out.mkdir(parents=True, exist_ok=True)
    storage = JournalStorage(JournalFileBackend(str(out / STUDY_FILE)))
    return optuna.create_study(study_name="search", storage=storage, load_if_exists=True, direction="maximize",
                               sampler=optuna.samplers.TPESampler(seed=seed))


def _tell(study: Any, number: int, info: Mapping[str, Any]) -> None:
    """Record a finished trial: its objective, the held-out reward of the final evaluation."""
    from optuna.trial import TrialState

    value = float(info["final_evaluation"]["mean_reward"])
    study.tell(number, value if math.isfinite(value) else None,
               state=TrialState.COMPLETE if math.isfinite(value) else TrialState.FAIL)


def search(config: str | Path, space: str | Path | Mapping[str, Any], n_trials: int, out_dir: str | Path, *,
           seed: int = 0, n_timesteps: int | None = None, executor: Executor | None = None,
           command: str = "") -> SearchResult:
    """Search ``space`` for the config's hyperparameters that maximize the held-out reward of the
    final evaluation (``train_info.json``), until ``n_trials`` trials ran to the end; resumes the
    study in ``out_dir`` (see the module docstring). Trial ``k`` trains into ``out_dir/trial_k``;
    ``executor.slots`` trials run at once. ``search.json``: every trial and the best."""
    from optuna.trial import TrialState

    from .config import TrainConfig, load_config

    n_trials = check_int(n_trials, "--trials", 1)
    space = load_space(space)
    base = load_config(config).to_dict()
    if n_timesteps is not None:
        base["n_timesteps"] = n_timesteps
    out = Path(out_dir)
    study = _study(out, seed)
    for stale in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):  # its driver died
        info = finished_info(out / f"trial_{stale.number}")
        if info is not None:  # it finished before the driver could record it
            _tell(study, stale.number, info)
            continue
        study.set_user_attr(f"interrupted_{stale.number}", True)
        study.tell(stale.number, state=TrialState.FAIL)
        study.enqueue_trial(stale.params)
        shutil.rmtree(out / f"trial_{stale.number}{PARTIAL}", ignore_errors=True)

    def ran_to_end() -> int:
        interrupted = study.user_attrs
        return sum(t.state == TrialState.COMPLETE
                   or (t.state == TrialState.FAIL and f"interrupted_{t.number}" not in interrupted)
                   for t in study.get_trials(deepcopy=False))

    slots = executor.slots if executor is not None else 1
    ran: list[int] = []
    while (left := n_trials - ran_to_end()) > 0:
        trials, jobs = [], []
        for _ in range(min(left, slots)):
            trial = study.ask()
            params = _suggest(trial, space)
            cfg = TrainConfig.from_mapping({**base, **params}).to_dict()
            trials.append(trial)
            jobs.append(TrainJob(cfg, str(out / f"trial_{trial.number}"), command))
        for i, info, error in _run_jobs(jobs, executor):
            if info is None:
                trials[i].set_user_attr("error", error)
                study.tell(trials[i], state=TrialState.FAIL)
            else:
                _tell(study, trials[i].number, info)
            ran.append(trials[i].number)
    complete = study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
    best = max(complete, key=lambda t: t.value) if complete else None
    rs.write_json(out / SEARCH_FILE, {
        "objective": "final_evaluation.mean_reward (held-out subjects), maximized",
        "space": space, "best": None if best is None else {"trial": best.number, "value": best.value,
                                                            "params": best.params},
        "trials": [{"trial": t.number, "state": t.state.name, "value": t.value, "params": t.params,
                    "error": t.user_attrs.get("error")} for t in study.get_trials(deepcopy=False)]})
    return SearchResult(out, sorted(ran), None if best is None else dict(best.params),
                        None if best is None else float(best.value), ran_to_end())


# --- command line ---------------------------------------------------------------------------
def add_sweep_parsers(subparsers: Any) -> None:
    """Add ``train-sweep`` and ``search`` to the ``fes-gym`` sub-commands."""
    from .cli import config_path

    p = subparsers.add_parser("train-sweep", help="train configs x seeds (finished runs are skipped)",
                              description="Train every config at every seed into OUT/<config>-seed<seed>; a "
                                          "rerun skips finished runs. See agents.sweep.")
    p.add_argument("--config", required=True, nargs="+", type=Path, help="training configs (YAML)")
    p.add_argument("--seeds", required=True, nargs="+", type=int, help="training seeds")
    p.add_argument("--out", type=Path, default=Path("runs") / "sweep", help="output folder (default runs/sweep)")
    p.add_argument("--n-timesteps", type=int, default=None, help="override the configs' n_timesteps")
    add_executor_options(p)

    def sweep_main(args: argparse.Namespace) -> int:
        with executor_from_args(args) as executor:
            res = train_sweep([config_path(c) for c in args.config], args.seeds, args.out,
                              n_timesteps=args.n_timesteps, executor=executor, command=shlex.join(sys.argv))
        for name, error in res.failed.items():
            print(f"failed {name}: {error}")
        print(f"{len(res.ran)} runs trained, {len(res.reused)} finished before; in {res.out_dir}")
        return 1 if res.failed else 0

    p.set_defaults(func=sweep_main)

    p = subparsers.add_parser("search", help="Optuna hyperparameter search of a training config (resumable)",
                              description="Search hyperparameters of a training config for the best held-out "
                                          "reward; the study lives in OUT/study.journal, a rerun resumes it. "
                                          "See agents.sweep.")
    p.add_argument("--config", required=True, type=Path, help="training config (YAML)")
    p.add_argument("--space", required=True, type=Path,
                   help="YAML: hyperparameter -> {low, high[, log]} or {choices: [...]}")
    p.add_argument("--trials", required=True, type=int, help="trials that run to the end, in all")
    p.add_argument("--out", type=Path, default=Path("runs") / "search", help="output folder (default runs/search)")
    p.add_argument("--seed", type=int, default=0, help="sampler seed (default 0)")
    p.add_argument("--n-timesteps", type=int, default=None, help="override the config's n_timesteps")
    add_executor_options(p)

    def search_main(args: argparse.Namespace) -> int:
        with executor_from_args(args) as executor:
            res = search(config_path(args.config), args.space, args.trials, args.out, seed=args.seed,
                         n_timesteps=args.n_timesteps, executor=executor, command=shlex.join(sys.argv))
        print(f"{len(res.ran)} trials run now, {res.n_finished} in all; best {res.best_value} with "
              f"{res.best_params} -> {res.out_dir / SEARCH_FILE}")
        return 0

    p.set_defaults(func=search_main)
