"""Tasks: references, disturbances and the named experiments of the dissertations."""

from .knee import KNEE_TASKS, AddedLoad, Impulse, Task, TaskLike, list_tasks, make_task
from .references import FunctionReference, Reference, Samples, Setpoints, Sinusoid, reference_from_mapping

__all__ = [
    "KNEE_TASKS", "AddedLoad", "Impulse", "Task", "TaskLike", "list_tasks", "make_task",
    "FunctionReference", "Reference", "Samples", "Setpoints", "Sinusoid", "reference_from_mapping",
]
