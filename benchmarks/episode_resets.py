"""Resets per fixed number of env steps under untrained policies: zero and uniform random actions.

For each id (default: every id of ``fes_gym.env_ids()``), runs ``--steps`` single-env steps with
the default rider and task under two policies, all-zero actions and seeded uniform random actions
in [-1, 1], resetting after every termination or truncation, and reports the resets, how many of
them were terminations, and the mean episode length in steps. ``--spin-up`` also runs each id
whose task has a ``spin_up`` switch (the cycles) with it flipped, so the effect of the
motor-assisted spin-up of :mod:`fes_gym.tasks.cycle` shows on both variants. No clock is read: the figures are counts.

Usage: ``python benchmarks/episode_resets.py [--steps N] [--seed S] [--ids ID ...] [--spin-up]``.
"""

from __future__ import annotations

import argparse
from dataclasses import replace

import gymnasium as gym
import numpy as np

import fes_gym


def count_resets(env: gym.Env, policy: str, steps: int, seed: int) -> tuple[int, int, float]:
    """``(resets, terminations, mean episode length)`` over ``steps`` steps of ``policy``."""
    rng = np.random.default_rng(seed)
    env.reset(seed=seed)
    resets = terminations = length = 0
    lengths = []
    zero = np.zeros(env.action_space.shape, dtype=np.float32)
    for _ in range(steps):
        action = zero if policy == "zero" else rng.uniform(-1.0, 1.0, env.action_space.shape).astype(np.float32)
        _, _, terminated, truncated, _ = env.step(action)
        length += 1
        if terminated or truncated:
            resets += 1
            terminations += bool(terminated)
            lengths.append(length)
            length = 0
            env.reset()
    return resets, terminations, float(np.mean(lengths)) if lengths else float("nan")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--ids", nargs="*", default=None)
    parser.add_argument("--spin-up", action="store_true", help="also run each id with spin_up toggled")
    args = parser.parse_args()
    ids = args.ids or fes_gym.env_ids()
    print(f"| env | task | policy | resets / {args.steps} steps | of them terminations | mean episode (steps) |")
    print("|---|---|---|---:|---:|---:|")
    for env_id in ids:
        task = gym.make(env_id).unwrapped.config.task_obj
        tasks = [task] + ([replace(task, spin_up=not task.spin_up)] if args.spin_up and hasattr(task, "spin_up") else [])
        for t in tasks:
            env = gym.make(env_id, task=t)
            label = f"{t.name}{' (spin_up)' if getattr(t, 'spin_up', False) else ''}"
            for policy in ("zero", "random"):
                resets, terms, mean = count_resets(env, policy, args.steps, args.seed)
                print(f"| {env_id} | {label} | {policy} | {resets} | {terms} | {mean:.0f} |", flush=True)
            env.close()


if __name__ == "__main__":
    main()
