"""Environment steps per second of every registered env against Gymnasium references.

Measures, in one process and each after a warm-up (numba compiles on first use):

* the Gymnasium yardsticks the plants name (``Pendulum-v1`` for the ODE plants, ``Hopper-v5``
  for the MuJoCo plants) through ``gym.make``,
* every id of ``fes_gym.registry.env_ids()`` through ``gym.make``,
* Gymnasium's ``SyncVectorEnv`` of 8 of its envs (``vectorization_mode="sync"``),
* its native vector env at the plant's sub-env count (numba backend; ``--numpy`` adds numpy),

and reports per id the ratios single / yardstick and native / sync-8 against the goals of its
plant's record (``PlantRecord.speed_goals``: 1x Pendulum and 50x at 1024 sub-envs for the knee
and cycle), in env steps per second (step calls times sub-envs). Episodes are made long enough that
no truncation falls inside a measurement; terminations (random actions) reset as they come, so
resets are part of the figure. Vector configurations run fewer step calls (``--steps`` / 4 for
sync, / 20 for native) since each call does more work.

Usage: ``python benchmarks/env_speed.py [--steps N] [--repeats R] [--quick] [--ids ID ...]``.
"""

from __future__ import annotations

import argparse
import platform
import time

import gymnasium as gym
import numpy as np

import fes_gym
from fes_gym.registry import SpeedGoals, plant_of_env

WARMUP_STEPS = 200


def goals(env_id: str) -> SpeedGoals:
    return plant_of_env(env_id).speed_goals


class Case:
    """One configuration: an env (single or vector), pre-drawn random actions and a timer."""

    def __init__(self, label: str, env: gym.Env | gym.vector.VectorEnv, steps: int, seed: int = 0) -> None:
        self.label, self.env, self.steps = label, env, steps
        self.vector = isinstance(env, gym.vector.VectorEnv)
        self.n = env.num_envs if self.vector else 1
        rng = np.random.default_rng(seed)
        self.actions = rng.uniform(-1, 1, (min(steps, 256),) + env.action_space.shape).astype(np.float32)
        env.reset(seed=seed)
        self._loop(min(WARMUP_STEPS, steps))  # numba compiles here, not inside a measurement

    def _loop(self, steps: int) -> None:
        env, actions, m = self.env, self.actions, len(self.actions)
        for k in range(steps):
            _, _, terminated, truncated, _ = env.step(actions[k % m])
            if not self.vector and (terminated or truncated):
                env.reset()  # vector envs autoreset themselves

    def measure(self) -> float:
        """Env steps per second (step calls x sub-envs) over ``steps`` calls from a fresh reset."""
        self.env.reset()
        t0 = time.perf_counter()
        self._loop(self.steps)
        return self.steps * self.n / (time.perf_counter() - t0)


def run(steps: int, repeats: int, ids: list[str], numpy: bool) -> dict[str, float]:
    """Best-of-``repeats`` env steps per second of every configuration, keyed by its label.

    Repeats go round-robin over the configurations, so that load from other processes hits all of
    them alike and the ratios stay meaningful on a shared machine.
    """
    baselines = sorted({goals(env_id).baseline for env_id in ids})
    cases = [Case(f"{name} single", gym.make(name), steps) for name in baselines]
    for env_id in ids:
        n = goals(env_id).native_envs
        dt = gym.make(env_id).unwrapped.config.dt
        kw = dict(duration=(steps + WARMUP_STEPS + 1) * dt)  # no truncation inside a measurement
        cases.append(Case(f"{env_id} single", gym.make(env_id, **kw), steps))
        cases.append(Case(f"{env_id} sync 8", gym.make_vec(env_id, num_envs=8, vectorization_mode="sync", **kw),
                          max(steps // 4, 10)))
        for backend in ("numba", "numpy") if numpy else ("numba",):
            venv = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", backend=backend, **kw)
            cases.append(Case(f"{env_id} native {n} ({backend})", venv, max(steps // 20, 10)))
    best = {c.label: 0.0 for c in cases}
    for r in range(repeats):
        for c in cases:
            best[c.label] = max(best[c.label], c.measure())
        print(f"  round {r + 1}/{repeats} done", flush=True)
    for c in cases:
        c.env.close()
    return best


def report(results: dict[str, float], ids: list[str]) -> bool:
    """Print the table and the ratios per id; return whether all goals are met."""
    print("\n| configuration | env steps/s |\n|---|---:|")
    for label, sps in results.items():
        print(f"| {label} | {sps:,.0f} |")
    print("\n| env | single / yardstick | goal | native / SyncVectorEnv 8 | goal |\n|---|---:|---|---:|---|")
    ok = True
    for env_id in ids:
        g = goals(env_id)
        single = results[f"{env_id} single"] / results[f"{g.baseline} single"]
        vector = results[f"{env_id} native {g.native_envs} (numba)"] / results[f"{env_id} sync 8"]
        ok &= single >= g.single and vector >= g.vector
        print(f"| {env_id} | {single:.2f} {'PASS' if single >= g.single else 'MISS'} | "
              f">= {g.single:g} x {g.baseline} | {vector:.1f} {'PASS' if vector >= g.vector else 'MISS'} | "
              f">= {g.vector:g} at {g.native_envs} |")
    return ok


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=2000, help="single-env step() calls per measurement (default 2000)")
    parser.add_argument("--repeats", type=int, default=5, help="measurements per configuration, best kept (default 5)")
    parser.add_argument("--quick", action="store_true", help="1000 steps, 2 repeats (a smoke run, noisier)")
    parser.add_argument("--ids", nargs="*", default=None, help="env ids (default: every registered id)")
    parser.add_argument("--numpy", action="store_true", help="also time the native vector envs on numpy")
    args = parser.parse_args()
    steps, repeats = (1000, 2) if args.quick else (args.steps, args.repeats)
    if steps < 1 or repeats < 1:
        parser.error("--steps and --repeats must be >= 1")
    ids = args.ids or fes_gym.env_ids()
    print(f"env_speed: {steps} steps x best of {repeats}; Python {platform.python_version()}, "
          f"numpy {np.__version__}, gymnasium {gym.__version__}, {platform.processor() or platform.machine()}")
    report(run(steps, repeats, ids, args.numpy), ids)


if __name__ == "__main__":
    main()
