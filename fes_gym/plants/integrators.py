"""Integrators shared by plants, observers and controllers."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any


def rk4(rates: Callable[..., tuple[Any, ...]], state: tuple[Any, ...], h: float, n: int = 1) -> tuple[Any, ...]:
    """``n`` classical Runge-Kutta steps of ``h`` for ``d(state)/dt = rates(*state)``.

    ``state`` is a tuple of floats or arrays (one entry per state variable).
    """
    h2, h6 = 0.5 * h, h / 6.0
    for _ in range(n):
        k1 = rates(*state)
        k2 = rates(*[x + h2 * k for x, k in zip(state, k1)])
        k3 = rates(*[x + h2 * k for x, k in zip(state, k2)])
        k4 = rates(*[x + h * k for x, k in zip(state, k3)])
        state = tuple([x + h6 * (d1 + 2.0 * (d2 + d3) + d4) for x, d1, d2, d3, d4 in zip(state, k1, k2, k3, k4)])
    return state
