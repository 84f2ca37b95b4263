"""Tasks of the example elbow: hold a flexion angle after a step."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from fes_gym.units import RAD_PER_DEG
from fes_gym.validation import check_number


@dataclass(frozen=True)
class ElbowTask:
    """A step of the flexion reference from the rest angle to ``target_deg`` at ``t_step``."""

    name: str
    duration: float
    target_deg: float
    t_step: float
    ss_window: tuple[float, float]

    def reference(self, times: np.ndarray, rest: float) -> np.ndarray:
        return np.where(times >= self.t_step, self.target_deg * RAD_PER_DEG, rest)


ELBOW_TASKS: dict[str, ElbowTask] = {
    t.name: t for t in (ElbowTask("elbow_hold", 10.0, 60.0, 1.0, (3.0, 10.0)),
                        ElbowTask("elbow_hold_long", 60.0, 60.0, 1.0, (3.0, 60.0)))
}


def make_task(task: str | ElbowTask | Mapping[str, Any], duration: float | None = None) -> ElbowTask:
    """A task by name, as given, or from a mapping of :class:`ElbowTask` fields over ``elbow_hold``."""
    if isinstance(task, str):
        if task not in ELBOW_TASKS:
            raise ValueError(f"unknown elbow task {task!r}; known: {list(ELBOW_TASKS)}")
        task = ELBOW_TASKS[task]
    elif isinstance(task, Mapping):
        allowed = ("name", "duration", "target_deg", "t_step", "ss_window")
        unknown = sorted(set(task) - set(allowed))
        if unknown:
            raise ValueError(f"task: unknown field(s) {unknown}; allowed: {list(allowed)}")
        task = replace(ELBOW_TASKS["elbow_hold"], **{"name": "custom", **task})
    elif not isinstance(task, ElbowTask):
        raise ValueError(f"task must be a name of {list(ELBOW_TASKS)}, an ElbowTask or a mapping, got {task!r}")
    if duration is not None:
        task = replace(task, duration=check_number(duration, "duration", 0.0, low_open=True, unit="s"))
    check_number(task.target_deg, "task target_deg", 0.0, 140.0, unit="deg")
    return task
