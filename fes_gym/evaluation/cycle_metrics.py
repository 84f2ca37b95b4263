"""Metrics of the FES cycle (seed 001, Cousin 2019): cadence in RPM, rider power, six muscles, one
motor per crank; the split crank adds per-side metrics (suffixes ``_R``/``_L``) and the phase error.

Conventions on top of :mod:`.metric_common` (the cycle envs' info keys are documented in
:class:`fes_gym.envs.cycle.CycleEnv`):

* Window: tracking, effort and torque statistics use the step samples k with start <= t_k <= end
  of ``params.ss_window``, by default the task's ``ss_window``, which starts at or after the end of
  the motor-only ramp and ``fes_start`` (e.g. 20-180 s for ``cycle_power``), as Cousin reports
  steady-state values "after the initial cadence ramp" (Tables 3-2, 4-2, 5-1, 6-1). Energies and
  final fatigue cover the whole episode.
* Statistics: mean and population standard deviation (ddof = 0) over the window's samples; the
  text does not say which std it prints.
* Errors are target minus measurement, as Cousin's e = q_d - q (3-1): the cadence error is
  ``info["cadence_error_rpm"] = (q_dot_d - q_dot) / RAD_S_PER_RPM``; split crank: per side
  ``q_dot_d - q_dot_s``, while the un-suffixed metrics use the mean cadence of both sides.
* Controller stats (the admitted trajectory of the admittance controllers) are recorded once per
  ``act`` call, i.e. at the samples k = 0..N-1 the action was computed from; their window uses
  ``stats__time``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from ..units import DEG_PER_RAD, RAD_S_PER_RPM
from .metric_common import (
    GENERIC_METRICS,
    MetricFn,
    MetricParams,
    Trajectory,
    rms,
    step_samples,
    time_step,
    window_mask,
)

TWO_REVOLUTIONS = 4.0 * math.pi  # rad: the averaging window of Table 3-2's power errors
PASSIVE_WINDOW_S = 4.8  # s before the FES start over which Cousin averages the passive torque (ch. 4.3.3)
SIDES = ("R", "L")


def _in_window(traj: Trajectory, key: str, params: MetricParams) -> np.ndarray | None:
    """Step samples ``k = 1..N`` of ``key`` inside the window (``None`` if the key is absent)."""
    if key not in traj:
        return None
    x = step_samples(traj, key)
    return x[window_mask(step_samples(traj, "time"), params, time_step(traj))]


def _mean(x: np.ndarray | None) -> float | None:
    return float(np.mean(x)) if x is not None and x.size else None


def _std(x: np.ndarray | None) -> float | None:
    return float(np.std(x)) if x is not None and x.size else None


def _is_split(traj: Trajectory) -> bool:
    return "cadence_R" in traj


def _pooled(traj: Trajectory, keys: Sequence[str], params: MetricParams) -> np.ndarray | None:
    """The window samples of several signals (e.g. both motors) pooled into one array."""
    parts = [_in_window(traj, k, params) for k in keys]
    present = [p for p in parts if p is not None]
    if len(present) < len(parts):
        return None
    return np.concatenate(present)


def _mean_of_sides(values: Sequence[float | None]) -> float | None:
    """The mean of per-side values, ``None`` if any side has none."""
    present = [v for v in values if v is not None]
    return float(np.mean(present)) if len(present) == len(values) else None


def _currents(traj: Trajectory) -> tuple[str, ...]:
    return ("motor_current_R", "motor_current_L") if _is_split(traj) else ("motor_current",)


def _torques(traj: Trajectory) -> tuple[str, ...]:
    return ("rider_torque_R", "rider_torque_L") if _is_split(traj) else ("rider_torque",)


def _stats_in_window(traj: Trajectory, key: str, params: MetricParams) -> np.ndarray | None:
    """A controller's per-act stats trace ``stats__key`` inside the window (``None`` if not reported)."""
    name = f"stats__{key}"
    if name not in traj:
        return None
    x = np.asarray(traj[name], dtype=float).ravel()
    t = np.asarray(traj["stats__time"], dtype=float) if "stats__time" in traj else \
        np.asarray(traj["time"], dtype=float)[: x.size]
    if t.shape != x.shape:
        return None
    return x[window_mask(t, params, time_step(traj))]


