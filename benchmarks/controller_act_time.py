"""Time per ``act`` call of the feedback controllers (the per-step cost a controller adds to a run).

Each controller is reset on its env (exact model where it is model-based) and ``act`` is called
``--calls`` times on the reset's ``(obs, info)``; the figure is the best of ``--repeats``
measurements in microseconds per call. The NMPC/DCA solve times are in ``mpc_solve_time.py``.

    python benchmarks/controller_act_time.py [--calls 2000] [--repeats 5]

Target: the fatigue-compensation NN of seed 000 ch. 3 (a 100 Hz loop on the rig) stays under
100 us per call.
"""

from __future__ import annotations

import argparse
import platform
import time

import gymnasium as gym
import numpy as np

import fes_gym  # noqa: F401  (registers the ids)
from baselines import make_policy
from fes_gym.plants import KneePlant

CASES = (  # policy, env id, subject, task, model-based
    ("fatigue_compensation_nn", "fes_gym/KneeFES-v0", "kirsch2016/P1", "ch3_sinusoid_30s", True),
    ("pd", "fes_gym/KneeFES-v0", "kirsch2016/P1", None, False),
    ("pid", "fes_gym/KneeFES-v0", "kirsch2016/P1", None, False),
    ("switching_stsmc", "fes_gym/KneeHybrid-v0", "kirsch2016/P1", None, True),
    ("cadence_power_c", "fes_gym/Cycle-v0", "cousin2019/AB", None, False),
    ("admittance", "fes_gym/Cycle-v0", "cousin2019/AB", None, False),
)
TARGET_US = {"fatigue_compensation_nn": 100.0}


def act_time_us(policy: str, env_id: str, subject: str, task: str | None, model_based: bool,
                calls: int, repeats: int) -> float:
    kwargs = {"subject": subject} | ({"task": task} if task else {})
    env = gym.make(env_id, **kwargs)
    obs, info = env.reset(seed=0)
    pol = make_policy(policy)
    pol.reset(env.unwrapped.description, KneePlant(subject) if model_based else None)
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(calls):
            pol.act(obs, info)
        best = min(best, (time.perf_counter() - start) / calls)
    env.close()
    return 1e6 * best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    print(f"# Python {platform.python_version()}, {args.calls} calls, best of {args.repeats}")
    print("| controller | env | us per act | target |")
    print("|---|---|---:|---|")
    for policy, env_id, subject, task, model_based in CASES:
        us = act_time_us(policy, env_id, subject, task, model_based, args.calls, args.repeats)
        target = TARGET_US.get(policy)
        verdict = "" if target is None else f"< {target:g} us: {'PASS' if us < target else 'MISS'}"
        print(f"| {policy} | {env_id} | {us:.1f} | {verdict} |")


if __name__ == "__main__":
    main()
