"""Muscle-level models shared by every plant: recruitment, activation, fatigue, torque families.

Each function is plain arithmetic over an :class:`~fes_gym.physiology.backend.Ops` backend, so it
evaluates on Python floats, numpy arrays (batched over environments or muscle groups) and casadi
symbols alike.
"""

from .activation import activation_rate, time_constant_from_calcium_frequency
from .backend import CASADI, MATH, NUMPY, Ops, ops_for
from .fatigue import fatigue_after, fatigue_rate, steady_fatigue
from .recruitment import ding_inverse, ding_recruitment, make_ding_recruitment, recruitment, stimulation_level
from .torque import MUSCLE_FORMS, TORQUE_FORMS, TorqueFunctions, make_torque_functions

__all__ = [
    "CASADI", "MATH", "NUMPY", "Ops", "ops_for",
    "activation_rate", "time_constant_from_calcium_frequency",
    "fatigue_after", "fatigue_rate", "steady_fatigue",
    "ding_inverse", "ding_recruitment", "make_ding_recruitment", "recruitment", "stimulation_level",
    "MUSCLE_FORMS", "TORQUE_FORMS", "TorqueFunctions", "make_torque_functions",
]
