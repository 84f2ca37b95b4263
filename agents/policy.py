"""A trained SB3 agent behind the :class:`baselines.base.Policy` protocol.

``TrainedPolicy(path)`` loads ``model.zip``, ``vecnormalize.pkl`` and ``config.yaml`` from a
training output folder (:mod:`agents.train`) and acts deterministically on the *plain* env:

* direct mode: ``action = model.predict(normalize(obs))``;
* allocation mode: the policy carries its own allocator (:class:`~agents.allocation.TorqueAllocator`
  on the knee, :class:`~agents.cycle_allocation.CycleTorqueAllocator` on ``fes_gym/Cycle-v0``: the
  same object the training wrapper used), so from ``(obs, info)`` of the plain env it builds the
  wrapper observation (observers, outer-law or cadence-loop demand), asks the agent for the FES
  share and returns the normalized env action.

Decision interval: a policy trained with ``action_repeat = n`` asks the agent every ``n`` env
steps from the episode start and holds the answer in between, as in training; in allocation mode
the allocator still runs every step (observers, demand and split at the env's rate).

The allocator's model is the model instance the harness passes to :meth:`TrainedPolicy.reset`
when it passes one (so plant-model mismatch studies treat learned and paper allocation alike),
else the training config's ``allocation.model_subject`` (cycle: ``None`` is the episode's rider).
Direct-mode policies ignore the model.

``load_trained_policy("ppo:PATH")`` / ``"sac:PATH"`` (also ``a2c:``, ``td3:``) is the loader the
harness registers through :func:`register_with_harness`.
"""

from __future__ import annotations

import importlib
import pickle
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from baselines.base import Policy
from fes_gym.envs import EnvDescription
from fes_gym.errors import ConfigError
from fes_gym.evaluation.config_paths import find_shipped

from .allocation_base import make_allocator
from .config import TrainConfig, algo_class, algorithms
from .train import CONFIG_FILE, MODEL_FILE, companion_files


