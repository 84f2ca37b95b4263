"""Dynamic optimization of one gait step and of a walk of many (seed 000 ch. 7 sec. 7.2, eqs. 7.6-7.8;
``shared/spec/gait.md`` sec. 11).

Per step: ``min int_0^tf u^T R u dt`` subject to the plant's dynamics (the casadi model of
:mod:`fes_gym.plants.gait_model`, fatigue in the state), ``x(0) = [q0, 0, mu0]``, ``q(tf) = qf``
(velocities and fatigue free), ``|tau_w| <= 200`` N m, ``|i| <= 9`` A, ``u_s in [0, 1]``;
``tf = 0.75`` s. Three cases: ``"fes"`` (``i = 0``), ``"motor"`` (``u_s = 0``), ``"hybrid"``. K16 used
Simulink and fmincon with an unreported ``R``; here ``R = diag(1/200^2, 1/9^2 I_3, I_6)`` (spec sec.
11.1, assumed), which makes ``u^T R u`` the squared norm of the inputs scaled to their bounds: the
decision variables are those scaled inputs (O(1)), so IPOPT sees a well-scaled problem.

Transcription: direct collocation, trapezoidal, ``n_intervals`` intervals (50: 15 ms), inputs
piecewise linear between the nodes. The ground is rigid, not the plant's spring-damper law of
:mod:`fes_gym.plants.gait_contact` (that stiff law, with k = 89 kN/m and its 0.03 m/s damping speed,
kept IPOPT from converging in 3000 iterations): the heel and toe forces are decision variables
(scaled by :data:`FORCE_SCALE_N`) on a fixed contact schedule (:func:`contact_schedule`). At ``q0``
the body leans back over the stance ankle with ~357 N m of gravity about it, more than the walker's
200 N m, so the rear foot must push: its toe stays planted (``z = 0``, ``x_dot = 0``, ``F_z >= 0``,
``|F_x| <= mu F_z``) for ``push_off_s`` (0.1 s, assumed), the heel lifts at once (with the knee
straight at ``q0`` a flat planted foot cannot follow the hip forward), and afterwards both points
carry no force and stay above the ground. The first step starts from a quintic interpolation
``q0 -> qf`` with the knee flexed at mid-swing; the FES-only and hybrid cases go through the
motor-only solution first (:class:`StepOptimizer`).

A walk (:func:`optimize_walk`) solves step ``k`` from step ``k - 1``'s fatigue: the leg that just
swung spends the next step in stance recovering (``mu <- 1 - (1 - mu) exp(-tf / T_r)``, the exact
solution of eq. 7.5 at ``u = 0``), and the other leg's set seeds the swing (spec sec. 11.2).

Energy per step (spec sec. 10): motors ``int |K_m i phi_dot| / eta dt``; FES eq. 7.4 with idle
channels billed nothing (``"zero_at_rest"``) or at the threshold current (``"threshold_floor"``).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np

from fes_gym.plants.gait_actuators import FES_POWER_CONVENTIONS, GaitDevice, fes_power_W, motor_power_W
from fes_gym.plants.gait_model import GaitModel, gait_model
from fes_gym.plants.gait_subject import GROUPS
from fes_gym.plants.gait_tree import HEEL, TOE, gait_tree
from fes_gym.plants.planar import SymbolicTree
from fes_gym.subjects import Subject
from fes_gym.validation import check_choice, check_int, check_number

CASES = ("fes", "motor", "hybrid")
STEP_TIME_S = 0.75
KNEE_GUESS_RAD = 0.6
"""Knee flexion of the initial guess at mid-swing (rad), for foot clearance."""
POINTS = (HEEL, TOE)
FORCE_SCALE_N = 1000.0
"""Scale of the ground-force variables (N; the body weighs ~900 N)."""
PUSH_OFF_S = 0.1
"""How long the rear toe pushes off (s) before the swing foot leaves the ground (assumed)."""


@dataclass
class StepSolution:
    """One optimized step: node times, states ``(N + 1, 14)`` and inputs ``(N + 1, 10)`` at the nodes."""

    case: str
    t: np.ndarray
    x: np.ndarray
    u: np.ndarray
    cost: float
    success: bool
    status: str
    iterations: int
    solve_s: float
    ground_N: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))
    planted: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), bool))
    energy_J: dict[str, float] = field(default_factory=dict)

    @property
    def mu_end(self) -> np.ndarray:
        return self.x[-1, 8:14]


def input_scale(model: GaitModel) -> np.ndarray:
    d = model.device
    return np.array([d.walker_max, d.i_max, d.i_max, d.i_max] + [1.0] * len(GROUPS))


def _scaled_bounds(case: str) -> tuple[np.ndarray, np.ndarray]:
    motor = 0.0 if case == "fes" else 1.0
    stim = 0.0 if case == "motor" else 1.0
    return (np.array([-1.0, -motor, -motor, -motor] + [0.0] * 6),
            np.array([1.0, motor, motor, motor] + [stim] * 6))


def initial_guess(model: GaitModel, n: int, mu0: np.ndarray) -> np.ndarray:
    """States ``(n + 1, 14)``: quintic ``theta0 -> thetaf``, knee flexed mid-swing, foot kept level."""
    s = np.linspace(0.0, 1.0, n + 1)
    m = s ** 3 * (10 - 15 * s + 6 * s * s)
    th = model.theta0[None, :] + m[:, None] * (model.thetaf - model.theta0)[None, :]
    bump = KNEE_GUESS_RAD * np.sin(math.pi * s) ** 2  # theta_3 = -phi_k
    th[:, 1] += 0.5 * bump
    th[:, 2] -= bump
    th[:, 3] += 0.5 * bump
    thd = np.gradient(th, s * STEP_TIME_S, axis=0)
    return np.hstack([th, thd, np.tile(mu0, (n + 1, 1))])


def contact_rhs(model: GaitModel) -> ca.Function:
    """``(x, u, f) -> x_dot`` of the ground-free ``model`` with ground forces ``f = [F_x, F_z]`` (N) at
    the heel and the toe: ``x_dot`` plus ``[0, M^-1 (J_heel^T f_heel + J_toe^T f_toe), 0]``."""
    sym = SymbolicTree(gait_tree(model.subject.values))
    x, u, f = ca.SX.sym("x", model.nx), ca.SX.sym("u", model.nu), ca.SX.sym("f", 2 * len(POINTS))
    th = x[:4]
    gen = sum((sym.site_jacobian(name)(th).T @ f[2 * i: 2 * i + 2] for i, name in enumerate(POINTS)),
              ca.SX.zeros(4))
    qdd_f = ca.solve(sym.mass_matrix(th), gen)
    xdot = model.rhs(x, u) + ca.vertcat(ca.SX.zeros(4), qdd_f, ca.SX.zeros(model.nx - 8))
    return ca.Function("contact_rhs", [x, u, f], [xdot])


def contact_kinematics(model: GaitModel) -> ca.Function:
    """``x -> [z_heel, z_toe, x_dot_heel, x_dot_toe]`` (m, m/s)."""
    sym = SymbolicTree(gait_tree(model.subject.values))
    x = ca.SX.sym("x", model.nx)
    th, thd = x[:4], x[4:8]
    z = [sym.site_position(nm)(th)[1] for nm in POINTS]
    v = [sym.site_velocity(nm)(th, thd)[0] for nm in POINTS]
    return ca.Function("contact_kinematics", [x], [ca.vertcat(*z, *v)])


class StepProblem:
    """The NLP of one step, built once and solved for any ``mu0``, relaxation and warm start.

    Decision variables: states at the nodes, inputs scaled to their bounds, ground forces scaled by
    :data:`FORCE_SCALE_N` at the heel and toe. The ground is rigid: per point and node ``z >= 0``,
    ``F_z >= 0``, ``|F_x| <= mu F_z`` and the relaxed complementarities ``F_z z <= eps`` and
    ``|F_z x_dot| <= eps`` (no force off the ground, no slip under load), ``eps`` a parameter
    a parameter; or, on a contact schedule, ``z = 0`` and ``x_dot = 0`` where a point is planted and
    no force where it is not (:meth:`solve`)."""

    def __init__(self, model: GaitModel, case: str, n_intervals: int, max_iter: int = 500,
                 print_level: int = 0) -> None:
        self.model, self.case = model, check_choice(case, "case", CASES)
        n = self.n = check_int(n_intervals, "n_intervals", 5)
        h = STEP_TIME_S / n
        self.scale = input_scale(model)
        nx, nu, nf = model.nx, model.nu, 2 * len(POINTS)
        X, Us, Fs = ca.SX.sym("X", nx, n + 1), ca.SX.sym("U", nu, n + 1), ca.SX.sym("F", nf, n + 1)
        mu0 = ca.SX.sym("mu0", len(GROUPS))
        U = ca.repmat(ca.DM(self.scale), 1, n + 1) * Us
        F = contact_rhs(model).map(n + 1)(X, U, FORCE_SCALE_N * Fs)
        defects = X[:, 1:] - X[:, :-1] - 0.5 * h * (F[:, 1:] + F[:, :-1])
        trapezoid = ca.DM(np.r_[1.0, [2.0] * (n - 1), 1.0]).T * (0.5 * h)
        cost = ca.sum2(ca.sum1(Us * Us) * trapezoid)  # int u^T R u dt with R = diag(scale)^-2
        kin = contact_kinematics(model).map(n + 1)(X)
        np_ = len(POINTS)
        z, vx = kin[:np_, :], kin[np_:, :]
        fx, fz = Fs[0::2, :], Fs[1::2, :]
        mu_g = model.subject.values["mu_ground"]
        x0 = ca.vertcat(ca.DM(model.theta0), ca.DM.zeros(4), mu0)
        eq = [ca.vec(defects), X[:, 0] - x0, X[:4, n] - ca.DM(model.thetaf)]
        ineq = [ca.vec(z), ca.vec(vx), ca.vec(fx - mu_g * fz), ca.vec(-fx - mu_g * fz)]
        self._n_eq, self._n_pts = sum(e.numel() for e in eq), z.numel()
        self._n_rest = sum(e.numel() for e in ineq) - 2 * self._n_pts
        lo, hi = _scaled_bounds(self.case)
        x_lo, x_hi = np.full((n + 1, nx), -np.inf), np.full((n + 1, nx), np.inf)
        x_lo[:, 8:], x_hi[:, 8:] = 0.0, 1.0
        self._w_lo = np.concatenate([x_lo.ravel(), np.tile(lo, n + 1)])
        self._w_hi = np.concatenate([x_hi.ravel(), np.tile(hi, n + 1)])
        self._sizes = (nx * (n + 1), nu * (n + 1))
        w = ca.vertcat(ca.vec(X), ca.vec(Us), ca.vec(Fs))
        self.solver = ca.nlpsol("step", "ipopt",
                                {"x": w, "p": mu0, "f": cost, "g": ca.vertcat(*eq, *ineq)},
                                {"print_time": False,
                                 "ipopt": {"max_iter": max_iter, "print_level": print_level, "tol": 1e-6,
                                           "acceptable_tol": 1e-4, "acceptable_iter": 5,
                                           "mu_strategy": "adaptive", "sb": "yes"}})

    def _bounds(self, planted: np.ndarray) -> tuple[np.ndarray, ...]:
        """``(lbw, ubw, lbg, ubg)`` on the contact schedule ``planted (n + 1, 2)``: a planted point
        stays where it is, a free one carries no force and stays above the ground."""
        n, npt = self.n, len(POINTS)
        f_lo, f_hi = np.full((n + 1, 2 * npt), -np.inf), np.full((n + 1, 2 * npt), np.inf)
        f_lo[:, 1::2] = 0.0
        z_lo, z_hi = np.zeros((n + 1, npt)), np.full((n + 1, npt), np.inf)
        v_lo, v_hi = np.full((n + 1, npt), -np.inf), np.full((n + 1, npt), np.inf)
        loaded = planted & np.vstack([planted[1:], np.zeros((1, npt), bool)])
        free = np.repeat(~loaded, 2, axis=1)
        f_lo[free], f_hi[free] = 0.0, 0.0
        z_hi[planted], v_lo[planted], v_hi[planted] = 0.0, 0.0, 0.0
        for a in (z_lo, v_lo):  # the first and last nodes' poses are fixed: no redundant constraints
            a[[0, n]] = -np.inf
        for a in (z_hi, v_hi):
            a[[0, n]] = np.inf
        lbg = np.concatenate([np.zeros(self._n_eq), z_lo.ravel(), v_lo.ravel(), np.full(self._n_rest, -np.inf)])
        ubg = np.concatenate([np.zeros(self._n_eq), z_hi.ravel(), v_hi.ravel(), np.zeros(self._n_rest)])
        return (np.concatenate([self._w_lo, f_lo.ravel()]), np.concatenate([self._w_hi, f_hi.ravel()]), lbg, ubg)

    def solve(self, mu0: np.ndarray, planted: np.ndarray, x_guess: np.ndarray, us_guess: np.ndarray,
              fs_guess: np.ndarray) -> StepSolution:
        """The step from fatigue ``mu0`` on the contact schedule ``planted``, from the guesses."""
        n, nx, nu = self.n, self.model.nx, self.model.nu
        w0 = np.concatenate([x_guess.ravel(), us_guess.ravel(), fs_guess.ravel()])
        lbw, ubw, lbg, ubg = self._bounds(planted)
        w0 = np.clip(w0, lbw, ubw)
        t0 = time.perf_counter()
        res = self.solver(x0=w0, p=mu0, lbx=lbw, ubx=ubw, lbg=lbg, ubg=ubg)
        solve_s = time.perf_counter() - t0
        st = self.solver.stats()
        w = np.array(res["x"]).ravel()
        a, b = self._sizes
        x, us, fs = w[:a].reshape(n + 1, nx), w[a:a + b].reshape(n + 1, nu), w[a + b:].reshape(n + 1, -1)
        sol = StepSolution(self.case, np.linspace(0.0, STEP_TIME_S, n + 1), x, us * self.scale,
                           float(res["f"]), bool(st["success"]), str(st["return_status"]),
                           int(st["iter_count"]), solve_s, ground_N=fs * FORCE_SCALE_N, planted=planted)
        sol.energy_J = step_energy(self.model, sol)
        return sol


def step_energy(model: GaitModel, sol: StepSolution) -> dict[str, float]:
    """Electrical energy of a step (J, trapezoid over the nodes): motors, FES in both conventions of
    spec sec. 10, and their sums."""
    dev, p = model.device, model.subject.values
    trap = np.r_[0.5, np.ones(len(sol.t) - 2), 0.5] * (sol.t[1] - sol.t[0])
    rates = np.array(model.joint_rates.map(len(sol.t))(sol.x.T)).T
    out = {"motor": float(trap @ motor_power_W(dev.K_m, dev.efficiency, sol.u[:, 1:4], rates).sum(axis=1))}
    for conv in FES_POWER_CONVENTIONS:
        stim = np.clip(sol.u[:, 4:], 0.0, 1.0)  # IPOPT may leave -1e-9 on a bound
        fes = float(trap @ fes_power_W(stim, p["I_t"], p["I_s"], p["R_s"], dev.f_s, dev.w_p, conv).sum(axis=1))
        out[f"fes_{conv}"] = fes
        out[f"total_{conv}"] = fes + out["motor"]
    return out


def contact_schedule(n: int, push_off_s: float) -> np.ndarray:
    """``planted (n + 1, 2)`` (heel, toe): the heel lifts at once and carries nothing, the toe stays
    put until ``push_off_s`` (a flat planted foot cannot follow the hip forward: the knee is straight
    at q0). A point carries force only at nodes followed by a planted node: the trapezoid spreads a
    node's force over the next interval, where a lifted point would take it as an unphysical kick."""
    t = np.linspace(0.0, STEP_TIME_S, n + 1)
    return np.stack([np.zeros(n + 1, bool), t <= push_off_s], axis=1)


