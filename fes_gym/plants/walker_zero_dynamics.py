"""Hybrid zero dynamics of a walker under Bezier virtual constraints (seed 002 sec. 2.3; spec gait.md A.3).

On the constraint surface ``y = 0`` the configuration is a function of the phase ``theta = c . q``,
``q = Phi(theta)`` (the unactuated coordinate from ``theta``, the actuated ones from the Bezier
polynomials), so ``q' = Phi'(theta) theta'`` and the unactuated row of the dynamics (its ``B`` row
is zero) becomes, with ``zeta = theta'^2 / 2``::

    d zeta / d theta = P(theta) zeta + Q(theta),
    P = -2 (D_0 Phi'' + kappa) / (D_0 Phi'),  Q = -G_0 / (D_0 Phi'),

``D_0`` the first row of the mass matrix, ``kappa = b_0(q, Phi') - G_0`` (the bias is quadratic in
``q'``) and ``G_0`` gravity's first entry: a linear ODE in ``zeta`` over ``theta`` (Westervelt et
al. 2007, ch. 5). The impact maps ``theta'`` linearly, ``theta'+ = delta theta'-``, so the
restricted Poincare map over a step is affine in ``zeta-``: ``zeta-_next = a delta^2 zeta- + k``;
its slope ``a delta^2`` is the eigenvalue of the zero dynamics' fixed point.

Everything here is written on casadi expressions (:func:`zero_dynamics_step`) so that the gait
design (:mod:`fes_gym.plants.walker_design`) differentiates through it; :class:`ZeroDynamics`
evaluates it numerically for a designed gait (the return map over pre-impact hip speed, the
stance foot's ground reaction along the step).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from typing import Any

import casadi as ca
import numpy as np

from .walker import WalkerModel
from .walker_constraints import bezier, bezier_dw

PHASE = (-1.0,)
"""The phase variable is ``theta = -q[0]``: the stance leg's forward lean, rising over a step."""


def constraint_surface(model: WalkerModel, alpha: Any, theta_start: Any, theta_end: Any, theta: Any) -> tuple:
    """``Phi, Phi', Phi''`` at phase ``theta`` (casadi), the outputs ``q[1:] = b(w)``."""
    span = theta_end - theta_start
    w = (theta - theta_start) / span
    n_out = model.layout.nq - 1
    phi = ca.vertcat(-theta, *[bezier(alpha, i, w) for i in range(n_out)])
    dphi = ca.vertcat(-1.0, *[bezier_dw(alpha, i, w) / span for i in range(n_out)])
    ddphi = ca.vertcat(0.0, *[bezier_dw(alpha, i, w, 2) / span ** 2 for i in range(n_out)])
    return phi, dphi, ddphi


def zero_dynamics_terms(model: WalkerModel, alpha: Any, theta_start: Any, theta_end: Any, theta: Any) -> tuple:
    """``(P, Q, q, Phi', Phi'')`` of the module docstring at ``theta``."""
    sym = model.symbolic
    q, dphi, ddphi = constraint_surface(model, alpha, theta_start, theta_end, theta)
    D0 = sym.mass_matrix(q)[0, :]
    G0 = sym.gravity(q)[0]
    kappa = sym.bias(q, dphi)[0] - G0
    den = ca.mtimes(D0, dphi)
    return -2.0 * (ca.mtimes(D0, ddphi) + kappa) / den, -G0 / den, q, dphi, ddphi


def joint_torques_on_surface(model: WalkerModel, q: Any, dphi: Any, ddphi: Any, zeta: Any, P: Any, Q: Any) -> Any:
    """Generalized forces ``M q'' + b`` that hold the walker on the surface (rows 1.. are the
    actuated joints' torques; row 0 vanishes up to rounding)."""
    sym = model.symbolic
    thd = _rate(zeta)
    thdd = P * zeta + Q
    qd = dphi * thd
    qdd = ddphi * thd * thd + dphi * thdd
    return ca.mtimes(sym.mass_matrix(q), qdd) + sym.bias(q, qd)


def stance_reaction(model: WalkerModel, q: Any, qd: Any, qdd: Any) -> Any:
    """Ground force (N) on the pinned stance foot, ``(F_T, F_N)``: the base rows of
    ``D_e q_e'' + b_e`` in extended coordinates (the base does not move)."""
    fl = model.symbolic_floating
    qe, qde, qdde = ca.vertcat(0.0, 0.0, q), ca.vertcat(0.0, 0.0, qd), ca.vertcat(0.0, 0.0, qdd)
    return (ca.mtimes(fl.mass_matrix(qe), qdde) + fl.bias(qe, qde))[0:2]


