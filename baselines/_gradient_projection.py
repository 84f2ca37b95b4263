"""Fixed-horizon optimal control problem and its two solvers (seed 000, ch. 4.2 and 6.2).

The problem is (4.7)-(4.8) / (6.8)-(6.9) discretized as the dissertation implements it (ch. 4.3,
6.3): ``N`` intervals of length ``h`` (0.5 s at 100 Hz: ``N = 50``), Heun's method for the
dynamics and the trapezoidal rule for the integral cost. The input is held over each interval
(zero-order hold, as the plant receives it), so with ``U = [u_0, ..., u_{N-1}]``::

    x_{k+1} = F(x_k, u_k) = x_k + h/2 (f(x_k, u_k) + f(x_k + h f(x_k, u_k), u_k))      (Heun)
    J(U) = sum_k h/2 (l(x_k, u_k) + l(x_{k+1}, u_k)) + (x_N - x_des)' P (x_N - x_des)   (4.8)
    l(x, u) = (x - x_des)' Q (x - x_des) + (u - u_des)' R (u - u_des),   u_k in [u_lb, u_ub]

:class:`GradientProjectionSolver` is the algorithm of ch. 4.2.2 (GRAMPC, refs. [49, 67]): forward
Heun rollout (steps 1c, 2e), backward costate integration (2a), the gradient of the Hamiltonian
with respect to the inputs as search direction (2b), GRAMPC's adaptive line search (2c: three trial
steps, a fitted parabola, an interval that grows or shrinks with the accepted step), the projected
step (2d, projection 4.11) and the stopping test (2f). One safeguard is added to GRAMPC's line
search: the parabola's step is taken only where its cost, evaluated as step 2e does, beats the best
trial, so the cost never increases (far from the optimum the parabola can point to a step whose
cost is orders of magnitude higher). The costate recursion is the exact adjoint of the
Heun/trapezoid discretization::

    lambda_N = dV/dx_N + h Q (x_N - x_des)
    lambda_k = 2 h Q (x_k - x_des) + F_x(x_k, u_k)' lambda_{k+1}                       (costates)
    dJ/du_k  = 2 h R (u_k - u_des) + F_u(x_k, u_k)' lambda_{k+1}  =  h dH_k/du_k       (gradient)

with the discrete Hamiltonian ``H_k = (L_k + lambda_{k+1}' F(x_k, u_k)) / h``: a consistent
backward integration of ``lambda_dot = -dH/dx`` whose gradient is the exact gradient of the
discretized cost, so that the line search minimizes the function whose gradient it follows.
(GRAMPC integrates the continuous costate equation with the same integrator instead; both are
consistent discretizations of the same costate equation.)

Every expression is one casadi SX graph built once per problem structure from the model's casadi
dynamics ``f(x, u, p)``; model parameters ``p``, bounds, target and terminal weight are inputs, so
one graph serves every subject. A gradient-projection iteration is a single casadi call with one
packed input and output (each casadi call from Python costs ~10 us per argument), evaluated by
casadi's SX virtual machine.

:class:`ShootingNLPSolver` hands the same discretized problem (same rollout, same cost expression)
to a casadi ``nlpsol`` (single shooting) for comparison of solve time and optimality.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np
import scipy.linalg

__all__ = [
    "HorizonProblem", "Target", "Solution", "GradientProjectionSolver", "ShootingNLPSolver",
    "care_terminal_weight", "weight_matrix",
]


def weight_matrix(value: Any, n: int, name: str, definite: bool) -> np.ndarray:
    """A symmetric weight from a scalar (``n = 1``), a diagonal of length ``n`` or an ``n x n`` matrix.

    Raises ``ValueError`` naming ``name`` unless the result is finite, symmetric and positive
    definite (``definite``) or semi-definite.
    """
    arr = np.asarray(value, dtype=np.float64)
    if arr.ndim == 0 and n == 1:
        arr = arr.reshape(1, 1)
    elif arr.ndim == 1 and arr.shape == (n,):
        arr = np.diag(arr)
    if arr.shape != (n, n) or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be a finite diagonal of length {n} or a {n}x{n} matrix, got {value!r}")
    if not np.allclose(arr, arr.T):
        raise ValueError(f"{name} must be symmetric, got {value!r}")
    low = float(np.linalg.eigvalsh(arr).min())
    if low < -1e-12 * float(np.abs(arr).max()) or (definite and low <= 0):
        kind = "positive definite" if definite else "positive semi-definite"
        raise ValueError(f"{name} must be {kind} (smallest eigenvalue {low:.3g}), got {value!r}")
    return arr


def care_terminal_weight(A: np.ndarray, B: np.ndarray, Q: np.ndarray, R: np.ndarray) -> np.ndarray:
    """``P`` of the continuous algebraic Riccati equation (4.12)/(6.10).

    ``P A + A' P - P B R^-1 B' P + Q = 0``: ``x' P x`` is the infinite-horizon LQR cost of the
    linearization, an approximate control Lyapunov function used as terminal cost.
    """
    P = scipy.linalg.solve_continuous_are(A, B, Q, R)
    return 0.5 * (P + P.T)


@dataclass(frozen=True)
class Target:
    """Desired state and input of (4.17)/(6.11) and the terminal weight ``P`` computed there.

    ``cost_offset`` is a cost that the text's target would add to ``J`` and this one leaves out
    (the offset-free fatigue target, :meth:`baselines.nmpc.KneeMPC.target`): the stopping test of
    :class:`GradientProjectionSolver` measures changes relative to ``J + cost_offset``.
    """

    x_des: np.ndarray
    u_des: np.ndarray
    P: np.ndarray
    cost_offset: float = 0.0


@dataclass
class Solution:
    """Result of one solve.

    Attributes:
        U: inputs over the horizon (``nu x N``), inside the box.
        cost: ``J(U)`` (an NLP solver's objective, before ``U`` is clipped to the box it may
            overstep by its bound tolerance).
        iterations: iterations spent.
        converged: the stopping test held (otherwise the iteration limit cut the solve short).
    """

    U: np.ndarray
    cost: float
    iterations: int
    converged: bool


class HorizonProblem:
    """The discretized optimal control problem for dynamics ``f(x, u, p)`` (a casadi SX ``Function``).

    Args:
        f: ``x_dot = f(x, u, p)`` with ``nx`` states, ``nu`` inputs and model parameters ``p``; an
            SX function (its expression is inlined into the horizon graph).
        Q, R: stage weights (``nx x nx`` positive semi-definite, ``nu x nu`` positive definite).
        n_steps: number of intervals ``N`` (the horizon is ``N h``).
        h: interval length (s), the control period.
    """

    def __init__(self, f: ca.Function, Q: Any, R: Any, n_steps: int, h: float) -> None:
        if not (isinstance(n_steps, int) and n_steps >= 1):
            raise ValueError(f"n_steps must be an integer >= 1, got {n_steps!r}")
        if not (isinstance(h, (int, float)) and math.isfinite(h) and h > 0):
            raise ValueError(f"h must be a positive interval length (s), got {h!r}")
        self.f = f
        self.nx, self.nu, self.n_params = f.size1_in(0), f.size1_in(1), f.size1_in(2)
        self.N, self.h = n_steps, float(h)
        self.Q = weight_matrix(Q, self.nx, "Q", definite=False)
        self.R = weight_matrix(R, self.nu, "R", definite=True)
        nx, nu = self.nx, self.nu
        self.U = ca.SX.sym("U", nu, self.N)
        self.x0 = ca.SX.sym("x0", nx)
        self.x_des = ca.SX.sym("x_des", nx)
        self.u_des = ca.SX.sym("u_des", nu)
        self.P = ca.SX.sym("P", nx, nx)
        self.p = ca.SX.sym("p", self.n_params)
        x, u, lam = ca.SX.sym("x", nx), ca.SX.sym("u", nu), ca.SX.sym("lam", nx)
        x_next = self._heun(x, u)
        self._step = ca.Function("heun_step", [x, u, self.p], [x_next])
        vjp = ca.jtimes(x_next, ca.vertcat(x, u), lam, True)  # [F_x' lam; F_u' lam]
        self._step_adjoint = ca.Function("heun_adjoint", [x, u, self.p, lam], [vjp[:nx], vjp[nx:]])
        self.X, self.J = self.rollout(self.U)
        self.G = self.gradient(self.U, self.X)
        inputs = [self.U, self.x0, self.x_des, self.u_des, self.P, self.p]
        self._numeric = ca.Function("horizon_numeric", inputs, [self.J, self.G, ca.horzcat(*self.X)])
        xs, us = ca.SX.sym("x", nx), ca.SX.sym("u", nu)
        fx = f(xs, us, self.p)
        self._jacobians = ca.Function("prediction_jacobians", [xs, us, self.p],
                                      [ca.jacobian(fx, xs), ca.jacobian(fx, us)])
        self.cache: dict[tuple, ca.Function] = {}
        """Functions built on this structure (solver iterations, NLP solvers), by setting."""

    def _heun(self, x: ca.SX, u: ca.SX) -> ca.SX:
        k1 = self.f(x, u, self.p)
        k2 = self.f(x + self.h * k1, u, self.p)
        return x + 0.5 * self.h * (k1 + k2)

    def rollout(self, U: ca.SX) -> tuple[list[ca.SX], ca.SX]:
        """Heun states ``x_0..x_N`` for inputs ``U`` and the trapezoidal cost ``J`` (4.8)."""
        h, Q, R = self.h, ca.DM(self.Q), ca.DM(self.R)
        X = [self.x0]
        for k in range(self.N):
            X.append(self._step(X[-1], U[:, k], self.p))
        lx = [ca.bilin(Q, xk - self.x_des, xk - self.x_des) for xk in X]
        J = 0.5 * h * (lx[0] + lx[-1]) + h * sum(lx[1:-1], ca.SX(0))
        for k in range(self.N):
            du = U[:, k] - self.u_des
            J += h * ca.bilin(R, du, du)
        dxN = X[-1] - self.x_des
        return X, J + ca.bilin(self.P, dxN, dxN)

    def gradient(self, U: ca.SX, X: list[ca.SX]) -> ca.SX:
        """``dJ/dU`` (``nu x N``) by the backward costate recursion (module docstring)."""
        h, Q, R = self.h, ca.DM(self.Q), ca.DM(self.R)
        dxN = X[-1] - self.x_des
        lam = ca.mtimes(self.P + self.P.T, dxN) + h * ca.mtimes(Q, dxN)
        G_reversed: list[ca.SX] = []
        for k in range(self.N - 1, -1, -1):
            lam_x, lam_u = self._step_adjoint(X[k], U[:, k], self.p, lam)
            G_reversed.append(2.0 * h * ca.mtimes(R, U[:, k] - self.u_des) + lam_u)
            lam = lam_x + 2.0 * h * ca.mtimes(Q, X[k] - self.x_des)
        return ca.horzcat(*reversed(G_reversed))

    # --- numeric evaluation ---------------------------------------------------------------------
    def _evaluate(self, U: np.ndarray, x0: np.ndarray, target: Target, p: np.ndarray) -> list:
        return self._numeric(np.reshape(U, (self.nu, self.N)), x0, target.x_des, target.u_des, target.P, p)

    def cost_and_gradient(self, U: np.ndarray, x0: np.ndarray, target: Target, p: np.ndarray) -> tuple[float, np.ndarray]:
        """Cost ``J(U)`` and its gradient ``dJ/dU`` (``nu x N``) for numeric inputs."""
        J, G, _ = self._evaluate(U, x0, target, p)
        return float(J), np.array(G)

    def cost(self, U: np.ndarray, x0: np.ndarray, target: Target, p: np.ndarray) -> float:
        """Cost ``J(U)`` of the discretized problem."""
        return float(self._evaluate(U, x0, target, p)[0])

    def trajectory(self, U: np.ndarray, x0: np.ndarray, target: Target, p: np.ndarray) -> np.ndarray:
        """Predicted states ``x_0..x_N`` (``nx x (N+1)``)."""
        return np.array(self._evaluate(U, x0, target, p)[2])

    def linearize(self, x: np.ndarray | Sequence[float], u: np.ndarray | Sequence[float], p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Jacobians ``A = df/dx`` and ``B = df/du`` of the prediction model (4.13), (6.12)."""
        A, B = self._jacobians(x, u, p)
        return np.array(A), np.array(B)

    def target(self, x_des: Sequence[float], u_des: Sequence[float], p: np.ndarray) -> Target:
        """Desired point with the Riccati terminal weight of its linearization (4.12)-(4.16)."""
        x_point = np.asarray(x_des, dtype=np.float64).reshape(self.nx)
        u_point = np.asarray(u_des, dtype=np.float64).reshape(self.nu)
        A, B = self.linearize(x_point, u_point, p)
        return Target(x_point, u_point, care_terminal_weight(A, B, self.Q, self.R))

    @staticmethod
    def shift(U: np.ndarray) -> np.ndarray:
        """Warm start: the previous solution advanced by one interval, last input repeated."""
        return np.concatenate([U[:, 1:], U[:, -1:]], axis=1)

    def iteration_function(self, interval_factor: float, adapt_factor: float, interval_tolerance: float,
                           step_min: float, step_max: float) -> ca.Function:
        """One gradient-projection iteration (steps 2a-2d) as a packed function, built once per setting.

        ``z = [vec U, x0, x_des, u_des, vec P, p, u_lb, u_ub, s, alpha] -> [vec U_new, J(U),
        J(U_new), alpha_new, alpha*, stationary]``: trial steps ``alpha (1 - k), alpha, alpha (1 +
        k)`` on the projected direction ``-s^2 dH/du``, the minimum of the parabola through their
        costs where it beats the best trial (else that trial, or no step when none decreases
        ``J``), and GRAMPC's interval adaptation.
        ``stationary`` is 1 when the projected direction is zero (``U`` is a stationary point of
        the box-constrained problem, e.g. every input held at a bound it is pushed against); the
        interval is then left alone instead of being shrunk for want of a decrease.
        """
        key = ("gradient_projection", interval_factor, adapt_factor, interval_tolerance, step_min, step_max)
        if key in self.cache:
            return self.cache[key]
        nu, N = self.nu, self.N
        lb, ub, scale = ca.SX.sym("u_lb", nu), ca.SX.sym("u_ub", nu), ca.SX.sym("u_scale", nu)
        alpha = ca.SX.sym("alpha")
        direction = -ca.repmat(scale * scale, 1, N) * self.G / self.h  # s = -dH/du (step 2b), scaled

        def project(U: ca.SX) -> ca.SX:  # psi of (4.11)
            return ca.fmin(ca.fmax(U, ca.repmat(lb, 1, N)), ca.repmat(ub, 1, N))

        k = interval_factor
        steps = [alpha * (1.0 - k), alpha, alpha * (1.0 + k)]
        costs = [self.rollout(project(self.U + a * direction))[1] for a in steps]
        best_step = ca.if_else(ca.logic_and(costs[0] <= costs[1], costs[0] <= costs[2]), steps[0],
                               ca.if_else(costs[2] <= costs[1], steps[2], steps[1]))
        best_cost = ca.fmin(costs[0], ca.fmin(costs[1], costs[2]))
        # The parabola's minimum is taken only where it really is better than the best trial
        # (step 2e evaluates it anyway): the cost then never increases.
        fit_step = _parabola_minimum(steps, costs, best_step)
        fit_cost = self.rollout(project(self.U + fit_step * direction))[1]
        use_fit = fit_cost <= best_cost
        step = ca.if_else(use_fit, fit_step, best_step)
        cost = ca.if_else(use_fit, fit_cost, best_cost)
        improves = cost < self.J
        step = ca.if_else(improves, step, 0.0)
        cost = ca.if_else(improves, cost, self.J)
        moved = ca.mmax(ca.fabs(project(self.U + alpha * direction) - self.U)) > 0
        lo, hi = steps[0], steps[2]
        grow = ca.logic_and(step >= lo + (1 - interval_tolerance) * (hi - lo), hi * adapt_factor <= step_max)
        shrink = ca.logic_and(ca.logic_and(moved, step <= lo + interval_tolerance * (hi - lo)),
                              lo / adapt_factor >= step_min)
        new_alpha = ca.if_else(grow, alpha * adapt_factor, ca.if_else(shrink, alpha / adapt_factor, alpha))
        z = ca.vertcat(ca.vec(self.U), self.x0, self.x_des, self.u_des, ca.vec(self.P), self.p, lb, ub, scale, alpha)
        out = ca.vertcat(ca.vec(project(self.U + step * direction)), self.J, cost, new_alpha, step,
                         ca.logic_not(moved))
        self.cache[key] = fn = ca.Function("gradient_projection_iteration", [z], [ca.cse(out)])
        return fn


