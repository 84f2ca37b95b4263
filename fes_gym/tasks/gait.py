"""Gait tasks (seed 000 ch. 7 sec. 7.2-7.3; ``shared/spec/gait.md`` sec. 11).

* ``gait_step``: one step of ``step_time_s = 0.75`` s from ``q0 = [a, -a, -a, pi/2]`` at rest to
  ``qf = [-a, a, a, pi/2]`` (eqs. 7.7, 7.8), muscles rested.
* ``gait_walk``: ``n_steps = 100`` such steps in a row, legs alternating (spec sec. 11.2): when a
  step ends within ``terminal_tolerance_rad`` of ``qf`` (every absolute angle), the legs swap, the
  next step starts from ``q0`` at rest (as every step of K16 does) and the two legs' fatigue sets
  trade places; the stance leg's set recovers (``u = 0``) all along. A step that ends farther from
  ``qf`` ends the episode.
* ``seaho_walk``: 20 such steps of 1.5 s, for the SEAHO orthosis (seed 000 ch. 8: its user walked
  at their own pace; the hip motor's 54 N m cannot swing the leg in 0.75 s, GAIT.md).

The reward's joint-angle reference (not in K16, whose optimization constrains only the end pose) is
assumed: hip ``phi_h`` from ``-a`` to ``a`` and the stance angle from ``a`` to ``-a`` along a
minimum-jerk profile, knee flexion ``knee_flexion_peak_rad sin^2(pi s)`` for foot clearance
(Winter's swing-phase knee flexion is about 60 deg), ankle at 0 (flat foot).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields, replace
from typing import Any

import numpy as np

from ..errors import ConfigError
from ..validation import check_int, check_number, check_window


@dataclass(frozen=True)
class GaitTask:
    """One gait task (module docstring).

    Attributes:
        name: identifier.
        duration: episode length (s); ``n_steps * step_time_s`` by default.
        n_steps: steps to walk.
        step_time_s: duration of one step (K16: 0.75 s).
        terminal_tolerance_rad: how close to ``qf`` a step must end to go on (rad, every angle).
        knee_flexion_peak_rad: peak knee flexion of the reward's reference (rad).
        ss_window: window of the window metrics (s).
    """

    name: str
    duration: float
    n_steps: int = 1
    step_time_s: float = 0.75
    terminal_tolerance_rad: float = 0.15
    knee_flexion_peak_rad: float = 1.0
    ss_window: tuple[float, float] = (0.0, math.inf)

    def phase(self, t: Any) -> Any:
        """Fraction ``s`` in [0, 1] of the current step at time ``t`` (s) since the step began."""
        return np.clip(np.asarray(t, dtype=float) / self.step_time_s, 0.0, 1.0)

    def reference(self, s: Any, alpha: Any) -> np.ndarray:
        """``(4, ...)``: the stance angle ``q1`` and ``[phi_h, phi_k, phi_a]`` (rad) at phase ``s``."""
        s = np.asarray(s, dtype=float)
        m = s ** 3 * (10.0 - 15.0 * s + 6.0 * s * s)
        return np.stack([alpha * (1.0 - 2.0 * m), alpha * (2.0 * m - 1.0),
                         self.knee_flexion_peak_rad * np.sin(math.pi * s) ** 2, 0.0 * s])


GAIT_TASKS: dict[str, GaitTask] = {t.name: t for t in (
    GaitTask("gait_step", 0.75),
    GaitTask("gait_walk", 75.0, n_steps=100),
    GaitTask("seaho_walk", 30.0, n_steps=20, step_time_s=1.5),
)}


def make_gait_task(task: str | GaitTask | Mapping[str, Any], duration: float | None = None) -> GaitTask:
    """A task by name, as given, or from a mapping of :class:`GaitTask` fields over ``gait_step``
    (``duration`` defaults to ``n_steps * step_time_s``); raises ``ConfigError`` naming the field."""
    if isinstance(task, str):
        if task not in GAIT_TASKS:
            raise ConfigError(f"unknown gait task {task!r}; known: {list(GAIT_TASKS)}")
        task = GAIT_TASKS[task]
    elif isinstance(task, Mapping):
        allowed = [f.name for f in fields(GaitTask)]
        unknown = sorted(set(task) - set(allowed))
        if unknown:
            raise ConfigError(f"task: unknown field(s) {unknown}; allowed: {allowed}")
        base = GAIT_TASKS["gait_step"]
        given = {"name": "custom", **task}
        if "duration" not in given:
            given["duration"] = (check_int(given.get("n_steps", 1), "task 'n_steps'", 1)
                                 * check_number(given.get("step_time_s", base.step_time_s), "task 'step_time_s'",
                                                0.0, low_open=True, unit="s"))
        task = replace(base, **given)
    elif not isinstance(task, GaitTask):
        raise ConfigError(f"task must be a name of {list(GAIT_TASKS)}, a GaitTask or a mapping, got {task!r}")
    if duration is not None:
        task = replace(task, duration=duration)
    return replace(
        task,
        duration=check_number(task.duration, "task 'duration'", 0.0, low_open=True, unit="s"),
        n_steps=check_int(task.n_steps, "task 'n_steps'", 1),
        step_time_s=check_number(task.step_time_s, "task 'step_time_s'", 0.0, low_open=True, unit="s"),
        terminal_tolerance_rad=check_number(task.terminal_tolerance_rad, "task 'terminal_tolerance_rad'", 0.0,
                                            low_open=True, unit="rad"),
        knee_flexion_peak_rad=check_number(task.knee_flexion_peak_rad, "task 'knee_flexion_peak_rad'", 0.0, 2.5,
                                           unit="rad"),
        ss_window=check_window(task.ss_window, "task 'ss_window'"),
    )
