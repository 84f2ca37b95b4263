"""Step-size limit of the classic RK4 integrator for a plant's linearized dynamics.

RK4 applied to ``x' = lambda x`` multiplies the state by ``R(h lambda)`` per step, ``R(z) = 1 + z
+ z^2/2 + z^3/6 + z^4/24``; a decaying mode is integrated without blowing up while ``|R(h lambda)|
<= 1``. On each ray of the left half-plane that set is an interval ``[0, r_max]`` (``r_max`` from
2.61 to 2.96; 2.785 on the negative real axis, 2 sqrt 2 on the imaginary one), so the largest
stable step of a mode is found by bisection. Growing modes (``Re lambda >= 0``, e.g. a pendulum
above its pivot) are physics, not integration error, and set no limit.

The envs check their RK4 step ``h = dt / substeps`` against :func:`max_rk4_step` over the states
an episode can dwell in (each plant's config names them), so that a too-coarse step is refused
at construction instead of diverging to NaN mid-episode.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

_BISECTIONS = 50
_FD_STEP = 1e-6  # relative forward-difference step of the Jacobians


def _rk4_gain(z: np.ndarray) -> np.ndarray:
    return np.abs(1.0 + z * (1.0 + z * (0.5 + z * (1.0 / 6.0 + z / 24.0))))


def rk4_step_limits(eigenvalues: np.ndarray) -> np.ndarray:
    """Largest RK4 step (s) keeping each mode ``exp(lambda t)`` bounded; ``inf`` where ``Re lambda >= 0``."""
    lam = np.asarray(eigenvalues, dtype=complex).ravel()
    out = np.full(lam.shape, np.inf)
    decaying = lam.real < 0.0
    mode = lam[decaying] / np.abs(lam[decaying])
    lo, hi = np.zeros(mode.shape), np.full(mode.shape, 3.0)  # |z| <= 2.96 on every left ray
    for _ in range(_BISECTIONS):
        mid = 0.5 * (lo + hi)
        stable = _rk4_gain(mid * mode) <= 1.0
        lo, hi = np.where(stable, mid, lo), np.where(stable, hi, mid)
    out[decaying] = lo / np.abs(lam[decaying])
    return out


def jacobians(rates: Callable[[np.ndarray, np.ndarray], np.ndarray], X: np.ndarray, U: np.ndarray) -> np.ndarray:
    """``df/dx`` at each column of ``X (n_x, N)`` with inputs ``U (n_u, N)``, shape ``(N, n_x, n_x)``.

    ``rates(X, U) -> X_dot`` evaluates the dynamics on a batch of columns; the Jacobians come from
    one batched call of forward differences.
    """
    n, N = X.shape
    d = _FD_STEP * np.maximum(1.0, np.abs(X))
    Xs = np.repeat(X[:, None, :], n + 1, axis=1)  # (n, n + 1, N): the point, then one perturbation per state
    Xs[np.arange(n), np.arange(1, n + 1), :] += d
    Us = np.repeat(U[:, None, :], n + 1, axis=1)
    F = np.asarray(rates(Xs.reshape(n, -1), Us.reshape(U.shape[0], -1)), dtype=float).reshape(n, n + 1, N)
    J = (F[:, 1:, :] - F[:, :1, :]) / d[None, :, :]  # (row, column, point)
    return np.transpose(J, (2, 0, 1))


def max_rk4_step(rates: Callable[[np.ndarray, np.ndarray], np.ndarray], X: np.ndarray,
                 U: np.ndarray) -> tuple[float, int, float]:
    """``(h_max, k, rate)``: the largest RK4 step stable at every column of ``X``/``U``, the column
    that binds and its fastest decay rate ``|lambda|`` (1/s). ``h_max`` is ``inf`` if no mode decays."""
    J = jacobians(rates, X, U)
    if not np.all(np.isfinite(J)):
        k = int(np.flatnonzero(~np.isfinite(J).all(axis=(1, 2)))[0])
        return 0.0, k, np.inf
    lam = np.linalg.eigvals(J)  # (N, n_x)
    limits = rk4_step_limits(lam).reshape(lam.shape)
    per_point = limits.min(axis=1)
    k = int(np.argmin(per_point))
    j = int(np.argmin(limits[k]))
    return float(per_point[k]), k, float(abs(lam[k, j]))
