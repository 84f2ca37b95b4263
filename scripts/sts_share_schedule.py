"""The FES share schedule of a sit-to-stand allocation agent, and the training objective of harness runs.

``python scripts/sts_share_schedule.py schedule models/ppo_sts_allocation heldout/STS-01 ...`` runs the
agent on ``sts_a`` (rested, seed 0, the subject as the controller's model, as
configs/learned/sts_allocation.yaml) and prints per subject the mean commanded share per leg and trial,
its range, and the correlation of each leg's share with the observers' fatigue estimate mu_hat over
the agent's decisions.

``python scripts/sts_share_schedule.py objective results/learned_sts_allocation`` prints for every
run of a ``fes-gym evaluate`` output the objective of configs/agents/ppo_sts_allocation.yaml,
``E + 0.05 sum(1 - mean mu) + 0.04 sum(mean u^2)`` (J; the tracking term is the same for every
allocation under the shared top level and left out), from the stored trajectories.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import gymnasium as gym
import numpy as np

import fes_gym  # noqa: F401  (registers the envs)
from fes_gym.evaluation.policies import build_policy, make_model, parse_policy_spec
from fes_gym.evaluation.runner import run_episode

ENV = "fes_gym/SitToStand-v0"
W_FATIGUE, W_STIMULATION = 0.05, 0.04  # configs/agents/ppo_sts_allocation.yaml's reward weights
MU_HAT = slice(-7, -5)  # fatigue_estimate_L, _R in the agent's observation (agents/sit_to_stand_allocation.py)


def schedule(model: str, subject: str) -> dict:
    """Per-trial mean share per leg and the share's correlation with mu_hat over one protocol."""
    policy = build_policy(parse_policy_spec(f"ppo:{model}"))
    decisions: list[tuple[np.ndarray, np.ndarray]] = []
    predict = policy.predict

    def recording(agent_obs: np.ndarray) -> np.ndarray:
        action = predict(agent_obs)
        decisions.append((np.asarray(agent_obs[0, MU_HAT], dtype=float), 0.5 * (action[0] + 1.0)))
        return action

    policy.predict = recording
    env = gym.make(ENV, subject=subject, task="sts_a")
    try:
        traj, _ = run_episode(env, policy, seed=0, model_factory=lambda d: make_model(ENV, subject, d, {}, {}))
    finally:
        env.close()
    mu = np.array([m for m, _ in decisions])
    share = np.array([s for _, s in decisions])
    trial = np.asarray(traj["trial"])[1::policy.config.action_repeat][:len(share)]
    per_trial = {int(k): [round(float(v), 3) for v in share[trial == k].mean(axis=0)] for k in np.unique(trial)}
    corr = [round(float(np.corrcoef(mu[:, j], share[:, j])[0, 1]), 3) for j in range(2)]
    return {"subject": subject, "share_per_trial_LR": per_trial,
            "share_min_max": [round(float(share.min()), 3), round(float(share.max()), 3)],
            "corr_share_mu_hat_LR": corr, "mu_hat_min_LR": [round(float(x), 3) for x in mu.min(axis=0)]}


def objective(run_dir: Path) -> float:
    """The training objective (J, without tracking) of one stored run."""
    z = np.load(run_dir / "trajectory.npz", allow_pickle=True)
    dt = float(z["dt"])
    energy = dt * z["motor_power_W"][1:].sum()
    return float(energy + W_FATIGUE * (1.0 - z["fatigue"][1:].mean(axis=1)).sum()
                 + W_STIMULATION * (z["stimulation"][1:] ** 2).mean(axis=1).sum())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("schedule")
    s.add_argument("model")
    s.add_argument("subjects", nargs="+")
    o = sub.add_parser("objective")
    o.add_argument("out")
    args = parser.parse_args()
    if args.cmd == "schedule":
        for subject in args.subjects:
            print(json.dumps(schedule(args.model, subject)), flush=True)
    else:
        for run in sorted((Path(args.out) / "runs").iterdir()):
            print(f"{run.name}: {objective(run):.0f}")


if __name__ == "__main__":
    main()
