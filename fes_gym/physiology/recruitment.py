"""Stimulation-to-recruitment maps (Kirsch 2016, seed 000, ch. 2 eq. 2.7, ch. 4 eq. 4.5).

A stimulator sets a current amplitude ``I`` (mA) at fixed pulse width and frequency, or a pulse
width (us) at fixed amplitude (the cycle, seed 001). Recruitment is linear between a threshold and
a saturation level and flat outside:

    u = clip((I - I_t) / (I_s - I_t), 0, 1)

(2.7) and (6.5) print the middle branch as ``(I_s - I) / (I_s - I_t)``, which would make recruitment
fall as current rises; (7.3) and the inverse map (4.5) show the intended form used here. The same
functions serve pulse-width control with ``(pw_t, pw_s)`` in place of ``(I_t, I_s)``.
"""

from __future__ import annotations

from typing import Any

from .backend import MATH, Ops


def recruitment(level: Any, threshold: Any, saturation: Any, ops: Ops = MATH) -> Any:
    """Normalized stimulation ``u`` in [0, 1] produced by a current (or pulse width) ``level``."""
    return ops.clip((level - threshold) / (saturation - threshold), 0.0, 1.0)


def stimulation_level(u: Any, threshold: Any, saturation: Any) -> Any:
    """Inverse of :func:`recruitment` on [0, 1] (eq. 4.5): ``I = I_t + u (I_s - I_t)``."""
    return threshold + u * (saturation - threshold)