def _fes_start(traj: Trajectory) -> float | None:
    """The first sample time at which stimulation was allowed (``info["fes_enabled"]``)."""
    if "fes_enabled" not in traj:
        return None
    on = np.flatnonzero(np.asarray(traj["fes_enabled"], dtype=bool))
    return float(np.asarray(traj["time"], dtype=float)[on[0]]) if on.size else None


def _passive_torque(traj: Trajectory, key: str) -> float | None:
    """Mean of ``key`` over the step samples with ``fes_start - 4.8 s <= t_k < fes_start``."""
    start = _fes_start(traj)
    if start is None or key not in traj:
        return None
    t = step_samples(traj, "time")
    before = (t >= start - PASSIVE_WINDOW_S - 1e-9) & (t < start - 1e-9)
    return _mean(step_samples(traj, key)[before])


def _power_error(traj: Trajectory, params: MetricParams) -> np.ndarray | None:
    """``P_d - P`` (W) in the window: the task's rider power target minus ``info["rider_power_W"]``."""
    target = _in_window(traj, "rider_power_reference_W", params)
    power = _in_window(traj, "rider_power_W", params)
    if target is None or power is None:
        return None
    return target - power


def cadence_mean_rpm(traj: Trajectory, params: MetricParams) -> float | None:
    """Mean cadence (RPM) in the window (split crank: the mean of both sides), Cousin's q_dot."""
    return _mean(_in_window(traj, "cadence_rpm", params))


def cadence_std_rpm(traj: Trajectory, params: MetricParams) -> float | None:
    """Standard deviation of the cadence (RPM) in the window: the ripple around the mean."""
    return _std(_in_window(traj, "cadence_rpm", params))


def cadence_error_mean_rpm(traj: Trajectory, params: MetricParams) -> float | None:
    """Mean cadence error (RPM) in the window, ``mean_k (q_dot_d,k - q_dot_k) / RAD_S_PER_RPM`` (Table 3-2's e1 bar)."""
    return _mean(_in_window(traj, "cadence_error_rpm", params))


def cadence_error_std_rpm(traj: Trajectory, params: MetricParams) -> float | None:
    """Standard deviation of the cadence error (RPM) in the window (Table 3-2's STD(e1_dot))."""
    return _std(_in_window(traj, "cadence_error_rpm", params))


def cadence_rmse_rpm(traj: Trajectory, params: MetricParams) -> float | None:
    """Cadence RMSE (RPM) in the window, ``sqrt(mean_k e_k^2)``: ``sqrt(mean^2 + std^2)`` of the error."""
    e = _in_window(traj, "cadence_error_rpm", params)
    return rms(e) if e is not None else None


def rider_power_mean_W(traj: Trajectory, params: MetricParams) -> float | None:
    """Mean rider power (W) in the window: ``info["rider_power_W"]``, power-meter torque times cadence
    (split crank: summed over both sides); Cousin's P of ch. 3."""
    return _mean(_in_window(traj, "rider_power_W", params))


def power_error_mean_W(traj: Trajectory, params: MetricParams) -> float | None:
    """Mean rider power error (W) in the window, ``mean_k (P_d,k - P_k)``; ``None`` without a power target."""
    return _mean(_power_error(traj, params))


def power_error_std_W(traj: Trajectory, params: MetricParams) -> float | None:
    """Standard deviation of the rider power error (W) in the window, unfiltered."""
    return _std(_power_error(traj, params))


