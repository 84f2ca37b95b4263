"""State estimation shared by the model-based controllers and allocators.

:mod:`.disturbance_ekf`: the augmented-state EKF of an unmodelled torque (offset-free control).
:mod:`.muscle_observer`: the open-loop muscle observer (recruitment-driven activation, fatigue,
electromechanical delay) and the generic RK4 it integrates with.
"""

from ..plants.integrators import rk4
from .disturbance_ekf import DisturbanceEKF
from .muscle_observer import DelayLine, MuscleObserver

__all__ = ["DelayLine", "DisturbanceEKF", "MuscleObserver", "rk4"]
