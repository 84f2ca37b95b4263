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
from .walker import WalkerModel, walker_model
from .walker_zero_dynamics import Gait, constraint_surface, impact_velocity_map, zero_dynamics_step

MOTOR_PEAK_NM = 54.0  # LPA-17-100-SP peak torque (seed 002 L1339; spec gait.md sec. 8.1)


@dataclass(frozen=True)
class DesignSettings:
    """Choices of the gait design (all stated; none is in seed 002 except the three-link speed target).

    The starting guess is a hand-made periodic pose pair: the pre-impact pose (both legs at
    ``initial_leg_rad`` from the vertical, the line foot-hip; knees flexed by ``initial_knee_rad``;
    the torso at ``initial_torso_rad``) and its relabelled image (:meth:`WalkerModel.relabel`), the
    post-impact pose, joined linearly in the phase, the swing knee flexed further to
    ``initial_swing_knee_mid_rad`` at mid-step."""

    hip_speed_mps: float = 1.037
    """Pre-impact hip speed the gait has (seed 002's three-link fixed point)."""
    average_speed_mps: float = 0.0
    """Where positive, the step's average speed (step length / step time) is asked instead of
    ``hip_speed_mps`` (which then only sets the starting guess)."""
    degree: int = 5
    n_grid: int = 40
    coarse_grid: int = 0
    """Solve first on this many phase intervals and start the ``n_grid`` solve there (0: no warm start)."""
    max_torque_Nm: float = MOTOR_PEAK_NM
    min_zeta: float = 0.02
    """Floor of ``theta'^2 / 2`` along the step (rad^2/s^2): the phase keeps rising."""
    min_normal_force_N: float = 10.0
    min_step_length_m: float = 0.1
    initial_theta_end: float = 0.35
    """Starting guess of the leg angle at the impact (``initial_leg_rad``; the three-link stance
    leg's angle, the phase at the impact)."""
    initial_torso_rad: float = -0.2
    """Starting guess of the torso's absolute angle (negative: leaning forward)."""
    initial_knee_rad: float = 0.0
    initial_swing_knee_mid_rad: float = 0.0
    knee_flexion_rad: tuple[float, float] = (0.0, 1.2)
    """Bounds of every knee's anatomical flexion along the step (on the Bezier coefficients, whose
    convex hull holds the curve): the knees bend the human way."""
    min_clearance_m: float = 0.0
    """Swing-foot height at mid-step, asked as ``z >= min_clearance_m sin(pi w)`` at the grid nodes
    (0: none, as a straight-legged walker cannot have it)."""
    cost_scale: float = 1.0
    """The cost is divided by it (IPOPT sees a cost of order one)."""
    max_cpu_time_s: float = 600.0


def pre_impact_pose(model: WalkerModel, leg_rad: float, knee_rad: float, torso_rad: float) -> np.ndarray:
    """``q`` with the stance foot behind and the swing foot ahead on the ground, the lines foot-hip
    of both legs at ``leg_rad`` from the vertical, both knees flexed by ``knee_rad``."""
    half = 0.5 * knee_rad
    stance = {"stance_leg": -leg_rad, "stance_shank": -leg_rad - half, "stance_thigh": -leg_rad + half}
    swing = {"swing_leg": leg_rad, "swing_thigh": leg_rad + half, "swing_shank": leg_rad - half}
    absolute = {**stance, **swing, "torso": torso_rad}
    hinged = [s.name for s in model.tree.segments if s.joint is not None]
    # every segment hangs on the previous hinged one (the welded hip adds no angle)
    return np.diff(np.r_[0.0, [absolute[name] for name in hinged]])


def initial_coefficients(model: WalkerModel, settings: DesignSettings) -> np.ndarray:
    """Bezier coefficients ``alpha[:, 1:]`` of the starting guess (see :class:`DesignSettings`)."""
    M = settings.degree
    q_minus = pre_impact_pose(model, settings.initial_theta_end, settings.initial_knee_rad,
                              settings.initial_torso_rad)
    q_plus, _ = model.relabel(q_minus, np.zeros_like(q_minus))
    w = np.arange(1, M + 1) / M
    guess = q_plus[1:, None] + (q_minus - q_plus)[1:, None] * w
    lay = model.layout
    if "swing_knee" in lay.actuated:
        i = lay.actuated.index("swing_knee")
        extra = settings.initial_swing_knee_mid_rad - settings.initial_knee_rad
        guess[i] += lay.anatomical_sign[i] * extra * 4.0 * w * (1.0 - w)
    return guess


