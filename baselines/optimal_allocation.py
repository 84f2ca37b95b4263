"""ORACLE: the perfect-knowledge, full-horizon optimal FES/motor allocation of the knee (issue 10).

**An upper bound, not a controller.** It knows the plant exactly (its subject, the whole task and
the episode's initial state, fatigue included) and plans the episode before it starts, which no
real controller can. Benchmarks use it to say how much motor energy an allocation leaves on the
table (:mod:`fes_gym.evaluation.allocation_front`).

At the first :meth:`~OptimalAllocation.act` of an episode the policy solves the problem of
:mod:`baselines._allocation_ocp` (casadi + ipopt; motor electrical energy minimized subject to
``|e| <= bound_deg`` after ``rise_s`` and, optionally, ``mu(T) >= reserve``) for the model it was
given, which must be the plant's own subject (the oracle's model is exact, so a harness config
keeps ``model_subjects: same``). It then replays the plan: the planned stimulation and current of
each interval, plus a PD on the motor current around the plan's own trajectory (simulated on the
env's step grid) that absorbs the residual of the solve and the integrator differences::

    i = i_plan + (kp (theta_plan - theta) + kd (theta_dot_plan - theta_dot)) / K_m

Solves are cached (see :func:`baselines._allocation_ocp.solve_allocation`): in memory, and on disk
under ``cache_dir`` (default ``$FES_GYM_CACHE_DIR/optimal_allocation`` where that variable is set,
else none), so repeated episodes of the same problem do not solve it again.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from fes_gym.errors import ConfigError
from fes_gym.plants.knee import KneePlant, knee_parameter_vector
from fes_gym.subjects import load_subject
from fes_gym.validation import check_int, check_number

from ._allocation_ocp import AllocationPlan, AllocationProblem, reference_at, solve_allocation
from .base import Policy

CACHE_ENV_VAR = "FES_GYM_CACHE_DIR"
"""Environment variable naming the folder of the disk cache (solves go to its ``optimal_allocation``)."""


def default_cache_dir() -> Path | None:
    """``$FES_GYM_CACHE_DIR/optimal_allocation``, or ``None`` (memory only) where it is unset."""
    root = os.environ.get(CACHE_ENV_VAR)
    return Path(root) / "optimal_allocation" if root else None


class OptimalAllocation(Policy):
    """ORACLE upper bound: the full-horizon optimal allocation with perfect knowledge of the plant.

    Args:
        bound_deg: tracking bound ``|e| <= bound_deg`` after ``rise_s`` (deg).
        reserve: final fatigue reserve ``mu(T) >= reserve`` in [0, 1]; ``None`` leaves it free.
        rise_s: when the bound starts to hold (s); ``None``: the task's ``ss_window`` start
            (5 s for ``ch6_step``).
        w_motor: objective weight per J of motor electrical energy.
        w_stimulation: objective weight on ``integral u^2 dt`` (s); 0 by default.
        w_smooth: weight on the squared input increments between intervals (stimulation and
            current / i_max); a small regularization that makes the solve well posed.
        max_stimulation: upper bound of the planned stimulation in [0, 1]; 0 gives the motor-only
            optimum at the same bound.
        interval_s: length of a planning interval (s); 0.1 gives 600 intervals over 60 s.
        substeps: RK4 steps per planning interval.
        env_substeps: the env's RK4 substeps per control step (its ``substeps``, default 2), for
            the replay's nominal trajectory.
        motor_resistance_ohm: the env's ``motor_resistance`` (default 1 ohm).
        kp, kd: replay feedback gains (N m/rad, N m s/rad).
        cache_dir: folder of the disk cache (``None``: :func:`default_cache_dir`).
    """

    name = "optimal_allocation"
    plants = ("knee",)
    motors = (1,)
    model_based = True
    needs_full_state = True
    oracle = True

    def __init__(self, bound_deg: float = 1.0, reserve: float | None = None, rise_s: float | None = None,
                 w_motor: float = 1.0, w_stimulation: float = 0.0, w_smooth: float = 1e-4,
                 max_stimulation: float = 1.0, interval_s: float = 0.1, substeps: int = 5, env_substeps: int = 2,
                 motor_resistance_ohm: float = 1.0, kp: float = 60.0, kd: float = 6.0,
                 cache_dir: str | None = None) -> None:
        self.bound_deg = check_number(bound_deg, "bound_deg", 0.0, 90.0, low_open=True, unit="deg")
        self.reserve = None if reserve is None else check_number(reserve, "reserve", 0.0, 1.0)
        self.rise_s = None if rise_s is None else check_number(rise_s, "rise_s", 0.0, unit="s")
        self.w_motor = check_number(w_motor, "w_motor", 0.0)
        self.w_stimulation = check_number(w_stimulation, "w_stimulation", 0.0)
        self.w_smooth = check_number(w_smooth, "w_smooth", 0.0)
        if self.w_motor == 0.0 and self.w_stimulation == 0.0:
            raise ConfigError("w_motor, w_stimulation: at least one objective weight must be > 0")
        self.max_stimulation = check_number(max_stimulation, "max_stimulation", 0.0, 1.0)
        self.interval_s = check_number(interval_s, "interval_s", 0.0, low_open=True, unit="s")
        self.substeps = check_int(substeps, "substeps", 1)
        self.env_substeps = check_int(env_substeps, "env_substeps", 1)
        self.motor_resistance_ohm = check_number(motor_resistance_ohm, "motor_resistance_ohm", 0.0, unit="ohm")
        self.kp = check_number(kp, "kp", 0.0, unit="N m/rad")
        self.kd = check_number(kd, "kd", 0.0, unit="N m s/rad")
        self.cache_dir = Path(cache_dir) if cache_dir is not None else default_cache_dir()
        self.plan: AllocationPlan | None = None

    def reset(self, description: Any, model: Any | None = None) -> None:
        super().reset(description, model)
        if not isinstance(model, KneePlant):
            raise ConfigError("model: optimal_allocation needs the knee model of the plant's subject "
                              f"(a KneePlant), got {type(model).__name__}")
        exact = knee_parameter_vector(description.subject, model.K_m, model.fatigue)
        if not np.array_equal(exact, model.p):
            raise ConfigError("model_subjects: optimal_allocation is an oracle and plans with the plant itself; "
                              f"its model ({load_subject(model.subject).id!r}) must be the plant's subject "
                              f"({description.subject.id!r}): use model_subjects 'same'")
        task = description.task
        if task.impulses or task.added_load is not None:
            raise ConfigError(f"task: optimal_allocation plans without disturbances or added loads; task "
                              f"{task.name!r} has them")
        n = task.duration / self.interval_s
        if abs(n - round(n)) > 1e-9 * n or round(n) < 1:
            raise ConfigError(f"interval_s: must divide the task duration {task.duration:g} s into whole "
                              f"intervals, got {self.interval_s:g} s")
        self._intervals = int(round(n))
        self._i_max = self.action_map.actuators[1].high
        self.plan = None
        self._k = 0

    # --- the plan ---------------------------------------------------------------------------
    def problem(self, x0: tuple[float, float, float, float]) -> AllocationProblem:
        """The allocation problem of this episode from initial state ``x0``."""
        task = self.description.task
        times = np.linspace(0.0, task.duration, self._intervals * self.substeps + 1)
        return AllocationProblem(
            params=tuple(float(v) for v in self.model.p), form=self.model.form, x0=x0,
            reference_rad=reference_at(task.reference, times), duration_s=float(task.duration),
            substeps=self.substeps, i_max_A=float(self._i_max), motor_resistance_ohm=self.motor_resistance_ohm,
            bound_rad=math.radians(self.bound_deg),
            rise_s=float(task.ss_window[0]) if self.rise_s is None else self.rise_s,
            reserve=self.reserve, w_motor=self.w_motor, w_stimulation=self.w_stimulation, w_smooth=self.w_smooth,
            max_stimulation=self.max_stimulation)

    def _nominal(self, plan: AllocationPlan) -> np.ndarray:
        """The plan's states on the env's step grid, integrated as the env integrates them."""
        dt = self.description.dt
        steps = int(round(self.description.task.duration / dt))
        x = plan.states[0].copy()
        out = np.empty((steps + 1, 4))
        out[0] = x
        for k in range(steps):
            j = min(int((k * dt + 1e-9) / self.interval_s), self._intervals - 1)
            x = self.model.step(x, (plan.stimulation[j], plan.motor_current_A[j]), dt, self.env_substeps)
            out[k + 1] = x
        return out

    def act(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        if self.plan is None:
            x0 = (float(info["angle"]), float(info["angular_velocity"]), float(info["activation"]),
                  float(info["fatigue"]))
            self.plan = solve_allocation(self.problem(x0), self.cache_dir)
            self._track = self._nominal(self.plan)
        plan, k = self.plan, self._k
        j = min(int((k * self.description.dt + 1e-9) / self.interval_s), self._intervals - 1)
        x = self._track[min(k, len(self._track) - 1)]
        tau = self.kp * (x[0] - info["angle"]) + self.kd * (x[1] - info["angular_velocity"])
        self._k += 1
        return self.to_action(float(plan.stimulation[j]), float(plan.motor_current_A[j]) + tau / self.model.K_m)

    @property
    def stats(self) -> dict[str, Any]:
        if self.plan is None:
            return {}
        return {"oracle": True, "ocp_success": self.plan.success, "ocp_iterations": self.plan.iterations,
                "plan_motor_energy_J": self.plan.motor_energy_J,
                "plan_final_fatigue": float(self.plan.states[-1, 3]),
                "bound_deg": self.bound_deg, "reserve_target": -1.0 if self.reserve is None else self.reserve}
