"""What the sit-to-stand env reports after a step, in one call: reward, termination, observation
and the info rows, per sub-env column (numba kernel, or the same source over Python floats).

:func:`report_kernel` returns ``report(Q, QD, X, U, OUT, REF, P, BW, PHASE, C, obs, reward, code,
S)``: from the plant's state (hinge angles and rates ``Q``, ``QD``, muscle states ``X``), its
commands ``U`` and forces ``OUT`` (:class:`~fes_gym.plants.sit_to_stand.SitToStandSim`), the
references ``REF (2, N)``, parameters ``P``, body weights ``BW`` and trial phases ``PHASE``, it
fills ``obs (N, 15)`` (the full observation; the measured one is its first 11 columns),
``reward (N)``, ``code (N)`` (0 or the termination reason, :data:`REASONS`) and the float info rows
``S (len(INFO_ROWS), N)``. ``C`` holds the constants (layout ``C_*``).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..physiology import MATH
from ..plants.kernel_cache import kernel_factory
from ..plants.sit_to_stand import ROW
from ..plants.sit_to_stand_forces import I, make_laws

INFO_LAYOUT = (("angle", 3), ("angular_velocity", 3), ("reference", 2), ("error", 2), ("stimulation", 2),
               ("activation", 2), ("fatigue", 2), ("fes_torque_Nm", 2), ("knee_motor_torque_Nm", 2),
               ("hip_motor_current_A", 2), ("hip_motor_torque_Nm", 2), ("hip_speed_limited", 2),
               ("passive_moment_Nm", 3), ("seat_force_N", 2), ("handle_force_N", 1), ("handle_force_vertical_N", 1),
               ("com_x_m", 1), ("com_in_support", 1), ("motor_power_W", 4), ("fes_power_W", 2),
               ("fes_power_floor_W", 2))
"""Float info entries the kernel writes, in row order (name, size); size-1 entries are scalars."""
INFO_ROWS: dict[str, slice] = {}
_i = 0
for _name, _size in INFO_LAYOUT:
    INFO_ROWS[_name] = slice(_i, _i + _size)
    _i += _size
N_INFO = _i
BOOL_INFO = ("hip_speed_limited", "com_in_support")
MAX_SPEED = 20.0
"""rad/s: faster joint motion ends the episode (a thrown limb)."""
REASONS = ("", "ankle angle left safe_ankle_angle", "knee angle left safe_knee_angle",
           "hip angle left safe_hip_angle", f"a joint moved faster than {MAX_SPEED:g} rad/s")
N_OBS = 15
# constants: safe ranges (ankle, knee, hip: low, high), reward weights, scales
C_SAFE, C_W, C_MAX_SPEED, C_OBS_BOUND, C_POWER_SCALE = 0, 6, 11, 12, 13
N_CONSTANTS = 14


@kernel_factory
def report_kernel(backend: str) -> Callable:
    """``report(...)`` of the module docstring on ``backend`` (``"numba"`` or ``"numpy"``: the same
    source over Python floats, column by column)."""
    if backend == "numba":
        from ..plants._jit import NUMBA_OPS, njit

        laws = make_laws(NUMBA_OPS, njit)
        compile = njit
    else:
        laws = make_laws(MATH)

        def compile(f):
            return f

    motor_power, stim_power = laws.motor_power, laws.stimulation_power
    r_fes, r_knee, r_hip, r_pas, r_seat = ROW["fes_torque_L"], ROW["knee_motor_torque_L"], ROW["hip_motor_torque_L"], \
        ROW["passive_ankle"], ROW["seat_Fx"]
    r_hx, r_hz, r_com = ROW["handle_Fx"], ROW["handle_Fz"], ROW["com_x"]
    i_back, i_front = I["bos_back"], I["bos_front"]
    rows = tuple((s.start, s.stop) for s in INFO_ROWS.values())
    n_rows = N_INFO

    def one(Q, QD, X, U, OUT, REF, P, BW, PHASE, C, obs, reward, code, S, j):
        phi_a, phi_k, phi_h = -Q[0, j], Q[1, j], -Q[2, j]
        v_a, v_k, v_h = -QD[0, j], QD[1, j], -QD[2, j]
        e_k, e_h = REF[0, j] - phi_k, REF[1, j] - phi_h
        handle = (OUT[r_hx, j] ** 2 + OUT[r_hz, j] ** 2) ** 0.5
        pk_l = motor_power(OUT[r_knee, j], v_k, P[:, j])
        pk_r = motor_power(OUT[r_knee + 1, j], v_k, P[:, j])
        ph_l = motor_power(OUT[r_hip, j], v_h, P[:, j])
        ph_r = motor_power(OUT[r_hip + 1, j], v_h, P[:, j])
        s_l, s_r = stim_power(U[0, j], P[:, j], False), stim_power(U[1, j], P[:, j], False)
        f_l, f_r = stim_power(U[0, j], P[:, j], True), stim_power(U[1, j], P[:, j], True)
        reward[j] = -(C[C_W] * (e_k * e_k + e_h * e_h) + C[C_W + 1] * 0.5 * (U[0, j] ** 2 + U[1, j] ** 2)
                      + C[C_W + 2] * (pk_l + pk_r + ph_l + ph_r) / C[C_POWER_SCALE]
                      + C[C_W + 3] * (1.0 - 0.5 * (X[2, j] + X[3, j])) + C[C_W + 4] * handle / BW[j])
        reason = 0
        if not (C[C_SAFE] <= phi_a <= C[C_SAFE + 1]):
            reason = 1
        elif not (C[C_SAFE + 2] <= phi_k <= C[C_SAFE + 3]):
            reason = 2
        elif not (C[C_SAFE + 4] <= phi_h <= C[C_SAFE + 5]):
            reason = 3
        if reason == 0 and not (abs(v_a) <= C[C_MAX_SPEED] and abs(v_k) <= C[C_MAX_SPEED]
                                and abs(v_h) <= C[C_MAX_SPEED]):
            reason = 4
        code[j] = reason
        b = C[C_OBS_BOUND]
        vals = (phi_k, phi_h, phi_a, v_k, v_h, v_a, REF[0, j], REF[1, j], OUT[r_seat + 1, j] / BW[j], handle / BW[j],
                PHASE[j], X[0, j], X[1, j], X[2, j], X[3, j])
        for i in range(N_OBS):
            obs[j, i] = min(max(vals[i], -b), b)
        com_x = OUT[r_com, j]
        # the info rows, in INFO_LAYOUT order
        S[0, j] = phi_a
        S[1, j] = phi_k
        S[2, j] = phi_h
        S[3, j] = v_a
        S[4, j] = v_k
        S[5, j] = v_h
        S[6, j] = REF[0, j]
        S[7, j] = REF[1, j]
        S[8, j] = e_k
        S[9, j] = e_h
        S[10, j] = U[0, j]
        S[11, j] = U[1, j]
        S[12, j] = X[0, j]
        S[13, j] = X[1, j]
        S[14, j] = X[2, j]
        S[15, j] = X[3, j]
        S[16, j] = OUT[r_fes, j]
        S[17, j] = OUT[r_fes + 1, j]
        S[18, j] = OUT[r_knee, j]
        S[19, j] = OUT[r_knee + 1, j]
        S[20, j] = U[4, j]
        S[21, j] = U[5, j]
        S[22, j] = OUT[r_hip, j]
        S[23, j] = OUT[r_hip + 1, j]
        S[24, j] = 1.0 if (U[4, j] != 0.0 and OUT[r_hip, j] == 0.0) else 0.0
        S[25, j] = 1.0 if (U[5, j] != 0.0 and OUT[r_hip + 1, j] == 0.0) else 0.0
        S[26, j] = OUT[r_pas, j]
        S[27, j] = OUT[r_pas + 1, j]
        S[28, j] = OUT[r_pas + 2, j]
        S[29, j] = OUT[r_seat, j]
        S[30, j] = OUT[r_seat + 1, j]
        S[31, j] = handle
        S[32, j] = OUT[r_hz, j]
        S[33, j] = com_x
        S[34, j] = 1.0 if P[i_back, j] <= com_x <= P[i_front, j] else 0.0
        S[35, j] = pk_l
        S[36, j] = pk_r
        S[37, j] = ph_l
        S[38, j] = ph_r
        S[39, j] = s_l
        S[40, j] = s_r
        S[41, j] = f_l
        S[42, j] = f_r

    one = compile(one)
    assert rows[-1][1] == n_rows == 43

    def report(Q, QD, X, U, OUT, REF, P, BW, PHASE, C, obs, reward, code, S):
        for j in range(Q.shape[1]):
            one(Q, QD, X, U, OUT, REF, P, BW, PHASE, C, obs, reward, code, S, j)

    return compile(report)


def constants(safe: tuple[tuple[float, float], ...], weights: dict[str, float], max_speed: float, obs_bound: float,
              power_scale: float) -> np.ndarray:
    """The ``C`` array of the report kernel."""
    c = np.zeros(N_CONSTANTS)
    for i, (lo, hi) in enumerate(safe):
        c[C_SAFE + 2 * i], c[C_SAFE + 2 * i + 1] = lo, hi
    c[C_W:C_W + 5] = [weights[k] for k in ("tracking", "stimulation", "motor_power", "fatigue", "handle")]
    c[C_MAX_SPEED], c[C_OBS_BOUND], c[C_POWER_SCALE] = max_speed, obs_bound, power_scale
    return c


@kernel_factory
def clock_kernel(backend: str) -> Callable:
    """``advance(k, active, last, trial_steps, last_ends_trial, dt, seat_fz, seated, seat_off_time,
    trial, within, trial_time)`` on ``backend``: after a step of the ``active`` columns, their
    sample index ``k`` one on, the iteration protocol's clock of every column (``trial``, steps
    ``within`` it and its time ``trial_time``; the episode's last sample ``last`` ends its trial and
    starts none where ``last_ends_trial``), and for the active columns seat-off (``seated`` from
    the seat's normal force ``seat_fz``, ``seat_off_time`` the trial time where it fell to zero)."""

    def advance(k, active, last, trial_steps, last_ends_trial, dt, seat_fz, seated, seat_off_time, trial, within,
                trial_time):
        for j in range(k.shape[0]):
            if active[j]:
                k[j] += 1
            t, w = k[j] // trial_steps, k[j] % trial_steps
            if last_ends_trial and k[j] == last:
                t, w = t - 1, w + trial_steps
            trial[j], within[j] = t, w
            trial_time[j] = w * dt
            if active[j]:
                if seated[j] and seat_fz[j] <= 0.0:
                    seat_off_time[j] = trial_time[j]
                seated[j] = seat_fz[j] > 0.0

    if backend == "numba":
        from ..plants._jit import njit

        return njit(advance)
    return advance
