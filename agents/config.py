"""Training configuration: one YAML file per experiment (SB3 hyperparameter names, the Zoo's ``lin_`` schedules).

RL Baselines3 Zoo reads its own format, generated from these files (:mod:`agents.rl_zoo`).

Keys (``n_timesteps`` and ``algo`` and ``env_id`` required; everything else has a default)::

    env_id: fes_gym/KneeHybrid-v0
    algo: ppo                      # ppo | a2c | sac | td3
    policy: MlpPolicy
    n_timesteps: 1000000           # agent decisions (env steps / action_repeat)
    n_envs: 8
    seed: 0
    mode: allocation               # direct | allocation
    allocation: {outer_law: feedback_linearization, kp: 100, kd: 20, model_subject: kirsch2016/SCI}
    action_repeat: 1               # env steps per agent decision (10 on the 500 Hz cycle: 50 Hz)
    termination_penalty: 0.0       # subtracted from the reward of a step that terminates (not truncates) an episode
    env_kwargs: {task: ch6_step}   # keyword arguments of the env (training and evaluation)
    train_env_kwargs: {}           # overrides for the training episodes only (e.g. a shorter duration)
    domain_randomization:
      subjects: {bases: [kirsch2016/SCI], spread: {}}   # SubjectSampler arguments (knee), or
                                                        # {choice: [cousin2019/AB, cousin2019/SCI]}, or null
      initial_fatigue: [0.5, 1.0]                       # number or [low, high], or null
    normalize: {norm_obs: true, norm_reward: true}      # or true / false (VecNormalize; default false)
    evaluation: {freq: 50000, n_subjects: 4, seed: 20161, initial_fatigue: 1.0}
    checkpoint_freq: 100000        # timesteps; 0 disables
    torch_threads: 1
    device: cpu
    # every other key is a hyperparameter of the SB3 algorithm (validated against its signature):
    learning_rate: 3.0e-4          # or "lin_3e-4" (linear decay to 0, as the Zoo)
    batch_size: 256
    policy_kwargs: {net_arch: [64, 64], activation_fn: tanh}

``allocation`` takes the keys of the allocation config of the env's plant (the plant record's
``allocator``: :class:`agents.allocation.AllocationConfig` on the knee envs,
:class:`agents.cycle_allocation.CycleAllocationConfig` on ``fes_gym/Cycle-v0``). The subject
sampler's bases must be subjects of the env's plant and perturbable by the sampler; otherwise
domain randomization draws one of the listed registered subjects per episode (``choice``,
uniformly from the env's ``np_random``), e.g. the cycle's riders.

Bad values raise :class:`fes_gym.errors.ConfigError` (a ``ValueError``) naming the field.
"""

from __future__ import annotations

import copy
import inspect
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import yaml

from fes_gym.errors import ConfigError
from fes_gym.registry import plant_of_env
from fes_gym.validation import check_number

from .allocation_base import AnyAllocationConfig, allocation_config_for
from .vec_env import check_action_repeat, parse_initial_fatigue

if TYPE_CHECKING:
    from stable_baselines3.common.base_class import BaseAlgorithm

MODES = ("direct", "allocation")
ACTIVATIONS = ("tanh", "relu", "elu", "leaky_relu", "silu")
NORMALIZE_KEYS = ("norm_obs", "norm_reward", "clip_obs", "clip_reward", "gamma", "epsilon")
EVALUATION_KEYS = ("freq", "n_subjects", "seed", "subjects", "initial_fatigue")
RANDOMIZATION_KEYS = ("subjects", "initial_fatigue")
SAMPLER_KEYS = ("bases", "spread", "hold_angle", "max_hold_stimulation", "max_tries")
CHOICE_KEY = "choice"  # domain_randomization.subjects: {choice: [ids]} (a rider drawn per episode)
# Arguments of the SB3 constructors that the trainer sets itself.
_RESERVED = ("self", "policy", "env", "seed", "verbose", "device", "tensorboard_log", "_init_setup_model")


def algorithms() -> dict[str, type[BaseAlgorithm]]:
    """Supported algorithms: name -> SB3 class (Box action spaces)."""
    from stable_baselines3 import A2C, PPO, SAC, TD3

    return {"ppo": PPO, "a2c": A2C, "sac": SAC, "td3": TD3}


def algo_class(name: str) -> type[BaseAlgorithm]:
    algos = algorithms()
    if name not in algos:
        raise ConfigError(f"algo must be one of {sorted(algos)}, got {name!r}")
    return algos[name]


