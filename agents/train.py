"""Train an SB3 agent on a registered fes-gym env from a :mod:`agents.config` YAML file.

Output folder (``out_dir``):

| file | content |
|---|---|
| ``model.zip`` | the final SB3 model |
| ``vecnormalize.pkl`` | observation/reward normalization statistics (when ``normalize`` is on) |
| ``config.yaml`` | the resolved configuration (defaults filled, CLI overrides applied) |
| ``progress.csv`` | SB3 logger: rollout and training statistics, ``eval/*`` rows |
| ``monitor.csv`` | one row per training episode (return, length, wall time) |
| ``eval.csv`` | held-out evaluations: reward, the harness's headline metrics of the env (knee: angle errors in deg, ...; cycle: cadence in RPM, power in W, ...), commanded FES share, terminations |
| ``training_curves.png`` | episode return and held-out reward and first headline metric over timesteps |
| ``best_model.zip``, ``best_vecnormalize.pkl`` | the model with the best held-out reward |
| ``checkpoints/`` | periodic checkpoints (``checkpoint_freq``), with normalization and replay buffer |
| ``train_info.json`` | command, seed, wall time of ``learn`` (periodic evaluations included), timesteps, throughput, versions, final evaluation |

Domain randomization: ``domain_randomization.subjects`` builds a
:class:`fes_gym.subjects.SubjectSampler` (a new virtual subject every episode) or, with
``choice``, a :class:`SubjectChoice` (one of the listed riders per episode), and
``domain_randomization.initial_fatigue`` draws ``mu0`` per episode. Held-out evaluation runs one
deterministic episode per subject of :func:`fes_gym.subjects.held_out_subjects` (or the listed
``evaluation.subjects``; for ``choice`` the listed riders) at ``evaluation.initial_fatigue``, on
``env_kwargs`` (training episodes also apply ``train_env_kwargs``, e.g. a shorter duration).
"""

from __future__ import annotations

import copy
import csv
import importlib.util
import json
import math
import platform
import re
import shlex
import subprocess
import sys
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import yaml
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback, CallbackList, CheckpointCallback
from stable_baselines3.common.logger import configure
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from stable_baselines3.common.utils import set_random_seed
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper, VecMonitor, VecNormalize

from fes_gym.errors import ConfigError
from fes_gym.evaluation.metrics import compute_metrics, env_metric_kind, headline_metrics
from fes_gym.evaluation.runner import metric_params_for
from fes_gym.subjects import SubjectSampler, held_out_subjects, load_subject

from .config import CHOICE_KEY, TrainConfig, algo_class, load_config
from .vec_env import FesSB3VecEnv

if TYPE_CHECKING:
    from tqdm import tqdm

MODEL_FILE, VECNORM_FILE, CONFIG_FILE, INFO_FILE = "model.zip", "vecnormalize.pkl", "config.yaml", "train_info.json"
REPLAY_FILE = "replay_buffer.pkl"
ConfigLike = str | Path | Mapping[str, Any] | TrainConfig


# --- environments -------------------------------------------------------------------------
class SubjectChoice:
    """Per-episode rider: one of ``subjects`` drawn uniformly from the env's generator.

    The cycle's domain randomization (no perturbing sampler exists for cycle riders): e.g. the
    two presets ``cousin2019/AB`` and ``cousin2019/SCI`` in equal proportion.
    """

    def __init__(self, subjects: Sequence[Any]) -> None:
        try:
            self.subjects = [load_subject(s) for s in subjects]
        except ValueError as exc:
            raise ConfigError(f"domain_randomization.subjects.choice: {exc}") from exc

    def __call__(self, rng: np.random.Generator) -> Any:
        return self.subjects[int(rng.integers(len(self.subjects)))]


def env_kwargs_for(cfg: TrainConfig) -> dict[str, Any]:
    """The training env's keyword arguments: ``env_kwargs`` updated by ``train_env_kwargs``, with
    the subject sampler of ``domain_randomization``."""
    kwargs = copy.deepcopy(cfg.env_kwargs)
    kwargs.update(copy.deepcopy(cfg.train_env_kwargs))
    sampler = subject_sampler(cfg)
    if sampler is not None:
        kwargs["subject"] = sampler
    return kwargs


