"""Stable-Baselines3 ``VecEnv`` over any registered env's native vector env, with same-step autoreset.

The native vector env (``gym.make_vec(env_id, vectorization_mode="vector_entry_point")``, the
plant record's ``vector_env``) autoresets ``NEXT_STEP`` (the step after an episode ends resets that
sub-env and ignores its action). SB3 expects the ``SAME_STEP`` convention of its ``DummyVecEnv``:
the step that ends an episode already returns the first observation of the next one, with the last
observation in ``info["terminal_observation"]`` and ``info["TimeLimit.truncated"]`` set for
time-outs (PPO and SAC bootstrap from it). The adapter resets finished sub-envs inside the same
``step_wait`` with the vector env's ``reset_at(indices, options=None, seeds=None)``, so no step is
lost and every action acts on the plant.

Decision interval (``action_repeat = n``): the agent decides every ``n`` env steps and its action
is held over them (e.g. ``n = 10`` on the 500 Hz cycle: the agent acts at 50 Hz). In allocation
mode the held action is the FES share and the allocator still runs every env step (cadence loop,
observers and split at 500 Hz). The reward of a decision is the sum of the env's rewards over its
steps. A sub-env whose episode ends inside a decision reports the end at once (``terminal_observation``
is the observation at its last step) and is reset at once; for the rest of that decision it runs
its new episode under the idle action (allocation: share 0, the cadence loop with the motor alone;
direct: no stimulation, motor off) and the agent's first decision there sees the state that
follows. Those few steps' rewards belong to no decision and are dropped. With an episode length a
multiple of ``n`` (validated) this only happens after a termination.

Termination penalty (``termination_penalty = c``): the step that terminates an episode (not a
time-out) earns ``reward - c``. Where the env's reward is a sum of costs, ending early would
otherwise save the cost of the rest of the episode (e.g. a fall in the sit-to-stand).

Sub-env ``j`` seeded with ``s`` (``venv.seed(s)``, SB3's convention ``s + j``) follows a single
env ``reset(seed=s + j)`` wrapped the same way (:func:`make_single_env`: :class:`RandomInitialFatigue`,
the allocation wrapper, :class:`ActionRepeat`) step for step, as long as no episode ends inside a
decision.

Per-episode options: a random initial fatigue ``mu0 ~ U(low, high)`` (drawn from a per-sub-env
generator seeded from the sub-env's seed, separate from the env's own ``np_random``) and, for
evaluation, a fixed subject per sub-env (``subjects``).

``infos`` per sub-env hold only what SB3 reads (``terminal_observation``, ``TimeLimit.truncated``,
``termination_reason`` when terminated); the native env's full info of the last env step (before the
same-step resets) or reset, arrays over the batch, is :attr:`FesSB3VecEnv.step_info`, and the allocation diagnostics
of the last env step are :attr:`FesSB3VecEnv.allocation_info`. With ``record_steps = True`` the adapter
also keeps every env step of the last decision in :attr:`FesSB3VecEnv.env_steps` (for evaluation).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import VecEnv
from stable_baselines3.common.vec_env.base_vec_env import VecEnvStepReturn

import fes_gym  # noqa: F401  (registers the envs)
from fes_gym.envs import EnvDescription, PlantVectorEnv
from fes_gym.errors import ConfigError
from fes_gym.validation import check_number

from .allocation_base import AnyAllocationConfig, make_allocator

FatigueSpec = None | float | Sequence[float]
MAX_ACTION_REPEAT = 1000
_FATIGUE_STREAM = 0x5EED_FA71  # separates the fatigue draws from the env's own seed stream


def parse_initial_fatigue(spec: FatigueSpec, where: str = "initial_fatigue") -> tuple[float, float] | None:
    """``None``, a value ``mu0`` or a range ``[low, high]`` in (0, 1] -> ``(low, high)`` or ``None``."""
    if spec is None:
        return None
    if isinstance(spec, bool):
        raise ConfigError(f"{where} must be a number or [low, high], got {spec!r}")
    values = [spec] * 2 if isinstance(spec, (int, float)) else list(spec)
    if len(values) != 2 or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
        raise ConfigError(f"{where} must be a number or [low, high], got {spec!r}")
    lo, hi = float(values[0]), float(values[1])
    if not (0.0 < lo <= hi <= 1.0):
        raise ConfigError(f"{where} must satisfy 0 < low <= high <= 1, got {spec!r}")
    return lo, hi


def fatigue_rng(seed: int | None) -> np.random.Generator:
    """Generator of the initial-fatigue draws of an env seeded with ``seed``."""
    return np.random.default_rng(None if seed is None else [int(seed), _FATIGUE_STREAM])


def draw_fatigue(rng: np.random.Generator, bounds: tuple[float, float]) -> float:
    lo, hi = bounds
    return lo if lo == hi else float(rng.uniform(lo, hi))


class RandomInitialFatigue(gym.Wrapper):
    """Single-env twin of the adapter's initial fatigue: ``reset`` passes ``fatigue=mu0``.

    ``mu0 ~ U(low, high)`` from :func:`fatigue_rng` of the reset seed; an explicit
    ``options["fatigue"]`` wins.
    """

    def __init__(self, env: gym.Env, initial_fatigue: FatigueSpec) -> None:
        super().__init__(env)
        bounds = parse_initial_fatigue(initial_fatigue)
        if bounds is None:
            raise ConfigError("RandomInitialFatigue needs initial_fatigue (a number or [low, high])")
        self.bounds = bounds
        self._rng: np.random.Generator | None = None

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Any, dict[str, Any]]:
        if seed is not None or self._rng is None:
            self._rng = fatigue_rng(seed)
        options = {"fatigue": draw_fatigue(self._rng, self.bounds), **(options or {})}
        return self.env.reset(seed=seed, options=options)


def check_action_repeat(value: Any, where: str = "action_repeat") -> int:
    """``action_repeat`` must be an integer in [1, MAX_ACTION_REPEAT]."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 1 <= value <= MAX_ACTION_REPEAT:
        raise ConfigError(f"{where} must be an integer in [1, {MAX_ACTION_REPEAT}] (env steps per agent decision), "
                          f"got {value!r}")
    return int(value)