def power_error_rms_W(traj: Trajectory, params: MetricParams) -> float | None:
    """RMS of the rider power error (W) in the window, ``sqrt(mean_k (P_d,k - P_k)^2)``."""
    e = _power_error(traj, params)
    return rms(e) if e is not None else None


def power_error_std_filtered_W(traj: Trajectory, params: MetricParams) -> float | None:
    """Std of the power error (W) after a two-crank-revolution moving average, as Table 3-2 (note ‡).

    The average runs over ``L = round(4 pi / (mean q_dot_d dt))`` consecutive window samples (2.4 s
    at 50 RPM; "valid" mode, so only full windows count); ``None`` if the window is shorter.
    """
    e = _power_error(traj, params)
    ref = _in_window(traj, "cadence_reference", params)
    if e is None or ref is None or not e.size or np.mean(ref) <= 0:
        return None
    n = int(round(TWO_REVOLUTIONS / (float(np.mean(ref)) * time_step(traj))))
    if n < 1 or e.size < n:
        return None
    return _std(np.convolve(e, np.full(n, 1.0 / n), mode="valid"))


def passive_torque_Nm(traj: Trajectory, params: MetricParams) -> float | None:
    """Cousin's passive torque tau_p (N m): the mean power-meter torque over the 4.8 s before ``fes_start``.

    Ch. 4.3.3: averaged "for 4.8 seconds prior to controller activation", while the motor alone
    turns the passive rider. Split crank: the mean of both sides' values. ``None`` if stimulation
    is allowed from the first sample.
    """
    return _mean_of_sides([_passive_torque(traj, k) for k in _torques(traj)])


def rider_power_est_W(traj: Trajectory, params: MetricParams) -> float | None:
    """Cousin's estimated rider power (W): ``mean(q_dot) (mean(tau_int) - tau_p)`` (ch. 4.3.3, ch. 6.3.3).

    ``q_dot`` in rad/s and the power-meter torque ``tau_int`` averaged over the window,
    ``tau_p`` as :func:`passive_torque_Nm`; split crank: the sum of both sides' estimates.
    """
    if _is_split(traj):
        pairs = [("cadence_R", "rider_torque_R"), ("cadence_L", "rider_torque_L")]
    else:
        pairs = [("cadence", "rider_torque")]
    total = 0.0
    for cad, tau in pairs:
        qd, tq, tp = _mean(_in_window(traj, cad, params)), _mean(_in_window(traj, tau, params)), \
            _passive_torque(traj, tau)
        if qd is None or tq is None or tp is None:
            return None
        total += qd * (tq - tp)
    return total


def interaction_torque_mean_Nm(traj: Trajectory, params: MetricParams) -> float | None:
    """Mean power-meter (interaction) torque tau_int (N m) in the window (split: both sides pooled)."""
    return _mean(_pooled(traj, _torques(traj), params))


def interaction_torque_std_Nm(traj: Trajectory, params: MetricParams) -> float | None:
    """Standard deviation of the power-meter torque (N m) in the window (split: both sides pooled)."""
    return _std(_pooled(traj, _torques(traj), params))


def interaction_torque_error_rms_Nm(traj: Trajectory, params: MetricParams) -> float | None:
    """RMS of ``tau_int - tau_d`` (N m) in the window, the admittance filter's input (4-1), (5-6).

    ``tau_d`` is ``info["interaction_torque_reference"]``; split crank: both sides pooled.
    ``None`` for tasks without a desired interaction torque.
    """
    ref = _in_window(traj, "interaction_torque_reference", params)
    if ref is None:
        return None
    tau = [_in_window(traj, k, params) for k in _torques(traj)]
    if any(x is None for x in tau):
        return None
    return rms(np.concatenate([x - ref for x in tau]))


def motor_current_mean_cycle_A(traj: Trajectory, params: MetricParams) -> float | None:
    """Mean motor current (A) in the window, Cousin's u_e (split crank: both motors pooled)."""
    return _mean(_pooled(traj, _currents(traj), params))


