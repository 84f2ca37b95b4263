"""Virtual-constraint design of a walker gait by one casadi NLP (seed 002 sec. 2.3.3; spec gait.md A.3).

Seed 002 finds the Bezier coefficients with a hybrid genetic algorithm / particle swarm (GAPSO)
followed by SQP, minimizing the effort per step length (eq. 2.28)
``J = 1 / (2 p) integral_0^T sum_i u_i^2 dt``. Here the same cost is minimized by one gradient-based
NLP (IPOPT), transcribed on the hybrid zero dynamics (:mod:`fes_gym.plants.walker_zero_dynamics`)
instead of simulating the closed loop for each candidate:

* unknowns: the Bezier coefficients ``alpha[:, 1:]`` (``alpha[:, 0]`` follows from the impact),
  the impact phase ``theta-`` and the pre-impact ``zeta- = theta'^2 / 2``;
* the gait is on the constraint surface by construction; the step integrates the zero dynamics
  over the phase with RK4, so time, effort and torques are functions of the unknowns;
* constraints: the swing foot on the ground ahead at ``theta-``; the post-impact state on the
  surface (``alpha[:, 0]`` from the relabelled configuration, the post-impact output rate zero:
  impact invariance); periodicity ``zeta-`` after one step; the phase rate positive all along; the
  impact admissible (``F_N > 0``, ``|F_T| <= mu F_N``) and the old stance foot lifting off; the
  stance foot neither lifting nor slipping; joint torques within the motors' 54 N m; the
  pre-impact hip speed at the design target (seed 002 reports its fixed point at 1.037 m/s).

No swing-foot clearance is asked for: with straight legs and point feet the swing foot is at or
below the ground whenever the swing leg is more vertical than the stance leg, which it must be as
it passes vertical (seed 002 and Westervelt et al. end a step by an angle condition and ignore
that contact; the env ignores ground crossings closer than ``min_step_length`` to the stance foot).

Differences from seed 002: no global search (a start from a symmetric gait is enough for this
small problem; a local optimum is not excluded), the speed is a constraint rather than an outcome,
and the cost is on the joint torques ``u`` of the rigid-body model (seed 002's ``u_i`` are "the
control inputs"; with the FES/motor split left to the controllers, the torques are what a design
can know).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from ..subjects import Subject
from .walker import walker_model
from .walker_zero_dynamics import Gait, constraint_surface, impact_velocity_map, zero_dynamics_step

MOTOR_PEAK_NM = 54.0  # LPA-17-100-SP peak torque (seed 002 L1339; spec gait.md sec. 8.1)


@dataclass(frozen=True)
class DesignSettings:
    """Choices of the gait design (all stated; none is in seed 002 except the speed target)."""

    hip_speed_mps: float = 1.037
    degree: int = 5
    n_grid: int = 40
    max_torque_Nm: float = MOTOR_PEAK_NM
    min_zeta: float = 0.02
    """Floor of ``theta'^2 / 2`` along the step (rad^2/s^2): the phase keeps rising."""
    min_normal_force_N: float = 10.0
    initial_theta_end: float = 0.35
    initial_torso_rad: float = -0.2
    """Starting guess of the torso's absolute angle (negative: leaning forward)."""


