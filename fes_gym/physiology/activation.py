"""First-order muscle activation (seed 000, ch. 2 eq. 2.6; ch. 3 eq. 3.4).

``a_dot = (u - a) / T_a``. Chapter 3 writes the calcium dynamics as ``2 x_dot = -w x + w u``, the
same law with ``T_a = 2 / w`` (:func:`time_constant_from_calcium_frequency`).
"""

from __future__ import annotations

from typing import Any


def activation_rate(a: Any, u: Any, T_a: Any) -> Any:
    """Time derivative of the normalized activation ``a`` for normalized stimulation ``u``."""
    return (u - a) / T_a


def time_constant_from_calcium_frequency(w: float) -> float:
    """Activation time constant ``T_a = 2 / w`` of eq. (3.4), ``w`` in rad/s."""
    if not w > 0:
        raise ValueError(f"calcium natural frequency w must be > 0, got {w}")
    return 2.0 / w
