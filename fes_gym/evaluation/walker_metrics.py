"""Metrics of the walkers (seed 002 ch. 2-3; spec gait.md A.5): steps, speed, impacts, outputs,
FES/motor switches, energy by actuator.

On top of :mod:`.metric_common`: ``info["steps"]`` counts impacts, ``info["hip_x_m"]`` is the hip's
forward position in the world, ``info["impact"]`` marks the control steps with an impact and the
``last_impact_*`` keys hold that impact's values; ``info["output_rad"]`` holds the designed gait's
virtual-constraint outputs at each state.

A step (an iteration of the ILC, seed 002 ch. 3) runs from the sample after an impact's sample
(the post-impact state, where the next step begins) to that of the next impact: the impact sample
starts a step. The mode of a joint's stimulator at a sample is FES while any of its groups is
stimulated and motor while only its motor drives it (the fatigue-switched controllers' two modes; a
sample with neither keeps the previous mode), read from ``stimulation`` and ``motor_current_A``.
A stimulator follows its leg: after an impact sample the previous modes are exchanged between the
stance and swing joints (the actuated joints are listed stance side first, swing side mirrored, so
the exchange reverses their order).
"""

from __future__ import annotations

import numpy as np

from ..envs.walker import MOTOR_EFFICIENCY, fes_channel_power_W
from .metric_common import GENERIC_METRICS, MetricFn, MetricParams, Trajectory, rms, step_samples, time_step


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


def output_rms_rad(traj: Trajectory, params: MetricParams) -> float | None:
    """RMS of the virtual-constraint outputs (rad) over every step sample and output."""
    return rms(step_samples(traj, "output_rad"))


def _step_bounds(traj: Trajectory) -> list[tuple[int, int]]:
    """``(start, end)`` step-sample indices of each completed step (``end`` excluded: the impact)."""
    starts = [0, *np.flatnonzero(step_samples(traj, "impact").astype(bool)).tolist()]
    return [(a, b) for a, b in zip(starts, starts[1:]) if b > a]


def output_rms_per_step_rad(traj: Trajectory, params: MetricParams) -> list[float]:
    """Output RMS (rad) of each completed step, in order (seed 002 Fig. 9's RMS per iteration)."""
    y = step_samples(traj, "output_rad")
    return [float(np.sqrt(np.mean(np.square(y[a:b])))) for a, b in _step_bounds(traj)]


def step_lengths_m(traj: Trajectory, params: MetricParams) -> list[float]:
    """Length (m) of each step, in order of the impacts."""
    return _impact_rows(traj, "last_impact_step_length_m").tolist()


def step_times_s(traj: Trajectory, params: MetricParams) -> list[float]:
    """Duration (s) of each completed step (between the samples of its impacts), the first counted
    from the reset."""
    return np.diff(np.concatenate([[0.0], _impact_rows(traj, "time")])).tolist()


def _switched(traj: Trajectory) -> np.ndarray:
    """Per step sample: whether a stimulator changed mode there (see the module docstring)."""
    stim = step_samples(traj, "stimulation")
    current = step_samples(traj, "motor_current_A")
    impact = step_samples(traj, "impact").astype(bool)
    n_j = current.shape[1]
    stimulated = np.abs(stim.reshape(len(stim), n_j, -1)).max(axis=2) > 0.0
    motor_only = ~stimulated & (current != 0.0)
    prev, switched = np.ones(n_j), np.zeros(len(stim), dtype=bool)
    for k in range(len(stim)):
        if k and impact[k - 1]:
            prev = prev[::-1]
        mode = np.where(stimulated[k], 1.0, np.where(motor_only[k], 0.0, prev))
        switched[k] = bool(np.any(mode != prev))
        prev = mode
    return switched


def switch_times_s(traj: Trajectory, params: MetricParams) -> list[float]:
    """Instants (s) at which a stimulator switches between FES and motor: the start of the first
    control step applied in the new mode (every stimulator starts in FES)."""
    t = step_samples(traj, "time") - time_step(traj)
    return [float(t[k]) for k in np.flatnonzero(_switched(traj))]


def fes_energy_by_group_J(traj: Trajectory, params: MetricParams) -> list[float]:
    """Stimulator energy (J) of each FES group, in the env's group order (sums to ``fes_energy_J``)."""
    power = np.vectorize(fes_channel_power_W, otypes=[float])(step_samples(traj, "stimulation"))
    return (time_step(traj) * power.sum(axis=0)).tolist()


def motor_energy_by_joint_J(traj: Trajectory, params: MetricParams) -> list[float]:
    """Motor electrical energy (J) of each actuated joint, ``|tau omega| / 0.8`` at the step's end
    state as the env bills it (sums to ``motor_energy_J``)."""
    tau = step_samples(traj, "motor_torque_Nm")
    omega = step_samples(traj, "qd")[:, -tau.shape[1]:]
    return (time_step(traj) * np.abs(tau * omega).sum(axis=0) / MOTOR_EFFICIENCY).tolist()


def min_fatigue(traj: Trajectory, params: MetricParams) -> float | None:
    """Lowest fatigue state of any FES group over the episode."""
    return float(np.min(step_samples(traj, "fatigue")))


WALKER_METRICS: dict[str, MetricFn] = {f.__name__: f for f in (
    steps, distance_m, speed_mps, step_length_m, step_time_s, step_lengths_m, step_times_s,
    pre_impact_hip_speed_mps, impact_energy_loss_J, output_rms_rad, output_rms_per_step_rad, switch_times_s,
    fes_energy_J, motor_energy_J, fes_energy_by_group_J, motor_energy_by_joint_J, min_fatigue, *GENERIC_METRICS,
)}
"""Every walker metric by name, in report order."""

WALKER_HEADLINE_METRICS: tuple[str, ...] = (
    "steps", "speed_mps", "step_length_m", "output_rms_rad", "fes_energy_J", "motor_energy_J", "min_fatigue",
)
"""The walker metrics of the summary table unless a config chooses others."""
