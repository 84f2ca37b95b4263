"""Template env classes every plant builds on: what is the same for every plant lives here once.

A plant provides two small leaf classes (its module and its registry record, nothing else):

* a :class:`PlantEnv` subclass with the plant's config parsing and four hooks:
  ``_use_subject(subject)`` (build the episode's plant), ``_initial_state(options)`` (the starting
  state from the reset options, drawing from ``np_random``), ``_start(x0)`` (load it) and
  ``_step(action)`` (advance one control step with a validated action and return the Gymnasium
  5-tuple); plus ``_observation()``, ``_info()`` and ``render()``;
* a :class:`PlantVectorEnv` subclass naming its single env class in ``env_class`` and providing
  ``_load(j, x0)`` (start sub-env ``j`` from the template's plant), ``_step_batch(actions,
  pending)`` (advance the batch, returning rewards, terminations, truncations and reasons) and
  ``_observation()``, ``_info()``.

Seeding, reset options, subject and sampler resolution, ``reset_at``, the ``NEXT_STEP`` autoreset,
action checks, backend and render-mode checks are here. The vector env resets a sub-env through a
template single env whose ``np_random`` is that sub-env's generator, so sub-env ``k`` reset with
seed ``s`` draws exactly what a single env reset with ``s + k`` draws (``SyncVectorEnv``
convention). Variants (FES-only / hybrid, coupled / split crank) are constructor flags set by the
registry kwargs; the env id of a flag set comes from the plant's record
(:func:`fes_gym.registry.variant_with`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from ..errors import ConfigError
from ..plants.backend import resolve_backend
from ..plants.kernel_cache import HoldsKernels
from ..registry import variant_with
from ..subjects import Subject, load_subject
from ..validation import check_int, check_keys, check_numbers
from .actuators import Actuator, EnvDescription

RESET_OPTIONS = ("subject", "fatigue", "state")


def check_action(action: Any, n: int) -> list[float]:
    """Validate a normalized action: shape ``(n,)``, finite, inside [-1, 1]; else raise.

    Returns the action as Python floats.
    """
    return _validated_action(action, n)[1]


def check_action_array(action: Any, n: int) -> np.ndarray:
    """:func:`check_action` returning the action as a float64 array of shape ``(n,)`` (not a copy
    where it already is one)."""
    return _validated_action(action, n)[0]


def _validated_action(action: Any, n: int) -> tuple[np.ndarray, list[float]]:
    try:
        a = np.asarray(action, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"action must be {n} numbers in [-1, 1], got {action!r}") from exc
    if a.shape != (n,):
        raise ValueError(f"action must have shape ({n},), got {a.shape}")
    values = a.tolist()
    for v in values:
        if not -1.0 <= v <= 1.0:  # also false for NaN
            what = "finite" if not math.isfinite(v) else "in [-1, 1] (normalized; not clipped)"
            raise ValueError(f"action must be {what}, got {values}")
    return a, values


def check_batch_action(actions: Any, num_envs: int, n: int) -> np.ndarray:
    """Validate a batch of normalized actions, shape ``(num_envs, n)``; return it as float64."""
    try:
        A = np.asarray(actions, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"actions must be ({num_envs}, {n}) numbers in [-1, 1], got {actions!r}") from exc
    if A.shape != (num_envs, n):
        raise ValueError(f"actions must have shape ({num_envs}, {n}), got {A.shape}")
    if not np.all(np.abs(A) <= 1.0):  # also false for NaN
        check_action(A.reshape(-1), A.size)  # raises with the offending values
    return A


def check_seed(seed: Any, name: str = "seed") -> int:
    """A seed is a non-negative integer (Python or numpy); anything else raises ``ConfigError``."""
    return check_int(seed, name, 0)


class PlantEnv(gym.Env, HoldsKernels):
    """Single-env template; see the module docstring for the hooks a plant provides.

    Subclasses set ``plant_name`` (the registry record and the subjects' ``plant``) and
    ``variant_flags`` (the constructor flags that choose the env id, in registry-kwargs form).
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 50}
    plant_name: ClassVar[str] = ""
    reset_options: ClassVar[tuple[str, ...]] = RESET_OPTIONS
    config: Any
    actuators: tuple[Actuator, ...]
    observation_names: tuple[str, ...]

    def _init_template(self, render_mode: str | None, backend: str | None, flags: dict[str, bool]) -> None:
        """Checks shared by every plant's constructor; call first."""
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ConfigError(f"render_mode must be None or one of {self.metadata['render_modes']}, got {render_mode!r}")
        self.render_mode = render_mode
        self.backend = resolve_backend(backend)
        self.env_id = variant_with(self.plant_name, flags).id
        self._plant: Any = None
        self._plant_subject: Subject | None = None
        self._ended = ""  # how the episode ended ("" while it runs): stepping on raises ResetNeeded

    def _set_render_fps(self, dt: float) -> None:
        """Frames per second of real time: one frame per control step (RecordVideo plays at 1x)."""
        self.metadata = {**type(self).metadata, "render_fps": 1.0 / dt}

    # --- shared pieces -------------------------------------------------------------------------
    @property
    def plant(self) -> Any:
        """The simulated plant of the current episode."""
        if self._plant is None:
            raise gym.error.ResetNeeded("call reset() before using the plant")
        return self._plant

    @property
    def subject(self) -> Subject | None:
        """The subject of the current episode (the fixed subject before the first reset)."""
        return self._plant_subject or self.config.fixed_subject

    def _begin_episode(self, options: dict | None) -> Any:
        """Check the reset options, resolve the subject and return the starting state."""
        options = check_keys(options or {}, "reset options", self.reset_options)
        for name, ndims in (("fatigue", (0, 1)), ("state", (1,))):  # the plant checks shape and range
            if name in options:
                check_numbers(options[name], f"reset option {name!r}", ndims)
        cfg = self.config
        if "subject" in options:
            try:
                subject = load_subject(options["subject"])
            except ValueError as exc:
                raise ConfigError(f"reset option 'subject': {exc}") from exc
        elif cfg.sampler is not None:
            subject = load_subject(cfg.sampler(self.np_random))
        else:
            subject = cfg.fixed_subject
        if subject is not self._plant_subject:
            if subject.plant != self.plant_name:
                raise ConfigError(f"subject {subject.id!r} is a {subject.plant!r} subject; "
                                  f"this env needs plant {self.plant_name!r}")
            self._use_subject(subject)
            self._plant_subject = subject
        return self._initial_state(options)

    # --- Gymnasium API ---------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=None if seed is None else check_seed(seed))
        self._start(self._begin_episode(options))
        self._ended = ""
        return self._observation(), self._info()

    def step(self, action: Any):
        if self._plant is None:
            raise gym.error.ResetNeeded("call reset() before step()")
        if self._ended:
            raise gym.error.ResetNeeded(f"the episode {self._ended}: call reset() before step()")
        out = self._step(self._check_action(action))
        if out[2]:
            self._ended = f"terminated ({out[4].get('termination_reason', '')})"
        elif out[3]:
            self._ended = "was truncated (its duration elapsed)"
        return out

    @property
    def max_episode_steps(self) -> int:
        """Control steps until the episode is truncated, ``round(duration / dt)``.

        The registered spec's ``max_episode_steps`` stays ``None``: the episode length follows the
        ``duration`` kwarg (or the task's), so a fixed ``TimeLimit`` would disagree with it.
        """
        return int(round(self.config.task_obj.duration / self.config.dt))

    def _check_action(self, action: Any) -> Any:
        """The validated action in the form ``_step`` takes: Python floats (a plant may override)."""
        return _validated_action(action, self.n_act)[1]

    def _check_render(self) -> bool:
        """Whether to draw a frame (rgb_array mode, after a reset)."""
        if self.render_mode != "rgb_array":
            return False
        if self._plant is None:
            raise gym.error.ResetNeeded("call reset() before render()")
        return True

    # --- hooks ---------------------------------------------------------------------------------
    n_act: int

    @property
    def description(self) -> EnvDescription:
        """What a policy may know before acting (see :mod:`baselines.base`)."""
        raise NotImplementedError

    def _use_subject(self, subject: Subject) -> None:
        raise NotImplementedError

    def _initial_state(self, options: dict) -> Any:
        raise NotImplementedError

    def _start(self, x0: Any) -> None:
        raise NotImplementedError

    def _step(self, action: Any) -> tuple:
        raise NotImplementedError

    def _observation(self) -> np.ndarray:
        raise NotImplementedError

    def _info(self) -> dict[str, Any]:
        raise NotImplementedError

    def _transition(self, reward: Any, terminated: Any, truncated: Any, reason: Any) -> tuple:
        """The Gymnasium step tuple of one step's outcome (a plant's ``_step`` ends with this):
        the observation and info after it, with ``termination_reason`` on termination."""
        info = self._info()
        if terminated:
            info["termination_reason"] = reason
        return self._observation(), float(reward), bool(terminated), bool(truncated), info


