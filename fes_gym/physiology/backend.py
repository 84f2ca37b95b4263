"""Numeric backends so that every model is written once.

Model code in :mod:`fes_gym.physiology` and :mod:`fes_gym.plants` never imports numpy or casadi
directly for its arithmetic. It receives an :class:`Ops` namespace and calls ``ops.sin``,
``ops.fmax``, ``ops.where`` ... The same source then evaluates on

* :data:`MATH`: Python floats through :mod:`math` (the single-environment hot path: a scalar
  ufunc call costs ~1 us, a :mod:`math` call ~50 ns),
* :data:`NUMPY`: numpy arrays, batched over environments (the native vector env),
* :data:`CASADI`: casadi ``SX``/``MX`` symbols (Jacobians, NMPC, allocation, optimization).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np


@dataclass(frozen=True)
class Ops:
    """Elementary functions of one backend, with identical semantics across backends."""

    name: str
    sin: Callable[[Any], Any]
    cos: Callable[[Any], Any]
    exp: Callable[[Any], Any]
    tanh: Callable[[Any], Any]
    fmax: Callable[[Any, Any], Any]
    fmin: Callable[[Any, Any], Any]
    where: Callable[[Any, Any, Any], Any]
    """``where(cond, a, b)``: ``a`` where ``cond`` holds, else ``b`` (both evaluated)."""

    def clip(self, x: Any, lo: Any, hi: Any) -> Any:
        return self.fmin(self.fmax(x, lo), hi)


def _scalar_where(cond: bool, a: float, b: float) -> float:
    return a if cond else b


MATH = Ops("math", math.sin, math.cos, math.exp, math.tanh, max, min, _scalar_where)
NUMPY = Ops("numpy", np.sin, np.cos, np.exp, np.tanh, np.maximum, np.minimum, np.where)
CASADI = Ops("casadi", ca.sin, ca.cos, ca.exp, ca.tanh, ca.fmax, ca.fmin, ca.if_else)


def ops_for(x: Any) -> Ops:
    """Pick the backend matching a value: casadi symbol/matrix, numpy array, or Python float."""
    if isinstance(x, (ca.SX, ca.MX, ca.DM)):
        return CASADI
    if isinstance(x, np.ndarray):
        return NUMPY
    return MATH