def subject_sampler(cfg: TrainConfig) -> SubjectSampler | SubjectChoice | None:
    args = cfg.domain_randomization["subjects"]
    if args is None:
        return None
    if CHOICE_KEY in args:
        return SubjectChoice(args[CHOICE_KEY])
    args = dict(args)
    if "bases" in args:
        args["bases"] = tuple(args["bases"])
    try:
        return SubjectSampler(**args)
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"domain_randomization.subjects: {exc}") from exc


def make_train_venv(cfg: TrainConfig) -> FesSB3VecEnv:
    """The adapter over ``n_envs`` training episodes (randomized subjects and fatigue)."""
    try:
        return FesSB3VecEnv(cfg.env_id, cfg.n_envs, env_kwargs_for(cfg), cfg.allocation,
                            cfg.domain_randomization["initial_fatigue"], action_repeat=cfg.action_repeat,
                            termination_penalty=cfg.termination_penalty)
    except ConfigError as exc:
        raise ConfigError(f"env_kwargs: {exc}") from exc


def evaluation_subjects(cfg: TrainConfig) -> list | None:
    """Held-out subjects of the evaluation, or ``None`` for the env's own fixed subject."""
    ev = cfg.evaluation
    if ev["subjects"] is not None:
        return [load_subject(s) for s in ev["subjects"]]
    sampler = subject_sampler(cfg)
    if sampler is None:
        return None
    if isinstance(sampler, SubjectChoice):
        return list(sampler.subjects)
    return held_out_subjects(ev["n_subjects"], ev["seed"], sampler)


def make_eval_venv(cfg: TrainConfig) -> FesSB3VecEnv:
    """One sub-env per held-out subject, at the evaluation's fixed initial fatigue (``env_kwargs``)."""
    subjects = evaluation_subjects(cfg)
    kwargs = copy.deepcopy(cfg.env_kwargs)
    return FesSB3VecEnv(cfg.env_id, 1 if subjects is None else len(subjects), kwargs, cfg.allocation,
                        cfg.evaluation["initial_fatigue"], subjects, action_repeat=cfg.action_repeat,
                        termination_penalty=cfg.termination_penalty)


def _unwrap_adapter(venv: VecEnv) -> FesSB3VecEnv:
    while not isinstance(venv, FesSB3VecEnv):
        if not isinstance(venv, VecEnvWrapper):
            raise TypeError(f"{venv!r} is neither a FesSB3VecEnv nor a VecEnvWrapper around one")
        venv = venv.venv
    return venv


def eval_metric_names(env_id: str) -> tuple[str, ...]:
    """What :func:`evaluate` reports for ``env_id`` besides the reward: the harness's headline metrics
    of the env's metric kind (plant registry), then the commanded FES share and the terminations."""
    return (*headline_metrics(env_metric_kind(env_id)), "fes_share_commanded", "n_terminated")


def tracking_metric(env_id: str) -> str:
    """The metric the CLI line and ``training_curves.png`` show: the env's first headline metric."""
    return headline_metrics(env_metric_kind(env_id))[0]


def _numeric(info: Mapping[str, Any], n: int) -> dict[str, np.ndarray]:
    """The batched numeric info entries (first axis: sub-envs) as float arrays, as the harness stores them."""
    return {k: np.asarray(v, dtype=float) for k, v in info.items()
            if isinstance(v, np.ndarray) and v.dtype.kind in "biuf" and v.shape[:1] == (n,)}


