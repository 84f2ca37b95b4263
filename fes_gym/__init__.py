"""fes-gym: Gymnasium environments for FES/motor allocation in hybrid neuroprostheses.

Importing the package registers the built-in plants (:mod:`fes_gym.records`) and their
environments under the ``fes_gym/`` namespace; :mod:`fes_gym.registry` says what each plant offers.
"""

from . import records  # noqa: F401  (registers the plants and their env ids)
from .registry import env_ids, plant, plant_of_env

__version__ = "0.1.0"

__all__ = ["env_ids", "plant", "plant_of_env"]
