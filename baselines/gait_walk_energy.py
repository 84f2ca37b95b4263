"""Seed 000 ch. 7 Table 7.1 as a ``fes-gym reproduce`` analysis: a walk of per-step dynamic
optimizations (:func:`baselines.gait_dynamic_optimization.optimize_walk`) summarized by its
electrical energy per step, fatigue and solve time (``scripts/gait_table71.py`` prints the same walk
with every step)."""

from __future__ import annotations

import math
import statistics

import numpy as np

from fes_gym.evaluation.reproduce_analyses import analysis
from fes_gym.plants.gait_actuators import GaitDevice
from fes_gym.subjects import load_subject
from fes_gym.validation import check_choice, check_int, check_number

from .gait_dynamic_optimization import CASES, StepOptimizer, StepSolution, optimize_walk


@analysis("steps", "converged_steps", "first_energy_J", "last_energy_J", "first_energy_floor_J",
          "last_energy_floor_J", "mean_energy_J", "fes_mean_energy_J", "energy_per_step_J", "final_fatigue_min",
          "median_solve_s")
def walk_energy(subject: str, case: str, steps: int, intervals: int = 50,
                walker_max_Nm: float | None = None) -> dict[str, object]:
    """Optimize ``steps`` steps of ``case`` (``"fes"``, ``"motor"``, ``"hybrid"``) on ``subject``.

    Energies (J) are spec sec. 10's: ``*_energy_J`` with idle stimulation channels billed nothing,
    ``*_energy_floor_J`` billed at the threshold current. A step IPOPT did not solve still hands its
    fatigue on, but its energy is no optimum: it is NaN in ``energy_per_step_J`` (every step's, first
    convention) and in ``first_*`` / ``last_*``, and left out of ``mean_energy_J`` (mean over the
    converged steps) and ``fes_mean_energy_J`` (its stimulation part). ``final_fatigue_min`` is the
    most fatigued group of the last step's swing leg; ``median_solve_s`` the median wall time of a
    step's solve. ``walker_max_Nm``: the walker moment bound (default the device's, seed 000's 200 N m).
    """
    check_choice(case, "case", CASES)
    device = GaitDevice() if walker_max_Nm is None else GaitDevice(
        walker_max=check_number(walker_max_Nm, "walker_max_Nm", 0.0, None, low_open=True, unit="N m"))
    sols = optimize_walk(StepOptimizer(load_subject(subject), case, check_int(intervals, "intervals", 2),
                                       device=device), check_int(steps, "steps", 1))

    def energy(sol: StepSolution, key: str = "total_zero_at_rest") -> float:
        return sol.energy_J[key] if sol.success else math.nan

    converged = [s for s in sols if s.success]
    return {"steps": len(sols), "converged_steps": len(converged),
            "first_energy_J": energy(sols[0]), "last_energy_J": energy(sols[-1]),
            "first_energy_floor_J": energy(sols[0], "total_threshold_floor"),
            "last_energy_floor_J": energy(sols[-1], "total_threshold_floor"),
            "mean_energy_J": _mean([energy(s) for s in converged]),
            "fes_mean_energy_J": _mean([energy(s, "fes_zero_at_rest") for s in converged]),
            "energy_per_step_J": [energy(s) for s in sols], "final_fatigue_min": float(np.min(sols[-1].mu_end)),
            "median_solve_s": statistics.median(s.solve_s for s in sols)}


def _mean(values: list[float]) -> float:
    return float(np.mean(values)) if values else math.nan


__all__ = ["walk_energy"]