def evaluation_trajectories(model: BaseAlgorithm, venv: VecEnv, seed: int) -> tuple[list[dict[str, Any]], dict]:
    """One deterministic episode per sub-env of ``venv``, each as a harness trajectory.

    A trajectory holds, like :func:`fes_gym.evaluation.run_episode`, every numeric info key at the
    reset and after each env step of that sub-env's episode (inside decision intervals too),
    ``reward`` per env step, ``dt`` and ``terminated``. Returns the trajectories and the episode
    totals (``mean_reward`` over decisions, ``fes_share_commanded``, ``n_terminated``).
    """
    adapter = _unwrap_adapter(venv)
    n = adapter.num_envs
    venv.seed(seed)
    obs = venv.reset()
    first = _numeric(adapter.step_info, n)
    steps: list[dict[str, np.ndarray]] = []
    live_steps: list[np.ndarray] = []
    rewards: list[np.ndarray] = []
    active = np.ones(n, dtype=bool)
    ret, share, share_cnt = np.zeros(n), np.zeros(n), np.zeros(n)
    terminated = np.zeros(n, dtype=bool)
    adapter.record_steps = True
    try:
        while active.any():
            assert isinstance(obs, np.ndarray)  # the adapter's observations are Box arrays
            action, _ = model.predict(obs, deterministic=True)
            obs, reward, dones, infos = venv.step(action)
            ret += np.where(active, reward, 0.0)
            for info, alloc, env_reward, counts in adapter.env_steps:
                live = active & counts
                steps.append(_numeric(info, n))
                live_steps.append(live)
                rewards.append(np.asarray(env_reward, dtype=float))
                if alloc:  # the agent's commanded share while stimulation may act
                    fes_on = live & np.asarray(info.get("fes_enabled", np.ones(n, dtype=bool)), dtype=bool)
                    share += np.where(fes_on, alloc["fes_share"], 0.0)
                    share_cnt += fes_on
            ending = active & dones
            terminated |= ending & np.array(["TimeLimit.truncated" in i and not i["TimeLimit.truncated"]
                                             for i in infos])
            active &= ~dones
    finally:
        adapter.record_steps = False
        adapter.env_steps = []
    live = np.array(live_steps)
    dt = float(adapter.native.config.dt)
    stacked = {k: np.stack([step[k] for step in steps]) for k in first if all(k in step for step in steps)}
    reward = np.stack(rewards)
    trajs = []
    for j in range(n):
        rows = live[:, j]
        traj: dict[str, Any] = {k: np.concatenate([first[k][j][None], v[rows, j]]) for k, v in stacked.items()}
        traj.update(reward=reward[rows, j], dt=dt, terminated=bool(terminated[j]))
        trajs.append(traj)
    totals = {"mean_reward": float(ret.mean()),
              "fes_share_commanded": float(share.sum() / share_cnt.sum()) if share_cnt.sum() > 0 else math.nan,
              "n_terminated": int(terminated.sum())}
    return trajs, totals


def evaluate(model: BaseAlgorithm, venv: VecEnv, seed: int) -> dict[str, Any]:
    """One deterministic episode per sub-env of ``venv``, scored by the evaluation harness's metrics.

    The metrics are the headline metrics of the env's metric kind (:func:`eval_metric_names`),
    computed by :func:`fes_gym.evaluation.compute_metrics` on :func:`evaluation_trajectories` with
    the harness's metric parameters for the task (steady-state window clipped to the episode), in
    the units their names state (deg, RPM, W, J). Each is the mean over the sub-envs (held-out
    subjects) that have a value (NaN if none); ``per_subject`` holds the values per sub-env.
    ``fes_share_commanded`` is the mean commanded FES share while stimulation is enabled
    (allocation mode; NaN in direct mode). The metrics read the plant's true state (e.g. fatigue)
    for scoring only, never for the controller.
    """
    adapter = _unwrap_adapter(venv)
    kind = env_metric_kind(adapter.env_id)
    params, _ = metric_params_for(adapter.native.config.task_obj, float(adapter.native.config.dt))
    names = headline_metrics(kind)
    trajs, totals = evaluation_trajectories(model, venv, seed)
    per = [compute_metrics(t, params, names, kind=kind) for t in trajs]
    out: dict[str, Any] = {"mean_reward": totals["mean_reward"]}
    for name in names:
        values = [float(m[name]) for m in per if m[name] is not None]
        out[name] = float(np.mean(values)) if values else math.nan
    out["fes_share_commanded"] = totals["fes_share_commanded"]
    out["n_terminated"] = totals["n_terminated"]
    out["per_subject"] = {name: [m[name] for m in per] for name in names}
    out["subjects"] = [str(s) for s in adapter.step_info["subject"]]
    return out


# --- callbacks ----------------------------------------------------------------------------
class ProgressCallback(BaseCallback):
    """A tqdm bar over timesteps (SB3's own bar needs ``rich``, which fes-gym does not require)."""

    def __init__(self, total: int) -> None:
        super().__init__()
        self.total = total
        self.bar: tqdm | None = None

    def _on_training_start(self) -> None:
        from tqdm.auto import tqdm

        self.bar = tqdm(total=self.total, unit="step", dynamic_ncols=True)

    def _on_step(self) -> bool:
        if self.bar is not None:
            self.bar.update(self.training_env.num_envs)
        return True

    def _on_training_end(self) -> None:
        if self.bar is not None:
            self.bar.close()


