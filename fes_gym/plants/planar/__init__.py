"""Planar rigid-body core shared by the MuJoCo plants (gait, walkers, sit-to-stand).

One segment table (:class:`BodyTree`) is the single source of numbers for both dynamics:
:func:`to_mjcf` writes the MJCF that MuJoCo simulates and renders, and :class:`SymbolicTree`
builds the casadi twin (Lagrange's equations of the same tree) that optimizers and model-based
controllers use. :func:`agreement.twin_errors` measures how far the two are apart, so each plant's
tests can assert that they agree. :mod:`.kernels` computes the same dynamics in numba for a
plant's compiled env step (forces that change within a control step, e.g. a stiff ground law,
then cost no Python call per substep). Everything is sagittal: the x-z plane of MuJoCo, x forward,
z up, every hinge about ``0 -1 0`` (a positive angle turns "down" towards +x).
"""

import os
import sys

# MuJoCo picks its OpenGL platform once, on import: offscreen EGL where no display exists and the
# user chose nothing (the renderer falls back to a flat drawing where EGL is missing too).
if "mujoco" not in sys.modules and not os.environ.get("DISPLAY") and sys.platform == "linux":
    os.environ.setdefault("MUJOCO_GL", "egl")

from .mjcf import to_mjcf  # noqa: E402
from .render import TreeRenderer  # noqa: E402
from .simulator import MujocoBatch, MujocoTree  # noqa: E402
from .symbolic import SymbolicTree  # noqa: E402
from .tree import BodyTree, Segment, Site  # noqa: E402

__all__ = ["BodyTree", "MujocoBatch", "MujocoTree", "Segment", "Site", "SymbolicTree",
           "TreeRenderer", "to_mjcf"]
