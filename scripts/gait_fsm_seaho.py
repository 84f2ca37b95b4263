"""The ``fsm_seaho`` walk on ``fes_gym/GaitSEAHO-v0`` and its step metrics (GAIT.md, "fsm_seaho").

``PYTHONPATH=. python scripts/gait_fsm_seaho.py [--steps 20] [--step-time 1.5] [--walker-max 400]
[--subject kirsch2016/gait] [--policy-config '{"stimulation": 0.7}']``
"""

from __future__ import annotations

import argparse
import json

import gymnasium as gym
import numpy as np

import fes_gym  # noqa: F401  (registers the envs)
from baselines import make_policy
from fes_gym.evaluation.gait_metrics import GAIT_METRICS
from fes_gym.evaluation.metric_common import MetricParams
from fes_gym.evaluation.runner import run_episode
from fes_gym.plants.gait_subject import GROUPS


def walk(steps: int, step_time_s: float, walker_max: float, subject: str, config: dict) -> dict:
    """Run the walk; the metrics, the per-actuator energies and the fatigue of every group."""
    env = gym.make("fes_gym/GaitSEAHO-v0", subject=subject, walker_max=walker_max,
                   task={"name": "seaho_walk", "n_steps": steps, "step_time_s": step_time_s})
    policy = make_policy("fsm_seaho", **config)
    traj, extras = run_episode(env, policy, seed=0)
    env.close()
    # when each state began, in s since its step began and in % of the swing leg's gait cycle
    # (the step is the second half, 50-100 %, as in K16's Fig. 8.3)
    starts: dict[str, list[float]] = {}
    for t, k, state in policy.transitions:  # type: ignore[attr-defined]
        starts.setdefault(state, []).append(t - k * step_time_s)
    onsets = {state: {"s": round(float(np.mean(ts)), 3), "cycle_pct": round(50.0 + 50.0 * float(np.mean(ts)) / step_time_s, 1)}
              for state, ts in starts.items()}
    done = int(traj["steps_completed"][-1])
    params = MetricParams()
    metrics = {k: GAIT_METRICS[k](traj, params) for k in (
        "steps_completed", "joint_limit_steps", "hip_rmse_deg", "fes_energy_per_step_J",
        "fes_energy_floor_per_step_J", "motor_energy_per_step_J", "fes_share", "walker_moment_rms",
        "final_fatigue_min")}
    started = max(done + 1, 1)  # steps begun (the last may be the one that missed)
    motor = np.asarray(traj["motor_energy_J"]).sum(axis=0) / started
    return {"termination_reason": extras["termination_reason"], "time_s": float(traj["time"][-1]),
            **metrics, "motor_energy_per_step_J_hip_knee_ankle": motor.round(3).tolist(),
            "walker_moment_peak": float(np.abs(traj["walker_moment"]).max()),
            "fatigue_end": dict(zip(GROUPS, np.round(traj["fatigue"][-1], 3).tolist())),
            "fatigue_stance_end": dict(zip(GROUPS, np.round(traj["fatigue_stance"][-1], 3).tolist())),
            "heel_force_peak_N": float(np.asarray(traj["ground_force"])[:, 1].max()),
            "clutch_torque_peak": float(-np.asarray(traj["clutch_torque"]).min()),
            "state_onsets": onsets, "step_length_m": float(env.unwrapped.subject.values["step_length"]),
            "step_time_s": step_time_s}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--step-time", type=float, default=1.5)
    ap.add_argument("--walker-max", type=float, default=400.0)
    ap.add_argument("--subject", default="kirsch2016/gait")
    ap.add_argument("--policy-config", default="{}")
    a = ap.parse_args()
    print(json.dumps(walk(a.steps, a.step_time, a.walker_max, a.subject, json.loads(a.policy_config)), indent=1))


if __name__ == "__main__":
    main()
