"""Solve time per control step of the NMPC (seed 000 ch. 4) and the DCA (ch. 6), both solvers.

Runs, in one process, a representative closed-loop episode for each controller with the exact
model: the NMPC on ``KneeFES-v0`` (P1, ``ch4_step``, plant fatigue off as in ch. 4) and the DCA on
``KneeHybrid-v0`` (SCI, ``ch6_step``), each solved by the gradient projection algorithm
(``nmpc``, ``dca``) and by the casadi NLP solver (``nmpc_casadi``, ``dca_casadi``). Prints the
median and 95th percentile of ``policy.stats["solve_ms"]``, the mean iterations, the steady-state
RMSE within the episode, the total time spent in ``act``, and the suboptimality of the real-time gradient-projection iterate: at every
``--quality-every``-th step the casadi solver re-solves the same problem (same state estimate and
target, warm-started from the gradient solution; SQP with Gauss-Newton Hessian) and the relative
cost gap is reported.

Then the cost of the offset-free variants' estimator (issue 11: at most 0.5 ms added to the median
solve time per step): the gradient-projection NMPC and DCA with and without ``offset_free`` on the
same episodes (the DCA also with ``gain_estimate``, alone and with ``activation_estimate``), alternated ``--overhead-repeats`` times in this
process; per variant the median over repeats of each episode's median ``solve_ms``, their
difference and ratio. With the exact model
the torque estimate stays at zero, so both variants solve the same problems.

    python benchmarks/mpc_solve_time.py [--nmpc-duration 15] [--dca-duration 10] [--overhead-repeats 5]

The dissertation reports 2.0 ms per 10 ms control step for its GRAMPC NMPC (ch. 4.3).
"""

from __future__ import annotations

import argparse
import math
import platform
import time
from typing import Any

import gymnasium as gym
import numpy as np

import fes_gym  # noqa: F401  (registers the ids)
from baselines import make_policy
from baselines._gradient_projection import ShootingNLPSolver
from fes_gym.plants import KneePlant

# Offset-free variants timed against the plain controller; the DCA also with the muscle-gain estimate
# (and the activation-time-constant ratio beside it).
OVERHEAD_VARIANTS = {"dca": {"offset-free": {"offset_free": True},
                             "+gain": {"offset_free": True, "gain_estimate": True},
                             "+gain+activation": {"offset_free": True, "gain_estimate": True,
                                                  "activation_estimate": True}}}

CASES = (  # label, env id, subject, task, env kwargs, steady-state window start (s)
    ("nmpc", "fes_gym/KneeFES-v0", "kirsch2016/P1", "ch4_step", {"fatigue": False}, 10.0),
    ("dca", "fes_gym/KneeHybrid-v0", "kirsch2016/SCI", "ch6_step", {}, 5.0),
)


def run(policy: str, env_id: str, subject: str, task: str, duration: float, env_kwargs: dict,
        quality_every: int = 0, **config: Any) -> dict[str, Any]:
    """One closed-loop episode; optionally the cost gap of each ``quality_every``-th solution.

    Offset-free, ``estimator_ms`` holds the time of each step's estimator update and target.
    """
    env = gym.make(env_id, subject=subject, task=task, duration=duration, **env_kwargs)
    pol = make_policy(policy, **config)
    obs, info = env.reset(seed=0)
    pol.reset(env.unwrapped.description, KneePlant(subject))
    estimator_ms: list[float] = []
    if config.get("offset_free"):
        for method in ("_estimate", "target"):
            setattr(pol, method, _timed(getattr(pol, method), estimator_ms))
    solver = pol._solver
    checker = ShootingNLPSolver(solver.problem, solver.params, solver.u_lb, solver.u_ub) if quality_every else None
    t, err, gaps = [], [], []
    control_s = 0.0
    done = False
    while not done:
        start = time.perf_counter()
        action = pol.act(obs, info)
        control_s += time.perf_counter() - start
        if checker is not None and len(t) % quality_every == 0:
            sol, x0, tg = pol.last_solution, pol.last_state, pol.last_target
            J_gp = solver.problem.cost(sol.U, x0, tg, solver.params)
            J_ref = checker.solve(x0, tg, sol.U).cost
            gaps.append((J_gp - J_ref) / max(J_ref, 1e-12))
        obs, _, terminated, truncated, info = env.step(action)
        t.append(info["time"])
        err.append(info["error"])
        done = terminated or truncated
    wall = control_s
    return {"stats": pol.stats, "t": np.array(t), "error": np.array(err), "wall": wall, "gaps": np.array(gaps),
            "estimator_ms": np.add.reduceat(estimator_ms, np.arange(0, len(estimator_ms), 2)) if estimator_ms else None}


