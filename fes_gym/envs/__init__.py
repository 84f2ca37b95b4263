"""Gymnasium environments of fes-gym (registered on ``import fes_gym``).

Every plant has one env class and one native vector env class over the templates of
:mod:`fes_gym.envs.base`; the registry kwargs choose the variant (``hybrid``, ``split``).
"""

from .actuators import Actuator, EnvDescription
from .base import PlantEnv, PlantVectorEnv
from .cycle import CycleEnv, SplitCrankCycleEnv
from .cycle_vector import CycleVectorEnv, SplitCrankCycleVectorEnv
from .knee import KneeEnv, KneeFESEnv, KneeHybridEnv
from .knee_vector import KneeFESVectorEnv, KneeHybridVectorEnv, KneeVectorEnv

__all__ = [
    "Actuator", "EnvDescription", "PlantEnv", "PlantVectorEnv", "KneeEnv", "KneeFESEnv", "KneeHybridEnv",
    "KneeFESVectorEnv", "KneeHybridVectorEnv", "KneeVectorEnv",
    "CycleEnv", "SplitCrankCycleEnv", "CycleVectorEnv", "SplitCrankCycleVectorEnv",
]
