"""State estimation shared by the model-based controllers and allocators.

:mod:`.muscle_observer`: the open-loop muscle observer (recruitment-driven activation, fatigue,
electromechanical delay) and the generic RK4 it integrates with.
"""

from .muscle_observer import DelayLine, MuscleObserver, rk4

__all__ = ["DelayLine", "MuscleObserver", "rk4"]
