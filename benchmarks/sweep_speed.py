"""Sweep throughput on this machine: serial vs ``--workers 2`` vs the Ray executor, and the per-run
scheduling overhead of each executor.

    python benchmarks/sweep_speed.py            # 64 runs of 60 s KneeFES episodes; 200 near-empty runs
    python benchmarks/sweep_speed.py --quick    # smoke run (16 short runs): checks the script, not the speed

Throughput: one sweep of ``--runs`` runs (pd and pid x seeds on ``fes_gym/KneeFES-v0``) per
configuration, each into a fresh folder: serial in this process after a warm-up sweep (numba's
compilation done), the executors cold (their worker processes started and compiling inside the
measurement) and then warm (the same executor again, new folder). The Ray cluster (2
CPUs, started by this script) is up before the clock starts, as a cluster is when a sweep is sent.
Repeats go round-robin so that load from other processes hits the configurations alike.

Overhead: ``--empty-runs`` near-empty runs (one control period each) on warm executors. The cost
per run is the sweep's wall time times the executor's slots, divided by the runs, less the
runs' own mean time (``wall_s`` of their records); the serial path's own cost per run (planning,
reuse check, file writes) is given beside it.
"""

from __future__ import annotations

import argparse
import json
import logging
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

import gymnasium as gym

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from fes_gym.evaluation import run_experiment, single_sweep_config  # noqa: E402
from fes_gym.evaluation.executors import Executor, ProcessExecutor, RayExecutor  # noqa: E402

ENV = "fes_gym/KneeFES-v0"


def sweep(runs: int, duration_s: float, name: str):
    return single_sweep_config(ENV, ["pd", "pid"], seeds=list(range(runs // 2)), env_kwargs={"duration": duration_s},
                               ss_window=(0.0, duration_s), name=name)


def timed(cfg, executor: Executor | None, root: Path) -> tuple[float, list[float]]:
    out = Path(tempfile.mkdtemp(dir=root))
    t0 = time.perf_counter()
    res = run_experiment(cfg, out, progress=False, plots=False, log=lambda msg: None, executor=executor)
    wall = time.perf_counter() - t0
    assert len(res.ran) == len(res.config.sweeps[0].seeds) * 2 and not res.failed, res.failed
    run_s = [json.loads((out / "runs" / r / "metrics.json").read_text())["wall_s"] for r in res.ran]
    shutil.rmtree(out)
    return wall, run_s


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--runs", type=int, default=64, help="runs of the throughput sweep (even)")
    p.add_argument("--duration", type=float, default=60.0, help="episode length of those runs (s)")
    p.add_argument("--empty-runs", type=int, default=200, help="near-empty runs for the overhead")
    p.add_argument("--repeats", type=int, default=1, help="round-robin repeats (best kept)")
    p.add_argument("--quick", action="store_true", help="16 runs of 2 s, 40 empty runs: a smoke run")
    args = p.parse_args(argv)
    if args.quick:
        args.runs, args.duration, args.empty_runs = 16, 2.0, 40
    import ray

    ray.init(num_cpus=2, include_dashboard=False, logging_level=logging.WARNING)
    root = Path(tempfile.mkdtemp(prefix="sweep_speed_"))
    big = sweep(args.runs, args.duration, "throughput")
    probe = gym.make(ENV)
    probe.reset(seed=0)
    dt = float(probe.unwrapped.description.dt)  # one control period per near-empty run
    probe.close()
    empty = sweep(args.empty_runs, dt, "overhead")
    cold: dict[str, list[float]] = {"serial": [], "workers 2": [], "ray": []}
    warm: dict[str, list[float]] = {"workers 2": [], "ray": []}
    cost: dict[str, list[float]] = {"serial": [], "workers 2": [], "ray": []}
    try:
        timed(sweep(2, 1.0, "warmup"), None, root)  # this process compiles the env kernels once, outside the clock
        for _ in range(args.repeats):
            cold["serial"].append(timed(big, None, root)[0])
            wall, run_s = timed(empty, None, root)
            cost["serial"].append(wall / args.empty_runs - statistics.mean(run_s))
            for name, make in (("workers 2", lambda: ProcessExecutor(2)), ("ray", RayExecutor)):
                with make() as ex:
                    cold[name].append(timed(big, ex, root)[0])
                    warm[name].append(timed(big, ex, root)[0])
                    wall, run_s = timed(empty, ex, root)
                    cost[name].append(wall * ex.slots / args.empty_runs - statistics.mean(run_s))
    finally:
        ray.shutdown()
        shutil.rmtree(root, ignore_errors=True)
    serial = min(cold["serial"])
    print(f"{args.runs} runs of {args.duration:g} s ({ENV}, pd and pid), best of {args.repeats}:\n")
    print("| configuration | wall (s) | runs/s | vs serial |\n|---|---:|---:|---:|")
    rows = [("serial", serial)] + [(f"{n} (cold)", min(cold[n])) for n in warm] + [(f"{n} (warm)", min(w))
                                                                                 for n, w in warm.items()]
    for label, wall in rows:
        print(f"| {label} | {wall:.2f} | {args.runs / wall:.2f} | {serial / wall:.2f}x |")
    print(f"\n{args.empty_runs} near-empty runs (one {dt * 1000:g} ms step), cost per run beyond the run itself "
          "(per worker slot):\n")
    print("| path | ms per run |\n|---|---:|")
    for name, values in cost.items():
        print(f"| {name} | {1000 * min(values):.1f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
