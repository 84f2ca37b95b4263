"""Native batched knee environments: numpy over the batch, same dynamics code as the single env.

``gym.make_vec("fes_gym/KneeFES-v0", num_envs=N, vectorization_mode="vector_entry_point")``.
The batch runs through a numba loop of the single env's compiled RK4 step (``backend="numba"``,
the default where numba imports) or through the numpy evaluation of the same dynamics code
(``backend="numpy"``; agrees to rounding, ~2x slower at 1024 envs).
Sub-environment ``k`` reset with ``seed=s`` follows the single env reset with ``seed=s + k``
step for step (Gymnasium's ``SyncVectorEnv`` seeding convention). Autoreset is ``NEXT_STEP``: the
step after an episode ends resets that sub-environment, ignores its action and returns reward 0.
``info`` holds one array per key of the single env (no ``_key`` masks: every key is present for
every sub-environment), plus ``termination_reason`` (object array, ``""`` where not terminated).
"""

from __future__ import annotations

import math
from typing import Any, Optional

import gymnasium as gym
import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from ..errors import ConfigError
from ..plants.knee import (
    HALF_PI, M0, N_PARAMS, THETA_EQ, default_backend, knee_batch_kernel, knee_gain_kernel, knee_step_kernel,
)
from .knee import MAX_ANGULAR_VELOCITY, KneeFESEnv, KneeHybridEnv, check_batch_action, fes_power