def _timed(method: Any, log: list[float]) -> Any:
    def timed(*args: Any) -> Any:
        start = time.perf_counter()
        out = method(*args)
        log.append(1e3 * (time.perf_counter() - start))
        return out
    return timed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--nmpc-duration", type=float, default=15.0, help="s of ch4_step (step at 5 s)")
    parser.add_argument("--dca-duration", type=float, default=10.0, help="s of ch6_step (step at 2 s)")
    parser.add_argument("--quality-every", type=int, default=10, help="re-solve every n-th step (0: off)")
    parser.add_argument("--overhead-repeats", type=int, default=5,
                        help="alternated episodes per variant for the estimator overhead (0: off)")
    args = parser.parse_args()
    print(f"python {platform.python_version()} on {platform.machine()}, {platform.processor() or 'cpu'}")
    header = (f"{'policy':<12} {'episode':<28} {'median ms':>9} {'p95 ms':>8} {'max ms':>8} "
              f"{'iters':>6} {'SS-RMSE deg':>11} {'act s':>7}")
    print(header)
    print("-" * len(header))
    quality = {}
    for label, env_id, subject, task, env_kwargs, ss_start in CASES:
        duration = args.nmpc_duration if label == "nmpc" else args.dca_duration
        for policy in (label, f"{label}_casadi"):
            out = run(policy, env_id, subject, task, duration, env_kwargs,
                      args.quality_every if policy == label else 0)
            ms = np.array(out["stats"]["solve_ms"])
            its = np.array(out["stats"]["iterations"])
            m = out["t"] >= ss_start
            rmse = math.degrees(float(np.sqrt(np.mean(out["error"][m] ** 2)))) if m.any() else math.nan
            episode = f"{subject.split('/')[-1]} {task} {duration:g} s"
            print(f"{policy:<12} {episode:<28} {np.median(ms):9.3f} {np.percentile(ms, 95):8.3f} "
                  f"{ms.max():8.2f} {its.mean():6.2f} {rmse:11.3f} {out['wall']:7.1f}")
            if len(out["gaps"]):
                quality[policy] = out["gaps"]
    for policy, gaps in quality.items():
        print(f"{policy}: cost of the real-time iterate above the casadi re-solve (relative, "
              f"{len(gaps)} steps): median {np.median(gaps):.2e}, p95 {np.percentile(gaps, 95):.2e}, "
              f"max {gaps.max():.2e}, min {gaps.min():.2e}")
    if args.overhead_repeats:
        estimator_overhead(args.nmpc_duration, args.dca_duration, args.overhead_repeats)


def estimator_overhead(nmpc_duration: float, dca_duration: float, repeats: int) -> None:
    """Median solve time per step with and without the offset-free estimator, alternated runs."""
    print(f"\noffset-free estimator overhead ({repeats} alternated episodes per variant; median over "
          "episodes of each episode's median solve_ms)")
    print("(iters: mean solver iterations per step; estimator ms: median time of the EKF update and "
          "the target per step, inside the offset-free solve time)")
    print(f"{'policy':<8} {'plain ms':>9} {'offset-free ms':>15} {'added ms':>9} {'ratio':>6} "
          f"{'iters plain':>11} {'iters o-f':>9} {'estimator ms':>12}")
    for label, env_id, subject, task, env_kwargs, _ in CASES:
        duration = nmpc_duration if label == "nmpc" else dca_duration
        variants = OVERHEAD_VARIANTS.get(label, {"offset-free": {"offset_free": True}})
        configs = {"plain": {}, **variants}
        medians: dict[str, list[float]] = {name: [] for name in configs}
        iterations: dict[str, float] = {}
        estimator: dict[str, list[float]] = {name: [] for name in variants}
        for _ in range(repeats):
            for name, config in configs.items():
                out = run(label, env_id, subject, task, duration, env_kwargs, **config)
                medians[name].append(float(np.median(out["stats"]["solve_ms"])))
                iterations[name] = float(np.mean(out["stats"]["iterations"]))
                if name in variants:
                    estimator[name].append(float(np.median(out["estimator_ms"])))
        plain = float(np.median(medians["plain"]))
        for name in variants:
            free = float(np.median(medians[name]))
            row = label if name == "offset-free" else f"{label} {name}"
            print(f"{row:<8} {plain:9.3f} {free:15.3f} {free - plain:9.3f} {free / plain:6.2f} "
                  f"{iterations['plain']:11.2f} {iterations[name]:9.2f} {np.median(estimator[name]):12.3f}")

if __name__ == "__main__":
    main()