def impact_velocity_map(model: WalkerModel, q_minus: Any) -> tuple[Any, Any, Any, Any]:
    """``(Q_plus, impulse_map, q_plus, liftoff_map)``: ``qd+ = Q_plus qd-`` (relabelled),
    ``F = impulse_map qd-`` and the old stance foot's velocity ``liftoff_map qd-`` of the impact
    at ``q_minus`` (casadi), and the relabelled configuration."""
    fl = model.symbolic_floating
    n = model.layout.nq
    qe = ca.vertcat(0.0, 0.0, q_minus)
    De = fl.mass_matrix(qe)
    E = fl.site_jacobian("swing_foot")(qe)
    K = ca.vertcat(ca.horzcat(De, -E.T), ca.horzcat(E, ca.DM.zeros(2, 2)))
    rhs = ca.vertcat(De[:, 2:], ca.DM.zeros(2, n))  # qde- = [0, 0, qd-]
    sol = ca.solve(K, rhs)
    R = ca.DM(model._relabel)
    q_plus = ca.mtimes(R, q_minus) + ca.DM(model._relabel_offset)
    return ca.mtimes(R, sol[2:n + 2, :]), sol[n + 2:, :], q_plus, sol[0:2, :]


ZETA_FLOOR = 1e-6
"""``theta' = sqrt(2 max(zeta, ZETA_FLOOR))``: finite where an optimizer's trial point stalls."""


def _rate(zeta: Any) -> Any:
    return ca.sqrt(2.0 * ca.fmax(zeta, ZETA_FLOOR))


@cache
def _node_functions(model: WalkerModel, degree: int) -> tuple[ca.Function, ca.Function]:
    """``(rate, node)``: casadi Functions of ``(theta, zeta, alpha, theta_start, theta_end)``:
    ``d zeta / d theta``, and that with the actuated torques, the stance reaction and ``q``.

    Built once on SX so that an optimizer's expression graph holds one call per grid node instead
    of the five-link mass matrix written out at each (the five-link design is otherwise too slow)."""
    n_out = model.layout.nq - 1
    alpha = ca.SX.sym("alpha", n_out, degree + 1)
    th0, th1, th, z = (ca.SX.sym(name) for name in ("theta_start", "theta_end", "theta", "zeta"))
    P, Q, q, dphi, ddphi = zero_dynamics_terms(model, alpha, th0, th1, th)
    tau = joint_torques_on_surface(model, q, dphi, ddphi, z, P, Q)
    thd = _rate(z)
    reaction = stance_reaction(model, q, dphi * thd, ddphi * thd * thd + dphi * (P * z + Q))
    args = [th, z, alpha, th0, th1]
    return (ca.Function("zd_rate", args, [P * z + Q]),
            ca.Function("zd_node", args, [P * z + Q, tau[1:], reaction, q]))


def zero_dynamics_step(model: WalkerModel, alpha: Any, theta_start: Any, theta_end: Any, zeta_start: Any,
                       n_grid: int) -> dict[str, Any]:
    """Integrate ``zeta`` over one step (RK4 on ``n_grid`` phase intervals); the grid values of
    ``zeta``, the torques, the stance reaction and the configuration, the step time and the effort
    integral."""
    rate_fn, node_fn = _node_functions(model, int(alpha.shape[1]) - 1)
    h = (theta_end - theta_start) / n_grid
    zetas, torques, reactions, thetas, configurations = [zeta_start], [], [], [], []
    z = zeta_start

    def rate(th, zz):
        return rate_fn(th, zz, alpha, theta_start, theta_end)

    for k in range(n_grid + 1):
        th = theta_start + k * h
        k1, tau, reaction, q = node_fn(th, z, alpha, theta_start, theta_end)
        reactions.append(reaction)
        torques.append(tau)
        thetas.append(th)
        configurations.append(q)
        if k == n_grid:
            break
        k2 = rate(th + h / 2, z + h / 2 * k1)
        k3 = rate(th + h / 2, z + h / 2 * k2)
        k4 = rate(th + h, z + h * k3)
        z = z + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        zetas.append(z)
    inv_rate = [1.0 / _rate(zz) for zz in zetas]
    effort = sum(0.5 * h * (ca.sumsqr(torques[k]) * inv_rate[k] + ca.sumsqr(torques[k + 1]) * inv_rate[k + 1])
                 for k in range(n_grid))
    time = sum(0.5 * h * (inv_rate[k] + inv_rate[k + 1]) for k in range(n_grid))
    return {"zeta": zetas, "torques": torques, "reactions": reactions, "theta": thetas, "effort": effort,
            "time": time, "configurations": configurations}


