"""Cold start: seconds from a fresh Python process to the first 100 steps, per registered env id.

Each id runs in fresh subprocesses that import ``gymnasium`` and ``fes_gym``, ``gym.make`` the id,
``reset`` it and take 100 steps of random actions (resetting on episode end). The first process
finds an empty numba cache (a temporary ``NUMBA_CACHE_DIR``): it compiles every kernel, as every
process did before the kernels were cached. The next ``--repeats`` processes find that cache warm
(the case of every later process: vector-env workers, CLI calls, test workers); the median is
reported. ``start`` is the parent's clock from launching the subprocess to the child's report
after its 100th step (interpreter start included, its exit not); the phases are the child's own
clock. Also timed: ``fes-gym --help`` (the CLI's startup, until it exits).

Target (issue 9): warm ``start`` under 3 s for every id.

Usage: ``python benchmarks/cold_start.py [--repeats R] [--ids ID ...]``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import fes_gym

ROOT = Path(__file__).resolve().parents[1]
TARGET_S = 3.0
PHASES = ("import", "make", "reset", "steps")

CHILD = """
import json, sys, time
t0 = time.perf_counter()
import gymnasium as gym
import numpy as np
import fes_gym
t1 = time.perf_counter()
env = gym.make(sys.argv[1])
t2 = time.perf_counter()
env.reset(seed=0)
t3 = time.perf_counter()
rng = np.random.default_rng(0)
for _ in range(100):
    _, _, terminated, truncated, _ = env.step(rng.uniform(-1.0, 1.0, env.action_space.shape).astype(np.float32))
    if terminated or truncated:
        env.reset()
t4 = time.perf_counter()
print(json.dumps({"import": t1 - t0, "make": t2 - t1, "reset": t3 - t2, "steps": t4 - t3}), flush=True)
"""


def timed(args: list[str], cache_dir: str) -> tuple[float, str]:
    """Seconds from launching a subprocess to its first line of output (or its exit), and that line."""
    env = {**os.environ, "NUMBA_CACHE_DIR": cache_dir, "PYTHONPATH": str(ROOT)}
    t0 = time.perf_counter()
    with subprocess.Popen(args, stdout=subprocess.PIPE, text=True, env=env) as proc:
        assert proc.stdout is not None
        line = proc.stdout.readline()
        seconds = time.perf_counter() - t0
        proc.stdout.read()
    if proc.returncode:
        raise RuntimeError(f"{args} failed with exit status {proc.returncode}")
    return seconds, line


def cli_time(cache_dir: str) -> float:
    env = {**os.environ, "NUMBA_CACHE_DIR": cache_dir, "PYTHONPATH": str(ROOT)}
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "fes_gym.cli", "--help"], capture_output=True, env=env, check=True)
    return time.perf_counter() - t0


def run_id(env_id: str, repeats: int) -> dict:
    with tempfile.TemporaryDirectory(prefix="fes_gym_numba_") as cache:
        cold_wall, _ = timed([sys.executable, "-c", CHILD, env_id], cache)
        warm = []
        for _ in range(repeats):
            wall, out = timed([sys.executable, "-c", CHILD, env_id], cache)
            warm.append({"start": wall, **json.loads(out)})
    return {"cold": cold_wall, **{k: statistics.median(w[k] for w in warm) for k in ("start", *PHASES)}}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=3, help="warm-cache processes per id (median)")
    ap.add_argument("--ids", nargs="*", default=None, help="env ids (default: every registered id)")
    args = ap.parse_args()
    ids = args.ids or fes_gym.env_ids()
    print(f"# {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, Python {platform.python_version()}")
    print(f"{'env id':28s} {'cold':>7s} {'warm':>7s}   warm phases: " + " ".join(f"{p:>7s}" for p in PHASES))
    worst = 0.0
    for env_id in ids:
        r = run_id(env_id, args.repeats)
        worst = max(worst, r["start"])
        print(f"{env_id:28s} {r['cold']:7.2f} {r['start']:7.2f}                " + " ".join(f"{r[p]:7.2f}" for p in PHASES))
    with tempfile.TemporaryDirectory() as cache:
        cli = statistics.median(cli_time(cache) for _ in range(args.repeats))
    print(f"{'fes-gym --help':28s} {'':7s} {cli:7.2f}")
    print(f"worst warm start {worst:.2f} s: target < {TARGET_S} s {'met' if worst < TARGET_S else 'NOT met'}")


if __name__ == "__main__":
    main()
