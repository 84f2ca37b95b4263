"""fes-gym: Gymnasium environments for FES/motor allocation in hybrid neuroprostheses.

Importing the package registers the built-in plants (:mod:`fes_gym.records`) and their
environments under the ``fes_gym/`` namespace; :mod:`fes_gym.registry` says what each plant offers.
"""

import os
import sys

# MuJoCo picks its OpenGL platform once, when it is first imported: make that offscreen EGL where
# no display exists and the user chose nothing, so the MuJoCo plants' rgb_array frames work
# headless (their renderer draws flat where EGL is missing too).
if "mujoco" not in sys.modules and not os.environ.get("DISPLAY") and sys.platform == "linux":
    os.environ.setdefault("MUJOCO_GL", "egl")

from . import records  # noqa: E402, F401  (registers the plants and their env ids)
from .registry import env_ids, plant, plant_of_env  # noqa: E402

__version__ = "0.1.0"

__all__ = ["env_ids", "plant", "plant_of_env"]