def algo_hyperparameters(name: str) -> list[str]:
    """Constructor arguments of algorithm ``name`` a config may set."""
    params = inspect.signature(algo_class(name)).parameters
    return [p for p in params if p not in _RESERVED]


def _positive_int(value: Any, where: str, minimum: int = 1) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        raise ConfigError(f"{where} must be an integer >= {minimum}, got {value!r}")
    return value


@dataclass
class TrainConfig:
    """A validated training configuration (see the module docstring for the keys)."""

    env_id: str
    algo: str
    n_timesteps: int
    policy: str = "MlpPolicy"
    n_envs: int = 1
    seed: int = 0
    mode: str = "direct"
    allocation: AnyAllocationConfig | None = None
    action_repeat: int = 1
    termination_penalty: float = 0.0
    env_kwargs: dict = field(default_factory=dict)
    train_env_kwargs: dict = field(default_factory=dict)
    domain_randomization: dict = field(default_factory=dict)
    normalize: Any = False
    evaluation: dict = field(default_factory=dict)
    checkpoint_freq: int = 0
    torch_threads: int = 1
    device: str = "cpu"
    hyperparams: dict = field(default_factory=dict)

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any]) -> TrainConfig:
        if not isinstance(values, Mapping):
            raise ConfigError(f"a training config is a mapping of keys, got {type(values).__name__}")
        given: dict[str, Any] = copy.deepcopy(dict(values))
        for key in ("env_id", "algo", "n_timesteps"):
            if key not in given:
                raise ConfigError(f"training config: missing required key {key!r}")
        algo = given.pop("algo")
        if not isinstance(algo, str):
            raise ConfigError(f"algo must be one of {sorted(algorithms())}, got {algo!r}")
        algo = algo.lower()
        hyper_names = algo_hyperparameters(algo)
        own = [f for f in cls.__dataclass_fields__ if f not in ("algo", "hyperparams")]
        unknown = sorted(set(given) - set(own) - set(hyper_names))
        if unknown:
            raise ConfigError(f"training config: unknown key(s) {unknown}; allowed: {sorted(own)} and the "
                              f"{algo} hyperparameters {hyper_names}")
        hyper = {k: given.pop(k) for k in list(given) if k in hyper_names}
        mode = given.pop("mode", "direct")
        if mode not in MODES:
            raise ConfigError(f"mode must be one of {list(MODES)}, got {mode!r}")
        alloc_values = given.pop("allocation", None)
        if mode == "direct" and alloc_values:
            raise ConfigError("allocation: settings given but mode is 'direct' (set mode: allocation)")
        env_id = given["env_id"]
        allocation = allocation_config_for(env_id, alloc_values) if mode == "allocation" else None
        cfg = cls(algo=algo, mode=mode, allocation=allocation, hyperparams=hyper, **given)
        cfg._validate()
        return cfg

    def _validate(self) -> None:
        from fes_gym import env_ids

        if self.env_id not in env_ids():
            raise ConfigError(f"env_id must be one of {sorted(env_ids())}, got {self.env_id!r}")
        self.n_timesteps = _positive_int(self.n_timesteps, "n_timesteps")
        self.n_envs = _positive_int(self.n_envs, "n_envs")
        self.seed = _positive_int(self.seed, "seed", 0)
        self.checkpoint_freq = _positive_int(self.checkpoint_freq, "checkpoint_freq", 0)
        self.torch_threads = _positive_int(self.torch_threads, "torch_threads")
        self.action_repeat = check_action_repeat(self.action_repeat)
        self.termination_penalty = check_number(self.termination_penalty, "termination_penalty", 0.0)
        if not isinstance(self.policy, str):
            raise ConfigError(f"policy must be an SB3 policy name such as 'MlpPolicy', got {self.policy!r}")
        if self.device not in ("cpu", "cuda", "auto"):
            raise ConfigError(f"device must be 'cpu', 'cuda' or 'auto', got {self.device!r}")
        if not isinstance(self.env_kwargs, Mapping):
            raise ConfigError("env_kwargs must be a mapping of env keyword arguments")
        self.env_kwargs = dict(self.env_kwargs)
        if not isinstance(self.train_env_kwargs, Mapping):
            raise ConfigError("train_env_kwargs must be a mapping of env keyword arguments")
        self.train_env_kwargs = dict(self.train_env_kwargs)
        if self.domain_randomization is not None and not isinstance(self.domain_randomization, Mapping):
            raise ConfigError(f"domain_randomization must be a mapping with keys {list(RANDOMIZATION_KEYS)}")
        subject_given = "subject" in self.env_kwargs or "subject" in self.train_env_kwargs
        if subject_given and (self.domain_randomization or {}).get("subjects"):
            raise ConfigError("env_kwargs.subject and domain_randomization.subjects are exclusive")
        self.domain_randomization = self._check_keys(self.domain_randomization, RANDOMIZATION_KEYS,
                                                     "domain_randomization")
        dr = self.domain_randomization
        dr.setdefault("subjects", None)
        dr.setdefault("initial_fatigue", None)
        if dr["subjects"] is not None:
            dr["subjects"] = self._parse_subjects(dr["subjects"])
        parse_initial_fatigue(dr["initial_fatigue"], "domain_randomization.initial_fatigue")
        self.normalize = self._parse_normalize(self.normalize)
        self.evaluation = self._parse_evaluation(self.evaluation)
        self.hyperparams = dict(self.hyperparams)
        for key in ("learning_rate", "clip_range"):
            value = self.hyperparams.get(key)
            if isinstance(value, str) and not value.startswith("lin_"):
                try:  # YAML reads 3e-4 (no dot) as a string
                    self.hyperparams[key] = float(value)
                except ValueError:
                    raise ConfigError(f"{key} must be a number or 'lin_<value>', got {value!r}") from None
            elif isinstance(value, str):
                _schedule(value, key)  # validates the "lin_<value>" form
        if "policy_kwargs" in self.hyperparams:
            _policy_kwargs(self.hyperparams["policy_kwargs"])

    def _parse_subjects(self, spec: Any) -> dict:
        where = "domain_randomization.subjects"
        if isinstance(spec, Mapping) and CHOICE_KEY in spec:
            spec = self._check_keys(spec, (CHOICE_KEY,), where)
            ids = spec[CHOICE_KEY]
            if isinstance(ids, str) or not isinstance(ids, (list, tuple)) or not ids:
                raise ConfigError(f"{where}.choice must be a non-empty list of subject ids, got {ids!r}")
            return {CHOICE_KEY: list(ids)}
        spec = self._check_keys(spec, SAMPLER_KEYS, where)
        self._check_sampler(spec, where)
        return spec

    def _check_sampler(self, spec: Mapping[str, Any], where: str) -> None:
        """The sampler must be buildable and draw subjects of the env's plant (registry)."""
        from fes_gym.subjects import SubjectSampler, load_subject

        args = {**spec, **({"bases": tuple(spec["bases"])} if "bases" in spec else {})}
        choice = "or give {choice: [subject ids]} (one of the listed subjects drawn per episode)"
        try:
            sampler = SubjectSampler(**args)
            plants = {str(b): load_subject(b).plant for b in sampler.bases}
            sampler(np.random.default_rng(0))  # one draw: the sampler must know the bases' parameters
        except (KeyError, TypeError, ValueError) as exc:
            raise ConfigError(f"{where}: the subject sampler cannot draw around these bases "
                              f"({type(exc).__name__}: {exc}); {choice}") from exc
        plant = plant_of_env(self.env_id).name
        foreign = sorted(b for b, p in plants.items() if p != plant)
        if foreign:
            raise ConfigError(f"{where}: bases {foreign} are not subjects of the {plant!r} plant of {self.env_id}; "
                              f"name {plant} subjects, {choice}")

    @staticmethod
    def _check_keys(values: Any, allowed: tuple[str, ...], where: str) -> dict:
        if values is None:
            return {}
        if not isinstance(values, Mapping):
            raise ConfigError(f"{where} must be a mapping with keys {list(allowed)}, got {values!r}")
        unknown = sorted(set(values) - set(allowed))
        if unknown:
            raise ConfigError(f"{where}: unknown key(s) {unknown}; allowed: {list(allowed)}")
        return dict(values)

    def _parse_normalize(self, spec: Any) -> dict:
        if spec is None or spec is False:
            return {"norm_obs": False, "norm_reward": False}
        spec = {} if spec is True else self._check_keys(spec, NORMALIZE_KEYS, "normalize")
        out = {"norm_obs": True, "norm_reward": True, "clip_obs": 10.0, "clip_reward": 10.0,
               "gamma": float(self.hyperparams.get("gamma", 0.99)), "epsilon": 1e-8, **spec}
        for k in ("clip_obs", "clip_reward", "gamma", "epsilon"):
            v = out[k]
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (math.isfinite(v) and v > 0):
                raise ConfigError(f"normalize.{k} must be a finite number > 0, got {v!r}")
        for k in ("norm_obs", "norm_reward"):
            if not isinstance(out[k], bool):
                raise ConfigError(f"normalize.{k} must be true or false, got {out[k]!r}")
        return out

    def _parse_evaluation(self, spec: Any) -> dict:
        spec = self._check_keys(spec, EVALUATION_KEYS, "evaluation")
        out = {"freq": 0, "n_subjects": 4, "seed": 20161, "subjects": None, "initial_fatigue": 1.0, **spec}
        _positive_int(out["freq"], "evaluation.freq", 0)
        _positive_int(out["n_subjects"], "evaluation.n_subjects")
        _positive_int(out["seed"], "evaluation.seed", 0)
        if out["subjects"] is not None and (isinstance(out["subjects"], str) or not out["subjects"]):
            raise ConfigError(f"evaluation.subjects must be a non-empty list of subjects, got {out['subjects']!r}")
        bounds = parse_initial_fatigue(out["initial_fatigue"], "evaluation.initial_fatigue")
        if bounds is None or bounds[0] != bounds[1]:
            raise ConfigError("evaluation.initial_fatigue must be one number in (0, 1] (evaluation is deterministic)")
        return out

    # --- views ------------------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """The resolved configuration (all defaults filled) as YAML-ready data."""
        out: dict[str, Any] = {
            "env_id": self.env_id, "algo": self.algo, "policy": self.policy, "n_timesteps": self.n_timesteps,
            "n_envs": self.n_envs, "seed": self.seed, "mode": self.mode,
        }
        if self.allocation is not None:
            out["allocation"] = self.allocation.to_dict()
        out.update({
            "action_repeat": self.action_repeat,
            "termination_penalty": self.termination_penalty,
            "env_kwargs": copy.deepcopy(self.env_kwargs),
            "train_env_kwargs": copy.deepcopy(self.train_env_kwargs),
            "domain_randomization": copy.deepcopy(self.domain_randomization),
            "normalize": dict(self.normalize), "evaluation": copy.deepcopy(self.evaluation),
            "checkpoint_freq": self.checkpoint_freq, "torch_threads": self.torch_threads, "device": self.device,
            **copy.deepcopy(self.hyperparams),
        })
        return out

    def algo_kwargs(self) -> dict[str, Any]:
        """Hyperparameters as the SB3 constructor takes them (schedules, policy_kwargs, tuples)."""
        kw = copy.deepcopy(self.hyperparams)
        for key in ("learning_rate", "clip_range"):
            if isinstance(kw.get(key), str):
                kw[key] = _schedule(kw[key], key)
        if "policy_kwargs" in kw:
            kw["policy_kwargs"] = _policy_kwargs(kw["policy_kwargs"])
        if isinstance(kw.get("train_freq"), list):
            kw["train_freq"] = tuple(kw["train_freq"])
        return kw