class StepOptimizer:
    """Solves steps of one subject and case (module docstring). A step with no warm start begins
    from :func:`initial_guess`; for the FES-only and hybrid cases that guess first goes through the
    motor-only problem, whose solution is the warm start (those cases do not converge from the
    interpolation). Later steps warm-start from the previous step."""

    def __init__(self, subject: Subject, case: str, n_intervals: int = 50, push_off_s: float = PUSH_OFF_S,
                 max_iter: int = 500, print_level: int = 0, device: GaitDevice | None = None) -> None:
        self.model = gait_model(subject, device, ground=False)
        self.problem = StepProblem(self.model, case, n_intervals, max_iter, print_level)
        self.cold = (self.problem if case == "motor"
                     else StepProblem(self.model, "motor", n_intervals, max_iter, print_level))
        self.planted = contact_schedule(self.problem.n,
                                        check_number(push_off_s, "push_off_s", 0.0, STEP_TIME_S, unit="s"))

    def solve(self, mu0: np.ndarray, warm: StepSolution | None = None) -> StepSolution:
        """One step from fatigue ``mu0``; ``warm``: an earlier solution to start from."""
        mu0, prob, n = np.asarray(mu0, float), self.problem, self.problem.n
        if warm is None:
            x, us = initial_guess(self.model, n, mu0), np.zeros((n + 1, self.model.nu))
            fs = np.zeros((n + 1, 2 * len(POINTS)))
            fs[self.planted[:, 1], 3] = 0.3  # the toe carries part of the weight at first
            if self.cold is not prob:
                warm = self.cold.solve(mu0, self.planted, x, us, fs)
                sol = self.solve(mu0, warm)
                sol.solve_s, sol.iterations = sol.solve_s + warm.solve_s, sol.iterations + warm.iterations
                return sol
        else:
            x, us, fs = warm.x.copy(), warm.u / prob.scale, warm.ground_N / FORCE_SCALE_N
            x[:, 8:] = np.clip(x[:, 8:] - x[0, 8:] + mu0, 0.0, 1.0)
        return prob.solve(mu0, self.planted, x, us, fs)


def stance_recovery(mu: np.ndarray, model: GaitModel) -> np.ndarray:
    """Fatigue after one step in stance (``u = 0``): ``1 - (1 - mu) exp(-tf / T_r)`` per group."""
    T_r = np.array([model.subject.values[f"T_r_{g}"] for g in GROUPS])
    return 1.0 - (1.0 - mu) * np.exp(-STEP_TIME_S / T_r)


def optimize_walk(optimizer: StepOptimizer, steps: int, callback: Any = None) -> list[StepSolution]:
    """``steps`` optimized steps, legs alternating, fatigue carried over (module docstring); each step
    warm-starts from the last converged one."""
    legs = [np.ones(len(GROUPS)), np.ones(len(GROUPS))]  # the swing leg's set first
    out: list[StepSolution] = []
    warm = None
    for k in range(check_int(steps, "steps", 1)):
        sol = optimizer.solve(legs[0], warm)
        out.append(sol)
        if callback is not None:
            callback(k, sol)
        legs = [stance_recovery(legs[1], optimizer.model), sol.mu_end.copy()]
        warm = sol if sol.success else warm
    return out
