"""Native batched cycling environments: one numba loop (or numpy) over the batch.

``gym.make_vec("fes_gym/Cycle-v0", num_envs=N, vectorization_mode="vector_entry_point")``.
Every sub-environment is a column of the same :class:`~fes_gym.envs.cycle.CycleBatch` the
single env runs with one column, so with ``backend="numba"`` (default where numba imports)
sub-environment ``k`` reset with ``seed=s`` follows the single env reset with ``seed=s + k`` bit
for bit (Gymnasium's ``SyncVectorEnv`` seeding convention); ``backend="numpy"`` evaluates the
same dynamics code on numpy arrays and agrees to rounding. Autoreset is ``NEXT_STEP``: the step
after an episode ends resets that sub-environment, ignores its action and returns reward 0.
``info`` holds one array per key of the single env with the batch first (per-muscle keys
``(N, 6)``; no ``_key`` masks: every key is present for every sub-environment), plus
``termination_reason`` (object array, ``""`` where not terminated). All sub-environments share
one electromechanical delay (subjects with another ``t_emd`` raise).
"""

from __future__ import annotations

from typing import Any, Optional

import gymnasium as gym
import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from ..errors import ConfigError
from .cycle import CycleBatch, CycleEnv, SplitCrankCycleEnv, default_backend
from .knee import check_batch_action


class CycleVectorEnv(VectorEnv):
    """Batched :class:`~fes_gym.envs.cycle.CycleEnv`; see that class for spaces, reward and info.

    Besides ``reset``/``step``, :meth:`reset_at` resets chosen sub-environments at once (for
    wrappers that need same-step autoreset), like :class:`~fes_gym.envs.KneeVectorEnv`.
    """

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}
    split = False
    env_id = "fes_gym/Cycle-v0"

    def __init__(self, num_envs: int = 1, backend: Optional[str] = None, **kwargs: Any) -> None:
        if not (isinstance(num_envs, int) and num_envs >= 1):
            raise ConfigError(f"num_envs must be a positive integer, got {num_envs!r}")
        kwargs.pop("render_mode", None)
        backend = backend if backend is not None else default_backend()
        if backend not in ("numba", "numpy"):
            raise ConfigError(f"backend must be 'numba' or 'numpy', got {backend!r}")
        self.num_envs = num_envs
        # A single env validates the kwargs and supplies the spaces and the per-episode setup
        # (subject, plant, initial state drawn from each sub-env's rng, disturbance noise).
        template = (SplitCrankCycleEnv if self.split else CycleEnv)(backend=backend, **kwargs)
        self._template = template
        self.config = template.config
        self.actuators = template.actuators
        self.n_act = template.n_act
        self.observation_names = template.observation_names
        self.single_action_space = template.action_space
        self.single_observation_space = template.observation_space
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self._core = CycleBatch(self.config, num_envs, backend, template._times, self.observation_names)
        self._rngs = [seeding.np_random(None)[0] for _ in range(num_envs)]
        self._ids = np.full(num_envs, "", dtype=object)
        self._done = np.zeros(num_envs, dtype=bool)
        self._started = False

    @property
    def description(self):
        return self._template.description

    # --- per-env reset ---------------------------------------------------------------------
    def _reset_one(self, j: int, options: dict) -> None:
        env = self._template
        env.np_random = self._rngs[j]
        x0 = env.initial_state(dict(options or {}))
        self._core.set_column(j, env.plant.p, x0, env._delay_steps)
        self._ids[j] = env._plant_subject.id
        self._done[j] = False

    def reset(self, *, seed: Optional[int | list] = None, options: Optional[dict] = None):
        if seed is not None:
            seeds = seed if isinstance(seed, (list, tuple)) else [seed + j for j in range(self.num_envs)]
            if len(seeds) != self.num_envs:
                raise ConfigError(f"reset: got {len(seeds)} seeds for {self.num_envs} envs")
            self._rngs = [seeding.np_random(s)[0] for s in seeds]
        for j in range(self.num_envs):
            self._reset_one(j, options or {})
        self._started = True
        return self._observation(), self._info()

    def reset_at(self, indices: Any, options: Optional[dict | list[dict]] = None,
                 seeds: Optional[list[int]] = None):
        """Reset the sub-environments ``indices`` now (same-step autoreset for wrappers).

        ``options`` is one dict for all or a list with one per index; ``seeds`` reseeds their
        generators first. Their pending ``NEXT_STEP`` autoreset is cleared. Returns the whole
        batch's ``(obs, info)``.
        """
        if not self._started:
            raise gym.error.ResetNeeded("call reset() before reset_at()")
        indices = [int(j) for j in np.atleast_1d(indices)]
        opts = options if isinstance(options, list) else [options or {}] * len(indices)
        if len(opts) != len(indices) or (seeds is not None and len(seeds) != len(indices)):
            raise ConfigError("reset_at: options and seeds need one entry per index")
        for n, j in enumerate(indices):
            if not 0 <= j < self.num_envs:
                raise ConfigError(f"reset_at: index {j} outside [0, {self.num_envs})")
            if seeds is not None:
                self._rngs[j] = seeding.np_random(int(seeds[n]))[0]
            self._reset_one(j, opts[n])
        return self._observation(), self._info()

    # --- stepping --------------------------------------------------------------------------
    def step(self, actions: Any):
        if not self._started:
            raise gym.error.ResetNeeded("call reset() before step()")
        A = check_batch_action(actions, self.num_envs, self.n_act)
        core = self._core
        # NEXT_STEP autoreset: sub-envs that ended on the previous step start over now and
        # ignore their action (their columns are not stepped).
        pending = self._done.copy()
        for j in np.flatnonzero(pending):
            self._reset_one(j, {})
        active = ~pending
        tau = core.tau_grid[core.k].T
        if self.config.disturbance_noise > 0:  # drawn from each sub-env's rng, as the single env does
            for j in np.flatnonzero(active):
                self._template.np_random = self._rngs[j]
                tau[:, j] = self._template.disturbance(int(core.k[j]))
        A = np.where(active[:, None], A, 0.0)
        core.step(A, tau, None if not pending.any() else active)
        terminated, reasons = core.terminations()
        reward = core.reward()
        truncated = core.k >= core.n_steps
        reward[pending] = 0.0
        terminated[pending] = truncated[pending] = False
        reason = np.array([r if not pending[j] else "" for j, r in enumerate(reasons)], dtype=object)
        self._done = terminated | truncated
        info = self._info()
        info["termination_reason"] = reason
        return self._observation(), reward, terminated, truncated, info

    def _observation(self) -> np.ndarray:
        return self._core.observation()

    def _info(self) -> dict[str, Any]:
        arrays, names, S = self._core.info()
        out: dict[str, Any] = dict(zip(names, S))
        for key, v in arrays.items():
            out[key] = v.T.copy() if v.ndim == 2 else v.copy()
        out["subject"] = self._ids.copy()
        return out


class SplitCrankCycleVectorEnv(CycleVectorEnv):
    __doc__ = CycleVectorEnv.__doc__
    split = True
    env_id = "fes_gym/SplitCrankCycle-v0"
