"""Gymnasium environments of fes-gym (registered on ``import fes_gym``)."""

from .actuators import Actuator, EnvDescription
from .cycle import CycleEnv, SplitCrankCycleEnv
from .cycle_vector import CycleVectorEnv, SplitCrankCycleVectorEnv
from .knee import KneeEnv, KneeFESEnv, KneeHybridEnv
from .knee_vector import KneeFESVectorEnv, KneeHybridVectorEnv, KneeVectorEnv

__all__ = [
    "Actuator", "EnvDescription", "KneeEnv", "KneeFESEnv", "KneeHybridEnv",
    "KneeFESVectorEnv", "KneeHybridVectorEnv", "KneeVectorEnv",
    "CycleEnv", "SplitCrankCycleEnv", "CycleVectorEnv", "SplitCrankCycleVectorEnv",
]
