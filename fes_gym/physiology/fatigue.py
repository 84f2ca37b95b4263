"""Muscle fatigue state of seed 000, ch. 3 eq. (3.6) (also 5.7, 6.6; Riener's model, ref. [117]).

    mu_dot = (mu_min - mu) a / T_f + (1 - mu) (1 - a) / T_r

``mu = 1`` is a rested muscle and ``mu_min`` full fatigue; with ``a`` in [0, 1] the set
``[mu_min, 1]`` is invariant. For constant activation the law is linear in ``mu`` with rate
``k(a) = a / T_f + (1 - a) / T_r`` and fixed point :func:`steady_fatigue`, so the exact solution
(:func:`fatigue_after`) is available for tests and for observers.
"""

from __future__ import annotations

import math
from typing import Any


def fatigue_rate(mu: Any, a: Any, T_f: Any, T_r: Any, mu_min: Any) -> Any:
    """Time derivative of the fatigue state (eq. 3.6)."""
    return (mu_min - mu) * a / T_f + (1.0 - mu) * (1.0 - a) / T_r


def steady_fatigue(a: Any, T_f: Any, T_r: Any, mu_min: Any) -> Any:
    """Fixed point of eq. (3.6) under constant activation ``a``."""
    return (mu_min * a / T_f + (1.0 - a) / T_r) / (a / T_f + (1.0 - a) / T_r)


def fatigue_after(t: float, mu0: float, a: float, T_f: float, T_r: float, mu_min: float) -> float:
    """Exact ``mu(t)`` of eq. (3.6) from ``mu0`` under constant activation ``a``."""
    k = a / T_f + (1.0 - a) / T_r
    mu_inf = steady_fatigue(a, T_f, T_r, mu_min)
    return mu_inf + (mu0 - mu_inf) * math.exp(-k * t)
