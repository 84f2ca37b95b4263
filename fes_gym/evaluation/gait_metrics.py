"""Metrics of the gait plant (seed 000 ch. 7 sec. 7.3; ``shared/spec/gait.md`` sec. 12).

Angles from ``info["joint_angle"]`` (``[phi_h, phi_k, phi_a]``, rad) against ``info["reference"]``'s
joint rows; energies from the per-step energies the env reports (``fes_energy_J``: the two billing
conventions of spec sec. 10, ``motor_energy_J`` per motor), summed over the episode and divided by
the steps walked.
"""

from __future__ import annotations

import numpy as np

from ..units import DEG_PER_RAD
from .metric_common import GENERIC_METRICS, MetricFn, MetricParams, Trajectory, rms, step_samples


def _error(traj: Trajectory, joint: int) -> np.ndarray:
    return (step_samples(traj, "reference")[:, 1 + joint] - step_samples(traj, "joint_angle")[:, joint])


def _joint_rmse(joint: int) -> MetricFn:
    def metric(traj: Trajectory, params: MetricParams) -> float | None:
        value = rms(_error(traj, joint))
        return None if value is None else value * DEG_PER_RAD
    return metric


hip_rmse_deg, knee_rmse_deg, ankle_rmse_deg = (_joint_rmse(j) for j in range(3))
hip_rmse_deg.__name__, knee_rmse_deg.__name__, ankle_rmse_deg.__name__ = "hip_rmse_deg", "knee_rmse_deg", "ankle_rmse_deg"
hip_rmse_deg.__doc__ = "Hip-angle RMSE against the task's reference (deg)."
knee_rmse_deg.__doc__ = "Knee-angle RMSE against the task's reference (deg)."
ankle_rmse_deg.__doc__ = "Ankle-angle RMSE against the task's reference (deg)."


def _steps(traj: Trajectory) -> int:
    return max(1, int(np.asarray(traj["steps_completed"], dtype=float)[-1]) + 1)


def fes_energy_per_step_J(traj: Trajectory, params: MetricParams) -> float | None:
    """Stimulation energy per step (J), idle channels billed nothing (spec sec. 10 (a))."""
    return float(step_samples(traj, "fes_energy_J")[:, 0].sum() / _steps(traj))


def fes_energy_floor_per_step_J(traj: Trajectory, params: MetricParams) -> float | None:
    """Stimulation energy per step (J), idle channels billed at the threshold current (spec sec. 10 (b))."""
    return float(step_samples(traj, "fes_energy_J")[:, 1].sum() / _steps(traj))


def motor_energy_per_step_J(traj: Trajectory, params: MetricParams) -> float | None:
    """Motor electrical energy per step (J), ``|K_m i phi_dot| / eta`` summed over the three motors."""
    return float(step_samples(traj, "motor_energy_J").sum() / _steps(traj))


def fes_share(traj: Trajectory, params: MetricParams) -> float | None:
    """Share of the actuators' joint-moment impulse ``sum |T|`` delivered by FES (0-1)."""
    fes = np.abs(step_samples(traj, "fes_torque")).sum()
    motor = np.abs(step_samples(traj, "motor_torque")).sum()
    return None if fes + motor == 0 else float(fes / (fes + motor))


def final_fatigue_min(traj: Trajectory, params: MetricParams) -> float | None:
    """The most fatigued group's ``mu`` at the end (swing and stance legs)."""
    return float(min(step_samples(traj, "fatigue")[-1].min(), step_samples(traj, "fatigue_stance")[-1].min()))


def walker_moment_rms(traj: Trajectory, params: MetricParams) -> float | None:
    """RMS walker moment (N m)."""
    return rms(step_samples(traj, "walker_moment"))


def terminal_residual_rad(traj: Trajectory, params: MetricParams) -> float | None:
    """Largest absolute-angle distance to ``qf`` at the episode's end (rad)."""
    return float(np.abs(step_samples(traj, "terminal_residual")[-1]).max())


def steps_completed(traj: Trajectory, params: MetricParams) -> float | None:
    """Steps completed and handed over to the other leg."""
    return float(np.asarray(traj["steps_completed"], dtype=float)[-1])


def joint_limit_steps(traj: Trajectory, params: MetricParams) -> float | None:
    """Control steps that ended with a swing-leg joint outside the env's ``joint_limits`` (0: none)."""
    return float(np.asarray(traj["joint_limit_steps"], dtype=float)[-1])


GAIT_METRICS = {f.__name__: f for f in (
    hip_rmse_deg, knee_rmse_deg, ankle_rmse_deg, fes_energy_per_step_J, fes_energy_floor_per_step_J,
    motor_energy_per_step_J, fes_share, final_fatigue_min, walker_moment_rms, terminal_residual_rad,
    steps_completed, joint_limit_steps, *GENERIC_METRICS)}
GAIT_HEADLINE_METRICS = ("knee_rmse_deg", "fes_energy_floor_per_step_J", "motor_energy_per_step_J", "fes_share",
                         "final_fatigue_min", "terminal_residual_rad")
