"""The gait plant's casadi model for optimization (seed 000 ch. 7 eqs. 7.1-7.5, 7.7): the same tree
(:class:`~fes_gym.plants.planar.SymbolicTree` of :func:`~.gait_tree.gait_tree`), the same joint
moments (:mod:`.gait_muscles` on the casadi backend) and the ground law of :mod:`.gait_contact` with
its kinks smoothed (``smooth_m_per_s``), so that a gradient-based solver can use it.

State ``x = [theta (4), theta_dot (4), mu (6)]`` (hinge angles and rates of the planar core, the
swing leg's fatigue states; K16's ``q = S theta + [0, 0, 0, pi/2]``); input
``u = [tau_w (N m), i_h, i_k, i_a (A), u_hf, u_he, u_kf, u_ke, u_af, u_ae]`` (K16 eq. 7.2). The only
differences to the MuJoCo plant are the smoothing of the ground law and the integration scheme.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from ..physiology.backend import CASADI
from ..subjects import Subject
from .gait_actuators import GaitDevice
from .gait_contact import ground_force
from .gait_muscles import (
    GaitMuscles,
    anatomical_angles,
    fatigue_rates,
    fes_moments,
    hinge_forces,
    muscle_gains,
    passive_moment,
)
from .gait_subject import GROUPS
from .gait_tree import HEEL, TOE, gait_tree, step_poses
from .planar import SymbolicTree

STATE_NAMES = ("th1", "hip", "knee", "ankle", "th1_dot", "hip_dot", "knee_dot", "ankle_dot",
               *(f"mu_{g}" for g in GROUPS))
INPUT_NAMES = ("tau_w", "i_h", "i_k", "i_a", *(f"u_{g}" for g in GROUPS))
SMOOTH_M_PER_S = 0.01
"""Friction-sign smoothing of the optimization's ground law (spec sec. 6: ``tanh(x_dot / 0.01)``)."""


@dataclass(frozen=True)
class GaitModel:
    """Casadi functions of one subject's gait plant (see the module docstring).

    Attributes:
        rhs: ``(x, u) -> x_dot``.
        joint_rates: ``x -> [phi_h_dot, phi_k_dot, phi_a_dot]`` (rad/s), for the motors' power.
        foot_heights: ``x -> [z_heel, z_toe]`` (m).
        theta0, thetaf: the step's start and end hinge angles (K16 eqs. 7.7, 7.8).
    """

    subject: Subject
    device: GaitDevice
    rhs: ca.Function
    joint_rates: ca.Function
    foot_heights: ca.Function
    theta0: np.ndarray
    thetaf: np.ndarray
    nx: int = len(STATE_NAMES)
    nu: int = len(INPUT_NAMES)


def gait_model(subject: Subject, device: GaitDevice | None = None, ground: bool = True,
               smooth_m_per_s: float = SMOOTH_M_PER_S) -> GaitModel:
    """The casadi model of ``subject`` with ``device`` (default :class:`GaitDevice`); ``ground=False``
    leaves the ground law out (an optimizer then keeps the foot above the ground by a constraint on
    :attr:`GaitModel.foot_heights`)."""
    device = device or GaitDevice()
    p = subject.values
    tree = gait_tree(p)
    sym = SymbolicTree(tree)
    m = GaitMuscles.of(p)
    x, u = ca.SX.sym("x", len(STATE_NAMES)), ca.SX.sym("u", len(INPUT_NAMES))
    th, thd, mu = x[0:4], x[4:8], [x[8 + g] for g in range(len(GROUPS))]
    stim = [u[4 + g] for g in range(len(GROUPS))]
    phi, phid = anatomical_angles([th[i] for i in range(4)], [thd[i] for i in range(4)])
    passive = [passive_moment(phi[i], phid[i], m.passive[i].tolist(), CASADI) for i in range(3)]
    fes = fes_moments(muscle_gains(phi, phid, m.muscle.tolist(), CASADI), mu, stim)
    T = [device.K_m * u[1 + i] + fes[i] - passive[i] for i in range(3)]
    Q = ca.vertcat(*hinge_forces(u[0], T))
    for name in (HEEL, TOE) if ground else ():
        xz, v = sym.site_position(name)(th), sym.site_velocity(name)(th, thd)
        fx, fz = ground_force(xz[1], v[0], v[1], p["k_ground"], p["v_ground_max"], p["mu_ground"], CASADI,
                              smooth_m_per_s=smooth_m_per_s)
        Q = Q + sym.site_jacobian(name)(th).T @ ca.vertcat(fx, fz)
    qdd = sym.forward_dynamics(th, thd, Q)
    mud = ca.vertcat(*fatigue_rates(mu, stim, m.fatigue.tolist()))
    rhs = ca.Function("gait_rhs", [x, u], [ca.vertcat(thd, qdd, mud)], ["x", "u"], ["x_dot"])
    joint_rates = ca.Function("joint_rates", [x], [ca.vertcat(*phid)], ["x"], ["phi_dot"])
    heights = ca.Function("foot_heights", [x], [ca.vertcat(*(sym.site_position(s)(th)[1] for s in (HEEL, TOE)))],
                          ["x"], ["z"])
    theta0, thetaf = step_poses(p)
    return GaitModel(subject, device, rhs, joint_rates, heights, theta0, thetaf)


def model_state(theta: Any, theta_dot: Any, mu: Any) -> np.ndarray:
    """``x`` of the model from the plant's hinge angles, rates and swing-leg fatigue."""
    return np.concatenate([np.asarray(theta, float), np.asarray(theta_dot, float), np.asarray(mu, float)])