def design_gait(subject: Subject, settings: DesignSettings = DesignSettings()) -> tuple[Gait, dict[str, Any]]:
    """Solve the design NLP for ``subject``; return the gait and a report (cost, step length, time,
    IPOPT status)."""

    model = walker_model(subject)
    n_out, M = model.layout.nq - 1, settings.degree
    mu = model.friction_coefficient
    opti = ca.Opti()
    a_free = opti.variable(n_out, M)
    theta_end = opti.variable()
    zeta_minus = opti.variable()
    alpha_end = a_free[:, M - 1]
    q_minus = ca.vertcat(-theta_end, alpha_end)
    Qp, impulse_map, q_plus, liftoff_map = impact_velocity_map(model, q_minus)
    theta_start = -q_plus[0]
    alpha = ca.horzcat(q_plus[1:], a_free)
    _, dphi_end, _ = constraint_surface(model, alpha, theta_start, theta_end, theta_end)
    thd_minus = ca.sqrt(2.0 * zeta_minus)
    qd_plus_unit = ca.mtimes(Qp, dphi_end)
    delta = -qd_plus_unit[0]
    step = zero_dynamics_step(model, alpha, theta_start, theta_end, delta ** 2 * zeta_minus, settings.n_grid)
    sym = model.symbolic
    foot = sym.site_position("swing_foot")(q_minus)
    step_length = foot[0]
    opti.subject_to(foot[1] == 0.0)
    opti.subject_to(step_length >= 0.1)
    opti.subject_to(theta_end - theta_start >= 0.1)

    # impact invariance: the output rate after the impact is zero (y' = q_a' + b'(0) q0' / span)
    span = theta_end - theta_start
    b_prime_0 = M * (alpha[:, 1] - alpha[:, 0])
    opti.subject_to(qd_plus_unit[1:] + b_prime_0 * qd_plus_unit[0] / span == 0.0)
    opti.subject_to(step["zeta"][-1] == zeta_minus)
    for z in step["zeta"]:
        opti.subject_to(z >= settings.min_zeta)
    F = ca.mtimes(impulse_map, dphi_end)
    opti.subject_to(F[1] >= 0.1)
    opti.subject_to(ca.fabs(F[0]) <= mu * F[1])
    opti.subject_to(ca.mtimes(liftoff_map, dphi_end)[1] >= 0.05)
    for r in step["reactions"]:
        opti.subject_to(r[1] >= settings.min_normal_force_N)
        opti.subject_to(ca.fabs(r[0]) <= mu * r[1])
    for tau in step["torques"]:
        opti.subject_to(opti.bounded(-settings.max_torque_Nm, tau, settings.max_torque_Nm))
    hip_speed = ca.mtimes(sym.site_jacobian("hip")(q_minus), dphi_end)[0] * thd_minus
    opti.subject_to(hip_speed == settings.hip_speed_mps)
    opti.minimize(step["effort"] / (2.0 * step_length))
    # start: legs symmetric at +-theta_end, the torso at a fixed lean, outputs linear in the phase
    th, torso = settings.initial_theta_end, settings.initial_torso_rad
    qa_minus = np.array([torso + th, th - torso])
    qa_plus = np.array([-torso - th, torso - th])  # the relabelled symmetric configuration
    guess = np.array([qa_plus + (qa_minus - qa_plus) * k / M for k in range(1, M + 1)]).T
    opti.set_initial(a_free, guess)
    opti.set_initial(theta_end, th)
    opti.set_initial(zeta_minus, 0.5 * (settings.hip_speed_mps / np.cos(th)) ** 2)

    opti.solver("ipopt", {"print_time": False}, {"print_level": 0, "max_iter": 500, "tol": 1e-10})
    sol = opti.solve()
    gait = Gait(np.asarray(sol.value(alpha)).reshape(n_out, M + 1), float(sol.value(theta_start)),
                float(sol.value(theta_end)))
    report = {"cost": float(sol.value(opti.f)), "step_length_m": float(sol.value(step_length)),
              "step_time_s": float(sol.value(step["time"])), "zeta_minus": float(sol.value(zeta_minus)),
              "hip_speed_mps": float(sol.value(hip_speed)), "delta": float(sol.value(delta)),
              "impulse_Ns": np.asarray(sol.value(F * thd_minus)).ravel().tolist(),
              "max_torque_Nm": float(max(np.max(np.abs(sol.value(t))) for t in step["torques"])),
              "status": sol.stats()["return_status"], "iterations": int(sol.stats()["iter_count"])}
    return gait, report
