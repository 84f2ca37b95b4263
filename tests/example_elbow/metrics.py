"""Metrics of the example elbow (the harness's metric table for its metric kind)."""

from __future__ import annotations

import numpy as np

from fes_gym.evaluation.metric_common import (
    GENERIC_METRICS,
    MetricParams,
    Trajectory,
    rms,
    step_samples,
    time_step,
    window_mask,
)
from fes_gym.units import DEG_PER_RAD


def rmse_deg(traj: Trajectory, params: MetricParams) -> float | None:
    """Tracking RMSE over the episode (deg)."""
    value = rms(step_samples(traj, "error"))
    return None if value is None else value * DEG_PER_RAD


def ss_rmse_deg(traj: Trajectory, params: MetricParams) -> float | None:
    """Tracking RMSE inside the steady-state window (deg); ``None`` if the episode never reaches it."""
    t, e = step_samples(traj, "time"), step_samples(traj, "error")
    mask = window_mask(t, params, time_step(traj))
    value = rms(e[mask]) if mask.any() else None
    return None if value is None else value * DEG_PER_RAD


def motor_energy_J(traj: Trajectory, params: MetricParams) -> float | None:
    """Electrical energy drawn by the motor, ``dt * sum max(P_m, 0)`` (J)."""
    return float(time_step(traj) * np.maximum(step_samples(traj, "motor_power_W"), 0.0).sum())


def final_fatigue(traj: Trajectory, params: MetricParams) -> float | None:
    """Fatigue state ``mu`` at the end of the episode."""
    return float(step_samples(traj, "fatigue")[-1])


ELBOW_METRICS = {f.__name__: f for f in (rmse_deg, ss_rmse_deg, motor_energy_J, final_fatigue, *GENERIC_METRICS)}
ELBOW_HEADLINE_METRICS = ("rmse_deg", "ss_rmse_deg", "motor_energy_J", "final_fatigue")