def motor_current_std_A(traj: Trajectory, params: MetricParams) -> float | None:
    """Standard deviation of the motor current (A) in the window (split crank: both motors pooled)."""
    return _std(_pooled(traj, _currents(traj), params))


def motor_current_rms_cycle_A(traj: Trajectory, params: MetricParams) -> float | None:
    """RMS motor current (A) in the window, ``sqrt(mean_k i_k^2)`` (split crank: both motors pooled)."""
    i = _pooled(traj, _currents(traj), params)
    return rms(i) if i is not None else None


def motor_energy_cycle_J(traj: Trajectory, params: MetricParams) -> float | None:
    """Electrical energy drawn by the motor(s) over the episode (J): ``dt * sum_k max(P_k, 0)``.

    ``P_k = info["motor_power_W"] = sum_s (R i_s^2 + b_e i_s q_dot_s)``; regenerated power is not
    credited. On the split crank the two motors share ``P_k``, so one motor's regeneration feeds
    the other (a common supply bus).
    """
    return float(time_step(traj) * np.sum(np.maximum(step_samples(traj, "motor_power_W"), 0.0)))


def fes_energy_cycle_J(traj: Trajectory, params: MetricParams) -> float | None:
    """Stimulation electrical energy over the episode (J): ``dt * sum_k sum_m (f_s pw_m,k I_m)^2 R_s``.

    ``info["fes_power_W"]`` with ``f_s = 60`` Hz, the fixed amplitudes ``I_m`` = 90 / 80 / 70 mA
    (quadriceps / hamstrings / gluteals, seed 001 lines 277-279), the emitted pulse widths ``pw_m``
    (s) and an assumed electrode load ``R_s = 1`` kohm: the mean stimulation current squared times R.
    """
    return float(time_step(traj) * np.sum(step_samples(traj, "fes_power_W")))


def _region_maxima(traj: Trajectory, params: MetricParams) -> np.ndarray | None:
    """Per muscle and FES region, the largest emitted pulse width (us) inside the window.

    The gate of step ``k`` is ``stimulation_region_{k-1} & fes_enabled_{k-1}`` (the region the action
    was taken in); a region is a maximal run of gated window steps. Muscles never stimulated in the
    window are left out (e.g. a controller that drives the quadriceps only, ch. 5 P1).
    """
    if "pulse_width" not in traj or "stimulation_region" not in traj:
        return None
    pw = np.asarray(traj["pulse_width"], dtype=float)[1:]
    gate = np.asarray(traj["stimulation_region"], dtype=bool)[:-1]
    if "fes_enabled" in traj:
        gate = gate & np.asarray(traj["fes_enabled"], dtype=bool)[:-1, None]
    inside = window_mask(step_samples(traj, "time"), params, time_step(traj))
    gate = gate & inside[:, None]
    maxima: list[float] = []
    for m in range(pw.shape[1]):
        if not np.any(pw[inside, m] > 0):
            continue
        edges = np.flatnonzero(np.diff(np.concatenate(([0], gate[:, m].astype(np.int8), [0]))))
        maxima += [float(pw[a:b, m].max()) for a, b in zip(edges[::2], edges[1::2])]
    return np.array(maxima)


def pulse_width_region_max_mean_us(traj: Trajectory, params: MetricParams) -> float | None:
    """Mean over muscles and FES regions of the largest pulse width per region (us), Cousin's u_m.

    Tables 4-2/4-3: "calculated using the maximum stimulation delivered to each muscle group for
    each FES region". ``None`` if no muscle was stimulated in the window.
    """
    return _mean(_region_maxima(traj, params))


def pulse_width_region_max_std_us(traj: Trajectory, params: MetricParams) -> float | None:
    """Standard deviation of the per-region maximum pulse widths (us), as :func:`pulse_width_region_max_mean_us`."""
    return _std(_region_maxima(traj, params))


