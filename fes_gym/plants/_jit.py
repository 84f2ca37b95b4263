"""numba compilation of the scalar (``math``) backend for the single-environment hot path."""

from __future__ import annotations

import math

from numba import njit as _njit

from ..physiology.backend import Ops, _scalar_where


def njit(f):
    """``numba.njit`` with the settings every plant kernel uses."""
    return _njit(cache=False, fastmath=False, error_model="numpy")(f)


NUMBA_OPS = Ops("numba", math.sin, math.cos, math.exp, math.tanh, max, min, njit(_scalar_where))