def _parabola_minimum(steps: list, costs: list, fallback: Any) -> Any:
    """GRAMPC's line-search fit: the minimum of the parabola through three trial points.

    ``fallback`` where the parabola is not convex or its minimum lies outside the trial interval.
    """
    (a0, a1, a2), (J0, J1, J2) = steps, costs
    d = (a0 - a1) * (a0 - a2) * (a1 - a2)
    c1 = (J2 * (a1 * a1 - a0 * a0) + J1 * (a0 * a0 - a2 * a2) + J0 * (a2 * a2 - a1 * a1)) / d
    c2 = ((J0 - J2) / (a0 - a2) + (J2 - J1) / (a1 - a2)) / (a0 - a1)
    a_fit = -c1 / (2.0 * c2)
    inside = ca.logic_and(c2 > 0, ca.logic_and(a_fit >= a0, a_fit <= a2))
    return ca.if_else(inside, a_fit, fallback)


def _check_box(problem: HorizonProblem, params: Any, u_lb: Any, u_ub: Any) -> tuple[np.ndarray, ...]:
    p = np.asarray(params, dtype=np.float64).reshape(-1)
    if p.shape != (problem.n_params,):
        raise ValueError(f"params must have {problem.n_params} entries, got {p.shape}")
    lb = np.asarray(u_lb, dtype=np.float64).reshape(-1)
    ub = np.asarray(u_ub, dtype=np.float64).reshape(-1)
    if lb.shape != (problem.nu,) or ub.shape != (problem.nu,) or not np.all(lb < ub):
        raise ValueError(f"u_lb, u_ub must be {problem.nu} bounds with u_lb < u_ub, got {u_lb!r}, {u_ub!r}")
    return p, lb, ub


