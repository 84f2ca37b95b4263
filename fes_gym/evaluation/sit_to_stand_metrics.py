"""Sit-to-stand metrics (metric kind ``"sit_to_stand"``): per joint and per iteration of the protocol.

An episode of a sit-to-stand task is its iteration protocol (:mod:`fes_gym.tasks.sit_to_stand`);
``traj["trial"]`` numbers the samples' iterations, so the per-iteration figures of seed 002
(RMSE per joint per iteration, improvement from the first to the last, M20 Tables 1-2 and 6;
handle force, Fig. 36; control effort, Table 7) come from one run. Errors are ``reference -
angle`` of the knee and hip flexion (rad), reported in deg; energies integrate the step samples
(``dt * sum``).
"""

from __future__ import annotations

import numpy as np

from ..units import DEG_PER_RAD
from .metric_common import GENERIC_METRICS, MetricParams, Trajectory, rms, step_samples, time_step

JOINT_COLUMNS = dict(zip(("knee", "hip"), (0, 1)))  # columns of info["error"] and ["reference"]


def _trials(traj: Trajectory) -> np.ndarray:
    return step_samples(traj, "trial").astype(int)


def _per_trial(traj: Trajectory, joint: str) -> list[float]:
    e, trial = step_samples(traj, "error")[:, JOINT_COLUMNS[joint]], _trials(traj)
    return [float(np.sqrt(np.mean(np.square(e[trial == k])))) * DEG_PER_RAD for k in np.unique(trial)]


def _improvement(values: list[float]) -> float | None:
    return None if len(values) < 2 or values[0] == 0 else 100.0 * (values[0] - values[-1]) / values[0]


def knee_rmse_deg(traj: Trajectory, params: MetricParams) -> float | None:
    """Knee tracking RMSE over the whole protocol (deg)."""
    value = rms(step_samples(traj, "error")[:, 0])
    return None if value is None else value * DEG_PER_RAD


def hip_rmse_deg(traj: Trajectory, params: MetricParams) -> float | None:
    """Hip tracking RMSE over the whole protocol (deg)."""
    value = rms(step_samples(traj, "error")[:, 1])
    return None if value is None else value * DEG_PER_RAD


def knee_rmse_per_trial_deg(traj: Trajectory, params: MetricParams) -> list[float]:
    """Knee RMSE of each iteration (deg), M20 Tables 1-2."""
    return _per_trial(traj, "knee")


def hip_rmse_per_trial_deg(traj: Trajectory, params: MetricParams) -> list[float]:
    """Hip RMSE of each iteration (deg)."""
    return _per_trial(traj, "hip")


def knee_improvement_pct(traj: Trajectory, params: MetricParams) -> float | None:
    """Knee RMSE reduction from the first to the last iteration (%), M20's "Improvement"."""
    return _improvement(_per_trial(traj, "knee"))


def hip_improvement_pct(traj: Trajectory, params: MetricParams) -> float | None:
    """Hip RMSE reduction from the first to the last iteration (%)."""
    return _improvement(_per_trial(traj, "hip"))


def seat_off_time_s(traj: Trajectory, params: MetricParams) -> float | None:
    """Mean over iterations of the trial time at which the seat released the hip (s); ``None`` if
    the subject never left the seat."""
    t, trial = step_samples(traj, "seat_off_time"), _trials(traj)
    last = [t[trial == k][-1] for k in np.unique(trial)]
    times = [v for v in last if v >= 0.0]
    return float(np.mean(times)) if times else None


def handle_force_per_trial_N(traj: Trajectory, params: MetricParams) -> list[float]:
    """Mean handle force of each iteration (N), M20 Fig. 36 (134.18 -> 113.92 N for participant 4)."""
    f, trial = step_samples(traj, "handle_force_N"), _trials(traj)
    return [float(np.mean(f[trial == k])) for k in np.unique(trial)]


