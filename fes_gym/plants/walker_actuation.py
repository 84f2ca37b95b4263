"""Joint torques of the hybrid walker: FES agonist/antagonist groups plus a motor (seed 002 eqs. 2.3-2.8).

Each actuated joint ``j`` has a flexor and an extensor group and a motor::

    T_j = T_flex,j - T_ext,j + K_m i_j                                  (2.3, 2.4)
    T_g = psi_l(th; c_g) psi_v(v_g; c_g) mu_g u_g                        (2.5-2.7, gaussian family)
    mu_g' = (mu_min - mu_g) u_g / T_f + (1 - mu_g)(1 - u_g) / T_r        (2.8)

``th`` is the joint's anatomical angle (flexion positive) and ``v_g`` the group's lengthening rate:
``-th'`` for the flexor and ``+th'`` for the extensor. Seed 002 writes ``psi_v(th')`` for both;
its template (seed 000 Table 5.1, a knee extensor in knee-flexion coordinates) rises with the
extensor's lengthening rate, so the flexor takes the mirrored argument (a reading, stated here).
Stimulation ``u`` acts without activation dynamics, as in eq. 2.5.

The functions are plain arithmetic over an :class:`~fes_gym.physiology.backend.Ops` backend
(floats, numpy batches, casadi symbols); the torque-length/velocity shapes and the fatigue law are
:mod:`fes_gym.physiology`'s.
"""

from __future__ import annotations

from functools import cache
from typing import Any

from ..physiology import MATH, Ops, TorqueFunctions, fatigue_rate, make_torque_functions

FLEXOR, EXTENSOR = 0, 1


@cache
def _gaussian(ops: Ops) -> TorqueFunctions:
    return make_torque_functions("gaussian", ops)


def group_gain(th: Any, thd: Any, c: Any, side: int, ops: Ops = MATH) -> Any:
    """``psi_l psi_v`` of one group (N m per unit ``mu u``); ``c = (unused, c1, ..., c5)``,
    ``side`` :data:`FLEXOR` or :data:`EXTENSOR`."""
    return _gaussian(ops).gain(th, thd if side == EXTENSOR else -thd, c)


def joint_torque(th: Any, thd: Any, u_flex: Any, u_ext: Any, mu_flex: Any, mu_ext: Any, motor_torque: Any,
                 c_flex: Any, c_ext: Any, ops: Ops = MATH) -> Any:
    """Net anatomical joint torque (flexion positive, N m) of eq. 2.3."""
    return (group_gain(th, thd, c_flex, FLEXOR, ops) * mu_flex * u_flex
            - group_gain(th, thd, c_ext, EXTENSOR, ops) * mu_ext * u_ext + motor_torque)


def group_fatigue_rate(mu: Any, u: Any, T_f: Any, T_r: Any, mu_min: Any) -> Any:
    """Eq. 2.8 with the stimulation ``u`` in the role of the activation (``u_h`` of seed 002)."""
    return fatigue_rate(mu, u, T_f, T_r, mu_min)
