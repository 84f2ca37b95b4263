"""Metrics of the walkers (seed 002 ch. 2-3; spec gait.md A.5): steps, speed, impacts, energy.

On top of :mod:`.metric_common`: ``info["steps"]`` counts impacts, ``info["hip_x_m"]`` is the hip's
forward position in the world, ``info["impact"]`` marks the control steps with an impact and the
``last_impact_*`` keys hold that impact's values.
"""

from __future__ import annotations

import numpy as np

from .metric_common import GENERIC_METRICS, MetricFn, MetricParams, Trajectory, step_samples, time_step


def steps(traj: Trajectory, params: MetricParams) -> float | None:
    """Impacts (completed steps) in the episode."""
    return float(step_samples(traj, "steps")[-1])


def distance_m(traj: Trajectory, params: MetricParams) -> float | None:
    """Forward travel of the hip (m) from the reset to the last sample."""
    x = np.asarray(traj["hip_x_m"], dtype=float)
    return float(x[-1] - x[0])


def speed_mps(traj: Trajectory, params: MetricParams) -> float | None:
    """Mean forward hip speed (m/s): distance over the episode's duration."""
    n = len(step_samples(traj, "time"))
    x = np.asarray(traj["hip_x_m"], dtype=float)
    return None if n == 0 else float(x[-1] - x[0]) / (n * time_step(traj))


def _impact_rows(traj: Trajectory, key: str) -> np.ndarray:
    return step_samples(traj, key)[step_samples(traj, "impact").astype(bool)]


def step_length_m(traj: Trajectory, params: MetricParams) -> float | None:
    """Mean step length (m): the swing foot's lead over the stance foot at each impact."""
    rows = _impact_rows(traj, "last_impact_step_length_m")
    return float(np.mean(rows)) if len(rows) else None


def step_time_s(traj: Trajectory, params: MetricParams) -> float | None:
    """Mean time between impacts (s), over the impacts after the first."""
    t = _impact_rows(traj, "time")
    return float(np.mean(np.diff(t))) if len(t) > 1 else None


def pre_impact_hip_speed_mps(traj: Trajectory, params: MetricParams) -> float | None:
    """Mean horizontal hip speed just before the impacts (m/s), the Poincare coordinate of ch. 2."""
    rows = _impact_rows(traj, "last_impact_pre_hip_speed_mps")
    return float(np.mean(rows)) if len(rows) else None


def impact_energy_loss_J(traj: Trajectory, params: MetricParams) -> float | None:
    """Kinetic energy lost in the impacts (J), summed."""
    rows = _impact_rows(traj, "last_impact_energy_loss_J")
    return float(np.sum(rows)) if len(rows) else 0.0


def fes_energy_J(traj: Trajectory, params: MetricParams) -> float | None:
    """Stimulator electrical energy (J) over the episode (spec sec. 10, no charge at u = 0)."""
    return float(step_samples(traj, "fes_energy_J")[-1])


def motor_energy_J(traj: Trajectory, params: MetricParams) -> float | None:
    """Motor electrical energy (J) over the episode, ``|tau omega| / 0.8`` (spec sec. 8.1)."""
    return float(step_samples(traj, "motor_energy_J")[-1])


def min_fatigue(traj: Trajectory, params: MetricParams) -> float | None:
    """Lowest fatigue state of any FES group over the episode."""
    return float(np.min(step_samples(traj, "fatigue")))


WALKER_METRICS: dict[str, MetricFn] = {f.__name__: f for f in (
    steps, distance_m, speed_mps, step_length_m, step_time_s, pre_impact_hip_speed_mps,
    impact_energy_loss_J, fes_energy_J, motor_energy_J, min_fatigue, *GENERIC_METRICS,
)}
"""Every walker metric by name, in report order."""

WALKER_HEADLINE_METRICS: tuple[str, ...] = (
    "steps", "speed_mps", "step_length_m", "fes_energy_J", "motor_energy_J", "min_fatigue",
)
"""The walker metrics of the summary table unless a config chooses others."""