def final_fatigue_min(traj: Trajectory, params: MetricParams) -> float | None:
    """Lowest fatigue state of the six muscles at the end of the episode, ``min_m mu_m,N`` (1 = fresh)."""
    mu = np.asarray(traj["fatigue"], dtype=float)
    return float(mu[-1].min()) if mu.size else None


def final_fatigue_mean(traj: Trajectory, params: MetricParams) -> float | None:
    """Mean fatigue state of the six muscles at the end of the episode, ``mean_m mu_m,N``."""
    mu = np.asarray(traj["fatigue"], dtype=float)
    return float(mu[-1].mean()) if mu.size else None


def _admitted_error(traj: Trajectory, params: MetricParams, side: str | None = None) -> np.ndarray | None:
    key = "admitted_cadence_error_rpm" + (f"_{side}" if side else "")
    return _stats_in_window(traj, key, params)


def _admitted_velocity(traj: Trajectory, params: MetricParams) -> np.ndarray | None:
    """``q_a_dot`` (RPM) from the stats: the admitted cadence minus the cadence reference it was built on."""
    adm = _stats_in_window(traj, "admitted_cadence_rpm", params)
    if adm is None:
        return None
    n = np.asarray(traj["stats__admitted_cadence_rpm"]).size
    ref = np.asarray(traj["cadence_reference"], dtype=float)[:n] / RAD_S_PER_RPM
    t = np.asarray(traj["stats__time"], dtype=float) if "stats__time" in traj else \
        np.asarray(traj["time"], dtype=float)[:n]
    return adm - ref[window_mask(t, params, time_step(traj))]


def admitted_cadence_mean_rpm(traj: Trajectory, params: MetricParams) -> float | None:
    """Mean admitted cadence ``q_dot_d + q_a_dot`` (RPM) in the window, from the controller's stats.

    Table 5-1/6-1's q_dot_alpha (split crank: the mean of both sides' filters). ``None`` if the
    policy reports no ``admitted_cadence_rpm`` stats (non-admittance controllers).
    """
    return _mean(_stats_in_window(traj, "admitted_cadence_rpm", params))


def admitted_velocity_mean_rpm(traj: Trajectory, params: MetricParams) -> float | None:
    """Mean admitted trajectory rate ``q_a_dot`` (RPM) in the window (Table 4-2's q_dot_a, < 0 when the
    rider gives less than tau_d), the admitted cadence minus the cadence reference."""
    return _mean(_admitted_velocity(traj, params))


def admitted_velocity_std_rpm(traj: Trajectory, params: MetricParams) -> float | None:
    """Standard deviation of ``q_a_dot`` (RPM) in the window."""
    return _std(_admitted_velocity(traj, params))


def admitted_cadence_error_mean_rpm(traj: Trajectory, params: MetricParams) -> float | None:
    """Mean admitted cadence error ``xi_dot = q_dot_d + q_a_dot - q_dot`` (RPM) in the window, from the stats.

    Tables 4-2, 5-1, 6-1 (the error the motor regulates, (4-3), (5-7)); split crank: the mean of
    both sides' means. ``None`` if the policy reports no ``admitted_cadence_error_rpm`` stats.
    """
    if _is_split(traj):
        return _mean_of_sides([_mean(_admitted_error(traj, params, s)) for s in SIDES])
    return _mean(_admitted_error(traj, params))


def admitted_cadence_error_std_rpm(traj: Trajectory, params: MetricParams) -> float | None:
    """Standard deviation of the admitted cadence error ``xi_dot`` (RPM) in the window.

    Split crank: the mean of both sides' standard deviations, the quantity whose reduction by
    adaptation (19-75 %) ch. 5.3.3 reports.
    """
    if _is_split(traj):
        return _mean_of_sides([_std(_admitted_error(traj, params, s)) for s in SIDES])
    return _std(_admitted_error(traj, params))