def idle_action(action_space: gym.Space, description: EnvDescription, allocation: bool) -> np.ndarray:
    """The action of a sub-env between an episode end and the next decision (module docstring)."""
    if allocation:
        assert isinstance(action_space, gym.spaces.Box)  # every allocator's action space is a Box
        return -np.ones(action_space.shape, dtype=np.float32)  # FES share 0
    return np.array([-1.0 if a.kind == "stimulation" else 0.0 for a in description.actuators], dtype=np.float32)


class FesSB3VecEnv(VecEnv):
    """SB3 ``VecEnv`` of ``num_envs`` episodes of a registered env, in direct or allocation mode.

    Args:
        env_id: a registered fes-gym env id (allocation mode: one whose plant has an allocator).
        num_envs: batch size.
        env_kwargs: keyword arguments of the env (``subject`` may be a callable ``rng -> subject``
            such as a :class:`~fes_gym.subjects.SubjectSampler` for per-episode subjects).
        allocation: allocation-mode settings (the plant's allocation config, e.g.
            :class:`~agents.allocation.AllocationConfig`); ``None`` is direct mode.
        initial_fatigue: ``None`` (the env's ``initial_fatigue``), a value or ``[low, high]``.
        subjects: one fixed subject per sub-env (evaluation on held-out subjects).
        action_repeat: env steps per agent decision (module docstring).
        termination_penalty: subtracted from the reward of a terminating step (module docstring).
    """

    def __init__(self, env_id: str, num_envs: int = 1, env_kwargs: dict | None = None,
                 allocation: AnyAllocationConfig | None = None, initial_fatigue: FatigueSpec = None,
                 subjects: Sequence[Any] | None = None, action_repeat: int = 1,
                 termination_penalty: float = 0.0) -> None:
        native = gym.make_vec(env_id, num_envs=num_envs, vectorization_mode="vector_entry_point",
                              **dict(env_kwargs or {})).unwrapped
        if not isinstance(native, PlantVectorEnv):
            raise ConfigError(f"env_id {env_id!r}: its vector env is no fes_gym PlantVectorEnv (with "
                              "reset_at(indices, options, seeds)), which the SB3 adapter needs")
        native.reset()  # a vector env is reset before its first reset_at; reset() below reseeds and redraws
        self.native = native
        self.env_id = env_id
        self.action_repeat = check_action_repeat(action_repeat)
        self.termination_penalty = check_number(termination_penalty, "termination_penalty", 0.0)
        n_steps = len(native.config.time_grid()) - 1
        if n_steps % self.action_repeat:
            raise ConfigError(f"action_repeat {self.action_repeat} must divide the episode's {n_steps} env steps "
                              "(choose duration or action_repeat accordingly)")
        self.fatigue_bounds = parse_initial_fatigue(initial_fatigue)
        if subjects is not None and len(subjects) != num_envs:
            raise ConfigError(f"subjects: got {len(subjects)} subjects for {num_envs} envs")
        self.subjects = list(subjects) if subjects is not None else None
        self.allocator = make_allocator(allocation, native.description, num_envs) if allocation is not None else None
        if self.allocator is not None:
            obs_space = self.allocator.observation_space(native.single_observation_space)
            act_space = self.allocator.action_space
        else:
            obs_space, act_space = native.single_observation_space, native.single_action_space
        self.idle_action = idle_action(act_space, native.description, self.allocator is not None)
        self.render_mode = None
        super().__init__(num_envs, obs_space, act_space)
        self._fatigue_rngs = [fatigue_rng(None) for _ in range(num_envs)]
        self._actions: np.ndarray | None = None
        self.step_info: dict[str, Any] = {}
        self.allocation_info: dict[str, np.ndarray] = {}
        self.record_steps = False
        """Keep every env step of a decision in :attr:`env_steps` (evaluation)."""
        self.env_steps: list[tuple[dict[str, Any], dict[str, np.ndarray], np.ndarray, np.ndarray]] = []
        """With :attr:`record_steps`: per env step of the last decision ``(info, allocation_info,
        reward, counts)``; ``counts`` marks the sub-envs whose step belongs to the decision's
        episode (not to an episode begun inside the decision)."""

    @property
    def description(self) -> EnvDescription:
        """The env's :class:`~fes_gym.envs.EnvDescription` (plant side, not the agent's spaces)."""
        return self.native.description

    # --- episodes ---------------------------------------------------------------------------
    def _episode_options(self, j: int) -> dict[str, Any]:
        opts: dict[str, Any] = {}
        if self.subjects is not None:
            opts["subject"] = self.subjects[j]
        if self.fatigue_bounds is not None:
            opts["fatigue"] = draw_fatigue(self._fatigue_rngs[j], self.fatigue_bounds)
        return opts

    def reset(self) -> np.ndarray:
        if any(self._options):
            raise NotImplementedError("FesSB3VecEnv takes its reset options from its constructor")
        seeds = [s for s in self._seeds if s is not None]  # SB3 sets every sub-env's seed or none
        reseed = bool(seeds)
        if reseed:
            self._fatigue_rngs = [fatigue_rng(s) for s in seeds]
        self._reset_seeds()
        indices = list(range(self.num_envs))
        obs, info = self.native.reset_at(indices, options=[self._episode_options(j) for j in indices],
                                         seeds=seeds if reseed else None)
        self.step_info = info
        return self._start_allocator(obs, info, indices) if self.allocator is not None else obs

    def _start_allocator(self, obs: np.ndarray, info: dict[str, Any], indices: Any) -> np.ndarray:
        """The allocator's :meth:`start` of the sub-envs ``indices``, telling an allocator whose model
        follows each episode's subject (``use_subjects``) which subjects they are."""
        assert self.allocator is not None
        use_subjects = getattr(self.allocator, "use_subjects", None)
        if use_subjects is not None:
            use_subjects([self.native.subjects[int(j)] for j in indices], indices)
        return self.allocator.start(obs, info, indices)

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions)

    def step_wait(self) -> VecEnvStepReturn:
        held = np.array(self._actions).reshape(self.num_envs, -1)  # a copy in the agent's dtype
        n = self.num_envs
        rewards = np.zeros(n)
        dones = np.zeros(n, dtype=bool)
        infos: list[dict[str, Any]] = [{} for _ in range(n)]
        self.env_steps = []
        for _ in range(self.action_repeat):
            if self.allocator is not None:
                env_actions, self.allocation_info = self.allocator.command(held)
            else:
                env_actions = held
            obs, reward, terminated, truncated, info = self.native.step(env_actions)
            self.step_info = info
            if self.allocator is not None:
                obs = self.allocator.update(obs, info)
            counts = ~dones
            rewards += np.where(counts, reward - self.termination_penalty * terminated, 0.0)
            if self.record_steps:
                self.env_steps.append((info, self.allocation_info, reward, counts))
            ending = terminated | truncated
            for j in np.flatnonzero(ending & counts):
                infos[j]["terminal_observation"] = obs[j].copy()
                infos[j]["TimeLimit.truncated"] = bool(truncated[j] and not terminated[j])
                if terminated[j]:
                    infos[j]["termination_reason"] = info["termination_reason"][j]
            dones |= ending
            ended = np.flatnonzero(ending)
            if len(ended):
                new_obs, new_info = self.native.reset_at(ended, options=[self._episode_options(int(j)) for j in ended])
                if self.allocator is not None:
                    new_obs = self._start_allocator(new_obs, new_info, ended)
                obs[ended] = new_obs[ended]
                held[ended] = self.idle_action
        return obs, rewards.astype(np.float32), dones, infos

    def close(self) -> None:
        self.native.close()

    # --- attribute access (SB3 API) ---------------------------------------------------------
    def _indices(self, indices: Any) -> list[int]:
        if indices is None:
            return list(range(self.num_envs))
        return [indices] if isinstance(indices, int) else list(indices)

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        """Attributes are shared by all sub-envs (one native env): the same value for each index."""
        value = self.render_mode if attr_name == "render_mode" else getattr(self.native, attr_name)
        return [value for _ in self._indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        raise NotImplementedError("FesSB3VecEnv: sub-envs share one native env; set attributes on .native")

    def env_method(self, method_name: str, *method_args: Any, indices: Any = None,
                   **method_kwargs: Any) -> list[Any]:
        raise NotImplementedError("FesSB3VecEnv: sub-envs share one native env; call methods on .native")

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        return [False for _ in self._indices(indices)]


class TerminationPenalty(gym.Wrapper):
    """Single-env twin of the adapter's termination penalty: a terminating step earns ``reward - c``."""

    def __init__(self, env: gym.Env, penalty: float) -> None:
        super().__init__(env)
        self.penalty = check_number(penalty, "termination_penalty", 0.0)

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        obs, reward, terminated, truncated, info = self.env.step(action)
        return obs, float(reward) - (self.penalty if terminated else 0.0), terminated, truncated, info


class ActionRepeat(gym.Wrapper):
    """Single-env twin of the adapter's decision interval: each action is held for ``n`` env steps.

    The reward is the sum over the steps; the info is the last step's. The episode's end stops the
    repeat (the caller resets).
    """

    def __init__(self, env: gym.Env, n: int) -> None:
        super().__init__(env)
        self.n = check_action_repeat(n)

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        total = 0.0
        for _ in range(self.n):
            obs, reward, terminated, truncated, info = self.env.step(action)
            total += float(reward)
            if terminated or truncated:
                break
        return obs, total, terminated, truncated, info


def make_single_env(env_id: str, env_kwargs: dict | None = None, allocation: AnyAllocationConfig | None = None,
                    initial_fatigue: FatigueSpec = None, action_repeat: int = 1,
                    termination_penalty: float = 0.0) -> gym.Env:
    """The single-env equivalent of one :class:`FesSB3VecEnv` sub-env (for tests and inspection)."""
    return wrap_single_env(gym.make(env_id, **dict(env_kwargs or {})), allocation, initial_fatigue, action_repeat,
                           termination_penalty)


def wrap_single_env(env: gym.Env, allocation: AnyAllocationConfig | None = None, initial_fatigue: FatigueSpec = None,
                    action_repeat: int = 1, termination_penalty: float = 0.0) -> gym.Env:
    """``env`` wrapped as one :class:`FesSB3VecEnv` sub-env: :class:`RandomInitialFatigue`, the
    allocation wrapper, :class:`TerminationPenalty`, :class:`ActionRepeat` (each only where it applies)."""
    from .allocation_base import make_allocation_wrapper

    if parse_initial_fatigue(initial_fatigue) is not None:
        env = RandomInitialFatigue(env, initial_fatigue)
    if allocation is not None:
        env = make_allocation_wrapper(env, allocation)
    if termination_penalty:
        env = TerminationPenalty(env, termination_penalty)
    if action_repeat != 1:
        env = ActionRepeat(env, action_repeat)
    return env


__all__ = ["ActionRepeat", "FesSB3VecEnv", "RandomInitialFatigue", "TerminationPenalty", "make_single_env",
           "parse_initial_fatigue", "wrap_single_env"]
