"""Tasks: references, disturbances and the named experiments of the dissertations."""

from .cycle import CYCLE_TASKS, Admittance, CycleTask, CycleTaskLike, list_cycle_tasks, make_cycle_task
from .knee import KNEE_TASKS, AddedLoad, Impulse, Task, TaskLike, list_tasks, make_task
from .references import FunctionReference, Reference, Samples, Setpoints, Sinusoid, reference_from_mapping

__all__ = [
    "KNEE_TASKS", "AddedLoad", "Impulse", "Task", "TaskLike", "list_tasks", "make_task",
    "CYCLE_TASKS", "Admittance", "CycleTask", "CycleTaskLike", "list_cycle_tasks", "make_cycle_task",
    "FunctionReference", "Reference", "Samples", "Setpoints", "Sinusoid", "reference_from_mapping",
]
