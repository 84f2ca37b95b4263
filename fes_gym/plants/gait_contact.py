"""Ground contact of the swing foot's heel and toe (seed 000 ch. 7 Fig. 7.2; ``shared/spec/gait.md``
sec. 6, Geyer & Herr's ground model).

Per contact point at height ``y`` (m, ground at 0) moving at ``(x_dot, y_dot)`` (m/s):

    F_y = k max(-y, 0) max(1 - y_dot / v_max, 0)       (spring with the equilibrium at the ground,
                                                          its damping vanishing at y_dot = v_max)
    F_x = -mu F_y sgn(x_dot)                             (Coulomb friction, no stiction: K16)

Written once over an :class:`~fes_gym.physiology.backend.Ops` backend. ``smooth_m_per_s`` (the
optimization's casadi model) replaces the kinks by smooth functions: ``max(z, 0)`` by
``(z + sqrt(z^2 + eps^2)) / 2`` (``eps = 1e-4 m`` for the penetration, ``eps = 1e-2`` for the
damping factor) and ``sgn`` by ``tanh(x_dot / smooth_m_per_s)`` (spec sec. 6 suggests softplus and
``tanh(x_dot / 0.01)``; the backends hold no ``log``, and the square-root form differs from the
exact law by at most ``eps / 2``).

The MuJoCo plant (:mod:`.gait_kernels`) applies this law with the normal damping taken at the end of
each MuJoCo step (backward Euler on ``c = k d / v_max``): ``c`` grows with the penetration ``d``, and
on the 1.3 kg foot a millimetre already gives ``c h / m_eff > 2`` at ``h = 1`` ms, where the law taken
at the start of the step pumps energy in and the foot chatters. Each step solves, over the points in
contact, ``F = k d - C (y_dot + h (a_0 + A F))`` with ``A = J_y M^-1 G``, ``a_0 = J_y M^-1 (Q - b)``,
``G`` the points' force directions (normal plus the Coulomb friction ``-mu sgn(x_dot)`` it drags
along), keeps ``F >= 0``, and tends to the law itself as ``h -> 0``.
"""

from __future__ import annotations

from typing import Any

from ..physiology.backend import NUMPY, Ops

PENETRATION_EPS_M = 1e-4
"""Smoothing width of the penetration ``max(-y, 0)`` in the smooth law (m)."""
DAMPING_EPS = 1e-2
"""Smoothing width of the damping factor ``max(1 - y_dot / v_max, 0)`` in the smooth law (1)."""


def _smooth_max0(z: Any, eps: float) -> Any:
    return 0.5 * (z + (z * z + eps * eps) ** 0.5)


def ground_force(y: Any, x_dot: Any, y_dot: Any, k: Any, v_max: Any, mu: Any, ops: Ops = NUMPY,
                 smooth_m_per_s: float | None = None) -> tuple[Any, Any]:
    """``(F_x, F_y)`` (N) on a contact point from the ground (module docstring)."""
    if smooth_m_per_s is None:
        f_y = k * ops.fmax(-y, 0.0) * ops.fmax(1.0 - y_dot / v_max, 0.0)
        sgn = ops.where(x_dot > 0.0, 1.0, ops.where(x_dot < 0.0, -1.0, 0.0))
    else:
        f_y = k * _smooth_max0(-y, PENETRATION_EPS_M) * _smooth_max0(1.0 - y_dot / v_max, DAMPING_EPS)
        sgn = ops.tanh(x_dot / smooth_m_per_s)
    return -mu * f_y * sgn, f_y