def phase_error_rms_deg(traj: Trajectory, params: MetricParams) -> float | None:
    """RMS deviation of the split cranks from anti-phase (deg) in the window.

    ``q_L - q_R - 180 deg`` wrapped to (-180, 180]; the admitted trajectory ``Xi`` is meant to keep
    the pedals half a turn apart (ch. 5.3.2). ``None`` on the coupled crank.
    """
    d = _in_window(traj, "phase_difference", params)
    if d is None:
        return None
    wrapped = np.angle(np.exp(1j * (d - math.pi)))
    return rms(wrapped * DEG_PER_RAD)


def _per_side(name: str, doc: str, compute: Callable[[Trajectory, MetricParams, str], float | None]) -> list[MetricFn]:
    """The ``_R`` and ``_L`` versions of a split-crank metric."""
    fns: list[MetricFn] = []
    for side in SIDES:
        def fn(traj: Trajectory, params: MetricParams, side: str = side) -> float | None:
            return compute(traj, params, side)
        fn.__name__ = fn.__qualname__ = f"{name}_{side}"
        fn.__doc__ = doc.format(side={"R": "right", "L": "left"}[side])
        fns.append(fn)
    return fns


def _side_error(traj: Trajectory, params: MetricParams, side: str) -> np.ndarray | None:
    cad = _in_window(traj, f"cadence_{side}", params)
    ref = _in_window(traj, "cadence_reference", params)
    return None if cad is None or ref is None else (ref - cad) / RAD_S_PER_RPM


def _side_cadence(traj: Trajectory, params: MetricParams, side: str) -> np.ndarray | None:
    cad = _in_window(traj, f"cadence_{side}", params)
    return None if cad is None else cad / RAD_S_PER_RPM


_SIDE_METRICS: list[MetricFn] = [
    *_per_side("cadence_mean_rpm", "Mean cadence of the {side} crank (RPM) in the window (Table 5-1's q_dot_x).",
               lambda t, p, s: _mean(_side_cadence(t, p, s))),
    *_per_side("cadence_std_rpm", "Standard deviation of the {side} crank's cadence (RPM) in the window.",
               lambda t, p, s: _std(_side_cadence(t, p, s))),
    *_per_side("cadence_error_mean_rpm", "Mean cadence error ``q_dot_d - q_dot_s`` of the {side} crank (RPM).",
               lambda t, p, s: _mean(_side_error(t, p, s))),
    *_per_side("cadence_error_std_rpm", "Standard deviation of the {side} crank's cadence error (RPM).",
               lambda t, p, s: _std(_side_error(t, p, s))),
    *_per_side("admitted_cadence_error_mean_rpm",
               "Mean admitted cadence error ``xi_dot_s`` of the {side} side (RPM), from the controller's stats.",
               lambda t, p, s: _mean(_admitted_error(t, p, s))),
    *_per_side("admitted_cadence_error_std_rpm",
               "Standard deviation of the {side} side's admitted cadence error ``xi_dot_s`` (RPM), Table 5-1.",
               lambda t, p, s: _std(_admitted_error(t, p, s))),
    *_per_side("motor_current_mean_A", "Mean current of the {side} motor (A) in the window (Table 5-1's u_e,x).",
               lambda t, p, s: _mean(_in_window(t, f"motor_current_{s}", p))),
    *_per_side("motor_current_std_A", "Standard deviation of the {side} motor's current (A) in the window.",
               lambda t, p, s: _std(_in_window(t, f"motor_current_{s}", p))),
    *_per_side("interaction_torque_mean_Nm", "Mean power-meter torque of the {side} crank (N m), Table 5-1's tau_x.",
               lambda t, p, s: _mean(_in_window(t, f"rider_torque_{s}", p))),
    *_per_side("interaction_torque_std_Nm", "Standard deviation of the {side} crank's power-meter torque (N m).",
               lambda t, p, s: _std(_in_window(t, f"rider_torque_{s}", p))),
]


