"""Stimulation-to-recruitment maps (Kirsch 2016, seed 000, ch. 2 eq. 2.7, ch. 4 eq. 4.5).

A stimulator sets a current amplitude ``I`` (mA) at fixed pulse width and frequency, or a pulse
width (us) at fixed amplitude (the cycle, seed 001). Recruitment is linear between a threshold and
a saturation level and flat outside:

    u = clip((I - I_t) / (I_s - I_t), 0, 1)

(2.7) and (6.5) print the middle branch as ``(I_s - I) / (I_s - I_t)``, which would make recruitment
fall as current rises; (7.3) and the inverse map (4.5) show the intended form used here. The same
functions serve pulse-width control with ``(pw_t, pw_s)`` in place of ``(I_t, I_s)``.

For pulse-width control at fixed amplitude the cycle (seed 001, ``shared/spec/cycle.md`` sec. 7)
uses the saturating exponential of Ding et al. 2007 (:func:`ding_recruitment`, inverse
:func:`ding_inverse`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from .backend import MATH, Ops


def _identity(f: Callable) -> Callable:
    return f


def recruitment(level: Any, threshold: Any, saturation: Any, ops: Ops = MATH) -> Any:
    """Normalized stimulation ``u`` in [0, 1] produced by a current (or pulse width) ``level``."""
    return ops.clip((level - threshold) / (saturation - threshold), 0.0, 1.0)


def stimulation_level(u: Any, threshold: Any, saturation: Any) -> Any:
    """Inverse of :func:`recruitment` on [0, 1] (eq. 4.5): ``I = I_t + u (I_s - I_t)``."""
    return threshold + u * (saturation - threshold)


def make_ding_recruitment(ops: Ops = MATH, compile: Callable = _identity) -> Callable[[Any, Any, Any], Any]:
    """``r(pw, pd0, pdt)`` of :func:`ding_recruitment` closed over backend ``ops``.

    ``compile`` is applied to the function (identity, or ``numba.njit``), which lets compiled plant
    kernels call it.
    """
    exp, fmax = ops.exp, ops.fmax

    def ding(pw, pd0, pdt):
        return 1.0 - exp(-fmax(pw - pd0, 0.0) / pdt)

    return compile(ding)


def ding_recruitment(pw: Any, pd0: Any, pdt: Any, ops: Ops = MATH) -> Any:
    """Recruitment in [0, 1) for pulse width ``pw`` (Ding et al. 2007; spec cycle.md sec. 7).

    ``r = 1 - exp(-(pw - pd0) / pdt)`` above the threshold ``pd0`` and 0 at or below it, with the
    pulse widths ``pw``, ``pd0`` and the scale ``pdt`` in the same unit (us). Written as
    ``1 - exp(-max(pw - pd0, 0) / pdt)``: continuous at ``pd0`` and branch-free on every backend.
    """
    return make_ding_recruitment(ops)(pw, pd0, pdt)


def ding_inverse(r: Any, pd0: Any, pdt: Any) -> np.ndarray:
    """Inverse of :func:`ding_recruitment`: the pulse width (us) recruiting ``r`` in [0, 1).

    ``pd0 - pdt ln(1 - r)`` for ``r > 0`` and 0 (no pulse) for ``r <= 0``; numpy arrays.
    """
    r = np.asarray(r, dtype=float)
    pos = r > 0.0
    return np.where(pos, pd0 - pdt * np.log1p(-np.where(pos, r, 0.0)), 0.0)
