"""The knee tasks of seed 000, ch. 3-6 (``shared/spec/knee.md`` section 4), and user tasks.

Angles are the shank angle ``theta`` of ch. 4-6 (rad). Values the text leaves open are marked
*assumed* in each task's ``notes``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ..units import RAD_PER_DEG
from ..validation import check_number, check_window
from .references import (
    FunctionReference,
    Number,
    Reference,
    RepeatedHolds,
    Setpoints,
    Sinusoid,
    reference_from_mapping,
)


@dataclass(frozen=True)
class Impulse:
    """A rectangular disturbance torque pulse on the shank (N m, extension positive)."""

    time: float
    torque: float
    duration: float = 0.1

    def __call__(self, t: float) -> float:
        return self.torque if self.time <= t < self.time + self.duration else 0.0


@dataclass(frozen=True)
class AddedLoad:
    """A point mass strapped to the shank (a weight on the leg-extension arm)."""

    mass: float
    distance: float

    def __post_init__(self) -> None:
        if not (self.mass >= 0 and self.distance >= 0):
            raise ValueError(f"added_load: 'mass' and 'distance' must be >= 0, got {self.mass}, {self.distance}")


@dataclass(frozen=True)
class Task:
    """What the shank should do, for how long, under which disturbances.

    Attributes:
        name: identifier.
        reference: ``theta`` reference (see :mod:`fes_gym.tasks.references`).
        duration: episode length (s).
        impulses: disturbance pulses.
        added_load: extra mass on the shank (changes the plant, not the controllers' models).
        ss_window: ``(start, end)`` seconds over which steady-state error is computed.
        chapter: where the task comes from.
        notes: choices the text leaves open.
    """

    name: str
    reference: Reference
    duration: float
    impulses: tuple[Impulse, ...] = ()
    added_load: AddedLoad | None = None
    ss_window: tuple[float, float] = (0.0, math.inf)
    chapter: str = "user"
    notes: str = ""
    hybrid_only: bool = False

    def __post_init__(self) -> None:
        if not (math.isfinite(self.duration) and self.duration > 0):
            raise ValueError(f"task {self.name!r}: 'duration' must be a positive number of seconds, got {self.duration!r}")

    def disturbance(self, t: float) -> float:
        """Sum of the impulse torques at ``t`` (N m)."""
        return sum(imp(t) for imp in self.impulses)


def _step(t_step: float, deg: float) -> Setpoints:
    return Setpoints(times=(t_step,), values=(0.0, deg * RAD_PER_DEG))


KNEE_TASKS: dict[str, Task] = {
    t.name: t for t in (
        Task("ch3_sinusoid_30s", Sinusoid(0.0, 45 * RAD_PER_DEG, 2.0), 30.0, ss_window=(4.0, 30.0), chapter="3.5",
             notes="Sinusoid 0-45 deg, period 2 s; SSRMS ignores the first two periods (Table 3.2)."),
        Task("ch3_sinusoid_120s", Sinusoid(0.0, 45 * RAD_PER_DEG, 2.0), 120.0, ss_window=(4.0, 120.0), chapter="3.5",
             notes="Two-minute version (Table 3.4)."),
        Task("ch4_step", _step(5.0, 40.0), 30.0, ss_window=(10.0, 30.0), chapter="4.3",
             notes="Step 0 -> 40 deg at t = 5 s (4.17); SSRMS 10-30 s (Table 4.1)."),
        Task("ch4_setpoints", Setpoints((5.0, 15.0, 25.0), (0.0, 40 * RAD_PER_DEG, 20 * RAD_PER_DEG, 60 * RAD_PER_DEG)), 35.0,
             ss_window=(10.0, 14.99), chapter="4.3",
             notes="40/20/60 deg for 10 s each from t = 5 s (Fig. 4.3); SSRMS windows 10-15, 20-25, "
                   "30-35 s (Table 4.2); ss_window holds the first, ending before the sample at 15 s "
                   "where the reference already steps to 20 deg."),
        Task("ch4_disturbance", _step(5.0, 40.0), 30.0,
             impulses=(Impulse(15.0, 10.0), Impulse(25.0, 10.0)), ss_window=(10.0, 30.0), chapter="4.3",
             notes="Taps of about 10 N m at about 15 s and 25 s (Table 4.3); pulse length 0.1 s and "
                   "direction (extension) assumed."),
        Task("ch4_load_60s", _step(5.0, 40.0), 60.0, added_load=AddedLoad(6.80, 0.40),
             ss_window=(10.0, 60.0), chapter="4.3",
             notes="15 lb (6.80 kg) weight on the machine arm, one minute (Fig. 4.5); lever arm 0.40 m "
                   "assumed; SS window assumed 10-60 s."),
        Task("ch5_sinusoid", Sinusoid(10 * RAD_PER_DEG, 50 * RAD_PER_DEG, 4.0), 90.0, ss_window=(4.0, 90.0), chapter="5.4",
             hybrid_only=True,
             notes="Sinusoid 10-50 deg, period 4 s (Fig. 5.4). Duration not stated; 90 s assumed so the "
                   "fatigue-switched controller can switch FES -> motor and back (recovery 0.5 -> 0.9 "
                   "takes ~46 s with T_r = 28.5 s)."),
        Task("ch6_step", _step(2.0, 40.0), 60.0, ss_window=(5.0, 60.0), chapter="6.3",
             notes="Step 0 -> 40 deg at t = 2 s (6.11), 60 s, SSRMS 5-60 s (DCA vs FES-only NMPC)."),
        Task("protocol_holds", RepeatedHolds(0.0, 40 * RAD_PER_DEG, hold=26.0, rest=30.0, ramp=2.0, start=2.0),
             600.0, ss_window=(2.0, 600.0), chapter="user",
             notes="Training protocol (issue 10, not from the seeds): ten 1-min cycles from t = 2 s of a 2 s "
                   "cosine ramp to 40 deg, a 26 s hold, a ramp down and a 30 s rest at 0 deg, 10 min in all. "
                   "Fatigue recovers in the rests with T_r, so when to stimulate matters: an allocation can "
                   "spend the muscle in one hold and let it recover, or spread it. The ramps are trackable, "
                   "so the tracking window starts at the first ramp (2 s)."),
    )
}

TaskLike = str | Task | Mapping[str, Any] | Callable[[Number], Any]
_TASK_FIELDS = {"name", "reference", "duration", "impulses", "added_load", "ss_window", "notes"}
DEFAULT_DURATION_S = 30.0
"""Episode length of a task given as a bare reference function (the ch. 3-4 tasks' 30 s)."""


def list_tasks() -> list[str]:
    """Names of the built-in knee tasks."""
    return list(KNEE_TASKS)


def make_task(task: TaskLike, duration: float | None = None) -> Task:
    """Resolve a task name, a :class:`Task`, a mapping, or a reference function.

    A mapping has ``reference`` (a :func:`reference_from_mapping` spec such as ``{"type":
    "sinusoid", "low_deg": 10, "high_deg": 50, "period": 4}``, a :class:`Reference` or a function)
    and optionally ``duration`` (s, default :data:`DEFAULT_DURATION_S`), ``impulses`` (list of
    ``{time, torque, duration}``), ``added_load`` (``{mass, distance}``), ``ss_window`` (``(start,
    end)`` s), ``name``, ``notes``. A bare function ``f(t) -> theta`` (rad; or ``(theta, rate,
    acceleration)``) is evaluated per time (:class:`FunctionReference`: a constant or a scalar-only
    function works) over :data:`DEFAULT_DURATION_S`. ``duration`` overrides the task's own.
    """
    if isinstance(task, str):
        if task not in KNEE_TASKS:
            raise ValueError(f"unknown task {task!r}; built-in tasks: {list_tasks()} "
                             "(or pass a Task, a mapping or a reference function)")
        base = KNEE_TASKS[task]
    elif isinstance(task, Task):
        base = task
    elif isinstance(task, Mapping):
        base = _task_from_mapping(task, duration)
    elif callable(task):
        base = Task("custom", FunctionReference(task), DEFAULT_DURATION_S if duration is None else float(duration))
    else:
        raise ValueError(f"task must be a name, a Task, a mapping or a function, got {type(task).__name__}")
    if duration is not None and duration != base.duration:
        base = replace(base, duration=float(duration))
    _check_reference(base)
    return base


def _task_from_mapping(task: Mapping[str, Any], duration: float | None) -> Task:
    unknown = sorted(str(k) for k in set(task) - _TASK_FIELDS)
    if unknown:
        raise ValueError(f"task: unknown field(s) {unknown}; allowed: {sorted(_TASK_FIELDS)}")
    if "reference" not in task:
        raise ValueError("task: missing field 'reference' (a mapping {'type': ...}, a Reference or a function t -> rad)")
    ref = task["reference"]
    if not isinstance(ref, Reference):
        ref = FunctionReference(ref) if callable(ref) else reference_from_mapping(ref, "task 'reference'")
    dur = task.get("duration", DEFAULT_DURATION_S if duration is None else duration)
    dur = check_number(dur, "task 'duration'", 0.0, low_open=True, unit="s")
    try:
        impulses = tuple(i if isinstance(i, Impulse) else Impulse(**i) for i in task.get("impulses", ()))
    except TypeError as exc:
        raise ValueError(f"task 'impulses' must be a list of {{time, torque, duration}} (s, N m, s): {exc}") from exc
    for k, imp in enumerate(impulses):
        for name in ("time", "torque", "duration"):
            check_number(getattr(imp, name), f"task 'impulses'[{k}].{name}")
    load = task.get("added_load")
    if load is not None and not isinstance(load, AddedLoad):
        try:
            load = AddedLoad(**load)
        except TypeError as exc:
            raise ValueError(f"task 'added_load' must be {{mass (kg), distance (m)}}: {exc}") from exc
    window = check_window(task.get("ss_window", (0.0, math.inf)), "task 'ss_window'")
    return Task(name=str(task.get("name", "custom")), reference=ref, duration=dur, impulses=impulses,
                added_load=load or None, ss_window=window, notes=str(task.get("notes", "")))


def _check_reference(task: Task) -> None:
    """Evaluate the reference once at the start: a failing or non-numeric user reference is refused
    here, naming the task, rather than on the env's time grid."""
    try:
        values = task.reference(np.array([0.0, task.duration]))
        ok = all(np.all(np.isfinite(np.asarray(v, dtype=float))) for v in values)
    except (TypeError, ValueError, ArithmeticError) as exc:
        raise ValueError(f"task {task.name!r}: the reference must map a time (s) to theta (rad) or "
                         f"(theta, rate, acceleration), finite: {type(exc).__name__}: {exc}") from exc
    if not ok:
        raise ValueError(f"task {task.name!r}: the reference must be finite, got {values!r} at t = 0 and "
                         f"{task.duration:g} s")