def handle_force_mean_N(traj: Trajectory, params: MetricParams) -> float | None:
    """Mean handle force over the protocol (N)."""
    return float(np.mean(step_samples(traj, "handle_force_N")))


def motor_energy_J(traj: Trajectory, params: MetricParams) -> float | None:
    """Electrical energy of the four motors, ``dt * sum P`` (J; spec sec. 8)."""
    return float(time_step(traj) * step_samples(traj, "motor_power_W").sum())


def fes_energy_J(traj: Trajectory, params: MetricParams) -> float | None:
    """Electrical energy of both stimulation channels, off at zero stimulation (J)."""
    return float(time_step(traj) * step_samples(traj, "fes_power_W").sum())


def fes_energy_floor_J(traj: Trajectory, params: MetricParams) -> float | None:
    """Stimulation energy with the stimulator held at threshold while off (J; spec sec. 8)."""
    return float(time_step(traj) * step_samples(traj, "fes_power_floor_W").sum())


def mean_stimulation(traj: Trajectory, params: MetricParams) -> float | None:
    """Mean normalized stimulation over both legs (M20 Table 7's u_F)."""
    return float(np.mean(step_samples(traj, "stimulation")))


def knee_motor_mean_abs_Nm(traj: Trajectory, params: MetricParams) -> float | None:
    """Mean |knee motor torque| per leg (N m; M20 Table 7's knee u_M)."""
    return float(np.mean(np.abs(step_samples(traj, "knee_motor_torque_Nm"))))


def hip_motor_mean_abs_Nm(traj: Trajectory, params: MetricParams) -> float | None:
    """Mean |hip motor torque| per leg (N m; M20 Table 7's hip u_M)."""
    return float(np.mean(np.abs(step_samples(traj, "hip_motor_torque_Nm"))))


def final_fatigue_L(traj: Trajectory, params: MetricParams) -> float | None:
    """Left quadriceps fatigue state at the end."""
    return float(step_samples(traj, "fatigue")[-1, 0])


def final_fatigue_R(traj: Trajectory, params: MetricParams) -> float | None:
    """Right quadriceps fatigue state at the end."""
    return float(step_samples(traj, "fatigue")[-1, 1])


def outside_support_s(traj: Trajectory, params: MetricParams) -> float | None:
    """Time off the seat with the centre of mass outside the base of support (s; spec sec. 5.1)."""
    off = step_samples(traj, "seated") == 0.0
    return float(time_step(traj) * np.sum(off & (step_samples(traj, "com_in_support") == 0.0)))


def min_ankle_reaction_N(traj: Trajectory, params: MetricParams) -> float | None:
    """Smallest vertical ankle reaction (N; negative: the feet would lift, spec sec. 5.1)."""
    return float(np.min(step_samples(traj, "ankle_reaction_N")[:, 1]))


STS_METRICS = {f.__name__: f for f in (
    knee_rmse_deg, hip_rmse_deg, knee_rmse_per_trial_deg, hip_rmse_per_trial_deg, knee_improvement_pct,
    hip_improvement_pct, seat_off_time_s, handle_force_per_trial_N, handle_force_mean_N, motor_energy_J,
    fes_energy_J, fes_energy_floor_J, mean_stimulation, knee_motor_mean_abs_Nm, hip_motor_mean_abs_Nm,
    final_fatigue_L, final_fatigue_R, outside_support_s, min_ankle_reaction_N, *GENERIC_METRICS)}
STS_HEADLINE_METRICS = ("knee_rmse_deg", "hip_rmse_deg", "knee_improvement_pct", "hip_improvement_pct",
                        "handle_force_mean_N", "motor_energy_J", "final_fatigue_L")
METRIC_CONVENTIONS: dict[str, str] = {
    "error": "e = reference - angle of the knee and hip flexion (rad), reported in deg",
    "iteration": "info['trial']: the protocol's trials within one episode; improvement = first vs last",
}
"""The sit-to-stand metrics' conventions, stated in results.json and summary.md."""
