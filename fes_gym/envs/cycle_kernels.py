"""Compiled kernels of the cycling envs' batch core (:class:`fes_gym.envs.cycle_batch.CycleBatch`).

:func:`cycle_env_kernels` integrates and measures a batch; :func:`fused_step_kernel` is the whole
control step in one numba call (gating, delay line, RK4, measurements, reward, termination flag,
observation and the float info entries), so that a single env pays one compiled call per step.
Every expression keeps the operation order of the numpy read-outs of ``CycleBatch`` (the reset
path and the numpy backend), so both give the same bits.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from ..errors import ConfigError
from ..plants.cycle import B_E, cycle_model, cycle_step_kernel
from ..plants.kernel_cache import kernel_factory
from ..units import RPM_PER_RAD_S


def _sum6(v: Any) -> Any:
    """``v[0] + ... + v[5]`` in a fixed order (same rounding for one env and for a batch)."""
    return ((((v[0] + v[1]) + v[2]) + v[3]) + v[4]) + v[5]


@kernel_factory
def cycle_env_kernels(split: bool, backend: str) -> tuple[Callable, Callable]:
    """``(advance, measure)`` over a batch of cycles for ``backend`` in {"numba", "numpy"}.

    ``advance(X, U, TAU, P, h, n) -> (X_next, M)`` integrates every column with RK4 (``n``
    substeps of ``h``, inputs held) and returns the measurements ``M`` of the new state under the
    same inputs; ``measure(X, U, TAU, P) -> M`` only measures. Shapes: ``X (n_x, N)``, ``U (n_u,
    N)``, ``TAU (N,)`` (split ``(2, N)``); ``P`` is ``(N, N_PARAMS)`` row-wise for numba and
    ``(N_PARAMS, N)`` for numpy. ``M`` rows: coupled ``[tau_pm, cos q, sin q, sigma_1..6]``;
    split ``[tau_pm_R, tau_pm_L, cos q_R, sin q_R, cos q_L, sin q_L, sigma_1..6]``.
    """
    n_m = 12 if split else 9
    if backend == "numpy":
        model, step = cycle_model("numpy", split), cycle_step_kernel(split, "numpy")

        def measure(X, U, TAU, P):
            pm = model.power_meter(X, U, TAU, P)
            if split:
                sig = model.sigma(X[0], X[1], X[2], X[3], P)
                rows = [pm[0], pm[1], np.cos(X[0]), np.sin(X[0]), np.cos(X[2]), np.sin(X[2]), *sig]
            else:
                sig = model.sigma(X[0], X[1], P)
                rows = [pm, np.cos(X[0]), np.sin(X[0]), *sig]
            return np.array(np.broadcast_arrays(*rows), dtype=np.float64)

        def advance(X, U, TAU, P, h, n):
            Xn = np.array(step(X, U, TAU, P, h, n), dtype=np.float64)
            return Xn, measure(Xn, U, TAU, P)

        return advance, measure
    if backend != "numba":
        raise ConfigError(f"backend must be 'numba' or 'numpy', got {backend!r}")
    from ..plants._jit import njit

    model, step = cycle_model("numba", split), cycle_step_kernel(split, "numba")
    pm_f, sig_f = model.power_meter, model.sigma

    if split:
        def measure_one(x, u, tau, p, out):
            pm = pm_f(x, u, tau, p)
            s = sig_f(x[0], x[1], x[2], x[3], p)
            out[0], out[1] = pm[0], pm[1]
            out[2], out[3], out[4], out[5] = math.cos(x[0]), math.sin(x[0]), math.cos(x[2]), math.sin(x[2])
            out[6], out[7], out[8], out[9], out[10], out[11] = s[0], s[1], s[2], s[3], s[4], s[5]

        measure_one = njit(measure_one)

        def measure(X, U, TAU, P):
            M = np.empty((n_m, X.shape[1]))
            for j in range(X.shape[1]):
                measure_one(X[:, j], U[:, j], TAU[:, j], P[j], M[:, j])
            return M

        def advance(X, U, TAU, P, h, n):
            Xn, M = np.empty_like(X), np.empty((n_m, X.shape[1]))
            for j in range(X.shape[1]):
                Xn[:, j] = step(X[:, j], U[:, j], TAU[:, j], P[j], h, n)
                measure_one(Xn[:, j], U[:, j], TAU[:, j], P[j], M[:, j])
            return Xn, M
    else:
        def measure_one(x, u, tau, p, out):
            s = sig_f(x[0], x[1], p)
            out[0] = pm_f(x, u, tau, p)
            out[1], out[2] = math.cos(x[0]), math.sin(x[0])
            out[3], out[4], out[5], out[6], out[7], out[8] = s[0], s[1], s[2], s[3], s[4], s[5]

        measure_one = njit(measure_one)

        def measure(X, U, TAU, P):
            M = np.empty((n_m, X.shape[1]))
            for j in range(X.shape[1]):
                measure_one(X[:, j], U[:, j], TAU[j], P[j], M[:, j])
            return M

        def advance(X, U, TAU, P, h, n):
            Xn, M = np.empty_like(X), np.empty((n_m, X.shape[1]))
            for j in range(X.shape[1]):
                Xn[:, j] = step(X[:, j], U[:, j], TAU[j], P[j], h, n)
                measure_one(Xn[:, j], U[:, j], TAU[j], P[j], M[:, j])
            return Xn, M

    _COLUMN_KERNELS[split] = (step, measure_one)
    return njit(advance), njit(measure)


_COLUMN_KERNELS: dict[bool, tuple[Callable, Callable]] = {}


def info_row_names(split: bool, power_target: bool, torque_target: bool, spin_up: bool = False) -> list[str]:
    """Names of the float info entries, in the row order of the fused kernel's ``S`` output."""
    names = ["time", "crank_angle", "cadence", "cadence_rpm", "cadence_reference", "cadence_reference_dot",
             "cadence_error_rpm", "crank_angle_reference"]
    if split:
        names += ["crank_angle_R", "crank_angle_L", "cadence_R", "cadence_L", "phase_difference",
                  "rider_torque_R", "rider_torque_L", "rider_power_W", "rider_power_R_W", "rider_power_L_W",
                  "motor_current_R", "motor_current_L", "motor_torque_R", "motor_torque_L", "motor_power_W"]
    else:
        names += ["rider_torque", "rider_power_W", "motor_current", "motor_torque", "motor_power_W",
                  "disturbance_torque"]
    if power_target:
        names.append("rider_power_reference_W")
    if torque_target:
        names.append("interaction_torque_reference")
    if spin_up:
        names += ["spin_up_current_R", "spin_up_current_L"] if split else ["spin_up_current"]
    return names + ["fes_power_W"]