class TrainedPolicy(Policy):
    """A trained agent loaded from an output folder of :func:`agents.train.train`.

    Args:
        path: the output folder (its ``model.zip``) or a model file in it (``best_model.zip``, or a
            checkpoint in ``checkpoints/``); a relative path missing in the working directory is
            looked up among the shipped files (``models/...``, :func:`~fes_gym.evaluation.config_paths.find_shipped`); the normalization file is the model's companion
            (:func:`agents.train.companion_files`) and ``config.yaml`` is looked up next to the
            model, then one folder up.
        algo: expected algorithm (``"ppo"``, ``"sac"`` ...); checked against the config.
        device: torch device for inference.
    """

    name = "trained"
    model_based = True  # allocation mode uses the model given at reset (ignored in direct mode)

    def __init__(self, path: str | Path, algo: str | None = None, device: str = "cpu") -> None:
        path = Path(path)
        if not path.exists():  # a shipped model (models/...) given from another folder
            path = find_shipped(path, directory=True) or find_shipped(path) or path
        model_path = path / MODEL_FILE if path.is_dir() else path
        if not model_path.is_file():
            raise ConfigError(f"trained policy: no model file {model_path} (give a training output folder "
                              "or a model .zip in it)")
        cfg_path = next((d / CONFIG_FILE for d in (model_path.parent, model_path.parent.parent)
                         if (d / CONFIG_FILE).is_file()), None)
        if cfg_path is None:
            raise ConfigError(f"trained policy: no {CONFIG_FILE} next to {model_path} or one folder up")
        self.path = model_path
        with cfg_path.open() as fh:
            self.config = TrainConfig.from_mapping(yaml.safe_load(fh))
        if algo is not None and algo.lower() != self.config.algo:
            raise ConfigError(f"trained policy {model_path} was trained with {self.config.algo!r}, not {algo!r}")
        self.agent = algo_class(self.config.algo).load(model_path, device=device)
        self.obs_normalizer = None
        norm_path = companion_files(model_path)[0]
        if (self.config.normalize["norm_obs"] or self.config.normalize["norm_reward"]):
            if not norm_path.is_file():
                raise ConfigError(f"trained policy: the config normalizes but {norm_path} is missing")
            with norm_path.open("rb") as fh:
                normalizer = pickle.load(fh)  # a VecNormalize without its venv
            normalizer.training = False
            self.obs_normalizer = normalizer if normalizer.norm_obs else None
        self.env_ids = (self.config.env_id,)
        self.needs_full_state = self.config.env_kwargs.get("observe", "measured") == "full"
        self.allocator: Any | None = None
        self._fresh = True
        self._step = 0
        self._held: np.ndarray | None = None
        self._counts: dict[str, Any] = {}

    @property
    def mode(self) -> str:
        return self.config.mode

    def reset(self, description: EnvDescription, model: Any | None = None) -> None:
        super().reset(description, model)
        if description.env_id != self.config.env_id:
            raise ConfigError(f"trained policy for {self.config.env_id} cannot act on {description.env_id}")
        if self.config.mode == "allocation":
            self.allocator = make_allocator(self.config.allocation, description, 1, model)
            n_obs = len(self.allocator.observation_names)
        else:
            n_obs = len(description.observation_names)
        agent_shape = self.agent.observation_space.shape
        if (n_obs,) != agent_shape:
            n_agent = "unshaped" if agent_shape is None else agent_shape[0]
            raise ConfigError(f"trained policy {self.path}: the agent observes {n_agent} "
                              f"entries but this env gives {n_obs} ({list(description.observation_names)}); was it "
                              f"trained on another task (training env_kwargs {self.config.env_kwargs})?")
        self._fresh = True
        self._step = 0
        self._held = None
        self._counts = {"steps": 0, "fes_share_sum": 0.0, "limits": {}}

    def agent_observation(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        """The observation the agent saw in training (before normalization), shape ``(1, n)``."""
        obs = np.asarray(obs, dtype=np.float32)[None]
        if self.allocator is None:
            return obs
        if self._fresh:
            return self.allocator.start(obs, info)
        return self.allocator.update(obs, info)

    def predict(self, agent_obs: np.ndarray) -> np.ndarray:
        """Deterministic agent action (clipped to [-1, 1]) for unnormalized agent observations."""
        x = self.obs_normalizer.normalize_obs(agent_obs) if self.obs_normalizer is not None else agent_obs
        action, _ = self.agent.predict(x, deterministic=True)
        return np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)

    def act(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        agent_obs = self.agent_observation(obs, info)
        self._fresh = False
        if self._step % self.config.action_repeat == 0:
            self._held = self.predict(agent_obs)
        self._step += 1
        action = self._held
        assert action is not None  # set at the first step of every episode
        self._counts["steps"] += 1
        if self.allocator is None:
            return action[0]
        env_action, diag = self.allocator.command(action)
        self._counts["fes_share_sum"] += float(diag["fes_share"][0])
        limit = diag["allocation_limit"][0]
        if limit:
            self._counts["limits"][limit] = self._counts["limits"].get(limit, 0) + 1
        # float64 as in training: the applied stimulation is then exactly what the observers integrate
        return env_action[0]

    @property
    def stats(self) -> dict[str, Any]:
        """Allocation mode: mean commanded FES share and the number of steps each limit bound."""
        if self.allocator is None or not self._counts.get("steps"):
            return {}
        return {"fes_share_mean": self._counts["fes_share_sum"] / self._counts["steps"],
                "allocation_limit_steps": dict(self._counts["limits"])}


def load_trained_policy(spec: str) -> TrainedPolicy:
    """``"<algo>:<path>"`` -> :class:`TrainedPolicy` (``algo`` in ppo, sac, a2c, td3)."""
    algo, sep, path = str(spec).partition(":")
    if not sep or not path:
        raise ConfigError(f"trained policy spec must be '<algo>:<path>' with algo in {sorted(algorithms())}, "
                          f"got {spec!r}")
    if algo.lower() not in algorithms():
        raise ConfigError(f"trained policy spec {spec!r}: algo must be one of {sorted(algorithms())}")
    return TrainedPolicy(path, algo=algo.lower())


def register_with_harness() -> bool:
    """Register ``ppo:``, ``sac:``, ``a2c:``, ``td3:`` with the evaluation harness, if it supports it.

    Calls ``fes_gym.evaluation.register_policy_prefix(prefix, loader)`` (the harness calls this
    function itself through its ``PREFIX_PROVIDERS``). ``loader(path, **config)`` takes the part
    after ``"<prefix>:"`` (a full spec works too) and :class:`TrainedPolicy` keyword arguments.
    Returns whether registration happened.
    """
    try:
        evaluation = importlib.import_module("fes_gym.evaluation")
    except ImportError:
        return False
    if not hasattr(evaluation, "register_policy_prefix"):
        return False
    for prefix in algorithms():
        def loader(spec: str, _prefix: str = prefix, **config: Any) -> TrainedPolicy:
            rest = spec[len(_prefix) + 1:] if spec.startswith(f"{_prefix}:") else spec
            return TrainedPolicy(rest, algo=_prefix, **config)

        evaluation.register_policy_prefix(prefix, loader)
    return True
