"""Constant FES shares through the sit-to-stand allocation mode: the per-episode terms of the reward.

Runs ``fes_gym/SitToStand-v0`` on ``sts_a`` (rested, seed 0, the controller's model = the subject)
with ``nnilc_mpc``'s top level and the same FES share on both legs for the whole protocol, and prints
one JSON line per (subject, share): motor energy (J), the fatigue integral sum(1 - mean mu) and the
stimulation effort sum(mean u^2) (both per 10 ms step), the tracking cost sum(e_knee^2 + e_hip^2)
and the final fatigue per leg. LEARNED.md (sit-to-stand, "Reward") picks the reward weights of
configs/agents/ppo_sts_allocation.yaml from these on the training bases S1-S3.

    python scripts/sts_constant_shares.py molazadeh2020/S1 0.25,0.375,0.5,0.75,1
"""

from __future__ import annotations

import argparse
import json

import gymnasium as gym
import numpy as np

import fes_gym  # noqa: F401  (registers the envs)
from agents.allocation_base import allocation_config_for, make_allocation_wrapper

ENV = "fes_gym/SitToStand-v0"
TRACKING_ONLY = {"tracking": 1.0, "stimulation": 0.0, "motor_power": 0.0, "fatigue": 0.0, "handle": 0.0}


def constant_share(subject: str, share: float, task: str = "sts_a") -> dict:
    """The reward terms of one protocol at a constant FES ``share`` on both legs."""
    env = make_allocation_wrapper(gym.make(ENV, task=task, subject=subject, reward_weights=TRACKING_ONLY),
                                  allocation_config_for(ENV, {"shares": "per_leg"}))
    env.reset(seed=0)
    dt = float(env.get_wrapper_attr("description").dt)
    action = np.full(2, 2.0 * share - 1.0, dtype=np.float32)
    energy_J = fatigue = effort = tracking = 0.0
    steps = 0
    while True:
        _, reward, terminated, truncated, info = env.step(action)
        tracking -= float(reward)
        energy_J += float(np.sum(info["motor_power_W"])) * dt
        fatigue += 1.0 - float(np.mean(info["fatigue"]))
        effort += float(np.mean(np.asarray(info["stimulation"]) ** 2))
        steps += 1
        if terminated or truncated:
            break
    env.close()
    return {"subject": subject, "share": share, "steps": steps, "terminated": bool(terminated), "E_J": energy_J,
            "sum_fatigue": fatigue, "sum_u2": effort, "tracking": tracking,
            "mu_final": [float(m) for m in info["fatigue"]]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("subject")
    parser.add_argument("shares", help="comma-separated FES shares in [0, 1]")
    parser.add_argument("--task", default="sts_a")
    args = parser.parse_args()
    for share in (float(s) for s in args.shares.split(",")):
        print(json.dumps(constant_share(args.subject, share, args.task)), flush=True)


if __name__ == "__main__":
    main()