# Layout of the fused kernel's constants ``c`` and time series ``T``.
(C_I_MAX, C_R, C_LO, C_HI, C_WC, C_WS, C_WM, C_WF, C_WP, C_WT, C_TAU_INT, C_REGIONS, C_POWER, C_TORQUE, C_FULL,
 C_H, C_SUBSTEPS, C_SPIN, C_SPIN_KQ, C_SPIN_KV) = range(20)
N_CONSTANTS = 20
T_QD_REF, T_QDD_REF, T_Q_REF, T_POWER, T_TORQUE, T_FES_ON, T_TIME, T_SPIN = range(8)


def state_rows(split: bool) -> dict[str, slice]:
    """Row blocks of the batch core's float state array ``F`` (one array, so that the fused kernel
    takes few arguments and a single env copies its column once for the info)."""
    n_s = 2 if split else 1
    # q0: crank angles at reset (the spin-up's angle offsets); assist: the spin-up's currents (A)
    sizes = {"X": 16 if split else 14, "M": 12 if split else 9, "cmd": 6, "applied": 6, "muscle": 6,
             "I": n_s, "tau": n_s, "reward": 1, "bad": 1, "q0": n_s, "assist": n_s}
    rows, i = {}, 0
    for name, size in sizes.items():
        rows[name] = slice(i, i + size)
        i += size
    rows["S"] = slice(i, None)  # the float info entries (:func:`info_row_names`)
    return rows


