"""Native batched knee environment: numpy over the batch, the single env's per-step functions.

``gym.make_vec("fes_gym/KneeFES-v0", num_envs=N, vectorization_mode="vector_entry_point")``.
The batch runs through a numba loop of the single env's compiled RK4 step (``backend="numba"``,
the default where numba imports) or through the numpy evaluation of the same dynamics code
(``backend="numpy"``; agrees to rounding). Reward, termination, observation and info are the
functions of :mod:`fes_gym.envs.knee` evaluated on arrays. Seeding, ``reset_at`` and the
``NEXT_STEP`` autoreset are those of :class:`~fes_gym.envs.base.PlantVectorEnv`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..errors import ConfigError
from ..plants.knee import HALF_PI, M0, N_PARAMS, THETA_EQ, knee_batch_kernel, knee_gain_kernel, knee_step_kernel
from .base import PlantVectorEnv
from .knee import (
    MAX_ANGULAR_VELOCITY,
    KneeEnv,
    knee_info,
    knee_observation,
    knee_reward,
    motor_power,
    termination_reason,
)


class KneeVectorEnv(PlantVectorEnv):
    """Batched :class:`~fes_gym.envs.knee.KneeEnv`; see that class for spaces, reward and info."""

    env_class = KneeEnv
    template: KneeEnv

    def __init__(self, num_envs: int = 1, backend: str | None = None, **kwargs: Any) -> None:
        super().__init__(num_envs, backend, **kwargs)
        n = self.num_envs
        self.hybrid = self.template.hybrid
        t = self.template
        self._times, self._n_steps = t._times, t._n_steps
        self._ref, self._tau_d = t._ref, t._tau_d
        self._P = np.zeros((N_PARAMS, n))
        self._P_rows = np.zeros((n, N_PARAMS))  # contiguous per env, for the numba loop
        self._I = np.zeros((2, n))  # I_t, I_s per env
        self._X = np.zeros((4, n))
        self._k = np.zeros(n, dtype=np.int64)
        self._last = np.zeros((self.n_act, n))
        self._applied = np.zeros((2, n))
        self._form: str | None = None

    def _load(self, j: int, x0: tuple[float, ...]) -> None:
        env = self.template
        if self._form is None:
            self._form = env.plant.form
            self._gain_kernel = knee_gain_kernel(self._form, "numpy")
            if self.backend == "numba":
                self._batch_kernel = knee_batch_kernel(self._form)
            else:
                self._step_kernel = knee_step_kernel(self._form, "numpy")
        elif env.plant.form != self._form:
            raise ConfigError("all sub-environments must share one muscle form "
                              f"({self._form!r}); got {env.plant.form!r}")
        self._P[:, j] = env.plant.p
        self._P_rows[j] = env.plant.p
        subject = env._plant_subject
        assert subject is not None  # the template's episode has begun
        self._I[:, j] = (subject["I_t"], subject["I_s"])
        self._X[:, j] = x0
        self._k[j] = 0
        self._last[:, j] = env._rest_action
        self._applied[:, j] = 0.0

    def _step_batch(self, A: np.ndarray, pending: np.ndarray):
        cfg = self.config
        U = 0.5 * (A[:, 0] + 1.0)
        I = A[:, 1] * cfg.i_max if self.hybrid else np.zeros(self.num_envs)
        X, h, n = self._X, cfg.dt / cfg.substeps, cfg.substeps
        # sub-envs that were just reset ignore their action: their integration is discarded
        if self.backend == "numba":
            Xn = self._batch_kernel(X, U, I, self._tau_d[self._k], self._P_rows, h, n)
        else:
            Xn = np.array(self._step_kernel(X[0], X[1], X[2], X[3], U, I, self._tau_d[self._k], self._P, h, n))
        self._X = np.where(pending, X, Xn)
        self._k = np.where(pending, 0, self._k + 1)
        self._last = np.where(pending, self._last, A.T)
        self._applied = np.where(pending, 0.0, np.stack([U, I]))
        th, thd, _, mu = self._X
        p_motor = motor_power(cfg, I, thd) if self.hybrid else np.zeros(self.num_envs)
        reward = knee_reward(cfg, self._ref[0][self._k] - th, U, p_motor, mu, np.maximum)
        phi = HALF_PI - th - self._P[THETA_EQ]
        lo, hi = cfg.safe_knee_angle
        terminated = ~((phi >= lo) & (phi <= hi)) | ~(np.abs(thd) <= MAX_ANGULAR_VELOCITY)
        reason = np.full(self.num_envs, "", dtype=object)
        for j in np.flatnonzero(terminated):
            reason[j] = termination_reason(cfg, float(phi[j]), float(thd[j]))
        return reward, terminated, self._k >= self._n_steps, reason

    def _observation(self) -> np.ndarray:
        th, thd, act, mu = self._X
        k, ref = self._k, self._ref
        cols = knee_observation(self.hybrid, self.config.observe == "full", th, thd, act, mu, ref[0][k], ref[1][k],
                                ref[2][k], self._last[0], self._last[-1])
        return np.stack(cols, axis=1).astype(np.float32)

    def _info(self) -> dict[str, Any]:
        th, thd, act, mu = self._X
        k = self._k
        started = k > 0
        U = np.where(started, self._applied[0], 0.0)
        I = np.where(started, self._applied[1], 0.0)
        phi = HALF_PI - th - self._P[THETA_EQ]
        stim_mA = np.where(U > 0, self._I[0] + U * (self._I[1] - self._I[0]), 0.0)
        gain = self._gain_kernel(phi, -thd, self._P[M0:M0 + 6])
        ref = self._ref
        return knee_info(self.config, np.zeros(self.num_envs), self._times[k], th.copy(), thd.copy(), act.copy(),
                         mu.copy(), phi, ref[0][k], ref[1][k], ref[2][k], U, I, stim_mA, gain,
                         np.where(started, self._tau_d[np.maximum(k - 1, 0)], 0.0), self._ids.copy())


class KneeFESVectorEnv(KneeVectorEnv):
    """``KneeVectorEnv(hybrid=False)`` under its old name."""

    def __init__(self, num_envs: int = 1, **kwargs: Any) -> None:
        super().__init__(num_envs, hybrid=False, **kwargs)


class KneeHybridVectorEnv(KneeVectorEnv):
    """``KneeVectorEnv(hybrid=True)`` under its old name."""

    def __init__(self, num_envs: int = 1, **kwargs: Any) -> None:
        super().__init__(num_envs, hybrid=True, **kwargs)