class PlantVectorEnv(VectorEnv, HoldsKernels):
    """Native vector-env template; see the module docstring for the hooks a plant provides.

    ``info`` holds one array per key of the single env with the batch first (no ``_key`` masks:
    every key is present for every sub-environment), plus ``termination_reason`` (object array,
    ``""`` where not terminated). Autoreset is ``NEXT_STEP``: the step after an episode ends resets
    that sub-environment, ignores its action and returns reward 0.
    """

    metadata: dict[str, Any] = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}
    env_class: ClassVar[Callable[..., PlantEnv]]
    """The plant's single-env class, called with the vector env's ``backend`` and kwargs."""

    def __init__(self, num_envs: int = 1, backend: str | None = None, **kwargs: Any) -> None:
        self.num_envs = check_int(num_envs, "num_envs", 1)
        kwargs.pop("render_mode", None)
        # A single env validates the kwargs and supplies the spaces, the time grid and the
        # per-episode setup (subject, plant, initial state drawn from each sub-env's rng).
        self.template: PlantEnv = self.env_class(backend=backend, **kwargs)
        t = self.template
        self.backend = t.backend
        self.config = t.config
        self.env_id = t.env_id
        self.actuators = t.actuators
        self.n_act = len(self.actuators)
        self.observation_names = t.observation_names
        self.single_action_space = t.action_space
        self.single_observation_space = t.observation_space
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self._rngs = [seeding.np_random(None)[0] for _ in range(self.num_envs)]
        self._ids = np.full(self.num_envs, "", dtype=object)
        self.subjects: list[Subject | None] = [None] * self.num_envs
        """The subject of each sub-env's current episode (``None`` before its first reset)."""
        self._done = np.zeros(self.num_envs, dtype=bool)
        self._started = False

    @property
    def description(self) -> EnvDescription:
        """What a policy may know before acting (the template single env's description)."""
        return self.template.description

    @property
    def max_episode_steps(self) -> int:
        """Control steps of each sub-env's episode (see :attr:`PlantEnv.max_episode_steps`)."""
        return self.template.max_episode_steps

    def _seeds(self, seed: Any, n: int, name: str) -> list[int]:
        if isinstance(seed, (list, tuple, np.ndarray)):
            if len(seed) != n:
                raise ConfigError(f"{name}: got {len(seed)} seeds for {n} envs")
            return [check_seed(s, name) for s in seed]
        s = check_seed(seed, name)
        return [s + j for j in range(n)]

    def _reset_one(self, j: int, options: dict | None) -> None:
        env = self.template
        env.np_random = self._rngs[j]
        x0 = env._begin_episode(options)
        self._load(j, x0)
        assert env._plant_subject is not None  # _begin_episode set it
        self._ids[j] = env._plant_subject.id
        self.subjects[j] = env._plant_subject
        self._done[j] = False

    # --- Gymnasium API ---------------------------------------------------------------------------
    def reset(self, *, seed: int | Sequence[int] | None = None, options: dict | None = None):
        """Reset every sub-env; ``seed`` is one integer (sub-env ``k`` gets ``seed + k``) or a list."""
        if seed is not None:
            self._rngs = [seeding.np_random(s)[0] for s in self._seeds(seed, self.num_envs, "seed")]
        for j in range(self.num_envs):
            self._reset_one(j, options)
        self._started = True
        return self._observation(), self._info()

    def reset_at(self, indices: Any, options: dict | list[dict] | None = None,
                 seeds: Sequence[int] | None = None):
        """Reset the sub-environments ``indices`` now (same-step autoreset for wrappers).

        ``options`` is one dict for all or a list with one per index; ``seeds`` (one per index)
        reseeds their generators first. Their pending ``NEXT_STEP`` autoreset is cleared. Returns
        the whole batch's ``(obs, info)``.
        """
        if not self._started:
            raise gym.error.ResetNeeded("call reset() before reset_at()")
        idx = [check_int(j, "reset_at index", 0, self.num_envs - 1) for j in np.atleast_1d(indices).tolist()]
        opts = options if isinstance(options, list) else [options] * len(idx)
        if len(opts) != len(idx):
            raise ConfigError(f"reset_at: options and seeds need one entry per index; got {len(opts)} options "
                              f"for {len(idx)} indices")
        if seeds is not None and (isinstance(seeds, (str, bytes)) or len(seeds) != len(idx)):
            raise ConfigError(f"reset_at: options and seeds need one entry per index; got seeds {seeds!r} "
                              f"for {len(idx)} indices")
        new_seeds = None if seeds is None else [check_seed(s, "reset_at seed") for s in seeds]
        for n, j in enumerate(idx):
            if new_seeds is not None:
                self._rngs[j] = seeding.np_random(new_seeds[n])[0]
            self._reset_one(j, opts[n])
        return self._observation(), self._info()

    def step(self, actions: Any):
        if not self._started:
            raise gym.error.ResetNeeded("call reset() before step()")
        A = check_batch_action(actions, self.num_envs, self.n_act)
        # NEXT_STEP autoreset: sub-envs that ended on the previous step start over now and
        # ignore their action.
        pending = self._done.copy()
        for j in np.flatnonzero(pending).tolist():
            self._reset_one(j, None)
        reward, terminated, truncated, reason = self._step_batch(A, pending)
        reward[pending] = 0.0
        terminated[pending] = truncated[pending] = False
        reason[pending] = ""
        self._done = terminated | truncated
        info = self._info()
        info["termination_reason"] = reason
        return self._observation(), reward, terminated, truncated, info

    # --- hooks ---------------------------------------------------------------------------------
    def _load(self, j: int, x0: Any) -> None:
        raise NotImplementedError

    def _step_batch(self, actions: np.ndarray, pending: np.ndarray) -> tuple:
        """Advance the batch; return ``(reward, terminated, truncated, reason)`` arrays, ``reason``
        an object array of termination reasons (``""`` where none)."""
        raise NotImplementedError

    def _observation(self) -> np.ndarray:
        raise NotImplementedError

    def _info(self) -> dict[str, Any]:
        raise NotImplementedError
