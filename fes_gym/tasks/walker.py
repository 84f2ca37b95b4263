"""Walking tasks of the N-link walkers (seed 002 ch. 2.4 and 3.4; spec gait.md A.5).

A walking task is how long to walk: the walker starts at the start of a step of its designed gait
(:mod:`fes_gym.plants.walker_gait`) and should keep walking without a fall. ``ss_window`` is the
window of the steady-state metrics.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

from ..errors import ConfigError
from ..validation import check_keys, check_number, check_window


@dataclass(frozen=True)
class WalkerTask:
    """Walk for ``duration`` seconds.

    Attributes:
        name: identifier.
        duration: episode length (s).
        ss_window: ``(start, end)`` seconds of the steady-state metrics.
        chapter: where the task comes from.
    """

    name: str
    duration: float
    ss_window: tuple[float, float] = (0.0, math.inf)
    chapter: str = "user"

    def __post_init__(self) -> None:
        check_number(self.duration, f"task {self.name!r}: 'duration'", 0.0, low_open=True, unit="s")
        object.__setattr__(self, "ss_window", check_window(self.ss_window, f"task {self.name!r}: 'ss_window'"))


WALKER_TASKS: dict[str, WalkerTask] = {t.name: t for t in (
    WalkerTask("walk", 10.0, (2.0, math.inf), "2-3 of seed 002 (a short walk)"),
    WalkerTask("walk_stsmc", 90.0, (5.0, math.inf), "2.4 of seed 002 (90 s, switching STSMC)"),
    WalkerTask("walk_ilc", 100.0, (5.0, math.inf), "3.4 of seed 002 (100 s, switching ILC)"),
)}

_FIELDS = ("name", "duration", "ss_window", "chapter")


def make_walker_task(task: str | WalkerTask | Mapping[str, Any], duration: float | None = None) -> WalkerTask:
    """A task by name, as given, or from a mapping of :class:`WalkerTask` fields over ``walk``;
    ``duration`` (s) replaces the task's."""
    if isinstance(task, str):
        if task not in WALKER_TASKS:
            raise ConfigError(f"task: unknown walker task {task!r}; known: {list(WALKER_TASKS)}")
        task = WALKER_TASKS[task]
    elif isinstance(task, Mapping):
        try:
            fields = check_keys(task, "task", _FIELDS)
        except ConfigError as exc:
            raise ConfigError(f"task: unknown field(s) in {dict(task)}; allowed: {list(_FIELDS)}") from exc
        task = replace(WALKER_TASKS["walk"], **{"name": "custom", **fields})
    elif not isinstance(task, WalkerTask):
        raise ConfigError(f"task must be a name of {list(WALKER_TASKS)}, a WalkerTask or a mapping, got {task!r}")
    if duration is not None:
        task = replace(task, duration=check_number(duration, "duration", 0.0, low_open=True, unit="s"))
    return task