def _schedule(spec: str, where: str) -> Callable[[float], float]:
    """``"lin_<v>"``: linear decay from ``v`` to 0 over training (RL Zoo convention)."""
    if not spec.startswith("lin_"):
        raise ConfigError(f"{where} must be a number or 'lin_<value>', got {spec!r}")
    try:
        start = float(spec[4:])
    except ValueError:
        raise ConfigError(f"{where} must be a number or 'lin_<value>', got {spec!r}") from None

    def schedule(progress_remaining: float) -> float:
        return progress_remaining * start

    return schedule


def _policy_kwargs(spec: Any) -> dict:
    if not isinstance(spec, Mapping):
        raise ConfigError(f"policy_kwargs must be a mapping, got {spec!r}")
    out = dict(spec)
    if "activation_fn" in out:
        import torch.nn as nn

        classes = {"tanh": nn.Tanh, "relu": nn.ReLU, "elu": nn.ELU, "leaky_relu": nn.LeakyReLU, "silu": nn.SiLU}
        name = out["activation_fn"]
        if name not in classes:
            raise ConfigError(f"policy_kwargs.activation_fn must be one of {list(ACTIVATIONS)}, got {name!r}")
        out["activation_fn"] = classes[name]
    return out


def load_config(source: str | Path | Mapping[str, Any] | TrainConfig) -> TrainConfig:
    """A :class:`TrainConfig` from a YAML path, a mapping or a config (returned as a copy)."""
    if isinstance(source, TrainConfig):
        return copy.deepcopy(source)
    if isinstance(source, (str, Path)):
        path = Path(source)
        if not path.is_file():
            raise ConfigError(f"config file not found: {path}")
        with path.open() as fh:
            data = yaml.safe_load(fh)
        try:
            return TrainConfig.from_mapping(data)
        except ConfigError as exc:
            raise ConfigError(f"{path}: {exc}") from exc
    return TrainConfig.from_mapping(source)