class KneeVectorEnv(VectorEnv):
    """Batched :class:`~fes_gym.envs.knee.KneeEnv`; see that class for spaces, reward and info."""

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}
    hybrid = False
    env_id = "fes_gym/KneeFES-v0"

    def __init__(self, num_envs: int = 1, backend: Optional[str] = None, **kwargs: Any) -> None:
        if not (isinstance(num_envs, int) and num_envs >= 1):
            raise ConfigError(f"num_envs must be a positive integer, got {num_envs!r}")
        kwargs.pop("render_mode", None)
        self.num_envs = num_envs
        # A single env validates the kwargs and supplies the spaces, the time grid and the
        # per-subject setup (plant, rest angle, initial state drawn from each sub-env's rng).
        template = (KneeHybridEnv if self.hybrid else KneeFESEnv)(**kwargs)
        self._template = template
        self.config = template.config
        self.actuators = template.actuators
        self.n_act = len(self.actuators)
        self.observation_names = template.observation_names
        self.single_action_space = template.action_space
        self.single_observation_space = template.observation_space
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self._times, self._n_steps = template._times, template._n_steps
        self._ref, self._tau_d = template._ref, template._tau_d
        self._P = np.zeros((N_PARAMS, num_envs))
        self._P_rows = np.zeros((num_envs, N_PARAMS))  # contiguous per env, for the numba loop
        self._ids = np.full(num_envs, "", dtype=object)
        self._backend = backend if backend is not None else default_backend()
        if self._backend not in ("numba", "numpy"):
            raise ConfigError(f"backend must be 'numba' or 'numpy', got {backend!r}")
        self._rest = np.zeros(num_envs)
        self._I = np.zeros((2, num_envs))  # I_t, I_s per env
        self._rngs = [seeding.np_random(None)[0] for _ in range(num_envs)]
        self._X = np.zeros((4, num_envs))
        self._k = np.zeros(num_envs, dtype=np.int64)
        self._last = np.zeros((self.n_act, num_envs))
        self._applied = np.zeros((2, num_envs))
        self._done = np.zeros(num_envs, dtype=bool)
        self._form: Optional[str] = None

    @property
    def description(self):
        return self._template.description

    # --- per-env reset ---------------------------------------------------------------------
    def _reset_one(self, j: int, options: dict) -> None:
        env = self._template
        env.np_random = self._rngs[j]
        env.reset(options=options or None)
        if self._form is None:
            self._form = env.plant.form
            self._gain_kernel = knee_gain_kernel(self._form, "numpy")
            if self._backend == "numba":
                self._batch_kernel = knee_batch_kernel(self._form)
            else:
                self._step_kernel = knee_step_kernel(self._form, "numpy")
        elif env.plant.form != self._form:
            raise ConfigError("all sub-environments must share one muscle form "
                              f"({self._form!r}); got {env.plant.form!r}")
        self._P[:, j] = env.plant.p
        self._P_rows[j] = env.plant.p
        self._ids[j] = env._plant_subject.id
        self._I[:, j] = (env._plant_subject["I_t"], env._plant_subject["I_s"])
        self._X[:, j] = env._x
        self._k[j] = 0
        self._last[:, j] = env._rest_action
        self._applied[:, j] = 0.0
        self._done[j] = False

    def reset(self, *, seed: Optional[int | list] = None, options: Optional[dict] = None):
        if seed is not None:
            seeds = seed if isinstance(seed, (list, tuple)) else [seed + j for j in range(self.num_envs)]
            if len(seeds) != self.num_envs:
                raise ConfigError(f"reset: got {len(seeds)} seeds for {self.num_envs} envs")
            self._rngs = [seeding.np_random(s)[0] for s in seeds]
        for j in range(self.num_envs):
            self._reset_one(j, options or {})
        return self._observation(), self._info()

    def reset_at(self, indices: Any, options: Optional[dict | list[dict]] = None,
                 seeds: Optional[list[int]] = None):
        """Reset the sub-environments ``indices`` now (same-step autoreset for wrappers).

        ``options`` is one dict for all or a list with one per index; ``seeds`` reseeds their
        generators first. Their pending ``NEXT_STEP`` autoreset is cleared. Returns the whole
        batch's ``(obs, info)``.
        """
        indices = [int(j) for j in np.atleast_1d(indices)]
        opts = options if isinstance(options, list) else [options or {}] * len(indices)
        if len(opts) != len(indices) or (seeds is not None and len(seeds) != len(indices)):
            raise ConfigError("reset_at: options and seeds need one entry per index")
        for n, j in enumerate(indices):
            if seeds is not None:
                self._rngs[j] = seeding.np_random(int(seeds[n]))[0]
            self._reset_one(j, opts[n])
        return self._observation(), self._info()

    # --- stepping --------------------------------------------------------------------------
    def step(self, actions: Any):
        if self._form is None:
            raise gym.error.ResetNeeded("call reset() before step()")
        A = check_batch_action(actions, self.num_envs, self.n_act)
        cfg = self.config
        # NEXT_STEP autoreset: sub-envs that ended on the previous step start over now and
        # ignore their action (their integration below is discarded).
        pending = self._done.copy()
        for j in np.flatnonzero(pending):
            self._reset_one(j, {})
        U = 0.5 * (A[:, 0] + 1.0)
        I = A[:, 1] * cfg.i_max if self.hybrid else np.zeros(self.num_envs)
        X, h, n = self._X, cfg.dt / cfg.substeps, cfg.substeps
        if self._backend == "numba":
            self._X = self._batch_kernel(X, U, I, self._tau_d[self._k], self._P_rows, h, n)
        else:
            self._X = np.array(self._step_kernel(X[0], X[1], X[2], X[3], U, I, self._tau_d[self._k], self._P, h, n))
        self._X = np.where(pending, X, self._X)
        self._k = np.where(pending, 0, self._k + 1)
        self._last = np.where(pending, self._last, A.T)
        self._applied = np.where(pending, 0.0, np.stack([U, I]))
        th, thd, _, mu = self._X
        e = self._ref[0][self._k] - th
        p_motor = (cfg.motor_resistance * I * I + cfg.K_m * I * thd) if self.hybrid else np.zeros(self.num_envs)
        w = cfg.weights
        reward = -(w["tracking"] * e * e + w["stimulation"] * U * U
                   + w["motor_power"] * np.maximum(p_motor, 0.0) + w["fatigue"] * (1.0 - mu))
        phi = HALF_PI - th - self._P[THETA_EQ]
        lo, hi = cfg.safe_knee_angle
        out_of_range = ~((phi >= lo) & (phi <= hi))
        too_fast = ~(np.abs(thd) <= MAX_ANGULAR_VELOCITY)
        terminated = out_of_range | too_fast
        truncated = self._k >= self._n_steps
        reason = np.full(self.num_envs, "", dtype=object)
        for j in np.flatnonzero(terminated):
            reason[j] = (f"knee angle {math.degrees(phi[j]):.1f} deg left the safe range "
                         f"[{math.degrees(lo):.1f}, {math.degrees(hi):.1f}] deg" if out_of_range[j] else
                         f"angular velocity {thd[j]:.1f} rad/s beyond {MAX_ANGULAR_VELOCITY} rad/s")
        reward[pending] = 0.0
        terminated[pending] = truncated[pending] = False
        reason[pending] = ""
        self._done = terminated | truncated
        info = self._info()
        info["termination_reason"] = reason
        return self._observation(), reward, terminated, truncated, info

    def _observation(self) -> np.ndarray:
        th, thd, act, mu = self._X
        k = self._k
        cols = [th, thd, self._ref[0][k], self._ref[1][k], self._ref[2][k], 0.5 * (self._last[0] + 1.0)]
        if self.hybrid:
            cols.append(self._last[1])
        if self.config.observe == "full":
            cols += [act, mu]
        return np.stack(cols, axis=1).astype(np.float32)

    def _info(self) -> dict[str, Any]:
        th, thd, act, mu = self._X
        k = self._k
        started = k > 0
        U = np.where(started, self._applied[0], 0.0)
        I = np.where(started, self._applied[1], 0.0)
        cfg = self.config
        phi = HALF_PI - th - self._P[THETA_EQ]
        stim_mA = np.where(U > 0, self._I[0] + U * (self._I[1] - self._I[0]), 0.0)
        gain = self._gain_kernel(phi, -thd, self._P[M0:M0 + 6])
        return {
            "time": self._times[k],
            "angle": th.copy(),
            "knee_angle": phi,
            "angular_velocity": thd.copy(),
            "reference": self._ref[0][k],
            "reference_dot": self._ref[1][k],
            "reference_ddot": self._ref[2][k],
            "error": self._ref[0][k] - th,
            "stimulation": U,
            "stimulation_mA": stim_mA,
            "activation": act.copy(),
            "fatigue": mu.copy(),
            "fes_torque": gain * act * mu,
            "motor_current": I,
            "motor_torque": cfg.K_m * I if self.hybrid else np.zeros(self.num_envs),
            "motor_power_W": (cfg.motor_resistance * I * I + cfg.K_m * I * thd) if self.hybrid
            else np.zeros(self.num_envs),
            "fes_power_W": fes_power(stim_mA),
            "disturbance_torque": np.where(started, self._tau_d[np.maximum(k - 1, 0)], 0.0),
            "subject": self._ids.copy(),
        }


class KneeFESVectorEnv(KneeVectorEnv):
    __doc__ = KneeVectorEnv.__doc__
    hybrid = False
    env_id = "fes_gym/KneeFES-v0"


class KneeHybridVectorEnv(KneeVectorEnv):
    __doc__ = KneeVectorEnv.__doc__
    hybrid = True
    env_id = "fes_gym/KneeHybrid-v0"
