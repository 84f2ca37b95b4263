"""Seed 002 ch. 4.4 on the five-link walker RABBIT: 10 steps under the virtual-constraint controllers.

Each walk runs ``fes_gym/Walker5-v0`` (subject ``chevallereau2003/walker5``, its designed gait)
through the harness (``run_episode``) for ``--duration`` seconds (7 s: the closed loop takes
about 0.61 s a step, so ten steps and a bit) and is scored by the walker metric set (:mod:`fes_gym.evaluation.walker_metrics`); prints
per run whether it fell, the steps, step length and time, speed, pre-impact hip speed, impact
losses, switch instants, energy by actuator and the output RMS per step. Runs: ``switching_ilc_vc``
and ``switching_stsmc_vc``, each with the exact model and with a 20 % mass/inertia mismatch.

``--dt`` sets the control period (the env's default 0.01 s; at 0.002 s the zero-order hold no
longer dominates the output error).

Usage: ``python scripts/walker5_walk.py [--duration 7.0] [--dt 0.01] [--subject chevallereau2003/walker5]``.
"""

from __future__ import annotations

import argparse

import gymnasium as gym
import numpy as np

import fes_gym  # noqa: F401  (registers the envs)
from baselines import make_policy
from fes_gym.evaluation.metrics import compute_metrics, with_kind
from fes_gym.evaluation.runner import run_episode

ENV = "fes_gym/Walker5-v0"
RUNS = (("switching_ilc_vc", 1.0), ("switching_ilc_vc", 1.2), ("switching_stsmc_vc", 1.0), ("switching_stsmc_vc", 1.2))


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--duration", type=float, default=7.0)
    parser.add_argument("--dt", type=float, default=0.01)
    parser.add_argument("--subject", default="chevallereau2003/walker5")
    args = parser.parse_args()
    for name, scale in RUNS:
        env = gym.make(ENV, subject=args.subject, duration=args.duration, dt=args.dt)
        policy = make_policy(name, model_mass_scale=scale)
        traj, extras = run_episode(env, policy, seed=0)
        m = {k: np.nan if v is None else v for k, v in compute_metrics(with_kind(traj, ENV)).items()}
        impact = traj["impact"].astype(bool)
        rms = np.array(m["output_rms_per_step_rad"]) * 1e3
        print(f"{name} model x{scale}: fell={m['terminated']} {extras['termination_reason'] or ''}".rstrip())
        print(f"  {m['episode_time_s']:.2f} s, {int(m['steps'])} steps, {m['distance_m']:.3f} m, "
              f"speed {m['speed_mps']:.3f} m/s, step {m['step_length_m']:.3f} m in {m['step_time_s']:.3f} s")
        print(f"  pre-impact hip speeds {np.round(traj['last_impact_pre_hip_speed_mps'][impact], 3).tolist()}")
        print(f"  impact losses {m['impact_energy_loss_J']:.2f} J, switches {m['switch_times_s']}, "
              f"min fatigue {m['min_fatigue']:.3f}")
        print(f"  energy FES {m['fes_energy_J']:.4f} J by group {np.round(m['fes_energy_by_group_J'], 4).tolist()}, "
              f"motor {m['motor_energy_J']:.2f} J by joint {np.round(m['motor_energy_by_joint_J'], 2).tolist()}")
        print(f"  output RMS {m['output_rms_rad'] * 1e3:.2f} mrad; per step {np.round(rms, 2).tolist()}")


if __name__ == "__main__":
    main()
