"""Frame time of ``render()`` (``render_mode="rgb_array"``) for every registered env id.

Replaces the timed assert the test suite used to hold (tests read no clock). Each env renders
after a reset and a warm-up frame; the figure is the best of ``--repeats`` means over ``--frames``
frames of a running episode (random actions).

Usage: ``python benchmarks/render_speed.py [--frames N] [--repeats R]``.
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np

import fes_gym


def frame_ms(env_id: str, frames: int, repeats: int) -> float:
    """Best mean milliseconds per frame of ``env_id``."""
    env = gym.make(env_id, render_mode="rgb_array")
    env.reset(seed=0)
    env.render()  # fonts and surfaces are cached on first use
    rng = np.random.default_rng(0)
    best = float("inf")
    for _ in range(repeats):
        total = 0.0
        for _ in range(frames):
            _, _, terminated, truncated, _ = env.step(rng.uniform(-1, 1, env.action_space.shape))
            if terminated or truncated:
                env.reset()
            t0 = time.perf_counter()
            env.render()
            total += time.perf_counter() - t0
        best = min(best, 1e3 * total / frames)
    env.close()
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--frames", type=int, default=50)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    print("| env | ms per frame |\n|---|---:|")
    for env_id in fes_gym.env_ids():
        print(f"| {env_id} | {frame_ms(env_id, args.frames, args.repeats):.2f} |", flush=True)


if __name__ == "__main__":
    main()
