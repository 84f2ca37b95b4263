"""The cycling envs' batch core: ``N`` cycles stepped together as the columns of one state array.

The single envs (:mod:`fes_gym.envs.cycle`, ``N = 1``) and the native vector env
(:mod:`fes_gym.envs.cycle_vector`) run :class:`CycleBatch`: gating by the stimulation regions, the
electromechanical delay line, the compiled RK4 step, the power meter and the region masks of the
new state, rewards, terminations, observations and info, all written elementwise so a
sub-environment of a batch computes bit for bit what a single env computes.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from gymnasium import spaces

from ..errors import ConfigError
from ..plants.cycle import B_E, MUSCLES, N_PARAMS, DelayLine
from ..plants.kernel_cache import HoldsKernels
from ..tasks.cycle import SPIN_UP_GAINS
from ..units import RPM_PER_RAD_S
from .base import check_action
from .cycle_config import (
    ELECTRODE_RESISTANCE_OHM,
    MAX_CADENCE,
    STIM_AMPLITUDE_MA,
    STIM_FREQUENCY_HZ,
    CycleConfig,
)
from .cycle_kernels import _sum6, cycle_env_kernels, fused_step_kernel, info_row_names, state_rows

MAX_RIDER_TORQUE = 500.0  # N m: observation bound of the power-meter torque
MAX_POWER_TARGET = 500.0  # W: observation bound of a rider power target
MAX_TORQUE_TARGET = 50.0  # N m: observation bound of a desired interaction torque
_FES_POWER_GAIN = (STIM_FREQUENCY_HZ * 1e-6 * STIM_AMPLITUDE_MA * 1e-3) ** 2 * ELECTRODE_RESISTANCE_OHM  # W/us^2


class CycleBatch(HoldsKernels):
    """``N`` cycles stepped together: the computation shared by the single and vector envs.

    Holds the states ``X (n_x, N)``, parameters, the delay line of the gated pulse widths and the
    last inputs and measurements. :meth:`step` takes normalized actions ``(N, n_act)`` and the
    disturbance torques of the step; :meth:`info`, :meth:`observation` read the current values.
    """

    def __init__(self, config: CycleConfig, n: int, backend: str, times: np.ndarray,
                 observation_names: tuple[str, ...]) -> None:
        cfg = self.config = config
        self.split, self.n = cfg.split, n
        self.backend = backend
        self._advance, self._measure = cycle_env_kernels(self.split, backend)
        self.n_s = 2 if self.split else 1  # cranks (and motors)
        self.n_x = 16 if self.split else 14
        self.a0 = 4 if self.split else 2
        self.times = times
        self.n_steps = len(times) - 1
        task = cfg.task_obj
        self.q_ref, self.qd_ref, self.qdd_ref = (np.asarray(v, dtype=float) for v in task.reference(times))
        self.fes_on = task.fes_enabled(times)
        self._fes_on_list: list[bool] = self.fes_on.tolist()
        self.spin_on = task.spin_up_active(times)
        self._spin_on_list: list[bool] = self.spin_on.tolist()
        self.power_ref = task.rider_power_reference(times)
        self.torque_ref = task.interaction_torque_reference(times)
        self.tau_grid = cfg.disturbance_grid(times).reshape(len(times), -1)  # (steps + 1, n_s)
        self.half_pw = 0.5 * cfg.pw_max_us[:, None]
        self.observation_names = observation_names
        self._row_names = info_row_names(self.split, task.rider_power_W is not None,
                                         task.interaction_torque is not None, task.spin_up)
        self.rows = state_rows(self.split)
        # One float array holds the state blocks (views below) and the fused kernel's read-outs.
        self.F = np.zeros((self.rows["S"].start + len(self._row_names), n))
        self.X = self.F[self.rows["X"]]
        self.P = np.zeros((N_PARAMS, n))
        self.P_rows = np.zeros((n, N_PARAMS))
        self.k = np.zeros(n, dtype=np.int64)
        self.cmd = self.F[self.rows["cmd"]]          # commanded pulse widths (us)
        self.applied = self.F[self.rows["applied"]]  # after the regions and fes_start (us)
        self.muscle = self.F[self.rows["muscle"]]    # out of the delay line: what the muscles receive (us)
        self.I = self.F[self.rows["I"]]              # motor currents (A)
        self.tau = self.F[self.rows["tau"]]
        self.M = self.F[self.rows["M"]]
        self.q0 = self.F[self.rows["q0"]]            # crank angles at reset (spin-up offsets, rad)
        self.assist = self.F[self.rows["assist"]]    # spin-up currents of the last step (A)
        rows, a = self.rows, self.rows["X"].start + self.a0
        self._s_rows, self._region_rows = rows["S"], slice(rows["M"].stop - 6, rows["M"].stop)
        self._column_one = self.F[:, 0]
        # rows of the per-muscle info entries in their key order (the _us keys repeat applied, cmd),
        # the region masks, then (split) tau
        self._gather = np.r_[rows["applied"], rows["cmd"], rows["muscle"], a:a + 12, rows["applied"], rows["cmd"],
                             self._region_rows, rows["tau"] if self.split else slice(0, 0)]
        self.delay: DelayLine | None = None
        self._inv_pw = 1.0 / cfg.pw_max_us[:, None]
        assert cfg.i_max is not None  # resolved by CycleConfig.__post_init__
        self._i_max: float = cfg.i_max
        self._inv_i_max = 1.0 / cfg.i_max
        self._fes_gain = _FES_POWER_GAIN[:, None]
        self._obs = np.zeros((len(observation_names), n))
        space = cycle_observation_space(observation_names)
        self._obs_low, self._obs_high = space.low, space.high
        self._fresh = False  # the fused kernel's read-outs hold the current state
        self._fused = fused_step_kernel(self.split) if backend == "numba" else None
        if self._fused is not None:
            self._init_fused(cfg, times)

    def _init_fused(self, cfg: CycleConfig, times: np.ndarray) -> None:
        task, w, n = cfg.task_obj, cfg.weights, self.n
        power, torque = task.rider_power_W is not None, task.interaction_torque is not None
        self._C = np.concatenate([
            [cfg.i_max, cfg.motor_resistance, *cfg.safe_cadence, w["cadence"], w["stimulation"], w["motor_power"],
             w["fatigue"], w["rider_power"], w["interaction_torque"], task.interaction_torque if torque else 0.0,
             float(cfg.stimulation_regions), float(power), float(torque), float(cfg.observe == "full"),
             cfg.dt / cfg.substeps, float(cfg.substeps), float(task.spin_up), *SPIN_UP_GAINS],
            self.half_pw[:, 0], self._inv_pw[:, 0], self._fes_gain[:, 0],
            self._obs_low.astype(np.float64), self._obs_high.astype(np.float64)])
        self._T = np.ascontiguousarray(np.stack([
            self.qd_ref, self.qdd_ref, self.q_ref, self.power_ref if power else np.zeros(len(times)),
            self.torque_ref if torque else np.zeros(len(times)), self.fes_on.astype(float), times,
            self.spin_on.astype(float)]))
        self._obs_out = np.zeros((n, len(self.observation_names)), dtype=np.float32)
        self._obs_one = self._obs_out.reshape(-1)  # the observation of a batch of one, as a flat view
        self._reward_row, self._bad_row = self.F[self.rows["reward"].start], self.F[self.rows["bad"].start]
        self._all, self._no_delay = np.ones(n, dtype=bool), np.zeros((0, 6, n))
        self._delay_buf: np.ndarray = self._no_delay  # the delay line of the fused call (none: 0 steps)

    # --- per-column setup ------------------------------------------------------------------
    def set_column(self, j: int, p: np.ndarray, x0: np.ndarray, delay_steps: int) -> None:
        """Start column ``j`` from state ``x0`` with parameter vector ``p`` and zero inputs."""
        if self.delay is None or (self.n == 1 and self.delay.steps != delay_steps):
            self.delay = DelayLine(delay_steps, (6, self.n))
        elif self.delay.steps != delay_steps:
            raise ConfigError("all sub-environments must share one electromechanical delay "
                              f"({self.delay.steps} steps); got {delay_steps} steps")
        self.delay.reset(index=j)
        self._delay_buf = self.delay._buf if self.delay.steps else self._no_delay
        self.P[:, j] = p
        self.P_rows[j] = p
        self.X[:, j] = x0
        self.k[j] = 0
        for arr in (self.cmd, self.applied, self.muscle, self.I, self.tau, self.assist):
            arr[:, j] = 0.0
        self.q0[:, j] = x0[0:2 * self.n_s:2]
        U = np.zeros((6 + self.n_s, 1))
        tau = np.zeros((2, 1)) if self.split else np.zeros(1)
        P = self.P_rows[j:j + 1] if self.backend == "numba" else self.P[:, j:j + 1]
        self.M[:, j] = self._measure(self.X[:, j:j + 1].copy(), U, tau, np.ascontiguousarray(P))[:, 0]
        self._fresh = False

    # --- one control step with its read-outs ---------------------------------------------------------
    def advance(self, A: np.ndarray, tau: np.ndarray, active: np.ndarray | None = None
                ) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`step`, then the rewards and termination flags of the new state (new arrays).

        On numba this is one compiled call (:func:`~fes_gym.envs.cycle_kernels.fused_step_kernel`)
        that also computes the observation and the float info entries.
        """
        if self._fused is None:
            self.step(A, tau, active)
            return self.reward(), self.terminations()[0]
        self._advance_fused(A, np.ascontiguousarray(tau), self._all if active is None else active)
        return self._reward_row.copy(), self._bad_row > 0.5

    def advance_one(self, A: np.ndarray, tau: np.ndarray) -> tuple[float, bool]:
        """:meth:`advance` of a batch of one: its reward and termination flag as Python values.

        On numba ``A`` may also be a flat float32 ``(n_act,)`` array, and need not be checked: the
        compiled call checks the range (and this raises ``ValueError`` like
        :func:`~fes_gym.envs.base.check_action`); ``A`` and ``tau (n_s, 1)`` must be C-contiguous.
        """
        if self._fused is None:
            reward, bad = self.advance(A, tau)
            return float(reward[0]), bool(bad[0])
        self._advance_fused(A, tau, self._all)
        return self._reward_row.item(0), self._bad_row.item(0) > 0.5

    def _advance_fused(self, A: np.ndarray, tau: np.ndarray, active: np.ndarray) -> None:
        d, fused = self.delay, self._fused
        assert d is not None and fused is not None  # set_column made the line; numba backend
        if not fused(self.F, self.k, A, tau, self.P_rows, active, self._C, self._T, self._delay_buf, d._i,
                     self._obs_out):
            check_action(A.reshape(-1), A.size)  # raises with the offending values
        if d.steps:
            d._i = (d._i + 1) % d.steps
        self._fresh = True

    # --- one control step --------------------------------------------------------------------
    def step(self, A: np.ndarray, tau: np.ndarray, active: np.ndarray | None = None) -> None:
        """Apply validated normalized actions ``A (N, n_act)`` with disturbances ``tau (n_s, N)``.

        Columns where ``active`` is False are left as they are (their delay line receives zeros).
        """
        cfg = self.config
        k = self.k
        cmd = (A[:, :6].T + 1.0) * self.half_pw
        gated = cmd * self.M[-6:] if cfg.stimulation_regions else cmd
        on = self.fes_on[k] if active is None else self.fes_on[k] & active
        applied = np.where(on, gated, 0.0)
        assert self.delay is not None  # set_column made it
        muscle = self.delay.push(applied)
        current = A[:, 6:].T * cfg.i_max
        spin = self.spin_on[k] if active is None else self.spin_on[k] & active
        if spin.any():  # the spin-up controller's current joins the policy's (fes_gym.tasks.cycle)
            kq, kv = SPIN_UP_GAINS
            q, qd = self.X[0:2 * self.n_s:2], self.X[1:2 * self.n_s:2]
            assist = np.where(spin, kq * (self.q_ref[k] + self.q0 - q) + kv * (self.qd_ref[k] - qd), 0.0)
            current = np.where(spin, np.minimum(np.maximum(current + assist, -self._i_max), self._i_max), current)
        else:
            assist = np.zeros_like(current)
        U = np.concatenate((muscle, current), axis=0)
        TAU = np.ascontiguousarray(tau if self.split else tau[0])
        P = self.P_rows if self.backend == "numba" else self.P
        X, M = self._advance(self.X, U, TAU, P, cfg.dt / cfg.substeps, cfg.substeps)
        if active is None:
            self.X, self.M, self.k = X, M, k + 1
            self.cmd, self.applied, self.muscle, self.I, self.tau = cmd, applied, muscle, current, tau
            self.assist = assist
        else:
            self.X = np.where(active, X, self.X)
            self.M = np.where(active, M, self.M)
            self.k = np.where(active, k + 1, k)
            self.cmd = np.where(active, cmd, self.cmd)
            self.applied, self.muscle = applied, np.where(active, muscle, self.muscle)
            self.I = np.where(active, current, self.I)
            self.tau = np.where(active, tau, self.tau)
            self.assist = np.where(active, assist, self.assist)

    # --- read-outs -----------------------------------------------------------------------------
    def sides(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Crank angles, cadences and power-meter torques per crank, each ``(n_s, N)``."""
        X, M = self.X, self.M
        if self.split:
            return X[0:4:2], X[1:4:2], M[:2]
        return X[:1], X[1:2], M[:1]

    def motor_power(self, qd: np.ndarray) -> np.ndarray:
        """Electrical input power of each motor ``R i^2 + b_e i q_dot`` (W), ``(n_s, N)``."""
        I = self.I
        return (self.config.motor_resistance * I + self.P[B_E] * qd) * I

    def reward(self) -> np.ndarray:
        """``-(w_c e^2 + w_s mean (pw/pw_max)^2 + w_m sum max(P_m, 0) + w_f mean (1 - mu) + w_P e_P^2 +
        w_tau e_tau^2)`` per column (see the env docstring)."""
        cfg, w, k = self.config, self.config.weights, self.k
        task = cfg.task_obj
        _, qd, pm = self.sides()
        e = self.qd_ref[k] - qd
        stim = self.applied * self._inv_pw
        p_motor = np.maximum(self.motor_power(qd), 0.0)
        if self.split:
            e2, p_m = 0.5 * (e[0] * e[0] + e[1] * e[1]), p_motor[0] + p_motor[1]
        else:
            e2, p_m = e[0] * e[0], p_motor[0]
        r = (w["cadence"] * e2 + w["stimulation"] * (_sum6(stim * stim) / 6.0) + w["motor_power"] * p_m
             + w["fatigue"] * (_sum6(1.0 - self.X[self.a0 + 6:]) / 6.0))
        if task.rider_power_W is not None:
            rider = pm[0] * qd[0] + pm[1] * qd[1] if self.split else pm[0] * qd[0]
            r = r + np.where(self.fes_on[k], w["rider_power"] * (rider - self.power_ref[k]) ** 2, 0.0)
        if task.interaction_torque is not None:
            err = pm - task.interaction_torque
            err2 = 0.5 * (err[0] * err[0] + err[1] * err[1]) if self.split else err[0] * err[0]
            r = r + np.where(self.fes_on[k], w["interaction_torque"] * err2, 0.0)
        return -r

    def terminations(self) -> tuple[np.ndarray, list[str]]:
        """Unsafe cadence on any crank, or a non-finite state: flags and reasons (``""`` if none)."""
        lo, hi = self.config.safe_cadence
        _, qd, _ = self.sides()
        bad = ~np.isfinite(self.X.sum(axis=0)) | (qd.min(axis=0) < lo) | (qd.max(axis=0) > hi)
        reasons = [""] * self.n
        for j in (np.flatnonzero(bad) if bad.any() else ()):
            rpm = ", ".join(f"{v * RPM_PER_RAD_S:.1f}" for v in qd[:, j])
            if not np.all(np.isfinite(self.X[:, j])):
                reasons[j] = "the state is not finite"
            elif qd[:, j].min() < lo:
                reasons[j] = f"cadence {rpm} RPM runs backwards faster than {lo * RPM_PER_RAD_S:.1f} RPM"
            else:
                reasons[j] = f"cadence {rpm} RPM beyond the safe {hi * RPM_PER_RAD_S:.1f} RPM"
        return bad, reasons

    def observation_one(self) -> np.ndarray:
        """The observation ``(n_obs,)`` of a batch of one (:meth:`observation` of its column)."""
        return self._obs_one.copy() if self._fresh else self.observation()[0]

    def observation(self) -> np.ndarray:
        """Observations ``(N, n_obs)`` in float32, clipped to the bounds (layout: env docstring)."""
        if self._fresh:
            return self._obs_out.copy()
        k, X, M, obs = self.k, self.X, self.M, self._obs
        if self.split:
            obs[0:2], obs[2], obs[3] = M[2:4], X[1], M[0]
            obs[4:6], obs[6], obs[7] = M[4:6], X[3], M[1]
            obs[8] = self.qd_ref[k]
            i = 9
        else:
            obs[0:2], obs[2], obs[3], obs[4] = M[1:3], X[1], self.qd_ref[k], M[0]
            i = 5
        obs[i:i + 6] = self.applied * self._inv_pw
        i += 6
        obs[i:i + self.n_s] = self.I * self._inv_i_max
        i += self.n_s
        if self.config.task_obj.rider_power_W is not None:
            obs[i] = self.power_ref[k]
            i += 1
        if self.config.task_obj.interaction_torque is not None:
            obs[i] = self.torque_ref[k]
            i += 1
        if self.config.task_obj.spin_up:
            obs[i] = self.spin_on[k]
            i += 1
        if i < len(obs):  # observe == "full"
            obs[i:] = X[self.a0:]
        out = obs.T.astype(np.float32)
        return np.clip(out, self._obs_low, self._obs_high, out=out)

    def info(self) -> tuple[dict[str, np.ndarray], list[str], np.ndarray]:
        """Info arrays with the batch on the last axis: ``(arrays, names, S)`` where ``arrays`` holds
        the per-muscle ``(6, N)`` and boolean keys and the float keys ``names`` are the rows of
        ``S (len(names), N)`` (one array, so a single env converts them in one ``tolist``)."""
        if self._fresh:
            return self._info_arrays(), self._row_names, self.F[self.rows["S"]].copy()
        k = self.k
        q, qd, pm = self.sides()
        I = self.I
        b_e = self.P[B_E]
        p_motor = self.motor_power(qd)
        rider = pm * qd
        qd_ref = self.qd_ref[k]
        if self.split:
            angle = 0.5 * (q[0] + q[1] - math.pi)  # mean phase in the right arm's convention
            cad = 0.5 * (qd[0] + qd[1])
        else:
            angle, cad = q[0], qd[0]
        rows = {
            "time": self.times[k],
            "crank_angle": angle, "cadence": cad, "cadence_rpm": cad * RPM_PER_RAD_S,
            "cadence_reference": qd_ref, "cadence_reference_dot": self.qdd_ref[k],
            "cadence_error_rpm": (qd_ref - cad) * RPM_PER_RAD_S, "crank_angle_reference": self.q_ref[k],
        }
        if self.split:
            rows.update({
                "crank_angle_R": q[0], "crank_angle_L": q[1], "cadence_R": qd[0], "cadence_L": qd[1],
                "phase_difference": q[1] - q[0],
                "rider_torque_R": pm[0], "rider_torque_L": pm[1],
                "rider_power_W": rider[0] + rider[1], "rider_power_R_W": rider[0], "rider_power_L_W": rider[1],
                "motor_current_R": I[0], "motor_current_L": I[1],
                "motor_torque_R": b_e * I[0], "motor_torque_L": b_e * I[1],
                "motor_power_W": p_motor[0] + p_motor[1],
            })
        else:
            rows.update({
                "rider_torque": pm[0], "rider_power_W": rider[0], "motor_current": I[0],
                "motor_torque": b_e * I[0], "motor_power_W": p_motor[0], "disturbance_torque": self.tau[0],
            })
        # present only for tasks with that target (a NaN would break Gymnasium's determinism check)
        if self.config.task_obj.rider_power_W is not None:
            rows["rider_power_reference_W"] = self.power_ref[k]
        if self.config.task_obj.interaction_torque is not None:
            rows["interaction_torque_reference"] = self.torque_ref[k]
        if self.config.task_obj.spin_up:
            for side, current in zip(("_R", "_L") if self.split else ("",), self.assist):
                rows[f"spin_up_current{side}"] = current
        rows["fes_power_W"] = _sum6(self._fes_gain * self.applied * self.applied)
        return self._info_arrays(), list(rows), np.array(list(rows.values()), dtype=np.float64)

    def column_info(self, j: int) -> dict[str, Any]:
        """The info of column ``j`` as a single env returns it (floats, 6-vectors and bools)."""
        if not self._fresh:
            arrays, names, S = self.info()
            out: dict[str, Any] = dict(zip(names, S[:, j].tolist()))
            for key, v in arrays.items():
                out[key] = v[:, j].copy() if v.ndim == 2 else v[j].item()
            return out
        col = self._column_one if j == 0 else self.F[:, j]
        out = dict(zip(self._row_names, col[self._s_rows].tolist()))
        block = col[self._gather]  # one gather copies the array entries; they are views of it
        out["pulse_width"], out["pulse_width_commanded"] = block[0:6], block[6:12]
        out["pulse_width_muscle"], out["activation"], out["fatigue"] = block[12:18], block[18:24], block[24:30]
        out["pulse_width_delivered_us"], out["pulse_width_commanded_us"] = block[30:36], block[36:42]
        if self.split:
            out["disturbance_torque"] = block[48:]
        out["stimulation_region"] = block[42:48].astype(bool)  # the kernel writes 0.0 or 1.0
        k = self.k.item(j)
        out["fes_enabled"], out["spin_up"] = self._fes_on_list[k], self._spin_on_list[k]
        return out

    def _info_arrays(self) -> dict[str, np.ndarray]:
        X, a0 = self.X, self.a0
        arrays = {
            "pulse_width": self.applied, "pulse_width_commanded": self.cmd, "pulse_width_muscle": self.muscle,
            "pulse_width_delivered_us": self.applied, "pulse_width_commanded_us": self.cmd,
            "stimulation_region": self.M[-6:] > 0.5, "fes_enabled": self.fes_on[self.k], "spin_up": self.spin_on[self.k],
            "activation": X[a0:a0 + 6], "fatigue": X[a0 + 6:],
        }
        if self.split:
            arrays["disturbance_torque"] = self.tau
        return arrays


def observation_names(config: CycleConfig) -> tuple[str, ...]:
    """Names of the observation entries for ``config`` (see the env docstring)."""
    pw = tuple(f"pulse_width_{m}" for m in MUSCLES)
    if config.split:
        names = ("cos_q_R", "sin_q_R", "cadence_R", "rider_torque_R", "cos_q_L", "sin_q_L", "cadence_L",
                 "rider_torque_L", "cadence_reference", *pw, "motor_R", "motor_L")
    else:
        names = ("cos_q", "sin_q", "cadence", "cadence_reference", "rider_torque", *pw, "motor")
    if config.task_obj.rider_power_W is not None:
        names += ("rider_power_reference",)
    if config.task_obj.interaction_torque is not None:
        names += ("interaction_torque_reference",)
    if config.task_obj.spin_up:
        names += ("spin_up",)
    if config.observe == "full":
        names += tuple(f"activation_{m}" for m in MUSCLES) + tuple(f"fatigue_{m}" for m in MUSCLES)
    return names


def cycle_observation_space(names: tuple[str, ...]) -> spaces.Box:
    def bound(name: str) -> tuple[float, float]:
        if name.startswith(("cos_", "sin_", "motor")):
            return -1.0, 1.0
        if name.startswith(("pulse_width_", "activation_", "fatigue_")) or name == "spin_up":
            return 0.0, 1.0
        if name.startswith("cadence"):
            return -MAX_CADENCE, MAX_CADENCE
        if name.startswith("rider_torque"):
            return -MAX_RIDER_TORQUE, MAX_RIDER_TORQUE
        if name == "rider_power_reference":
            return -MAX_POWER_TARGET, MAX_POWER_TARGET
        return -MAX_TORQUE_TARGET, MAX_TORQUE_TARGET  # interaction_torque_reference

    lo, hi = np.array([bound(n) for n in names], dtype=np.float32).T
    return spaces.Box(lo, hi, dtype=np.float32)