class GradientProjectionSolver:
    """The gradient projection algorithm of ch. 4.2.2 (steps 1-2f) on a :class:`HorizonProblem`.

    Args:
        problem: the discretized problem.
        params: numeric model parameters ``p`` of ``f``.
        u_lb, u_ub: the input box ``U`` of (4.7).
        max_iterations: the iteration limit ``N`` of step 2f (suboptimal, real-time solutions).
        tolerance: step 2f stops once ``|J(j+1) - J(j)| <= tolerance * max(J(j) + c, 1)`` with ``c``
            the target's ``cost_offset`` (0 unless the target says otherwise).
        step_init: initial centre ``alpha`` of the line-search interval.
        step_min, step_max: the interval is not shrunk below / grown above these.
        interval_factor: trial steps ``alpha (1 - k), alpha, alpha (1 + k)`` (GRAMPC: 0.85).
        adapt_factor: interval scaling when the fitted step lies at its edge (GRAMPC: 1.5).
        interval_tolerance: "at the edge", as a fraction of the interval (GRAMPC: 0.1).
        input_scale: per-input scale ``s`` of the search direction ``-s^2 dH/du`` (GRAMPC's input
            scaling); defaults to the box widths, so that a stimulation in [0, 1] and a motor
            torque in N m take comparable steps.

    The step-size interval persists between calls (a warm start of the line search, as in GRAMPC).
    """

    def __init__(self, problem: HorizonProblem, params: Any, u_lb: Any, u_ub: Any, max_iterations: int = 5,
                 tolerance: float = 1e-6, step_init: float = 0.05, step_min: float = 1e-6,
                 step_max: float = 50.0, interval_factor: float = 0.85, adapt_factor: float = 1.5,
                 interval_tolerance: float = 0.1, input_scale: Sequence[float] | None = None) -> None:
        if not (isinstance(max_iterations, int) and max_iterations >= 1):
            raise ValueError(f"max_iterations must be an integer >= 1, got {max_iterations!r}")
        if not tolerance >= 0:
            raise ValueError(f"tolerance must be >= 0, got {tolerance!r}")
        if not 0 < step_min <= step_init <= step_max:
            raise ValueError("line search steps must satisfy 0 < step_min <= step_init <= step_max, "
                             f"got {step_min}, {step_init}, {step_max}")
        if not 0 < interval_factor < 1:
            raise ValueError(f"interval_factor must be in (0, 1), got {interval_factor!r}")
        if not adapt_factor > 1:
            raise ValueError(f"adapt_factor must be > 1, got {adapt_factor!r}")
        if not 0 < interval_tolerance < 0.5:
            raise ValueError(f"interval_tolerance must be in (0, 0.5), got {interval_tolerance!r}")
        p, lb, ub = _check_box(problem, params, u_lb, u_ub)
        scale = ub - lb if input_scale is None else np.asarray(input_scale, dtype=np.float64).reshape(-1)
        if scale.shape != (problem.nu,) or not np.all(scale > 0):
            raise ValueError(f"input_scale must be {problem.nu} positive numbers, got {input_scale!r}")
        self.problem, self.params, self.u_lb, self.u_ub = problem, p, lb, ub
        self.max_iterations, self.tolerance = max_iterations, float(tolerance)
        self.step_init = float(step_init)
        self._iterate = problem.iteration_function(float(interval_factor), float(adapt_factor),
                                                   float(interval_tolerance), float(step_min),
                                                   float(step_max))
        self._fixed = np.concatenate([p, lb, ub, scale])
        self.reset()

    def set_params(self, params: Any) -> None:
        """Use the model parameters ``params`` from the next solve on (e.g. an updated disturbance)."""
        p = np.asarray(params, dtype=np.float64).reshape(-1)
        if p.shape != self.params.shape:
            raise ValueError(f"params must have {self.params.size} entries, got {p.shape}")
        self.params = p.copy()
        self._fixed[:p.size] = p

    def reset(self) -> None:
        """Forget the line-search interval (start of an episode)."""
        self.step = self.step_init

    def solve(self, x0: np.ndarray, target: Target, U0: np.ndarray) -> Solution:
        """Iterate from the initial guess ``U0`` (step 1b; projected onto the box)."""
        pb = self.problem
        n_u = pb.nu * pb.N
        U = np.clip(np.asarray(U0, dtype=np.float64).reshape(pb.nu, pb.N), self.u_lb[:, None], self.u_ub[:, None])
        z = np.concatenate([U.ravel(order="F"), x0, target.x_des, target.u_des, target.P.ravel(order="F"),
                            self._fixed, [self.step]])
        converged, cost, j, offset = False, math.nan, 0, target.cost_offset
        while j < self.max_iterations:
            out = self._iterate(z).full().ravel()
            j += 1
            before, cost, step, stationary = out[n_u], out[n_u + 1], out[n_u + 3], out[n_u + 4]
            z[:n_u] = out[:n_u]
            z[-1] = out[n_u + 2]
            # Step 2f; a step of zero (no trial decreased J) is not convergence but a shrunk interval.
            if stationary or (step > 0 and abs(before - cost) <= self.tolerance * max(before + offset, 1.0)):
                converged = True
                break
        self.step = float(z[-1])
        return Solution(z[:n_u].reshape(pb.nu, pb.N, order="F"), float(cost), j, converged)


