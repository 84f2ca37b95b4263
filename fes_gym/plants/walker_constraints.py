"""Bezier virtual constraints of the walkers (seed 002 eqs. 2.11-2.14, 3.11-3.14; spec gait.md A.3).

The outputs are ``y = h0(q) - h_d(theta(q))`` with ``h0(q) = H0 q`` (the actuated coordinates),
a phase variable ``theta(q) = c . q`` that rises monotonically over a step, its normalization
``w = (theta - theta_start) / (theta_end - theta_start)`` (0 at the start of a step, 1 at the
impact; eq. 2.14 with the orientation of eq. 3.14) and one Bezier polynomial of degree ``M`` per
output::

    b_i(w) = sum_k alpha_ik C(M, k) w^k (1 - w)^(M - k)                  (2.13)

Everything is arithmetic on indexable values, so one source evaluates on floats, numpy batches
(``q[j]`` a column) and casadi symbols (``alpha`` may itself be symbolic: the gait design
optimizes it). The time derivatives the controllers need follow from the chain rule:
``y' = J(q) q'`` with ``J = H0 - b'(w) c^T / dtheta`` and ``y'' = J q'' - b''(w) (c . q' / dtheta)^2``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from math import comb
from typing import Any

import numpy as np


def bezier(alpha: Any, i: int, w: Any) -> Any:
    """``b_i(w)`` of eq. 2.13 for row ``i`` of the coefficient table ``alpha`` (``(n, M + 1)``)."""
    M = alpha.shape[1] - 1
    return sum(alpha[i, k] * comb(M, k) * w ** k * (1 - w) ** (M - k) for k in range(M + 1))


def bezier_dw(alpha: Any, i: int, w: Any, order: int = 1) -> Any:
    """``d^order b_i / dw^order`` (a Bezier polynomial of the forward differences of ``alpha``)."""
    M = alpha.shape[1] - 1
    coeffs = [alpha[i, k] for k in range(M + 1)]
    scale = 1.0
    for r in range(order):
        coeffs = [coeffs[k + 1] - coeffs[k] for k in range(len(coeffs) - 1)]
        scale *= M - r
    m = len(coeffs) - 1
    if m < 0:
        return 0.0 * w
    return scale * sum(coeffs[k] * comb(m, k) * w ** k * (1 - w) ** (m - k) for k in range(m + 1))


@dataclass(frozen=True)
class VirtualConstraint:
    """Bezier outputs over a linear phase variable.

    Attributes:
        alpha: ``(n_outputs, M + 1)`` Bezier coefficients (rad).
        selection: ``(n_outputs, nq)`` matrix ``H0`` of the controlled coordinates.
        phase: ``(nq,)`` coefficients ``c`` of ``theta(q) = c . q``.
        theta_start, theta_end: the phase at the start of a step and at the impact (rad).
    """

    alpha: np.ndarray
    selection: np.ndarray
    phase: np.ndarray
    theta_start: float
    theta_end: float

    @property
    def n_outputs(self) -> int:
        return int(self.selection.shape[0])

    def theta(self, q: Any) -> Any:
        return sum(float(c) * q[j] for j, c in enumerate(self.phase) if c != 0.0)

    def w(self, q: Any) -> Any:
        """The normalized phase, 0 at the start of a step and 1 at the impact."""
        return (self.theta(q) - self.theta_start) / (self.theta_end - self.theta_start)

    def desired(self, w: Any) -> list[Any]:
        """``h_d`` at phase ``w``, one entry per output."""
        return [bezier(self.alpha, i, w) for i in range(self.n_outputs)]

    def _h0(self, q: Any, i: int) -> Any:
        return sum(float(s) * q[j] for j, s in enumerate(self.selection[i]) if s != 0.0)

    def output(self, q: Any) -> list[Any]:
        """``y = h0(q) - h_d(theta(q))`` (eq. 2.11)."""
        w = self.w(q)
        return [self._h0(q, i) - bezier(self.alpha, i, w) for i in range(self.n_outputs)]

    @cached_property
    def _power_rows(self) -> tuple[list[int], list[list[float]], float, float]:
        """Per output its coordinate (``selection`` rows are unit rows) and ``b_i`` in the power
        basis of ``w``, highest power first (for Horner); ``theta`` -> ``w`` as scale and offset."""
        M = self.alpha.shape[1] - 1
        cols = [int(np.flatnonzero(row)[0]) for row in self.selection]
        assert all(float(self.selection[i, j]) == 1.0 for i, j in enumerate(cols))
        # basis[k, M - p]: coefficient of w^p in C(M, k) w^k (1 - w)^(M - k)
        basis = np.zeros((M + 1, M + 1))
        for k in range(M + 1):
            for j in range(M - k + 1):
                basis[k, M - k - j] = comb(M, k) * comb(M - k, j) * (-1.0) ** j
        span = self.theta_end - self.theta_start
        return cols, (self.alpha @ basis).tolist(), 1.0 / span, -self.theta_start / span

    def output_floats(self, q: list[float]) -> list[float]:
        """:meth:`output` on a list of floats by Horner's rule in the power basis (the env reports it
        every control step; equal to :meth:`output` to rounding)."""
        cols, rows, scale, offset = self._power_rows
        w = offset
        for j, c in enumerate(self.phase):
            if c != 0.0:
                w += float(c) * q[j] * scale
        out = []
        for j, row in zip(cols, rows):
            b = 0.0
            for a in row:
                b = b * w + a
            out.append(q[j] - b)
        return out

    def output_rate(self, q: Any, qd: Any) -> list[Any]:
        """``y' = J(q) q'``."""
        w, wd = self.w(q), self.theta(qd) / (self.theta_end - self.theta_start)
        return [self._h0(qd, i) - bezier_dw(self.alpha, i, w) * wd for i in range(self.n_outputs)]

    def jacobian(self, q: np.ndarray) -> np.ndarray:
        """``J = dy/dq`` at a numpy configuration ``(nq,)``."""
        dtheta = self.theta_end - self.theta_start
        w = self.w(q)
        db = np.array([bezier_dw(self.alpha, i, w) for i in range(self.n_outputs)])
        return self.selection - np.outer(db, self.phase) / dtheta

    def drift(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """``y'' - J q'`` = ``-b''(w) (c . q' / dtheta)^2`` at a numpy state."""
        w, wd = self.w(q), self.theta(qd) / (self.theta_end - self.theta_start)
        return -np.array([bezier_dw(self.alpha, i, w, 2) for i in range(self.n_outputs)]) * wd * wd
