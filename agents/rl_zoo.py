"""RL Baselines3 Zoo: the training configs as Zoo hyperparameter files, and the wrapper they name.

``configs/rl_zoo/<algo>.yaml`` holds one entry per env id, generated from the training config of
:data:`ZOO_SOURCES` (``configs/agents/*.yaml``) by ``python -m agents.rl_zoo`` (the same numbers;
``tests/test_rl_zoo.py`` fails while a shipped file differs from the generated one)::

    pip install "fes-gym[zoo]"
    python -m rl_zoo3.train --algo ppo --env fes_gym/KneeHybrid-v0 --gym-packages fes_gym \\
        --conf-file configs/rl_zoo/ppo.yaml

An entry carries the algorithm's hyperparameters, ``n_timesteps``, ``n_envs``, ``normalize`` and the
training ``env_kwargs``; its ``env_wrapper`` :func:`training_setup` reads the training config itself
for what RL Zoo has no key for: per-episode subjects and initial fatigue (``domain_randomization``),
allocation mode and the decision interval. The config's ``seed``, ``torch_threads``, ``device`` and
``checkpoint_freq`` are RL Zoo options (``--seed``, ``--num-threads``, ``--device``,
``--save-freq``); RL Zoo's own evaluation (``--eval-freq``) runs episodes of the same wrapped env,
not the held-out subjects of ``fes-gym train``.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import yaml

from fes_gym.errors import ConfigError

from .config import TrainConfig, load_config

ZOO_DIR = "configs/rl_zoo"
AGENT_CONFIGS = "configs/agents"
ZOO_SOURCES: dict[str, tuple[str, ...]] = {
    "ppo": ("ppo_knee_hybrid_allocation", "ppo_cycle_allocation", "ppo_sts_allocation"),
    "sac": ("sac_knee_hybrid_allocation", "sac_cycle_allocation"),
}
"""Algorithm -> the training configs (``configs/agents/<name>.yaml``) of its Zoo file, one per env id."""

WRAPPER = "agents.rl_zoo.training_setup"
"""The ``env_wrapper`` of every entry (:func:`training_setup`, by its import path)."""
_SUBJECT_STREAM = 0x5EED_5B1E  # separates the subject draws from the env's and the fatigue's streams
_OWN_KEYS = ("policy", "n_timesteps", "n_envs", "normalize", "env_kwargs", "env_wrapper")


class EpisodeSubjects(gym.Wrapper):
    """A new subject every episode, passed to ``reset`` as the option ``subject``.

    The single-env stand-in for the env keyword ``subject=sampler`` (which a Zoo ``env_kwargs``
    cannot hold): ``sampler`` (a :class:`~fes_gym.subjects.SubjectSampler` or
    :class:`~agents.train.SubjectChoice`) draws from a generator of this wrapper, seeded from the
    reset seed; an explicit ``options["subject"]`` wins.
    """

    def __init__(self, env: gym.Env, sampler: Any) -> None:
        super().__init__(env)
        self.sampler = sampler
        self._rng: np.random.Generator | None = None

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Any, dict[str, Any]]:
        if seed is not None or self._rng is None:
            self._rng = np.random.default_rng(None if seed is None else [int(seed), _SUBJECT_STREAM])
        options = {"subject": self.sampler(self._rng), **(options or {})}
        return self.env.reset(seed=seed, options=options)


def _config(config: str | Path) -> TrainConfig:
    from .cli import config_path

    return load_config(config_path(Path(config)))


def training_setup(env: gym.Env, config: str) -> gym.Env:
    """RL Zoo ``env_wrapper``: ``env`` (made with the config's training ``env_kwargs``) set up as one
    training sub-env of ``fes-gym train`` with the training config ``config`` (a path, looked up
    among the shipped configs when missing here): :class:`EpisodeSubjects`, then
    :func:`~agents.vec_env.wrap_single_env` (initial fatigue, allocation mode, action repeat)."""
    from .train import subject_sampler
    from .vec_env import wrap_single_env

    cfg = _config(config)
    env_id = getattr(env.unwrapped, "env_id", None)
    if env_id != cfg.env_id:
        raise ConfigError(f"{config}: a training config of {cfg.env_id}, used on {env_id}")
    sampler = subject_sampler(cfg)
    if sampler is not None:
        env = EpisodeSubjects(env, sampler)
    return wrap_single_env(env, cfg.allocation, cfg.domain_randomization["initial_fatigue"], cfg.action_repeat,
                           cfg.termination_penalty)


def _python(value: Any) -> str:
    """``value`` as the Python source that RL Zoo evaluates (``policy_kwargs``)."""
    if isinstance(value, type):
        return f"nn.{value.__name__}"  # torch.nn is `nn` where RL Zoo evaluates policy_kwargs
    return repr(value)


def zoo_entry(cfg: TrainConfig, source: str) -> dict[str, Any]:
    """The Zoo hyperparameters of ``cfg`` (whose file is ``source``, named in ``env_wrapper``)."""
    entry: dict[str, Any] = {"policy": cfg.policy, "n_timesteps": cfg.n_timesteps, "n_envs": cfg.n_envs}
    norm = dict(cfg.normalize)
    if norm["norm_obs"] or norm["norm_reward"]:
        gamma = float(cfg.hyperparams.get("gamma", 0.99))
        if norm.pop("gamma") != gamma:  # RL Zoo sets VecNormalize's gamma to the algorithm's
            raise ConfigError(f"{source}: normalize.gamma must equal gamma ({gamma}) for RL Zoo")
        entry["normalize"] = norm
    else:
        entry["normalize"] = False
    entry["env_kwargs"] = {**cfg.env_kwargs, **cfg.train_env_kwargs}
    entry["env_wrapper"] = [{WRAPPER: {"config": source}}]
    for key, value in cfg.hyperparams.items():
        if key in _OWN_KEYS:
            raise ConfigError(f"{source}: hyperparameter {key!r} collides with an RL Zoo key")
        entry[key] = value
    if "policy_kwargs" in entry:
        kwargs = cfg.algo_kwargs()["policy_kwargs"]
        entry["policy_kwargs"] = f"dict({', '.join(f'{k}={_python(v)}' for k, v in kwargs.items())})"
    return entry


def _notes(cfg: TrainConfig) -> str:
    return (f"seed {cfg.seed}, torch_threads {cfg.torch_threads}, device {cfg.device}, "
            f"checkpoint_freq {cfg.checkpoint_freq}: --seed {cfg.seed} --num-threads {cfg.torch_threads} "
            f"--device {cfg.device}" + (f" --save-freq {cfg.checkpoint_freq}" if cfg.checkpoint_freq else ""))


def render_zoo_file(algo: str) -> str:
    """The text of ``configs/rl_zoo/<algo>.yaml`` from the configs of :data:`ZOO_SOURCES`."""
    if algo not in ZOO_SOURCES:
        raise ConfigError(f"algo must be one of {sorted(ZOO_SOURCES)}, got {algo!r}")
    lines = [
        f"# RL Baselines3 Zoo hyperparameters for {algo.upper()}, one entry per env id:",
        f"#   python -m rl_zoo3.train --algo {algo} --env ENV_ID --gym-packages fes_gym --conf-file {ZOO_DIR}/{algo}.yaml",
        "# GENERATED by `python -m agents.rl_zoo` from the training config named in each entry (edit that",
        "# and regenerate; tests/test_rl_zoo.py fails while this file differs). See agents/rl_zoo.py.",
    ]
    envs: set[str] = set()
    for name in ZOO_SOURCES[algo]:
        source = f"{AGENT_CONFIGS}/{name}.yaml"
        cfg = _config(source)
        if cfg.algo != algo or cfg.env_id in envs:
            raise ConfigError(f"{source}: a {algo} file takes one {algo} config per env id")
        envs.add(cfg.env_id)
        lines += ["", f"# {source}; {_notes(cfg)}",
                  yaml.safe_dump({cfg.env_id: zoo_entry(cfg, source)}, sort_keys=False).rstrip()]
    return "\n".join(lines) + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m agents.rl_zoo [--out DIR]``: write the Zoo files (default: ``configs/rl_zoo`` of the
    working directory, i.e. the repository's from its root)."""
    parser = argparse.ArgumentParser(prog="python -m agents.rl_zoo", description=main.__doc__)
    parser.add_argument("--out", type=Path, default=Path(ZOO_DIR), help=f"folder to write into (default: {ZOO_DIR})")
    out = parser.parse_args(argv).out
    out.mkdir(parents=True, exist_ok=True)
    for algo in ZOO_SOURCES:
        (out / f"{algo}.yaml").write_text(render_zoo_file(algo))
        print(out / f"{algo}.yaml")
    return 0


if __name__ == "__main__":
    sys.exit(main())