class ShootingNLPSolver:
    """The same discretized problem solved by a casadi ``nlpsol`` (single shooting).

    Args:
        problem: the discretized problem (its cost expression is the NLP objective).
        params, u_lb, u_ub: numeric model parameters and input box.
        solver: ``"sqpmethod"`` (SQP with the Gauss-Newton Hessian of the least-squares cost and
            casadi's ``qrqp`` QP solver; fast when warm-started) or ``"ipopt"`` (interior point,
            exact Hessian).
        tolerance: optimality tolerance handed to the solver.
        max_iterations: solver iteration limit.
    """

    SOLVERS = ("sqpmethod", "ipopt")

    def __init__(self, problem: HorizonProblem, params: Any, u_lb: Any, u_ub: Any, solver: str = "sqpmethod",
                 tolerance: float = 1e-8, max_iterations: int = 100) -> None:
        if solver not in self.SOLVERS:
            raise ValueError(f"solver must be one of {self.SOLVERS}, got {solver!r}")
        if not ca.has_nlpsol(solver):
            raise ValueError(f"solver {solver!r} is not available in this casadi build")
        if not (isinstance(max_iterations, int) and max_iterations >= 1):
            raise ValueError(f"max_iterations must be an integer >= 1, got {max_iterations!r}")
        if not tolerance > 0:
            raise ValueError(f"tolerance must be > 0, got {tolerance!r}")
        self.problem = problem
        self.params, self.u_lb, self.u_ub = _check_box(problem, params, u_lb, u_ub)
        self.solver_name = solver
        key = ("nlpsol", solver, float(tolerance), max_iterations)
        if key not in problem.cache:
            problem.cache[key] = self._build(solver, float(tolerance), max_iterations)
        self._nlp = problem.cache[key]
        self._lbx = np.tile(self.u_lb, problem.N)
        self._ubx = np.tile(self.u_ub, problem.N)

    def set_params(self, params: Any) -> None:
        """Use the model parameters ``params`` from the next solve on (e.g. an updated disturbance)."""
        p = np.asarray(params, dtype=np.float64).reshape(-1)
        if p.shape != self.params.shape:
            raise ValueError(f"params must have {self.params.size} entries, got {p.shape}")
        self.params = p.copy()

    def _build(self, solver: str, tolerance: float, max_iterations: int) -> ca.Function:
        pb = self.problem
        w = ca.vec(pb.U)
        p = ca.vertcat(pb.x0, pb.x_des, pb.u_des, ca.vec(pb.P), pb.p)
        opts: dict[str, Any] = {"print_time": False}
        if solver == "ipopt":
            opts["ipopt"] = {"print_level": 0, "sb": "yes", "tol": tolerance, "max_iter": max_iterations}
        else:
            opts.update({"qpsol": "qrqp", "qpsol_options": {"print_iter": False, "print_header": False,
                                                            "error_on_fail": False},
                         "hess_lag": self._gauss_newton_hessian(w, p), "print_header": False,
                         "print_iteration": False, "print_status": False, "tol_du": tolerance,
                         "tol_pr": tolerance, "max_iter": max_iterations, "error_on_fail": False})
        return ca.nlpsol("horizon_nlp", solver, {"x": w, "p": p, "f": pb.J}, opts)

    def _gauss_newton_hessian(self, w: ca.SX, p: ca.SX) -> ca.Function:
        """``hess_lag(x, p, lam_f, lam_g)``: ``lam_f`` times the Gauss-Newton Hessian of ``J``.

        ``J`` is a weighted sum of squares of ``x_k - x_des`` and ``u_k - u_des``; dropping the
        second derivatives of the Heun states leaves ``sum_k 2 w_k Jx_k' Q Jx_k + Jx_N' (P + P')
        Jx_N + 2 h R`` with ``Jx_k = dx_k/dU`` and trapezoid weights ``w_k``.
        """
        pb = self.problem
        H = 2.0 * pb.h * ca.SX(ca.kron(ca.DM.eye(pb.N), ca.DM(pb.R)))
        for k, xk in enumerate(pb.X[1:], start=1):
            Jx = ca.jacobian(xk, w)
            weight = ca.DM(pb.Q) * (pb.h if k < pb.N else 0.5 * pb.h)
            H += 2.0 * ca.mtimes([Jx.T, weight, Jx])
        Jx = ca.jacobian(pb.X[-1], w)
        H += ca.mtimes([Jx.T, pb.P + pb.P.T, Jx])
        lam_f, lam_g = ca.SX.sym("lam_f"), ca.SX.sym("lam_g", 0)
        H = ca.densify(lam_f * H)
        return ca.Function("gauss_newton_hessian", [w, p, lam_f, lam_g], [H],
                           ["x", "p", "lam_f", "lam_g"], ["hess_gamma_x_x"])

    def solve(self, x0: np.ndarray, target: Target, U0: np.ndarray) -> Solution:
        """Solve from the initial guess ``U0`` (projected onto the box)."""
        pb = self.problem
        w0 = np.clip(np.asarray(U0, dtype=np.float64).reshape(pb.nu, pb.N), self.u_lb[:, None], self.u_ub[:, None])
        p = np.concatenate([x0, target.x_des, target.u_des, target.P.ravel(order="F"), self.params])
        res = self._nlp(x0=w0.ravel(order="F"), p=p, lbx=self._lbx, ubx=self._ubx)
        stats = self._nlp.stats()
        U = np.array(res["x"]).reshape(pb.nu, pb.N, order="F")
        return Solution(np.clip(U, self.u_lb[:, None], self.u_ub[:, None]), float(res["f"]),
                        int(stats.get("iter_count", -1)), bool(stats.get("success", False)))
