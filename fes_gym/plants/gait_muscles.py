"""Joint moments of the gait's swing leg: six stimulated muscle groups, passive moments, fatigue.

Seed 000 ch. 7 sec. 7.1 (K16 eqs. 7.2, 7.5 and the unnumbered torque and passive laws), written
once over an :class:`~fes_gym.physiology.backend.Ops` backend so that the same source runs on
floats, numpy batches (columns = environments) and casadi symbols (the optimization):

* anatomical angles (K16 L1832, ``shared/spec/gait.md`` sec. 2): from the hinge coordinates
  ``theta`` of the planar core (MuJoCo's ``qpos``: stance, hip, knee, ankle hinges),
  ``phi_h = theta_1 + theta_2`` (= ``q2``), ``phi_k = -theta_3`` (= ``q2 - q3``),
  ``phi_a = theta_4`` (= ``q4 - q3 - pi/2``, dorsiflexion positive);
* muscle group ``g`` on joint ``i``: ``T_g = psi_g(phi_i, s_g phi_dot_i) mu_g u_g`` with the
  :mod:`fes_gym.physiology.torque` family ``quadratic_capped`` (sec. 8.2: the parabola floored at 0,
  ``eta = clip(1 + c3 v, 0, c4)``) and ``s_g = -1`` for a group pulling toward ``+phi`` (its
  shortening is ``phi_dot > 0``), ``+1`` otherwise; joint moment ``T_i = sum_g s'_g T_g`` with
  ``s'_g = +1`` for the ``+phi`` group and ``-1`` for the other (eq. 7.2);
* passive moment (from Popovic [110]; spec sec. 7)
  ``tau_p = d1 (phi - phi0) + d2 phi_dot + d3 exp(d4 phi) - d5 exp(d6 phi)``, which resists: it
  enters the joint moment as ``-tau_p``;
* fatigue per group, eq. 7.5 = :func:`fes_gym.physiology.fatigue_rate` with the stimulation in
  place of the activation (ch. 7 has no activation dynamics).

Generalized forces on the hinges: ``Q_theta = J_theta^T T + [tau_w, 0, 0, 0]`` with
``J_theta = dphi/dtheta`` (:data:`J_THETA`). Written in ``q`` this is spec sec. 4's
``Q = [tau_w, 0, 0, 0] + J^T [T_h, T_k, T_a]`` (``q = S theta + const`` and ``Q_theta = S^T Q``),
including the hip moment's missing reaction on the stance leg that spec sec. 5 asks for.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..physiology import fatigue_rate, make_torque_functions
from ..physiology.backend import NUMPY, Ops
from .gait_subject import GROUP_JOINT, GROUP_SIGN, GROUPS, JOINTS, MUSCLE_FORM


def _identity(f: Callable) -> Callable:
    return f


J_THETA = np.array([[1.0, 1.0, 0.0, 0.0], [0.0, 0.0, -1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
"""``dphi/dtheta``: rows hip, knee, ankle; columns the stance, hip, knee and ankle hinges."""


@dataclass(frozen=True)
class GaitMuscles:
    """The subject's joint-moment coefficients as arrays (a trailing batch axis where batched).

    Attributes:
        passive: ``(3, 7[, N])``: per joint ``phi0, d1, ..., d6``.
        muscle: ``(6, 5[, N])``: per group ``c0, ..., c4``.
        fatigue: ``(6, 3[, N])``: per group ``T_f, T_r, mu_min``.
    """

    passive: np.ndarray
    muscle: np.ndarray
    fatigue: np.ndarray

    @classmethod
    def of(cls, values: Mapping[str, float]) -> GaitMuscles:
        return cls(np.array([[values[f"{k}_{j}"] for k in ("phi0", "d1", "d2", "d3", "d4", "d5", "d6")]
                             for j in JOINTS]),
                   np.array([[values[f"c{k}_{g}"] for k in range(5)] for g in GROUPS]),
                   np.array([[values[f"{k}_{g}"] for k in ("T_f", "T_r", "mu_min")] for g in GROUPS]))

    @classmethod
    def stack(cls, items: Sequence[GaitMuscles]) -> GaitMuscles:
        """A batch (last axis) of per-subject coefficient sets."""
        return cls(*(np.stack([getattr(m, f) for m in items], axis=-1) for f in ("passive", "muscle", "fatigue")))


def anatomical_angles(theta: Sequence[Any] | np.ndarray, theta_dot: Sequence[Any] | np.ndarray
                      ) -> tuple[list[Any], list[Any]]:
    """``([phi_h, phi_k, phi_a], [rates])`` from the hinge coordinates and rates (spec sec. 2, 5);
    rows of an array are columns of a batch."""
    return ([theta[0] + theta[1], -theta[2], theta[3]],
            [theta_dot[0] + theta_dot[1], -theta_dot[2], theta_dot[3]])


def make_passive_moment(ops: Ops = NUMPY, compile: Callable = _identity) -> Callable[[Any, Any, Any], Any]:
    """:func:`passive_moment` closed over backend ``ops`` (``compile``: identity or ``numba.njit``)."""
    exp = ops.exp

    def passive(phi, phid, d):
        return d[1] * (phi - d[0]) + d[2] * phid + d[3] * exp(d[4] * phi) - d[5] * exp(d[6] * phi)

    return compile(passive)


def passive_moment(phi: Any, phid: Any, d: Sequence[Any], ops: Ops = NUMPY) -> Any:
    """``tau_p`` of one joint (N m), with ``d = (phi0, d1, ..., d6)`` (spec sec. 7); it resists."""
    return make_passive_moment(ops)(phi, phid, d)


def muscle_gains(phi: Sequence[Any], phid: Sequence[Any], c: Any, ops: Ops = NUMPY) -> list[Any]:
    """``psi_g`` (N m at full stimulation, rested) of the six groups; ``c[g]`` = ``(c0, ..., c4)``."""
    gain = make_torque_functions(MUSCLE_FORM, ops).gain
    return [gain(phi[GROUP_JOINT[g]], -GROUP_SIGN[g] * phid[GROUP_JOINT[g]], c[g]) for g in range(len(GROUPS))]


def fes_moments(gains: Sequence[Any], mu: Sequence[Any], u: Sequence[Any]) -> list[Any]:
    """Joint moments ``[T_h, T_k, T_a]`` of the stimulated muscles (eq. 7.2), N m."""
    out: list[Any] = [0.0, 0.0, 0.0]
    for g in range(len(GROUPS)):
        out[GROUP_JOINT[g]] = out[GROUP_JOINT[g]] + GROUP_SIGN[g] * gains[g] * mu[g] * u[g]
    return out


def fatigue_rates(mu: Sequence[Any], u: Sequence[Any], f: Any) -> list[Any]:
    """``mu_dot`` of the six groups (eq. 7.5); ``f[g] = (T_f, T_r, mu_min)``."""
    return [fatigue_rate(mu[g], u[g], f[g][0], f[g][1], f[g][2]) for g in range(len(GROUPS))]


def hinge_forces(tau_w: Any, joint_moments: Sequence[Any]) -> list[Any]:
    """``Q_theta = J_theta^T T + [tau_w, 0, 0, 0]`` for joint moments ``T = [T_h, T_k, T_a]``."""
    T_h, T_k, T_a = joint_moments
    return [tau_w + T_h, T_h, -T_k, T_a]