@kernel_factory
def fused_step_kernel(split: bool) -> Callable:  # noqa: C901  (one compiled call per step, by design)
    """One numba call for a whole control step of a batch (numba backend).

    ``fused(F, k, A, TAU, P, active, C, T, buf, pos, obs) -> bool`` updates the state array ``F``
    (row blocks :func:`state_rows`: ``X``, ``M``, ``cmd``, ``applied``, ``muscle``, ``I``, ``tau``),
    the step counters ``k`` and the delay line ``buf (steps, 6, N)`` at position ``pos`` in place,
    and fills the rows ``reward``, ``bad`` (1.0 where terminated) and ``S`` of ``F`` and ``obs (N,
    n_obs)`` (float32, clipped). ``A (N, n_act)`` (or flat, C-contiguous) are the normalized actions;
    if any is outside [-1, 1] or NaN it returns False before touching anything (the caller raises),
    else True. ``TAU (n_s, N)`` are the disturbances; where ``active`` is False a column keeps its
    state (its delay line receives zeros). ``C`` holds the constants (layout ``C_*``: few arrays, as
    each argument costs the call time), then half the pulse-width limits, their inverses and the FES
    power gains (6 each), then the observation bounds (low, high); ``T`` the time series (layout
    ``T_*``). While ``T_SPIN`` is set (spin-up tasks before ``fes_start``), each motor current is
    the policy's plus the spin-up controller's (:mod:`fes_gym.tasks.cycle`), limited to ``+-i_max``.
    """
    from ..plants._jit import njit

    cycle_env_kernels(split, "numba")
    step, measure_one = _COLUMN_KERNELS[split]
    n_s = 2 if split else 1
    a0 = 4 if split else 2
    n_u = 6 + n_s
    if split:
        tau_of = njit(lambda TAU, j: TAU[:, j].copy())
    else:
        tau_of = njit(lambda TAU, j: TAU[0, j])
    rpm = RPM_PER_RAD_S
    rows = state_rows(split)
    oX, oM, oC, oA, oU = rows["X"].start, rows["M"].start, rows["cmd"].start, rows["applied"].start, rows["muscle"].start
    oI, oT, oR, oB, oS = rows["I"].start, rows["tau"].start, rows["reward"].start, rows["bad"].start, rows["S"].start
    oQ0, oAS = rows["q0"].start, rows["assist"].start
    n_x, n_m = rows["X"].stop - oX, rows["M"].stop - oM
    n_c = N_CONSTANTS

    def fused(F, k, A, TAU, P, active, C, T, buf, pos, obs):  # noqa: C901
        X, M = F[oX:oX + n_x], F[oM:oM + n_m]
        A = A.reshape((X.shape[1], A.size // X.shape[1]))
        cmd, applied, muscle = F[oC:oC + 6], F[oA:oA + 6], F[oU:oU + 6]
        I, tau, S = F[oI:oI + n_s], F[oT:oT + n_s], F[oS:]
        c = C[:n_c]
        W = C[n_c:n_c + 18].reshape((3, 6))
        n_obs = obs.shape[1]
        low, high = C[n_c + 18:n_c + 18 + n_obs], C[n_c + 18 + n_obs:n_c + 18 + 2 * n_obs]
        N = X.shape[1]
        for j in range(N):
            for i in range(A.shape[1]):
                if not (A[j, i] >= -1.0 and A[j, i] <= 1.0):  # also true for NaN
                    return False
        h, n = C[C_H], int(C[C_SUBSTEPS])
        steps = buf.shape[0]
        u = np.empty(n_u)
        for j in range(N):
            act = active[j]
            kj = k[j]
            on = T[T_FES_ON, kj] > 0.5 and act
            for m in range(6):
                cm = (A[j, m] + 1.0) * W[0, m]
                g = cm * M[M.shape[0] - 6 + m, j] if c[C_REGIONS] > 0.5 else cm
                ap = g if on else 0.0
                applied[m, j] = ap
                if steps > 0:
                    mus = buf[pos, m, j]
                    buf[pos, m, j] = ap
                else:
                    mus = ap
                if act:
                    cmd[m, j] = cm
                    muscle[m, j] = mus
                u[m] = mus
            spin = T[T_SPIN, kj] > 0.5 and act
            for s in range(n_s):
                cur = A[j, 6 + s] * c[C_I_MAX]
                if spin:
                    ast = (c[C_SPIN_KQ] * (T[T_Q_REF, kj] + F[oQ0 + s, j] - X[2 * s, j])
                           + c[C_SPIN_KV] * (T[T_QD_REF, kj] - X[2 * s + 1, j]))
                    cur = min(max(cur + ast, -c[C_I_MAX]), c[C_I_MAX])
                else:
                    ast = 0.0
                u[6 + s] = cur
                if act:
                    I[s, j] = cur
                    tau[s, j] = TAU[s, j]
                    F[oAS + s, j] = ast
            if act:
                tj = tau_of(TAU, j)
                X[:, j] = step(X[:, j], u, tj, P[j], h, n)
                measure_one(X[:, j], u, tj, P[j], M[:, j])
                k[j] = kj + 1
            # --- read-outs of the (new) state, as CycleBatch.reward/terminations/observation/info
            kj = k[j]
            fes_on = T[T_FES_ON, kj] > 0.5
            qd_ref = T[T_QD_REF, kj]
            b_e = P[j, B_E]
            R = c[C_R]
            if n_s == 2:
                q0, q1, qd0, qd1, pm0, pm1 = X[0, j], X[2, j], X[1, j], X[3, j], M[0, j], M[1, j]
            else:
                q0, q1, qd0, qd1, pm0, pm1 = X[0, j], 0.0, X[1, j], 0.0, M[0, j], 0.0
            I0 = I[0, j]
            I1 = I[n_s - 1, j]
            p0 = (R * I0 + b_e * qd0) * I0
            p1 = (R * I1 + b_e * qd1) * I1
            e0 = qd_ref - qd0
            e1 = qd_ref - qd1
            if n_s == 2:
                e2 = 0.5 * (e0 * e0 + e1 * e1)
                pmax0 = p0 if not p0 < 0.0 else 0.0
                pmax1 = p1 if not p1 < 0.0 else 0.0
                p_m = pmax0 + pmax1
            else:
                e2 = e0 * e0
                p_m = p0 if not p0 < 0.0 else 0.0
            st = np.empty(6)
            lf = np.empty(6)
            fp = np.empty(6)
            for m in range(6):
                x = applied[m, j] * W[1, m]
                st[m] = x * x
                lf[m] = 1.0 - X[a0 + 6 + m, j]
                fp[m] = W[2, m] * applied[m, j] * applied[m, j]
            s_stim = ((((st[0] + st[1]) + st[2]) + st[3]) + st[4]) + st[5]
            s_fat = ((((lf[0] + lf[1]) + lf[2]) + lf[3]) + lf[4]) + lf[5]
            r = c[C_WC] * e2 + c[C_WS] * (s_stim / 6.0) + c[C_WM] * p_m + c[C_WF] * (s_fat / 6.0)
            rider = pm0 * qd0 + pm1 * qd1 if n_s == 2 else pm0 * qd0
            if c[C_POWER] > 0.5:
                d = rider - T[T_POWER, kj]
                r = r + (c[C_WP] * (d * d) if fes_on else 0.0)
            if c[C_TORQUE] > 0.5:
                d0 = pm0 - c[C_TAU_INT]
                d1 = pm1 - c[C_TAU_INT]
                err2 = 0.5 * (d0 * d0 + d1 * d1) if n_s == 2 else d0 * d0
                r = r + (c[C_WT] * err2 if fes_on else 0.0)
            F[oR, j] = -r
            finite = True
            for i in range(X.shape[0]):
                if not math.isfinite(X[i, j]):
                    finite = False
            qmin = min(qd0, qd1) if n_s == 2 else qd0
            qmax = max(qd0, qd1) if n_s == 2 else qd0
            F[oB, j] = 1.0 if (not finite) or qmin < c[C_LO] or qmax > c[C_HI] else 0.0
            # observation
            i = 0
            if n_s == 2:
                vals = (M[2, j], M[3, j], qd0, pm0, M[4, j], M[5, j], qd1, pm1, qd_ref)
            else:
                vals = (M[1, j], M[2, j], qd0, qd_ref, pm0, 0.0, 0.0, 0.0, 0.0)
            n0 = 9 if n_s == 2 else 5
            for v in range(n0):
                obs[j, i] = vals[v]
                i += 1
            for m in range(6):
                obs[j, i] = applied[m, j] * W[1, m]
                i += 1
            inv_i = 1.0 / c[C_I_MAX]
            for s in range(n_s):
                obs[j, i] = I[s, j] * inv_i
                i += 1
            if c[C_POWER] > 0.5:
                obs[j, i] = T[T_POWER, kj]
                i += 1
            if c[C_TORQUE] > 0.5:
                obs[j, i] = T[T_TORQUE, kj]
                i += 1
            if c[C_SPIN] > 0.5:
                obs[j, i] = T[T_SPIN, kj]
                i += 1
            if c[C_FULL] > 0.5:
                for m in range(12):
                    obs[j, i] = X[a0 + m, j]
                    i += 1
            for v in range(obs.shape[1]):
                o = obs[j, v]
                if o < low[v]:
                    obs[j, v] = low[v]
                elif o > high[v]:
                    obs[j, v] = high[v]
            # float info rows
            if n_s == 2:
                angle = 0.5 * (q0 + q1 - math.pi)
                cad = 0.5 * (qd0 + qd1)
            else:
                angle = q0
                cad = qd0
            row = 0
            base = (T[T_TIME, kj], angle, cad, cad * rpm, qd_ref, T[T_QDD_REF, kj], (qd_ref - cad) * rpm,
                    T[T_Q_REF, kj])
            for v in range(8):
                S[row, j] = base[v]
                row += 1
            if n_s == 2:
                r0 = pm0 * qd0
                r1 = pm1 * qd1
                more = (q0, q1, qd0, qd1, q1 - q0, pm0, pm1, r0 + r1, r0, r1, I0, I1, b_e * I0, b_e * I1,
                        p0 + p1)
                for v in range(15):
                    S[row, j] = more[v]
                    row += 1
            else:
                more1 = (pm0, pm0 * qd0, I0, b_e * I0, p0, tau[0, j])
                for v in range(6):
                    S[row, j] = more1[v]
                    row += 1
            if c[C_POWER] > 0.5:
                S[row, j] = T[T_POWER, kj]
                row += 1
            if c[C_TORQUE] > 0.5:
                S[row, j] = T[T_TORQUE, kj]
                row += 1
            if c[C_SPIN] > 0.5:
                for s in range(n_s):
                    S[row, j] = F[oAS + s, j]
                    row += 1
            S[row, j] = ((((fp[0] + fp[1]) + fp[2]) + fp[3]) + fp[4]) + fp[5]
        return True

    return njit(fused)


