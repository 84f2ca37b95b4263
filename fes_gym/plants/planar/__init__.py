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

from .mjcf import to_mjcf
from .render import TreeRenderer
from .simulator import MujocoBatch, MujocoTree
from .symbolic import SymbolicTree
from .tree import BodyTree, Segment, Site

__all__ = ["BodyTree", "MujocoBatch", "MujocoTree", "Segment", "Site", "SymbolicTree",
           "TreeRenderer", "to_mjcf"]
