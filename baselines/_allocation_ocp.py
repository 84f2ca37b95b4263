"""The full-horizon FES/motor allocation problem of the knee and its ipopt solve (issue 10).

Direct multiple shooting over ``N`` intervals of length ``T / N`` with the plant's own RK4
(:func:`fes_gym.plants.knee.make_knee_rk4`, ``m = substeps`` steps of ``h = T / (N m)`` per
interval), piecewise-constant stimulation ``u`` and motor current ``i``; ``j`` runs over the RK4
substep boundaries::

    min   w_motor * sum_j s_j + w_stimulation * sum_k u_k^2 T/N + w_smooth * sum_k ((u_k - u_{k-1})^2 + ((i_k - i_{k-1}) / i_max)^2)
    s.t.  x_{k+1} = RK4^m(x_k, u_k, i_k),  x_0 = the episode's initial state
          s_j >= R i^2 h + K_m i (theta_{j+1} - theta_j),  s_j >= 0            (motor energy, J)
          |r(t_j) - theta_j| <= bound  for t_j >= rise_s                        (tracking)
          mu_N >= reserve                                                       (optional)
          0 <= u_k <= max_stimulation,  |i_k| <= i_max

``s_j`` is the substep's electrical energy ``int (R i^2 + K_m i theta_dot) dt`` (exact for a
constant current) with regeneration not credited, as the harness's ``motor_energy_J`` counts it.
The bound holds at every substep boundary: held only at the interval nodes, the optimum swings
through it between them. The solution is the optimum for the *known* plant, subject, task and
initial state: an upper bound on what any real controller can reach (an oracle), not a controller.

Solves are deterministic and cached by problem (in memory, and on disk under ``cache_dir``).
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from fes_gym.physiology import CASADI, MATH
from fes_gym.plants.knee import ALPHA, FATIGUE_ON, K_M, make_knee_rhs, make_knee_rk4

SOLVER_VERSION = 2
"""Part of every cache key: bump when the formulation changes so stale solves are not reused."""


@dataclass(frozen=True)
class AllocationProblem:
    """One allocation problem, hashable so that equal problems share one solve.

    Attributes:
        params: the plant's parameter vector (:func:`fes_gym.plants.knee.knee_parameter_vector`).
        form: the muscle form of the subject.
        x0: initial state ``[theta, theta_dot, a, mu]``.
        reference_rad: ``theta`` reference at the ``N * substeps + 1`` RK4 substep boundaries.
        duration_s: horizon ``T``.
        substeps: RK4 steps per interval.
        i_max_A: motor current limit.
        motor_resistance_ohm: winding resistance ``R``.
        bound_rad: tracking bound after the rise.
        rise_s: time after which the bound holds.
        reserve: final fatigue reserve ``mu_N >= reserve`` (``None``: free).
        w_motor: weight per J of motor energy.
        w_stimulation: weight on ``sum u^2 dt`` (s).
        w_smooth: weight on the input increments (regularization; 0 for the bare energy optimum).
        max_stimulation: upper bound of ``u`` (0: the motor-only optimum).
    """

    params: tuple[float, ...]
    form: str
    x0: tuple[float, float, float, float]
    reference_rad: tuple[float, ...]
    duration_s: float
    substeps: int
    i_max_A: float
    motor_resistance_ohm: float
    bound_rad: float
    rise_s: float
    reserve: float | None
    w_motor: float = 1.0
    w_stimulation: float = 0.0
    w_smooth: float = 1e-4
    max_stimulation: float = 1.0

    @property
    def intervals(self) -> int:
        return (len(self.reference_rad) - 1) // self.substeps

    def key(self) -> str:
        """A stable digest of the problem (the disk cache's file name)."""
        text = json.dumps({"version": SOLVER_VERSION, **asdict(self)}, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:32]


@dataclass(frozen=True)
class AllocationPlan:
    """The solved open-loop plan: inputs per interval and the predicted states at the boundaries."""

    times_s: np.ndarray          # (N + 1,)
    stimulation: np.ndarray      # (N,)
    motor_current_A: np.ndarray  # (N,)
    states: np.ndarray           # (N + 1, 4)
    motor_energy_J: float        # sum_k s_k of the plan
    success: bool
    status: str
    iterations: int


TOLERANCE = 1e-6
"""ipopt's convergence tolerance."""
MAX_ITERATIONS = 3000

_MEMORY: dict[AllocationProblem, AllocationPlan] = {}


def solve_allocation(problem: AllocationProblem, cache_dir: str | Path | None = None) -> AllocationPlan:
    """The optimal plan for ``problem``, from the cache where it was solved before."""
    if problem in _MEMORY:
        return _MEMORY[problem]
    path = Path(cache_dir) / f"{problem.key()}.npz" if cache_dir is not None else None
    if path is not None and path.exists():
        plan = _load(path)
    else:
        plan = _solve(problem)
        if path is not None:
            _save(path, plan)
    _MEMORY[problem] = plan
    return plan


def clear_memory_cache() -> None:
    """Forget the in-memory solves (the disk cache stays)."""
    _MEMORY.clear()


def _save(path: Path, plan: AllocationPlan) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp.npz")
    np.savez(tmp, times_s=plan.times_s, stimulation=plan.stimulation, motor_current_A=plan.motor_current_A,
             states=plan.states, motor_energy_J=plan.motor_energy_J, success=plan.success,
             status=plan.status, iterations=plan.iterations)
    tmp.replace(path)


def _load(path: Path) -> AllocationPlan:
    with np.load(path) as z:
        return AllocationPlan(times_s=z["times_s"], stimulation=z["stimulation"],
                              motor_current_A=z["motor_current_A"], states=z["states"],
                              motor_energy_J=float(z["motor_energy_J"]), success=bool(z["success"]),
                              status=str(z["status"]), iterations=int(z["iterations"]))


def _interval_map(problem: AllocationProblem) -> ca.Function:
    """``F(x, [u, i]) -> (x_next, theta after each RK4 substep)``, mapped over all intervals."""
    x, w = ca.SX.sym("x", 4), ca.SX.sym("w", 2)
    step = make_knee_rk4(make_knee_rhs(CASADI, problem.form))
    p = ca.DM(problem.params)
    h = problem.duration_s / problem.intervals / problem.substeps
    state, angles = tuple(x[j] for j in range(4)), []
    for _ in range(problem.substeps):
        state = step(*state, w[0], w[1], 0.0, p, h, 1)
        angles.append(state[0])
    f = ca.Function("interval", [x, w], [ca.vertcat(*state), ca.vertcat(*angles)])
    return f.map(problem.intervals, "serial")


def _initial_guess(problem: AllocationProblem) -> tuple[np.ndarray, np.ndarray]:
    """Motor only on the reference: the angle on it, the holding current, a rested muscle."""
    n = problem.intervals
    theta = np.asarray(problem.reference_rad, dtype=float)[::problem.substeps].copy()
    theta[0] = problem.x0[0]
    X = np.zeros((4, n + 1))
    X[0] = theta
    X[3] = problem.x0[3]
    X[:, 0] = problem.x0
    rhs = make_knee_rhs(MATH, problem.form)
    # the static torque that holds theta: minus the passive and gravity acceleration over alpha
    hold = np.array([-rhs(float(th), 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, problem.params)[1] for th in theta[1:]])
    hold /= problem.params[ALPHA] * problem.params[K_M]
    W = np.vstack([np.zeros(n), np.clip(hold, -problem.i_max_A, problem.i_max_A)])
    return X, W


def _solve(problem: AllocationProblem) -> AllocationPlan:
    n, dt = problem.intervals, problem.duration_s / problem.intervals
    K_m, R = problem.params[K_M], problem.motor_resistance_ohm
    opti = ca.Opti()
    X = opti.variable(4, n + 1)
    W = opti.variable(2, n)   # [u; i]
    F = _interval_map(problem)
    X_next, TH = F(X[:, :-1], W)  # TH: (substeps, n), theta after each substep
    opti.subject_to(X[:, 1:] == X_next)
    opti.subject_to(X[:, 0] == ca.DM(problem.x0))
    opti.subject_to(opti.bounded(0.0, W[0, :], problem.max_stimulation))
    opti.subject_to(opti.bounded(-problem.i_max_A, W[1, :], problem.i_max_A))
    # motor energy per substep: int (R i^2 + K_m i theta_dot) dt over it, positive part
    m = problem.substeps
    theta = ca.vertcat(X[0, :-1], TH)  # (m + 1, n): theta at the substep boundaries
    i_rows = ca.repmat(W[1, :], m, 1)
    S = opti.variable(m, n)
    power = R * i_rows * i_rows * (dt / m) + K_m * i_rows * (theta[1:, :] - theta[:-1, :])
    opti.subject_to(ca.vec(S) >= ca.vec(power))  # vec: Opti reads a matrix >= as a matrix inequality
    opti.subject_to(ca.vec(S) >= 0)
    # tracking at every substep boundary after the rise (a bound at the nodes alone is met by
    # swinging through it between them)
    times = np.linspace(0.0, problem.duration_s, n + 1)
    fine_t = np.linspace(0.0, problem.duration_s, n * m + 1)[1:].reshape(n, m).T  # (m, n)
    fine_r = np.asarray(problem.reference_rad, dtype=float)[1:].reshape(n, m).T
    mask = fine_t >= problem.rise_s - 1e-9
    if mask.any():
        flat = np.flatnonzero(mask.ravel(order="F"))  # casadi is column-major
        e = ca.DM(fine_r.ravel(order="F")[flat]) - ca.reshape(TH, -1, 1)[flat.tolist()]
        opti.subject_to(opti.bounded(-problem.bound_rad, e, problem.bound_rad))
    if problem.reserve is not None and problem.params[FATIGUE_ON]:
        opti.subject_to(X[3, n] >= problem.reserve)
    cost = problem.w_motor * ca.sum1(ca.sum2(S))
    if problem.w_stimulation:
        cost += problem.w_stimulation * dt * ca.sumsqr(W[0, :])
    if problem.w_smooth:
        cost += problem.w_smooth * (ca.sumsqr(ca.diff(W[0, :], 1, 1))
                                    + ca.sumsqr(ca.diff(W[1, :], 1, 1)) / problem.i_max_A ** 2)
    opti.minimize(cost)
    X0, W0 = _initial_guess(problem)
    opti.set_initial(X, X0)
    opti.set_initial(W, W0)
    opti.set_initial(S, 0.0)
    opti.solver("ipopt", {"expand": True, "print_time": False, "show_eval_warnings": False},
                {"print_level": 0, "sb": "yes", "tol": TOLERANCE, "max_iter": MAX_ITERATIONS, "mu_strategy": "adaptive"})
    try:
        sol = opti.solve()
        success = True
        getter = sol.value
    except RuntimeError:
        success = False
        getter = opti.debug.value
    stats = opti.stats()
    Xv = np.asarray(getter(X), dtype=float).reshape(4, n + 1)
    Wv = np.asarray(getter(W), dtype=float).reshape(2, n)
    Sv = np.asarray(getter(S), dtype=float)
    return AllocationPlan(times_s=times, stimulation=Wv[0], motor_current_A=Wv[1], states=Xv.T,
                          motor_energy_J=float(Sv.sum()), success=success,
                          status=str(stats.get("return_status", "")), iterations=int(stats.get("iter_count", -1)))


def reference_at(reference: object, times_s: np.ndarray) -> tuple[float, ...]:
    """The ``theta`` reference of a :class:`~fes_gym.tasks.references.Reference` at ``times_s``."""
    r = reference(np.asarray(times_s, dtype=float))  # type: ignore[operator]  # a Reference is callable
    return tuple(float(v) for v in np.asarray(r[0], dtype=float))
