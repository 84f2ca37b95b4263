"""The ``fsm_seaho`` walk on ``fes_gym/GaitSEAHO-v0`` and its step metrics (GAIT.md, "fsm_seaho").

``PYTHONPATH=. python scripts/gait_fsm_seaho.py [--steps 20] [--step-time 1.5] [--walker-max 400]
[--subject kirsch2016/gait] [--policy-config '{"stimulation": 0.7}'] [--robustness]``

``--robustness`` runs the walk once per change of GAIT.md's robustness table instead (one line each).
"""

from __future__ import annotations

import argparse
import json
from typing import Any, cast

import gymnasium as gym
import numpy as np

import fes_gym  # noqa: F401  (registers the envs)
from baselines import make_policy
from fes_gym.evaluation.gait_metrics import GAIT_METRICS
from fes_gym.evaluation.metric_common import MetricParams
from fes_gym.evaluation.runner import run_episode
from fes_gym.plants.gait_subject import GROUPS

ROBUSTNESS: tuple[tuple[str, dict[str, Any], dict[str, Any]], ...] = (
    ("physics mujoco", {"physics": "mujoco"}, {}), ("100 steps", {"steps": 100}, {}),
    ("env step 1.75 s", {"step_time_s": 1.75}, {}), ("env step 2.0 s", {"step_time_s": 2.0}, {}),
    ("env step 1.25 s", {"step_time_s": 1.25}, {}), ("env step 0.75 s", {"step_time_s": 0.75}, {}),
    ("walker 200 N m", {"walker_max": 200.0}, {}), ("walker 300 N m", {"walker_max": 300.0}, {}),
    ("stimulation 0.5", {}, {"stimulation": 0.5}), ("stimulation 1.0", {}, {"stimulation": 1.0}),
    ("swing_hold -0.25", {}, {"swing_hold_rad": -0.25}), ("swing_hold -0.15", {}, {"swing_hold_rad": -0.15}),
    ("heel_off 0.12", {}, {"heel_off_extension_rad": 0.12}), ("heel_off 0.14", {}, {"heel_off_extension_rad": 0.14}),
    *((f"initial_angle_noise 0.02 seed {k}", {"initial_angle_noise": 0.02, "seed": k}, {}) for k in range(3)),
)
"""``(name, walk changes, policy config)`` of GAIT.md's robustness table."""


def walk(steps: int, step_time_s: float, walker_max: float, subject: str, config: dict,
         seed: int = 0, **env_kwargs: Any) -> dict:
    """Run the walk; the metrics, the per-actuator energies and the fatigue of every group."""
    env = gym.make("fes_gym/GaitSEAHO-v0", subject=subject, walker_max=walker_max,
                   task={"name": "seaho_walk", "n_steps": steps, "step_time_s": step_time_s}, **env_kwargs)
    policy = make_policy("fsm_seaho", **config)
    traj, extras = run_episode(env, policy, seed=seed)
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
    # per completed step (the harness metrics divide by steps_completed + 1, the steps begun)
    motor = np.asarray(traj["motor_energy_J"]).sum(axis=0) / max(done, 1)
    fes = np.asarray(traj["fes_energy_J"]).sum(axis=0) / max(done, 1)
    return {"termination_reason": extras["termination_reason"], "time_s": float(traj["time"][-1]),
            **metrics, "per_completed_step_motor_J_hip_knee_ankle": motor.round(3).tolist(),
            "per_completed_step_fes_J_zero_at_rest_threshold_floor": fes.tolist(),
            "walker_moment_peak": float(np.abs(traj["walker_moment"]).max()),
            "fatigue_end": dict(zip(GROUPS, np.round(traj["fatigue"][-1], 3).tolist())),
            "fatigue_stance_end": dict(zip(GROUPS, np.round(traj["fatigue_stance"][-1], 3).tolist())),
            "heel_force_peak_N": float(np.asarray(traj["ground_force"])[:, 1].max()),
            "clutch_torque_peak": float(-np.asarray(traj["clutch_torque"]).min()),
            "state_onsets": onsets, "step_length_m": float(cast(Any, env.unwrapped).subject.values["step_length"]),
            "step_time_s": step_time_s}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--step-time", type=float, default=1.5)
    ap.add_argument("--walker-max", type=float, default=400.0)
    ap.add_argument("--subject", default="kirsch2016/gait")
    ap.add_argument("--policy-config", default="{}")
    ap.add_argument("--robustness", action="store_true")
    a = ap.parse_args()
    base: dict[str, Any] = {"steps": a.steps, "step_time_s": a.step_time, "walker_max": a.walker_max, "subject": a.subject}
    if not a.robustness:
        print(json.dumps(walk(**base, config=json.loads(a.policy_config)), indent=1))
        return
    for name, changes, config in ROBUSTNESS:
        out = walk(**{**base, **changes}, config={**json.loads(a.policy_config), **config})
        print(json.dumps({"change": name, "steps": out["steps_completed"], "joint_limit_steps": out["joint_limit_steps"],
                          "end": out["termination_reason"], "mu_min": round(out["final_fatigue_min"], 3)}), flush=True)


if __name__ == "__main__":
    main()
