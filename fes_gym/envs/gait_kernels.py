"""Compiled bookkeeping of the gait envs' core (:class:`fes_gym.envs.gait.GaitCore`): reward,
termination, observation and the float info entries of every column, one call each, so that a
control step costs a few compiled calls rather than a few hundred numpy ones. The same loops run as
Python on the ``numpy`` backend; a batch of one is bit for bit a column of a batch of many.

The formulas are those of :class:`fes_gym.envs.gait.GaitEnv`'s docstring; the reference is
:meth:`fes_gym.tasks.gait.GaitTask.reference` (``tests/test_gait_env.py`` holds the two together),
the heel and toe those of :func:`fes_gym.plants.gait_kernels.foot_points`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from ..plants.gait_actuators import pulse_power_W
from ..plants.kernel_cache import kernel_factory

INFO_FLOATS = (("time", 1), ("q", 4), ("q_dot", 4), ("joint_angle", 3), ("joint_velocity", 3), ("reference", 4),
               ("error", 4), ("terminal_residual", 4), ("stimulation", 6), ("fatigue", 6), ("fatigue_stance", 6),
               ("fes_torque", 3), ("motor_current", 3), ("motor_torque", 3), ("passive_torque", 3),
               ("walker_moment", 1), ("motor_power_W", 3), ("fes_power_W", 6), ("fes_power_floor_W", 6),
               ("fes_energy_J", 2), ("motor_energy_J", 3), ("ground_force", 4), ("heel_xz", 2), ("toe_xz", 2))
"""The float info entries and their widths, in the order :func:`gait_env_kernels`' ``info`` writes them."""
SIGNAL_ROWS = (("fes_torque", 3), ("motor_torque", 3), ("passive_torque", 3), ("ground_force", 4),
               ("fes_energy_J", 2), ("motor_energy_J", 3))
"""Rows of the core's held per-step signals (:class:`fes_gym.plants.gait.StepSignals`), in order."""
INFO_OFFSET = {name: sum(w for _, w in INFO_FLOATS[:i]) for i, (name, _) in enumerate(INFO_FLOATS)}
INFO_WIDTH = sum(w for _, w in INFO_FLOATS)
TERMINATION_CODES = ("", "not finite", "sunk", "fell", "missed")
"""What ``terminate`` writes per column: 0 goes on, else the index of the first reason that holds."""


def _identity(f: Callable) -> Callable:
    return f