class HeldOutEvalCallback(BaseCallback):
    """Every ``freq`` timesteps: :func:`evaluate` on held-out subjects, log, keep the best model."""

    def __init__(self, eval_venv: VecEnv, freq: int, seed: int, out_dir: Path) -> None:
        super().__init__()
        self.eval_venv, self.freq, self.seed, self.out_dir = eval_venv, freq, seed, out_dir
        self.FIELDS = ("timesteps", "mean_reward", *eval_metric_names(_unwrap_adapter(eval_venv).env_id))
        self.best = -math.inf
        self._last = 0
        self.last_result: dict | None = None

    def _on_training_start(self) -> None:
        self._last = self.model.num_timesteps
        path = self.out_dir / "eval.csv"
        if path.exists():  # resumed into the same folder: the best model so far stays the bar
            with path.open() as fh:
                self.best = max([float(r["mean_reward"]) for r in csv.DictReader(fh)], default=-math.inf)

    def _on_step(self) -> bool:
        if self.freq > 0 and self.model.num_timesteps - self._last >= self.freq:
            self._last = self.model.num_timesteps
            self.run()
        return True

    def run(self) -> dict[str, Any]:
        """Evaluate now (also called once after training)."""
        if isinstance(self.eval_venv, VecNormalize):
            train_env = self.model.get_env()
            if not isinstance(train_env, VecNormalize):
                raise TypeError("a normalized evaluation env needs the training env's VecNormalize statistics")
            self.eval_venv.obs_rms = copy.deepcopy(train_env.obs_rms)
        result = evaluate(self.model, self.eval_venv, self.seed)
        steps = int(self.model.num_timesteps)
        result["timesteps"] = steps
        for key in self.FIELDS[1:]:
            self.logger.record(f"eval/{key}", result[key])
        self.logger.record("time/total_timesteps", steps)
        self.logger.dump(steps)
        path = self.out_dir / "eval.csv"
        new = not path.exists()
        with path.open("a", newline="") as fh:
            writer = csv.writer(fh)
            if new:
                writer.writerow(self.FIELDS)
            writer.writerow([result[k] for k in self.FIELDS])
        if result["mean_reward"] > self.best:
            self.best = result["mean_reward"]
            self.model.save(self.out_dir / "best_model.zip")
            env = self.model.get_env()
            if isinstance(env, VecNormalize):
                env.save(str(self.out_dir / "best_vecnormalize.pkl"))
        self.last_result = result
        return result


# --- resume -------------------------------------------------------------------------------
_CHECKPOINT = re.compile(r"(?P<prefix>.+)_(?P<steps>\d+)_steps\.zip")


def companion_files(model: Path) -> tuple[Path, Path]:
    """Normalization and replay-buffer files that belong to a saved model file.

    ``model.zip`` -> ``vecnormalize.pkl``; ``best_model.zip`` -> ``best_vecnormalize.pkl``;
    checkpoints ``P_N_steps.zip`` -> ``P_vecnormalize_N_steps.pkl``, ``P_replay_buffer_N_steps.pkl``.
    """
    match = _CHECKPOINT.fullmatch(model.name)
    if match:
        prefix, steps = match["prefix"], match["steps"]
        return (model.with_name(f"{prefix}_vecnormalize_{steps}_steps.pkl"),
                model.with_name(f"{prefix}_replay_buffer_{steps}_steps.pkl"))
    stem = model.name[:-len(".zip")] if model.name.endswith(".zip") else model.name
    tag = stem[:-len("model")] if stem.endswith("model") else f"{stem}_"
    return model.with_name(f"{tag}{VECNORM_FILE}"), model.with_name(f"{tag}{REPLAY_FILE}")


def resume_files(path: str | Path) -> tuple[Path, Path | None, Path | None]:
    """Model, normalization and replay-buffer files of an output folder or a saved model zip."""
    path = Path(path)
    model = path / MODEL_FILE if path.is_dir() else path
    vecnorm, replay = companion_files(model)
    if not model.is_file():
        raise ConfigError(f"--resume: no model at {model} (give an output folder or a checkpoint .zip)")
    return model, (vecnorm if vecnorm.is_file() else None), (replay if replay.is_file() else None)


