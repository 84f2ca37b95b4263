"""Metrics of the knee rig (seed 000): angle errors in deg, one stimulated muscle, an optional motor.

Conventions on top of :mod:`.metric_common`: the tracking error is ``e_k = reference_k - angle_k``
(rad, ``info["error"]``), converted to degrees where the name says ``_deg``.
"""

from __future__ import annotations

import numpy as np

from ..units import DEG_PER_RAD
from .metric_common import GENERIC_METRICS, MetricFn, MetricParams, Trajectory, rms, step_samples, time_step


def _error(traj: Trajectory) -> np.ndarray:
    return step_samples(traj, "error")


def rmse_deg(traj: Trajectory, params: MetricParams) -> float | None:
    """Tracking RMSE (deg): ``sqrt(mean_{k=1..N} e_k^2) * 180/pi``."""
    return rms(_error(traj) * DEG_PER_RAD)


def ss_rmse_deg(traj: Trajectory, params: MetricParams) -> float | None:
    """Steady-state RMSE (deg): the RMSE over the samples with ``start <= t_k <= end``.

    ``(start, end)`` is ``params.ss_window`` (the task's window, e.g. 10-30 s for ``ch4_step``,
    Table 4.1). ``None`` if no sample falls inside (e.g. a shortened episode).
    """
    return rms(_error(traj)[_ss_inside(traj, params)] * DEG_PER_RAD)


def _ss_inside(traj: Trajectory, params: MetricParams) -> np.ndarray:
    t = step_samples(traj, "time")
    start, end = params.ss_window
    eps = 1e-9 * max(1.0, time_step(traj))  # sample times are k*dt in floating point
    return (t >= start - eps) & (t <= end + eps)


def ss_max_abs_error_deg(traj: Trajectory, params: MetricParams) -> float | None:
    """Largest tracking error (deg) over the steady-state window (``|e| <= bound`` after the rise).

    The samples of :func:`ss_rmse_deg`; ``None`` if none falls inside.
    """
    e = np.abs(_error(traj)[_ss_inside(traj, params)])
    return float(e.max() * DEG_PER_RAD) if e.size else None


def max_abs_error_deg(traj: Trajectory, params: MetricParams) -> float | None:
    """Largest tracking error (deg): ``max_{k=1..N} |e_k| * 180/pi``."""
    e = np.abs(_error(traj))
    return float(e.max() * DEG_PER_RAD) if e.size else None


def stim_rms(traj: Trajectory, params: MetricParams) -> float | None:
    """RMS of the normalized stimulation ``u`` in [0, 1]: ``sqrt(mean_k u_k^2)``."""
    return rms(step_samples(traj, "stimulation"))


def stim_rms_mA(traj: Trajectory, params: MetricParams) -> float | None:
    """RMS of the stimulation amplitude (mA), ``info["stimulation_mA"]``."""
    return rms(step_samples(traj, "stimulation_mA"))


def motor_current_rms_A(traj: Trajectory, params: MetricParams) -> float | None:
    """RMS of the motor current (A): ``sqrt(mean_k i_k^2)`` (0 without motor)."""
    return rms(step_samples(traj, "motor_current"))


def motor_energy_J(traj: Trajectory, params: MetricParams) -> float | None:
    """Electrical energy drawn by the motor (J): ``dt * sum_k max(P_k, 0)``.

    ``P_k = info["motor_power_W"] = R i^2 + K_m i theta_dot``; regenerated power (``P < 0``) is
    not credited, since a typical rig's drive does not store it.
    """
    return float(time_step(traj) * np.sum(np.maximum(step_samples(traj, "motor_power_W"), 0.0)))


def fes_energy_J(traj: Trajectory, params: MetricParams) -> float | None:
    """Stimulation electrical energy (J): ``dt * sum_k P_fes,k`` with ``P_fes = (f_s w_p I)^2 R_s``."""
    return float(time_step(traj) * np.sum(step_samples(traj, "fes_power_W")))