@dataclass(frozen=True)
class Gait:
    """A designed periodic gait: Bezier coefficients over the phase ``theta = -q[0]``.

    Attributes:
        alpha: ``(n_outputs, M + 1)`` Bezier coefficients of the actuated coordinates (rad).
        theta_start, theta_end: the phase at the start of a step and at the impact (rad).
    """

    alpha: np.ndarray
    theta_start: float
    theta_end: float

    def configuration(self, model: WalkerModel, theta: float) -> np.ndarray:
        return np.asarray(ca.evalf(constraint_surface(model, ca.DM(self.alpha), self.theta_start, self.theta_end,
                                                       theta)[0])).ravel()


class ZeroDynamics:
    """Numeric zero dynamics of a designed gait: the restricted Poincare map and its fixed point."""

    def __init__(self, model: WalkerModel, gait: Gait, n_grid: int = 60) -> None:
        self.model, self.gait = model, gait
        a = ca.DM(gait.alpha)
        th0, th1 = gait.theta_start, gait.theta_end
        z0 = ca.MX.sym("zeta")
        out = zero_dynamics_step(model, a, th0, th1, z0, n_grid)
        reactions = ca.horzcat(*out["reactions"])
        self._step = ca.Function("zd_step", [z0], [out["zeta"][-1], ca.vertcat(*out["zeta"]), reactions,
                                                    out["time"], out["effort"]])
        q_minus = gait.configuration(model, th1)
        self.q_minus = q_minus
        Qp, impulse, q_plus, _ = impact_velocity_map(model, ca.DM(q_minus))
        _, dphi_end, _ = constraint_surface(model, a, th0, th1, th1)
        dphi_end = np.asarray(ca.evalf(dphi_end)).ravel()
        self.dphi_end = dphi_end
        qd_plus_unit = np.asarray(ca.evalf(ca.mtimes(Qp, ca.DM(dphi_end)))).ravel()
        self.delta = float(-qd_plus_unit[0])  # theta'+ / theta'- (theta = -q0)
        self.impulse_unit = np.asarray(ca.evalf(ca.mtimes(impulse, ca.DM(dphi_end)))).ravel()
        self.q_plus = np.asarray(ca.evalf(q_plus)).ravel()
        hip_jac = np.asarray(model.symbolic.site_jacobian("hip")(q_minus))
        self.hip_speed_unit = float((hip_jac @ dphi_end)[0])  # hip vx per unit theta'-
        # affine restricted map zeta-_next = slope * zeta- + offset (exactly affine: the ODE is linear)
        z_a, z_b = float(self._step(self.delta ** 2 * 1.0)[0]), float(self._step(self.delta ** 2 * 2.0)[0])
        self.slope = z_b - z_a
        self.offset = z_a - self.slope

    def hip_speed(self, zeta_minus: float) -> float:
        return self.hip_speed_unit * float(np.sqrt(2.0 * zeta_minus))

    def zeta_of_speed(self, v: float) -> float:
        return 0.5 * (v / self.hip_speed_unit) ** 2

    def fixed_point(self) -> float:
        """``zeta-`` of the periodic orbit."""
        return self.offset / (1.0 - self.slope)

    def eigenvalue(self) -> float:
        """Slope of the restricted Poincare map at its fixed point (in ``zeta`` or in hip speed)."""
        return self.slope

    def step_from(self, v_minus: float) -> dict[str, Any]:
        """One step of the zero dynamics from a pre-impact hip speed ``v_minus`` (m/s): the next
        pre-impact hip speed, or ``None`` where the map is undefined (the walker stops and falls
        back, or the stance foot would lift or slip), with the reason."""
        z_plus = self.delta ** 2 * self.zeta_of_speed(v_minus)
        z_end, zeta_grid, reaction_grid, time, effort = self._step(z_plus)
        zetas, reactions = np.asarray(zeta_grid).ravel(), np.asarray(reaction_grid)
        mu = self.model.friction_coefficient
        if np.min(zetas) <= 0.0:
            return {"next": None, "reason": "not enough energy to pass over the stance foot"}
        if np.min(reactions[1]) <= 0.0:
            return {"next": None, "reason": "the stance foot would lift off (F_N <= 0)"}
        if np.max(np.abs(reactions[0]) - mu * reactions[1]) > 0.0:
            return {"next": None, "reason": "the stance foot would slip (|F_T| > mu F_N)"}
        return {"next": self.hip_speed(float(z_end)), "reason": "", "time": float(time), "effort": float(effort)}

    def return_map(self, speeds: np.ndarray) -> np.ndarray:
        """Next pre-impact hip speed per pre-impact hip speed (NaN where undefined)."""
        out = [self.step_from(float(v))["next"] for v in speeds]
        return np.array([np.nan if v is None else v for v in out])