CYCLE_METRICS: dict[str, MetricFn] = dict([(f.__name__, f) for f in (
    cadence_mean_rpm, cadence_std_rpm, cadence_error_mean_rpm, cadence_error_std_rpm, cadence_rmse_rpm,
    rider_power_mean_W, power_error_mean_W, power_error_std_W, power_error_rms_W, power_error_std_filtered_W,
    passive_torque_Nm, rider_power_est_W, interaction_torque_mean_Nm, interaction_torque_std_Nm,
    interaction_torque_error_rms_Nm)] + [
    ("motor_current_mean_A", motor_current_mean_cycle_A), ("motor_current_std_A", motor_current_std_A),
    ("motor_current_rms_A", motor_current_rms_cycle_A), ("motor_energy_J", motor_energy_cycle_J),
    ("fes_energy_J", fes_energy_cycle_J)] + [(f.__name__, f) for f in (
    pulse_width_region_max_mean_us, pulse_width_region_max_std_us, final_fatigue_min, final_fatigue_mean,
    admitted_cadence_mean_rpm, admitted_velocity_mean_rpm, admitted_velocity_std_rpm,
    admitted_cadence_error_mean_rpm, admitted_cadence_error_std_rpm, *GENERIC_METRICS)])
"""Every cycle metric by name (coupled and split crank), in report order.

There is no ``fes_torque_share``: the cycle envs do not report the muscles' crank torque (the
power meter measures muscle minus passive-leg torque), so the FES share cannot be computed.
"""

SPLIT_CYCLE_METRICS: dict[str, MetricFn] = {
    **{k: v for k, v in CYCLE_METRICS.items() if k not in {f.__name__ for f in GENERIC_METRICS}},
    "phase_error_rms_deg": phase_error_rms_deg, **{f.__name__: f for f in _SIDE_METRICS},
    **{f.__name__: f for f in GENERIC_METRICS},
}
"""The cycle metrics plus the split crank's per-side metrics (suffix ``_R``/``_L``) and phase error."""

CYCLE_HEADLINE_METRICS: tuple[str, ...] = (
    "cadence_error_mean_rpm", "cadence_error_std_rpm", "cadence_rmse_rpm", "rider_power_mean_W",
    "power_error_mean_W", "power_error_std_filtered_W", "interaction_torque_error_rms_Nm",
    "admitted_cadence_error_std_rpm", "motor_current_mean_A", "motor_energy_J", "fes_energy_J",
    "final_fatigue_min",
)
"""The cycle metrics of the summary table unless a config chooses others."""

SPLIT_CYCLE_HEADLINE_METRICS: tuple[str, ...] = CYCLE_HEADLINE_METRICS[:-1] + ("phase_error_rms_deg", "final_fatigue_min")
"""The split-crank metrics of the summary table unless a config chooses others."""

METRIC_CONVENTIONS: dict[str, str] = {
    "cycle_window": ("cycle tracking, power, torque, current and pulse-width statistics use the samples with "
                     "start <= t_k <= end of the steady-state window (default: the task's, after the motor-only "
                     "ramp and fes_start; per run: metric_params); energies and final fatigue cover the episode"),
    "cycle_errors": ("errors are target - measurement: cadence error q_dot_d - q_dot (RPM), power error "
                     "P_d - P (W), interaction torque error tau_int - tau_d (N m); split crank: un-suffixed "
                     "metrics pool or average both sides, _R/_L are per side"),
    "cycle_statistics": "window mean and population std (ddof = 0) of the samples",
    "cycle_admitted": ("admitted cadence metrics come from the controller's stats (one sample per act call, "
                       "windowed by stats__time); None for controllers that do not report them"),
    "fes_energy": "dt * sum_k sum_m (f_s pw_m I_m)^2 R_s with 60 Hz, 90/80/70 mA (Q/H/G), R_s = 1 kohm (assumed)",
}
"""The cycling metrics' conventions, stated in results.json and summary.md (details: the module docstring)."""