def make_env_kernels(compile: Callable, power: Callable[..., float]) -> tuple[Callable, ...]:  # noqa: C901
    half_pi = 0.5 * math.pi
    o_ = INFO_OFFSET
    T, Q, QD, JA, JV, REF, ERR, RES = (o_[k] for k in ("time", "q", "q_dot", "joint_angle", "joint_velocity",
                                                        "reference", "error", "terminal_residual"))
    STIM, FAT, FATS, FES, CUR, MOT, PAS = (o_[k] for k in ("stimulation", "fatigue", "fatigue_stance", "fes_torque",
                                                           "motor_current", "motor_torque", "passive_torque"))
    WALK, MP, FP, FPF, FE, GF, HEEL = (o_[k] for k in ("walker_moment", "motor_power_W", "fes_power_W",
                                                       "fes_power_floor_W", "fes_energy_J", "ground_force", "heel_xz"))
    assert o_["motor_energy_J"] == FE + 2 and o_["toe_xz"] == HEEL + 2  # written as one run each

    @compile
    def phase(k_step, dt, step_time):
        return min(max(k_step * dt / step_time, 0.0), 1.0)

    @compile
    def reference(s, alpha, peak, out):
        m = s ** 3 * (10.0 - 15.0 * s + 6.0 * s * s)
        out[0], out[1] = alpha * (1.0 - 2.0 * m), alpha * (2.0 * m - 1.0)
        out[2], out[3] = peak * math.sin(math.pi * s) ** 2, 0.0

    @compile
    def residual(theta, thetaf, j, out):
        """``q - qf`` (the constant offset of ``q`` cancels)."""
        a, b = 0.0, 0.0
        for i in range(4):
            a += theta[i, j]
            b += thetaf[i, j]
            out[i] = a - b

    @compile
    def angles(theta, j, out):
        """``[q1, phi_h, phi_k, phi_a]``."""
        out[0], out[1], out[2], out[3] = theta[0, j], theta[0, j] + theta[1, j], -theta[2, j], theta[3, j]

    def before_step(A, active, low, span, motor_rows, stim_rows, tau_w, current, u, held_tau_w, held_current,
                    held_u):
        """The physical inputs of normalized actions ``A (N, n_act)`` (``low + (a + 1) span / 2``;
        no motor or no FES rows: zero), and the held ones of the ``active`` columns."""
        n = A.shape[0]
        for j in range(n):
            tau_w[j] = low[0] + (A[j, 0] + 1.0) * (0.5 * span[0])
            for i in range(current.shape[0]):
                r = motor_rows[i] if motor_rows.shape[0] else -1
                current[i, j] = low[r] + (A[j, r] + 1.0) * (0.5 * span[r]) if r >= 0 else 0.0
            for g in range(u.shape[0]):
                r = stim_rows[g] if stim_rows.shape[0] else -1
                u[g, j] = low[r] + (A[j, r] + 1.0) * (0.5 * span[r]) if r >= 0 else 0.0
            if active[j]:
                held_tau_w[j] = tau_w[j]
                for i in range(current.shape[0]):
                    held_current[i, j] = current[i, j]
                for g in range(u.shape[0]):
                    held_u[g, j] = u[g, j]

    def after_step(theta, thetaf, alpha, k, k_step, steps_done, active, u, tau_w, fes_torque, motor_torque,
                   passive_torque, ground_force, fes_e, motor_e, signals, mu, dt, step_time, peak, tol,
                   steps_per_gait_step, n_steps, w, walker_max, reward, truncated, missed, swap):
        """After the plant's step: the held signals and step counts of the active columns, the
        reward, and whether the episode is truncated, a gait step ended short of ``qf`` within
        ``tol`` (``missed``) or reached it with steps to go (``swap``: the legs trade places)."""
        n, n_g = theta.shape[1], u.shape[0]
        ref, ang, res = np.empty(4), np.empty(4), np.empty(4)
        for j in range(n):
            if active[j]:
                for i in range(3):
                    signals[i, j], signals[3 + i, j], signals[6 + i, j] = (fes_torque[i, j], motor_torque[i, j],
                                                                           passive_torque[i, j])
                    signals[15 + i, j] = motor_e[i, j]
                for i in range(4):
                    signals[9 + i, j] = ground_force[i, j]
                signals[13, j], signals[14, j] = fes_e[0, j], fes_e[1, j]
                k[j] += 1
                k_step[j] += 1
            reference(phase(k_step[j], dt, step_time), alpha[j], peak, ref)
            angles(theta, j, ang)
            residual(theta, thetaf, j, res)
            track, stim, fat, term = 0.0, 0.0, 0.0, 0.0
            ok = True
            for i in range(4):
                track += (ref[i] - ang[i]) ** 2
                term += res[i] ** 2
                ok = ok and abs(res[i]) <= tol
            for g in range(n_g):
                stim += u[g, j] ** 2
                fat += 1.0 - mu[g, j]
            power_W = (motor_e[0, j] + motor_e[1, j] + motor_e[2, j]) / dt
            end = active[j] and k_step[j] >= steps_per_gait_step
            r = -(w[0] * track + w[1] * stim / n_g + w[2] * power_W + w[3] * (tau_w[j] / max(walker_max, 1.0)) ** 2
                  + w[4] * fat / n_g + (w[5] * term if end else 0.0))
            reward[j] = r if math.isfinite(r) else -1e6
            done = k[j] >= n_steps
            truncated[j] = done and active[j]
            steps_done[j] += 1 if end and ok else 0
            missed[j] = end and not ok and not done
            swap[j] = end and ok and not done

    def terminate(theta, thetad, pen_max, unstable, missed, active, lo, hi, max_pen, limits, limit_hits, code):
        """Termination code per column (:data:`TERMINATION_CODES`) and the joint-limit count."""
        n = theta.shape[1]
        ang = np.empty(4)
        for j in range(n):
            code[j] = 0
            if not active[j]:
                continue
            finite = not unstable[j]
            for i in range(4):
                finite = finite and math.isfinite(theta[i, j]) and math.isfinite(thetad[i, j])
            angles(theta, j, ang)
            outside = False
            for i in range(3):
                outside = outside or not (limits[i, 0] <= ang[i + 1] <= limits[i, 1])
            limit_hits[j] += 1 if outside else 0
            if not finite:
                code[j] = 1
            elif not pen_max[j] <= max_pen:
                code[j] = 2
            elif not lo <= theta[0, j] <= hi:
                code[j] = 3
            elif missed[j]:
                code[j] = 4

    @compile
    def feet(theta, geo, j, out):
        """Heel and toe ``(x, z)`` into ``out[0:2]``, ``out[2:4]``."""
        q1 = theta[0, j]
        q2 = q1 + theta[1, j]
        q3 = q2 + theta[2, j]
        q4 = q3 + theta[3, j] + half_pi
        ax = -geo[0, j] * math.sin(q1) + geo[1, j] * math.sin(q2) + geo[2, j] * math.sin(q3)
        az = geo[0, j] * math.cos(q1) - geo[1, j] * math.cos(q2) - geo[2, j] * math.cos(q3)
        for k in range(2):
            s = -geo[4, j] if k == 0 else geo[3, j]
            out[2 * k], out[2 * k + 1] = ax + s * math.sin(q4), az - s * math.cos(q4)

    def observe(theta, thetad, k_step, dt, step_time, geo, mu, mu_stance, full, clutch, locked, bound, obs):
        """The observation (float32 rows), NaN read as 0 and clipped to ``+-bound``; with ``clutch``
        the held clutch command ``locked`` (0/1) ends the measured block."""
        n, n_g = theta.shape[1], mu.shape[0]
        row, pts = np.empty(obs.shape[1]), np.empty(4)
        for j in range(n):
            angles(theta, j, row[0:4])
            row[4], row[5], row[6], row[7] = thetad[0, j], thetad[0, j] + thetad[1, j], -thetad[2, j], thetad[3, j]
            row[8] = phase(k_step[j], dt, step_time)
            feet(theta, geo, j, pts)
            row[9], row[10] = pts[1], pts[3]
            c0 = 11
            if clutch:
                row[11] = 1.0 if locked[j] else 0.0
                c0 = 12
            if full:
                for g in range(n_g):
                    row[c0 + g], row[c0 + n_g + g] = mu[g, j], mu_stance[g, j]
            for c in range(obs.shape[1]):
                x = 0.0 if math.isnan(row[c]) else row[c]
                obs[j, c] = min(max(x, -bound), bound)

    def info(theta, thetad, thetaf, alpha, k, k_step, u, mu, mu_stance, sig, current, tau_w, stim, geo, dt,
             step_time, peak, efficiency, f_s, w_p, out):
        """The :data:`INFO_FLOATS` entries of every column, side by side in the rows of ``out``."""
        n, n_g = theta.shape[1], u.shape[0]
        ref, ang, res, pts = np.empty(4), np.empty(4), np.empty(4), np.empty(4)
        for j in range(n):
            reference(phase(k_step[j], dt, step_time), alpha[j], peak, ref)
            angles(theta, j, ang)
            residual(theta, thetaf, j, res)
            feet(theta, geo, j, pts)
            phid = (thetad[0, j] + thetad[1, j], -thetad[2, j], thetad[3, j])
            o = out[j]
            o[T] = k[j] * dt
            a, b = 0.0, 0.0
            for i in range(4):
                a += theta[i, j]
                b += thetad[i, j]
                o[Q + i], o[QD + i] = a, b
            o[Q + 3] += half_pi
            for i in range(3):
                o[JA + i], o[JV + i] = ang[i + 1], phid[i]
            for i in range(4):
                o[REF + i], o[ERR + i], o[RES + i] = ref[i], ref[i] - ang[i], res[i]
            for g in range(n_g):
                o[STIM + g], o[FAT + g], o[FATS + g] = u[g, j], mu[g, j], mu_stance[g, j]
                p = power(u[g, j], stim[0, j], stim[1, j], stim[2, j], f_s, w_p)
                o[FP + g], o[FPF + g] = p if u[g, j] > 0.0 else 0.0, p
            for i in range(3):
                o[FES + i], o[CUR + i], o[MOT + i], o[PAS + i] = sig[i, j], current[i, j], sig[3 + i, j], sig[6 + i, j]
                o[MP + i] = abs(sig[3 + i, j] * phid[i]) / efficiency
            o[WALK] = tau_w[j]
            for i in range(4):
                o[GF + i], o[HEEL + i] = sig[9 + i, j], pts[i]  # heel_xz, then toe_xz
            for i in range(5):
                o[FE + i] = sig[13 + i, j]  # fes_energy_J, then motor_energy_J

    return tuple(compile(f) for f in (before_step, after_step, terminate, observe, info))


@kernel_factory
def gait_env_kernels(backend: str = "numba") -> tuple[Callable[..., None], ...]:
    """``(before_step, after_step, terminate, observe, info)``: numba-compiled or plain Python (``"numpy"``)."""
    if backend == "numba":
        from ..plants._jit import njit
        return make_env_kernels(njit, njit(pulse_power_W))
    return make_env_kernels(_identity, pulse_power_W)


def info_views(buffer: np.ndarray, row: int | None = None) -> dict[str, Any]:
    """The :data:`INFO_FLOATS` entries as views of ``buffer``'s rows (width-one entries 1-D), or of
    its row ``row`` (width-one entries as floats)."""
    if row is None:
        return {name: buffer[:, c] if width == 1 else buffer[:, c:c + width] for name, c, width in _SLICES}
    r = buffer[row]
    return {name: float(r[c]) if width == 1 else r[c:c + width] for name, c, width in _SLICES}


_SLICES = tuple((name, INFO_OFFSET[name], width) for name, width in INFO_FLOATS)