def fes_torque_share(traj: Trajectory, params: MetricParams) -> float | None:
    """Share of the delivered actuator torque produced by FES, in [0, 1].

    ``sum_k |tau_fes,k| / (sum_k |tau_fes,k| + sum_k |tau_motor,k|)`` (the common ``dt`` cancels);
    ``None`` if neither actuator produced torque.
    """
    fes = float(np.sum(np.abs(step_samples(traj, "fes_torque"))))
    motor = float(np.sum(np.abs(step_samples(traj, "motor_torque"))))
    total = fes + motor
    return fes / total if total > 0 else None


def final_fatigue(traj: Trajectory, params: MetricParams) -> float | None:
    """Fatigue state ``mu`` (1 = fresh, eq. 3.6) at the end of the episode, ``mu_N``."""
    mu = step_samples(traj, "fatigue")
    return float(mu[-1]) if mu.size else None


def min_fatigue(traj: Trajectory, params: MetricParams) -> float | None:
    """Lowest fatigue state over the episode, ``min_{k=1..N} mu_k``."""
    mu = step_samples(traj, "fatigue")
    return float(mu.min()) if mu.size else None


def time_to_failure_s(traj: Trajectory, params: MetricParams) -> float | None:
    """When the task fails (s): the first ``t_k`` after which ``|e|`` stays beyond the bound.

    A *violation run* is a maximal sequence of consecutive step samples ``k..m`` with
    ``|e_j| > failure_bound_deg``; it lasts ``(m - k + 1) dt`` (rectangle rule). The task fails at
    ``t_k`` of the first run that lasts at least ``failure_hold_s``, or that reaches the end of an
    episode that was *terminated* (the leg left the safe range while off track). A short run cut
    off by the episode's time limit does not count: it is censored, not a failure. ``None`` if
    the task never fails.
    """
    bad = np.abs(_error(traj)) * DEG_PER_RAD > params.failure_bound_deg
    if not bad.any():
        return None
    t = step_samples(traj, "time")
    dt = time_step(traj)
    was_terminated = bool(np.asarray(traj.get("terminated", False)))
    # Run boundaries from the edges of the padded boolean signal.
    edges = np.flatnonzero(np.diff(np.concatenate(([0], bad.astype(np.int8), [0]))))
    for start, stop in zip(edges[::2], edges[1::2]):  # run = samples start..stop-1
        lasts = (stop - start) * dt >= params.failure_hold_s - 1e-9 * dt
        if lasts or (stop == bad.size and was_terminated):
            return float(t[start])
    return None



KNEE_METRICS: dict[str, MetricFn] = {f.__name__: f for f in (
    rmse_deg, ss_rmse_deg, max_abs_error_deg, ss_max_abs_error_deg, stim_rms, stim_rms_mA, motor_current_rms_A,
    motor_energy_J, fes_energy_J, fes_torque_share, final_fatigue, min_fatigue, time_to_failure_s,
    *GENERIC_METRICS,
)}
"""Every knee metric by name, in report order."""

KNEE_HEADLINE_METRICS: tuple[str, ...] = (
    "rmse_deg", "ss_rmse_deg", "max_abs_error_deg", "stim_rms", "motor_energy_J", "fes_torque_share",
    "final_fatigue", "time_to_failure_s", "solve_ms_median",
)
"""The knee metrics of the summary table unless a config chooses others."""

METRIC_CONVENTIONS: dict[str, str] = {
    "error": "e_k = reference_k - angle_k (theta, rad), reported in deg",
    "ss_window": "steady-state RMSE over samples with start <= t_k <= end (per run: metric_params)",
    "time_to_failure": ("first t_k after which |e| > failure_bound_deg for at least failure_hold_s "
                        "(or until a terminated episode ends)"),
}
"""The knee metrics' conventions, stated in results.json and summary.md."""
