"""Native batched cycling environment: every sub-environment a column of one batch core.

``gym.make_vec("fes_gym/Cycle-v0", num_envs=N, vectorization_mode="vector_entry_point")``.
Every sub-environment is a column of the same :class:`~fes_gym.envs.cycle_batch.CycleBatch` the
single env runs with one column, so with ``backend="numba"`` (default where numba imports)
sub-environment ``k`` reset with ``seed=s`` follows the single env reset with ``seed=s + k`` bit
for bit; ``backend="numpy"`` evaluates the same dynamics code on numpy arrays and agrees to
rounding. Seeding, ``reset_at`` and the ``NEXT_STEP`` autoreset are those of
:class:`~fes_gym.envs.base.PlantVectorEnv`; per-muscle info keys are ``(N, 6)``. All
sub-environments share one electromechanical delay (subjects with another ``t_emd`` raise).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .base import PlantVectorEnv
from .cycle import CycleEnv
from .cycle_batch import CycleBatch


class CycleVectorEnv(PlantVectorEnv):
    """Batched :class:`~fes_gym.envs.cycle.CycleEnv`; see that class for spaces, reward and info."""

    env_class = CycleEnv
    template: CycleEnv

    def __init__(self, num_envs: int = 1, backend: str | None = None, **kwargs: Any) -> None:
        super().__init__(num_envs, backend, **kwargs)
        self.split = self.template.split
        self._core = CycleBatch(self.config, self.num_envs, self.backend, self.template._times,
                                self.observation_names)

    @property
    def core(self) -> CycleBatch:
        """The batch core whose columns are the sub-environments."""
        return self._core

    def _load(self, j: int, x0: np.ndarray) -> None:
        env = self.template
        self._core.set_column(j, env.plant.p, x0, env._delay_steps)

    def _step_batch(self, A: np.ndarray, pending: np.ndarray):
        core = self._core
        active = ~pending
        tau = core.tau_grid[core.k].T
        if self.config.disturbance_noise > 0:  # drawn from each sub-env's rng, as the single env does
            for j in np.flatnonzero(active):
                self.template.np_random = self._rngs[j]
                tau[:, j] = self.template.disturbance(int(core.k[j]))
        A = np.where(active[:, None], A, 0.0)
        # reset columns are not stepped
        reward, terminated = core.advance(A, tau, None if not pending.any() else active)
        reason = np.full(self.num_envs, "", dtype=object)
        if terminated.any():
            reasons = core.terminations()[1]
            for j in np.flatnonzero(terminated):
                reason[j] = reasons[j]
        return reward, terminated, core.k >= core.n_steps, reason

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
    """``CycleVectorEnv(split=True)`` under its old name."""

    def __init__(self, num_envs: int = 1, **kwargs: Any) -> None:
        super().__init__(num_envs, split=True, **kwargs)
