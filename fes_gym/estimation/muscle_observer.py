"""Open-loop muscle observer: activation and fatigue estimated from the stimulation applied.

Neither activation nor fatigue is measured on a rig, so a model-based controller integrates the
model's muscle dynamics, driven by the recruitment of the stimulation that reaches the muscle
(:mod:`fes_gym.physiology.recruitment`), under a zero-order hold:

    a_dot  = (u - a) / T          T = T_act while u > a, else T_deact (T_act when no T_deact)
    mu_dot = fatigue_on * ((mu_min - mu) a / T_f + (1 - mu) (1 - a) / T_r)

(:func:`~fes_gym.physiology.activation_rate`, :func:`~fes_gym.physiology.fatigue_rate`). The
stimulation of a muscle with an electromechanical delay reaches it ``steps`` control periods after
it is applied (:class:`DelayLine`). Parameters and states are floats or numpy arrays that
broadcast (a batch of envs, muscles x envs), so one observer serves a single controller and a
batched allocator alike. The observer holds no state of its own: callers keep ``(a_hat, mu_hat)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..physiology import NUMPY, Ops, activation_rate, fatigue_rate
from ..plants.integrators import rk4


@dataclass
class MuscleObserver:
    """Activation and fatigue of the model's muscles under a held recruitment ``u``.

    Attributes:
        T_act: activation time constant (s); the only one when ``T_deact`` is ``None``.
        T_f, T_r: fatigue and recovery time constants (s).
        mu_min: fatigue floor.
        T_deact: deactivation time constant (s) of an asymmetric activation, or ``None``.
        fatigue_on: 1 to integrate fatigue, 0 to hold it (the model's fatigue switch).
        ops: the backend of the ``where`` that picks the time constant (:data:`NUMPY` for floats
            and arrays alike).

    Array attributes may be updated in place (per env of a batch) between calls.
    """

    T_act: Any
    T_f: Any
    T_r: Any
    mu_min: Any
    T_deact: Any | None = None
    fatigue_on: Any = 1.0
    ops: Ops = NUMPY

    def rates(self, a: Any, mu: Any, u: Any) -> tuple[Any, Any]:
        """``(a_dot, mu_dot)`` at ``(a, mu)`` under recruitment ``u``."""
        T = self.T_act if self.T_deact is None else self.ops.where(u > a, self.T_act, self.T_deact)
        return activation_rate(a, u, T), self.fatigue_on * fatigue_rate(mu, a, self.T_f, self.T_r, self.mu_min)

    def advance(self, a: Any, mu: Any, u: Any, duration: float, substeps: int = 1) -> tuple[Any, Any]:
        """``(a, mu)`` after ``duration`` (s) of recruitment ``u``: ``substeps`` RK4 steps."""
        h = duration / substeps
        return rk4(lambda a_, mu_: self.rates(a_, mu_, u), (a, mu), h, substeps)

    def activation_decay(self, duration: float, substeps: int = 1) -> Any:
        """Factor by which :meth:`advance` multiplies ``a`` under ``u = 0`` (symmetric activation).

        One RK4 step of ``a_dot = -a / T_act`` multiplies ``a`` by ``R(z)``, ``R`` the RK4 stability
        polynomial and ``z = -h / T_act``; ``substeps`` steps by ``R(z)^substeps``.
        """
        z = -duration / substeps / self.T_act
        return (1.0 + z + z * z / 2.0 + z ** 3 / 6.0 + z ** 4 / 24.0) ** substeps


class DelayLine:
    """Stimulation in transit: what is applied now reaches the muscle ``steps`` control periods later.

    Holds ``steps`` periods of values of shape ``shape`` (the last axis indexes the envs of a batch).
    """

    def __init__(self, steps: int, shape: tuple[int, ...]) -> None:
        self.steps = int(steps)
        self._buf = np.zeros((self.steps, *shape))
        self._i = 0

    def arriving(self, undelayed: Any) -> np.ndarray:
        """The values reaching the muscle in this period: those pushed ``steps`` periods ago, or
        ``undelayed`` (this period's own) without delay."""
        return self._buf[self._i].copy() if self.steps else undelayed

    def push(self, applied: Any) -> None:
        """Record this period's applied values and move on one period."""
        if self.steps:
            self._buf[self._i] = applied
            self._i = (self._i + 1) % self.steps

    def clear(self, index: Any) -> None:
        """Empty the line for the envs ``index`` (last axis), e.g. at their reset."""
        self._buf[..., index] = 0.0
