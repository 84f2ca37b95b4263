"""Table 7.1 of seed 000 (Kirsch 2016): electrical energy of the first and last of ``--steps``
optimized steps for FES-only, motor-only and hybrid actuation, each step from the previous step's
fatigue with the legs alternating (``baselines/gait_dynamic_optimization.py``).

    PYTHONPATH=. python scripts/gait_table71.py --steps 100 --subject kirsch2016/gait-APknee --walker-max 800 --out results/gait71

Writes ``<case>_steps.json`` (per step: status, iterations, solve time, energies, final fatigue) and
``<case>_first.npz`` / ``<case>_last.npz`` (nodes, states, inputs, ground forces) under ``--out``, and
prints the table.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from baselines.gait_dynamic_optimization import CASES, StepOptimizer, StepSolution, optimize_walk  # noqa: E402
from fes_gym.plants.gait_actuators import GaitDevice  # noqa: E402
from fes_gym.subjects import load_subject  # noqa: E402

K16_TABLE_71_J = {"fes": (6.85e-4, 7.35e-4), "motor": (41.7, 41.7), "hybrid": (21.3, 21.4)}


def _row(k: int, sol: StepSolution) -> dict:
    return {"step": k + 1, "status": sol.status, "success": sol.success, "iterations": sol.iterations,
            "solve_s": sol.solve_s, "cost": sol.cost, "energy_J": sol.energy_J, "mu_end": sol.mu_end.tolist()}


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=100)
    parser.add_argument("--subject", default="kirsch2016/gait-APknee")
    parser.add_argument("--cases", nargs="+", choices=CASES, default=list(CASES))
    parser.add_argument("--intervals", type=int, default=50)
    parser.add_argument("--out", type=Path, default=Path("results/gait71"))
    parser.add_argument("--walker-max", type=float, default=GaitDevice().walker_max,
                        help="walker moment bound (N m); K16's 200 cannot start the step (GAIT.md)")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    subject = load_subject(args.subject)
    for case in args.cases:
        rows: list[dict] = []

        def report(k: int, sol: StepSolution, rows: list[dict] = rows, case: str = case) -> None:
            rows.append(_row(k, sol))
            print(f"{case} step {k + 1}: {sol.status} ({sol.iterations} it, {sol.solve_s:.2f} s) "
                  f"E = {sol.energy_J}", flush=True)
            (args.out / f"{case}_steps.json").write_text(json.dumps(rows, indent=1))

        sols = optimize_walk(StepOptimizer(subject, case, args.intervals, device=GaitDevice(walker_max=args.walker_max)), args.steps, report)
        for tag, sol in (("first", sols[0]), ("last", sols[-1])):
            np.savez(args.out / f"{case}_{tag}.npz", t=sol.t, x=sol.x, u=sol.u, ground_N=sol.ground_N)
    print(f"\nsubject {args.subject}, {args.steps} steps, {args.intervals} intervals, walker {args.walker_max} N m")
    print("case    converged  median solve s  first/last E [J] (u=0 free)  (floor at I_t)     K16 first/last")
    for case in args.cases:
        rows = json.loads((args.out / f"{case}_steps.json").read_text())
        e = [r["energy_J"] for r in rows]
        print(f"{case:7s} {sum(r['success'] for r in rows):3d}/{len(rows):<3d}   "
              f"{statistics.median(r['solve_s'] for r in rows):8.2f}      "
              f"{e[0]['total_zero_at_rest']:.4g} / {e[-1]['total_zero_at_rest']:.4g}   "
              f"{e[0]['total_threshold_floor']:.4g} / {e[-1]['total_threshold_floor']:.4g}   "
              f"{K16_TABLE_71_J[case][0]:.3g} / {K16_TABLE_71_J[case][1]:.3g}")


if __name__ == "__main__":
    main()