def _keep_previous(out_dir: Path, timesteps: int) -> None:
    """Resuming into the same folder: keep the earlier logs instead of overwriting them."""
    for name in ("progress.csv", "monitor.csv"):
        f = out_dir / name
        if f.exists():
            f.rename(out_dir / f"{f.stem}_until_{timesteps}{f.suffix}")


# --- training -----------------------------------------------------------------------------
@dataclass
class TrainResult:
    """Where a run wrote its files and how long it took."""

    out_dir: Path
    model_path: Path
    vecnormalize_path: Path | None
    timesteps: int
    wall_s: float
    steps_per_s: float
    evaluation: dict | None


def train(config: ConfigLike, out_dir: str | Path, *, seed: int | None = None,
          n_timesteps: int | None = None, resume: str | Path | None = None,
          progress: bool = False, verbose: int = 0, command: str | None = None) -> TrainResult:
    """Train as configured; write the output folder described in the module docstring.

    Args:
        config: YAML path, mapping or :class:`~agents.config.TrainConfig`.
        out_dir: output folder (created).
        seed, n_timesteps: override the config's values.
        resume: an output folder or a checkpoint ``.zip`` to continue from (``n_timesteps`` is the
            total, including the steps already done). The model keeps its saved hyperparameters;
            the normalization statistics and (off-policy) the checkpoint's replay buffer are
            restored. Episodes restart, so a resumed run is not bit-identical to an
            uninterrupted one.
        progress: show a tqdm progress bar.
        verbose: SB3 verbosity (1 also prints the logger to stdout).
        command: the command line recorded in ``train_info.json`` (default ``sys.argv``).
    """
    cfg = load_config(config)
    overrides = {}
    if seed is not None:
        overrides["seed"] = seed
    if n_timesteps is not None:
        overrides["n_timesteps"] = n_timesteps
    if overrides:
        cfg = TrainConfig.from_mapping({**cfg.to_dict(), **overrides})
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    with (out / CONFIG_FILE).open("w") as fh:
        yaml.safe_dump(cfg.to_dict(), fh, sort_keys=False)

    import torch

    torch.set_num_threads(cfg.torch_threads)
    set_random_seed(cfg.seed)
    algo = algo_class(cfg.algo)
    adapter = make_train_venv(cfg)
    resume_from = resume_files(resume) if resume is not None else None
    if resume_from is not None:
        done_before = int(algo.load(resume_from[0], device="cpu").num_timesteps)
        _keep_previous(out, done_before)
    venv: VecEnv = VecMonitor(adapter, str(out / "monitor.csv"))
    norm = cfg.normalize
    use_norm = norm["norm_obs"] or norm["norm_reward"]
    if use_norm and resume_from is not None and resume_from[1] is not None:
        venv = VecNormalize.load(str(resume_from[1]), venv)
        venv.training = True
    elif use_norm:
        venv = VecNormalize(venv, **norm)
    venv.seed(cfg.seed)

    if resume_from is not None:
        model = algo.load(resume_from[0], env=venv, device=cfg.device)
        if resume_from[2] is not None and isinstance(model, OffPolicyAlgorithm):
            model.load_replay_buffer(resume_from[2])
    else:
        model = algo(cfg.policy, venv, seed=cfg.seed, verbose=verbose, device=cfg.device, **cfg.algo_kwargs())
    formats = ["csv"] + (["stdout"] if verbose else [])
    if importlib.util.find_spec("tensorboard") is not None:
        formats.append("tensorboard")
    model.set_logger(configure(str(out), formats))

    remaining = max(cfg.n_timesteps - model.num_timesteps, 0)
    callbacks: list[BaseCallback] = []
    if cfg.checkpoint_freq > 0:
        callbacks.append(CheckpointCallback(
            save_freq=max(cfg.checkpoint_freq // cfg.n_envs, 1), save_path=str(out / "checkpoints"),
            name_prefix="rl_model", save_vecnormalize=use_norm,
            save_replay_buffer=isinstance(model, OffPolicyAlgorithm)))
    eval_venv: VecEnv = make_eval_venv(cfg)
    if use_norm:
        eval_venv = VecNormalize(eval_venv, training=False, norm_obs=norm["norm_obs"], norm_reward=False,
                                 clip_obs=norm["clip_obs"], epsilon=norm["epsilon"])
    evaluator = HeldOutEvalCallback(eval_venv, cfg.evaluation["freq"], cfg.evaluation["seed"], out)
    callbacks.append(evaluator)
    if progress:
        callbacks.append(ProgressCallback(remaining))

    start = time.perf_counter()
    steps_before = model.num_timesteps
    if remaining > 0:
        model.learn(total_timesteps=remaining, callback=CallbackList(callbacks),
                    reset_num_timesteps=resume_from is None)
    wall = time.perf_counter() - start
    steps = model.num_timesteps - steps_before

    model.save(out / MODEL_FILE)
    vecnorm_path = None
    if isinstance(venv, VecNormalize):
        vecnorm_path = out / VECNORM_FILE
        venv.save(str(vecnorm_path))
    evaluator.init_callback(model)
    final_eval = evaluator.run()
    model.logger.close()  # flush progress.csv and release it (an open file warns when collected)
    plot_curves(out, tracking_metric(cfg.env_id))
    steps_per_s = steps / wall if wall > 0 else math.nan
    info = {
        "command": command if command is not None else shlex.join(sys.argv),
        "seed": cfg.seed,
        "algo": cfg.algo,
        "env_id": cfg.env_id,
        "mode": cfg.mode,
        "n_envs": cfg.n_envs,
        "action_repeat": cfg.action_repeat,
        "n_timesteps": cfg.n_timesteps,
        "timesteps": int(model.num_timesteps),
        "timesteps_this_run": int(steps),
        "wall_s": wall,
        "steps_per_s": steps_per_s,
        "env_steps_per_s": steps * cfg.action_repeat / wall if wall > 0 else math.nan,
        "resumed_from": str(resume_from[0]) if resume_from is not None else None,
        "torch_threads": cfg.torch_threads,
        "final_evaluation": final_eval,
        "versions": _versions(),
        "platform": platform.platform(),
        "cpu_count": _cpu_count(),
        "git": _git_state(),
    }
    with (out / INFO_FILE).open("w") as fh:
        json.dump(info, fh, indent=2)
    venv.close()
    eval_venv.close()
    return TrainResult(out, out / MODEL_FILE, vecnorm_path, int(model.num_timesteps), wall,
                       steps_per_s, final_eval)


# --- records ------------------------------------------------------------------------------
def _versions() -> dict[str, str]:
    out = {"python": platform.python_version()}
    for name in ("fes_gym", "stable_baselines3", "torch", "gymnasium", "numpy", "numba"):
        try:
            out[name] = str(__import__(name).__version__)
        except Exception:  # an optional package missing must not fail the run record
            out[name] = "unavailable"
    return out


def _cpu_count() -> int:
    import os

    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


def _git_state() -> dict[str, Any] | None:
    root = Path(__file__).resolve().parents[1]
    try:
        head = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True, text=True,
                              timeout=5, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain"], capture_output=True, text=True,
                               timeout=5, check=True).stdout.strip() != ""
    except (OSError, subprocess.SubprocessError):
        return None
    return {"commit": head, "dirty": dirty}


