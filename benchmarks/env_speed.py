"""Environment steps per second of the knee envs against Gymnasium references.

Measures, in one process and each after a warm-up (numba compiles on first use):

* Gymnasium ``Pendulum-v1`` through ``gym.make`` (the single-env yardstick),
* ``fes_gym/KneeFES-v0`` through ``gym.make``,
* Gymnasium's ``SyncVectorEnv`` of 8 knee envs (``vectorization_mode="sync"``),
* the native vector env at 256 and 1024 sub-envs (numba backend) and at 1024 (numpy backend),

and checks the project's targets: single knee env / Pendulum >= 1 and native-1024 / sync-8 >= 50
(in env steps per second, i.e. step calls times sub-envs).

Knee episodes are made long enough that no episode ends during a measurement (``--duration``
default), so every configuration times the same work: the integration step, observation and info.

Usage: ``python benchmarks/env_speed.py [--steps N] [--repeats R] [--quick]``.
"""

from __future__ import annotations

import argparse
import platform
import time
import gymnasium as gym
import numpy as np

import fes_gym  # noqa: F401  (registers the ids)

KNEE = "fes_gym/KneeFES-v0"
WARMUP_STEPS = 200
TARGETS = (  # (numerator, denominator, minimum ratio)
    ("KneeFES-v0 single", "Pendulum-v1 single", 1.0),
    ("native vector 1024 (numba)", "SyncVectorEnv 8", 50.0),
)


class Case:
    """One configuration: an env (single or vector), pre-drawn random actions and a timer."""

    def __init__(self, label: str, env: gym.Env | gym.vector.VectorEnv, steps: int, seed: int = 0) -> None:
        self.label, self.env, self.steps = label, env, steps
        self.vector = isinstance(env, gym.vector.VectorEnv)
        self.n = env.num_envs if self.vector else 1
        rng = np.random.default_rng(seed)
        self.actions = rng.uniform(-1, 1, (min(steps, 256),) + env.action_space.shape).astype(np.float32)
        env.reset(seed=seed)
        self._loop(WARMUP_STEPS)  # numba compiles here, not inside a measurement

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


def run(steps: int, repeats: int, duration: float) -> dict[str, float]:
    """Best-of-``repeats`` env steps per second of every configuration, keyed by its label.

    Repeats go round-robin over the configurations, so that load from other processes hits all of
    them alike and the ratios stay meaningful on a shared machine.
    """
    knee = dict(duration=duration)
    cases = [
        Case("Pendulum-v1 single", gym.make("Pendulum-v1"), steps),
        Case("KneeFES-v0 single", gym.make(KNEE, **knee), steps),
        Case("SyncVectorEnv 8", gym.make_vec(KNEE, num_envs=8, vectorization_mode="sync", **knee), steps),
    ]
    for n, backend in ((256, "numba"), (1024, "numba"), (1024, "numpy")):
        venv = gym.make_vec(KNEE, num_envs=n, vectorization_mode="vector_entry_point", backend=backend, **knee)
        cases.append(Case(f"native vector {n} ({backend})", venv, steps))
    best = {c.label: 0.0 for c in cases}
    for r in range(repeats):
        for c in cases:
            best[c.label] = max(best[c.label], c.measure())
        print(f"  round {r + 1}/{repeats} done", flush=True)
    for c in cases:
        c.env.close()
    return best


def report(results: dict[str, float]) -> bool:
    """Print the table and the targets; return whether all targets are met."""
    print(f"\n| configuration | env steps/s |\n|---|---:|")
    for label, sps in results.items():
        print(f"| {label} | {sps:,.0f} |")
    print("\n| target | ratio | goal | result |\n|---|---:|---:|---|")
    ok = True
    for num, den, goal in TARGETS:
        ratio = results[num] / results[den]
        ok &= ratio >= goal
        print(f"| {num} / {den} | {ratio:.1f} | >= {goal:g} | {'PASS' if ratio >= goal else 'MISS'} |")
    return ok


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=2000, help="step() calls per measurement (default 2000)")
    parser.add_argument("--repeats", type=int, default=7, help="measurements per configuration, best kept (default 7)")
    parser.add_argument("--quick", action="store_true", help="1000 steps, 2 repeats (a smoke run, noisier)")
    args = parser.parse_args()
    steps, repeats = (1000, 2) if args.quick else (args.steps, args.repeats)
    if steps < 1 or repeats < 1:
        parser.error("--steps and --repeats must be >= 1")
    duration = (steps + WARMUP_STEPS + 1) * 0.01  # no knee episode ends inside a measurement
    print(f"env_speed: {steps} steps x best of {repeats}; Python {platform.python_version()}, "
          f"numpy {np.__version__}, gymnasium {gym.__version__}, {platform.processor() or platform.machine()}")
    report(run(steps, repeats, duration))


if __name__ == "__main__":
    main()