def design_gait(subject: Subject, settings: DesignSettings = DesignSettings()) -> tuple[Gait, dict[str, Any]]:
    """Solve the design NLP for ``subject``; return the gait and a report (cost, step length, time,
    IPOPT status). With ``coarse_grid`` the problem is solved twice, the fine grid starting at the
    coarse solution."""
    model = walker_model(subject)
    start = (initial_coefficients(model, settings), settings.initial_theta_end,
             0.5 * (settings.hip_speed_mps / np.cos(settings.initial_theta_end)) ** 2)
    report: dict[str, Any] = {}
    if settings.coarse_grid:
        gait, coarse, start = _solve(model, settings, settings.coarse_grid, start)
        report["coarse"] = {k: coarse[k] for k in ("status", "iterations", "cost")}
    gait, fine, _ = _solve(model, settings, settings.n_grid, start)
    return gait, fine | report


def _solve(model: WalkerModel, settings: DesignSettings, n_grid: int,
           start: tuple[np.ndarray, float, float]) -> tuple[Gait, dict[str, Any], tuple[np.ndarray, float, float]]:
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
    step = zero_dynamics_step(model, alpha, theta_start, theta_end, delta ** 2 * zeta_minus, n_grid)
    sym = model.symbolic
    foot = sym.site_position("swing_foot")(q_minus)
    step_length = foot[0]
    opti.subject_to(foot[1] == 0.0)
    opti.subject_to(step_length >= settings.min_step_length_m)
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
    lay = model.layout
    lo, hi = settings.knee_flexion_rad
    for i, joint in enumerate(lay.actuated):
        if joint.endswith("_knee"):  # on the free columns: alpha[:, 0] is the relabelled alpha[:, M]
            opti.subject_to(opti.bounded(lo, lay.anatomical_sign[i] * a_free[i, :], hi))
    if settings.min_clearance_m > 0.0:
        for k in range(1, n_grid):
            height = sym.site_position("swing_foot")(step["configurations"][k])[1]
            opti.subject_to(height >= settings.min_clearance_m * np.sin(np.pi * k / n_grid))
    hip_speed = ca.mtimes(sym.site_jacobian("hip")(q_minus), dphi_end)[0] * thd_minus
    if settings.average_speed_mps > 0.0:
        opti.subject_to(step_length == settings.average_speed_mps * step["time"])
    else:
        opti.subject_to(hip_speed == settings.hip_speed_mps)
    opti.minimize(step["effort"] / (2.0 * step_length) / settings.cost_scale)
    opti.set_initial(a_free, start[0])
    opti.set_initial(theta_end, start[1])
    opti.set_initial(zeta_minus, start[2])

    opti.solver("ipopt", {"print_time": False},
                {"print_level": 0, "max_iter": 500, "tol": 1e-10, "max_cpu_time": settings.max_cpu_time_s})
    sol = opti.solve()
    gait = Gait(np.asarray(sol.value(alpha)).reshape(n_out, M + 1), float(sol.value(theta_start)),
                float(sol.value(theta_end)))
    report = {"cost": float(sol.value(opti.f)) * settings.cost_scale,
              "step_length_m": float(sol.value(step_length)),
              "step_time_s": float(sol.value(step["time"])), "zeta_minus": float(sol.value(zeta_minus)),
              "hip_speed_mps": float(sol.value(hip_speed)), "delta": float(sol.value(delta)),
              "impulse_Ns": np.asarray(sol.value(F * thd_minus)).ravel().tolist(),
              "max_torque_Nm": float(max(np.max(np.abs(sol.value(t))) for t in step["torques"])),
              "status": sol.stats()["return_status"], "iterations": int(sol.stats()["iter_count"])}
    solution = (np.asarray(sol.value(a_free)).reshape(n_out, M), float(sol.value(theta_end)),
                float(sol.value(zeta_minus)))
    return gait, report, solution