def _read_progress(out_dir: Path) -> list[dict[str, str]]:
    rows: list[dict[str, str]] = []
    for path in sorted(out_dir.glob("progress*.csv")):
        with path.open() as fh:
            rows += list(csv.DictReader(fh))
    return rows


def plot_curves(out_dir: str | Path, metric: str) -> Path | None:
    """``training_curves.png``: training episode return, and the held-out reward and ``metric`` over timesteps.

    ``metric`` is a harness metric logged as ``eval/<metric>`` (its name carries its unit).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir = Path(out_dir)
    rows = _read_progress(out_dir)

    def series(key: str) -> tuple[list[float], list[float]]:
        pts = sorted((float(r["time/total_timesteps"]), float(r[key])) for r in rows
                     if r.get(key) not in (None, "") and r.get("time/total_timesteps") not in (None, ""))
        return [p[0] for p in pts], [p[1] for p in pts]

    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for key, label in (("rollout/ep_rew_mean", "training episodes"), ("eval/mean_reward", "held-out subjects")):
        x, y = series(key)
        if x:
            ax1.plot(x, y, marker="." if len(x) < 30 else None, label=label)
    ax1.set_ylabel("episode return")
    ax1.legend(loc="best")
    x, y = series(f"eval/{metric}")
    if x:
        ax2.plot(x, y, marker=".", color="C1")
    ax2.set_ylabel(f"held-out {metric}")
    ax2.set_xlabel("timesteps")
    fig.tight_layout()
    path = out_dir / "training_curves.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
