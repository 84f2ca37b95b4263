"""Gradient-projection NMPC of FES (seed 000 ch. 4) and the shared solver core.

The solver: the costate (adjoint) gradient against finite differences of the discretized cost,
the Riccati terminal weight (4.12), the casadi NLP solvers against the gradient projection on the
same problem, the box (4.11). The controller: the ch. 4 step (4.17) with the exact model on the
three participants of Table 2.1 (acceptance: steady-state RMSE < 2 deg over 10-30 s), setpoint
changes (Fig. 4.3), model mismatch, the observers, and that the true hidden states are never read.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np
import pytest

import fes_gym  # noqa: F401  (registers the ids)
from baselines import make_policy
from baselines._gradient_projection import (
    GradientProjectionSolver,
    HorizonProblem,
    ShootingNLPSolver,
    Target,
    care_terminal_weight,
)
from baselines.nmpc import CH4_Q, CH4_R, CH6_Q, CH6_R_DCA, CH6_R_FES, horizon_problem
from fes_gym.plants import KneePlant
from fes_gym.plants.knee import FATIGUE_ON

FES, HYBRID = "fes_gym/KneeFES-v0", "fes_gym/KneeHybrid-v0"
P1, SCI = "kirsch2016/P1", "kirsch2016/SCI"
DEG40 = math.radians(40.0)
FORMS = {  # prediction form -> (subject, Q, R, input box)
    "fes": (P1, CH4_Q, CH4_R, ([0.0], [1.0])),
    "fes_fatigue": (SCI, CH6_Q, CH6_R_FES, ([0.0], [1.0])),
    "hybrid": (SCI, CH6_Q, CH6_R_DCA, ([-54.0, 0.0], [54.0, 1.0])),
}


def problem_for(form: str) -> tuple[HorizonProblem, np.ndarray, KneePlant]:
    subject, Q, R, _ = FORMS[form]
    model = KneePlant(subject)
    p = model.p.copy()
    p[FATIGUE_ON] = 1.0
    return horizon_problem(model, form, np.diag(np.atleast_1d(Q)), np.diag(np.atleast_1d(R)), 50, 0.01), p, model


def target_40deg(form: str, pb: HorizonProblem, p: np.ndarray, model: KneePlant) -> Target:
    if form == "hybrid":
        u, i = model.equilibrium_input(DEG40, fes_share=0.5)
        return pb.target([DEG40, 0.0, u, 1.0], [model.K_m * i, u], p)
    u, _ = model.equilibrium_input(DEG40)
    return pb.target([DEG40, 0.0, u] + ([1.0] if form == "fes_fatigue" else []), [u], p)


def transient_state(form: str) -> np.ndarray:
    """A state on the way up to 40 deg: 10 deg, rising, partly activated."""
    x = [math.radians(10.0), 1.0, 0.05]
    return np.array(x if form == "fes" else x + [0.95])


def run_episode(env_id: str, subject: str, task: str, policy: str, model: Any = None,
                info_filter: Any = None, env_kwargs: Any = None, **config: Any) -> dict[str, np.ndarray]:
    """Closed loop; returns time, angle, error, applied inputs and the policy."""
    env = gym.make(env_id, subject=subject, task=task, **(env_kwargs or {}))
    pol = make_policy(policy, **config)
    obs, info = env.reset(seed=0)
    pol.reset(env.unwrapped.description, model if model is not None else KneePlant(subject))
    rows = []
    done = False
    while not done:
        action = pol.act(obs, info_filter(info) if info_filter else info)
        obs, _, terminated, truncated, info = env.step(action)
        rows.append((info["time"], info["angle"], info["error"], info["stimulation"], info["motor_current"],
                     info["activation"], info["fatigue"]))
        assert not terminated, info.get("termination_reason")
        done = truncated
    out = dict(zip(("t", "theta", "error", "stim", "current", "a", "mu"), np.array(rows).T))
    out["policy"] = pol
    return out


def ss_rmse_deg(run: dict, window: tuple[float, float]) -> float:
    m = (run["t"] >= window[0]) & (run["t"] < window[1])  # half-open: a setpoint switch at the end is not in
    return math.degrees(float(np.sqrt(np.mean(run["error"][m] ** 2))))


# --- the solver core ------------------------------------------------------------------------------
@pytest.mark.parametrize("form", sorted(FORMS))
def test_adjoint_gradient_matches_finite_differences(form):
    pb, p, model = problem_for(form)
    tg = target_40deg(form, pb, p, model)
    lb, ub = (np.array(b) for b in FORMS[form][3])
    rng = np.random.default_rng(3)
    U = lb[:, None] + (ub - lb)[:, None] * rng.uniform(0.1, 0.9, (pb.nu, pb.N))
    x0 = transient_state(form)
    J, G = pb.cost_and_gradient(U, x0, tg, p)
    G_fd = np.zeros_like(U)
    for i in range(pb.nu):
        eps = 1e-6 * (ub[i] - lb[i])
        for k in range(pb.N):
            Up, Um = U.copy(), U.copy()
            Up[i, k] += eps
            Um[i, k] -= eps
            G_fd[i, k] = (pb.cost(Up, x0, tg, p) - pb.cost(Um, x0, tg, p)) / (2 * eps)
    assert J > 0
    assert np.max(np.abs(G - G_fd)) <= 1e-6 * np.max(np.abs(G_fd))
    # The gradient is not trivially small: the cost does depend on every input.
    assert np.all(np.abs(G_fd).max(axis=0) > 0)


@pytest.mark.parametrize("form", sorted(FORMS))
def test_riccati_terminal_weight(form):
    pb, p, model = problem_for(form)
    tg = target_40deg(form, pb, p, model)
    A, B = pb.linearize(tg.x_des, tg.u_des, p)
    P = tg.P
    residual = P @ A + A.T @ P - P @ B @ np.linalg.solve(pb.R, B.T @ P) + pb.Q
    assert np.allclose(P, P.T)
    assert np.linalg.eigvalsh(P).min() > 0
    assert np.max(np.abs(residual)) <= 1e-8 * np.max(np.abs(pb.Q))
    # The closed loop of the linearization under the LQR gain is stable (P is the stabilizing root).
    K = np.linalg.solve(pb.R, B.T @ P)
    assert np.linalg.eigvals(A - B @ K).real.max() < 0
    # Input matrix of (4.13)/(6.12): 1/T_a on the activation, alpha = 1/J on the motor torque.
    T_a, alpha = model.subject["T_a"], model.subject["alpha"]
    assert B[2, -1] == pytest.approx(1.0 / T_a)
    if form == "hybrid":
        assert B[1, 0] == pytest.approx(alpha)


def test_riccati_matches_a_hand_computed_lqr():
    """Scalar check of :func:`care_terminal_weight`: x_dot = a x + b u gives P = (a + sqrt(a^2 + b^2 q / r)) r / b^2."""
    a, b, q, r = -2.0, 3.0, 5.0, 0.5
    P = care_terminal_weight(np.array([[a]]), np.array([[b]]), np.array([[q]]), np.array([[r]]))
    assert P[0, 0] == pytest.approx((a + math.sqrt(a * a + b * b * q / r)) * r / (b * b), rel=1e-12)


@pytest.mark.parametrize("form", ["fes", "hybrid"])
def test_casadi_solvers_reach_the_gradient_projection_optimum(form):
    pb, p, model = problem_for(form)
    tg = target_40deg(form, pb, p, model)
    lb, ub = FORMS[form][3]
    x0 = transient_state(form)
    U0 = np.repeat(tg.u_des[:, None], pb.N, axis=1)
    gp = GradientProjectionSolver(pb, p, lb, ub, max_iterations=400, tolerance=0.0)
    J_gp = pb.cost(gp.solve(x0, tg, U0).U, x0, tg, p)
    J_start = pb.cost(U0, x0, tg, p)
    for solver in ShootingNLPSolver.SOLVERS:
        sol = ShootingNLPSolver(pb, p, lb, ub, solver=solver).solve(x0, tg, U0)
        J_nlp = pb.cost(sol.U, x0, tg, p)
        assert sol.converged
        assert J_nlp == pytest.approx(sol.cost, rel=1e-6)  # (ipopt relaxes bounds by ~1e-8; U is clipped)
        assert J_nlp <= J_gp * (1 + 1e-6)  # the NLP solvers are at least as good ...
        assert J_gp <= J_nlp * (1 + 1e-3)  # ... and the gradient method reaches their optimum
    assert J_gp < 0.8 * J_start


def test_gradient_projection_keeps_the_box_and_reaches_both_bounds():
    """From rest the stimulation saturates at 1; from 60 deg, fully activated, it is cut to 0 (4.11)."""
    pb, p, model = problem_for("fes")
    tg = target_40deg("fes", pb, p, model)
    for x0, bound in (([math.radians(-18.0), 0.0, tg.x_des[2]], 1.0), ([math.radians(60.0), 0.0, 1.0], 0.0)):
        gp = GradientProjectionSolver(pb, p, [0.0], [1.0], max_iterations=100)
        sol = gp.solve(np.array(x0), tg, np.full((1, pb.N), 0.5))
        assert sol.converged
        assert sol.U.min() >= 0.0 and sol.U.max() <= 1.0
        assert np.all(sol.U[0, :8] == bound)


def test_stationary_point_at_a_bound_keeps_the_step_interval():
    """All inputs pressed against the lower bound: converged at once, line-search interval unchanged."""
    pb, p, model = problem_for("fes")
    tg = pb.target([math.radians(-30.0), 0.0, 0.0], [0.0], p)  # below rest: the muscle cannot pull there
    gp = GradientProjectionSolver(pb, p, [0.0], [1.0], max_iterations=10)
    sol = gp.solve(np.array([model.equilibrium_angle(), 0.0, 0.0]), tg, np.zeros((1, pb.N)))
    assert sol.converged and sol.iterations == 1
    assert np.all(sol.U == 0.0)
    assert gp.step == gp.step_init


# --- the controller on the ch. 4 tasks ------------------------------------------------------------
@pytest.mark.parametrize("subject", ["kirsch2016/P1", "kirsch2016/P2", "kirsch2016/P3"])
def test_ch4_step_exact_model_steady_state_error(subject):
    """Acceptance: exact model, no fatigue in the plant, SS-RMSE (10-30 s) < 2 deg (Table 4.1 reports
    0.84-1.71 deg in experiments)."""
    run = run_episode(FES, subject, "ch4_step", "nmpc", env_kwargs={"fatigue": False})
    assert ss_rmse_deg(run, (10.0, 30.0)) < 2.0
    assert abs(math.degrees(run["theta"][-1]) - 40.0) < 1.0
    assert run["stim"].min() >= 0.0 and run["stim"].max() <= 1.0
    solve_ms = run["policy"].stats["solve_ms"]
    assert len(solve_ms) == len(run["t"]) and min(solve_ms) > 0
    assert max(run["policy"].stats["iterations"]) <= 5


def test_ch4_setpoints_recompute_the_terminal_weight_per_setpoint():
    run = run_episode(FES, P1, "ch4_setpoints", "nmpc", env_kwargs={"fatigue": False})
    for window in ((10.0, 15.0), (20.0, 25.0), (30.0, 35.0)):
        assert ss_rmse_deg(run, window) < 2.0
    targets = run["policy"]._targets
    assert sorted(round(math.degrees(k)) for k in targets) == [0, 20, 40, 60]
    Ps = [t.P for t in targets.values()]
    assert all(not np.allclose(Ps[0], P) for P in Ps[1:])


def test_ch4_step_with_a_mismatched_model_still_regulates():
    """The P1 plant controlled with P2's model: a steady-state offset, but the knee is held near 40 deg."""
    exact = run_episode(FES, P1, "ch4_step", "nmpc", env_kwargs={"fatigue": False})
    mismatch = run_episode(FES, P1, "ch4_step", "nmpc", model=KneePlant("kirsch2016/P2"),
                           env_kwargs={"fatigue": False})
    assert ss_rmse_deg(exact, (10, 30)) < ss_rmse_deg(mismatch, (10, 30)) < 10.0


def test_casadi_nmpc_closed_loop_matches_gradient_projection():
    gp = run_episode(FES, P1, "ch4_step", "nmpc", env_kwargs={"fatigue": False, "duration": 8.0})
    nlp = run_episode(FES, P1, "ch4_step", "nmpc_casadi", env_kwargs={"fatigue": False, "duration": 8.0})
    assert np.max(np.abs(np.degrees(gp["theta"] - nlp["theta"]))) < 0.1
    assert len(nlp["policy"].stats["solve_ms"]) == len(nlp["t"])


# --- observers and the information the controllers use ---------------------------------------------
class _MeasuredOnly(Mapping):
    """An info dict that refuses the plant's hidden states."""

    HIDDEN = ("activation", "fatigue")

    def __init__(self, info: Mapping) -> None:
        self._info = info

    def __getitem__(self, key: str) -> Any:
        if key in self.HIDDEN:
            raise AssertionError(f"controller read info[{key!r}]")
        return self._info[key]

    def __iter__(self):
        return (k for k in self._info if k not in self.HIDDEN)

    def __len__(self) -> int:
        return len(self._info) - len(self.HIDDEN)


@pytest.mark.parametrize("env_id,policy,config", [
    (FES, "nmpc", {}), (FES, "nmpc", {"fatigue_model": True}), (FES, "nmpc_casadi", {}),
    (HYBRID, "dca", {}), (HYBRID, "dca_casadi", {}),
])
def test_controllers_estimate_the_hidden_states(env_id, policy, config):
    subject = SCI if env_id == HYBRID or config else P1
    task = "ch6_step" if subject == SCI else "ch4_step"
    run = run_episode(env_id, subject, task, policy, info_filter=_MeasuredOnly,
                      env_kwargs={"duration": 2.5}, **config)
    pol = run["policy"]
    # Exact model: the open-loop activation and fatigue observers track the plant's hidden states.
    assert pol.last_state[2] == pytest.approx(run["a"][-2], abs=1e-6)
    if pol.form != "fes":
        assert pol.last_state[3] == pytest.approx(run["mu"][-2], abs=1e-6)


def test_fes_nmpc_on_the_hybrid_env_leaves_the_motor_off():
    run = run_episode(HYBRID, SCI, "ch6_step", "nmpc", env_kwargs={"duration": 3.0}, fatigue_model=True)
    assert np.all(run["current"] == 0.0)
    assert run["stim"].max() > 0.1


@pytest.mark.parametrize("policy,config,field", [
    ("nmpc", {"horizon": 0.0}, "horizon"),
    ("nmpc", {"Q": [1.0, 2.0]}, "Q"),
    ("nmpc", {"Q": [1.0, -2.0, 1.0]}, "Q"),
    ("nmpc", {"R": 0.0}, "R"),
    ("nmpc", {"fatigue_model": True, "Q": [10.0, 5.0, 1.0]}, "Q"),
    ("nmpc", {"max_iterations": 0}, "max_iterations"),
    ("nmpc", {"tolerance": -1.0}, "tolerance"),
    ("nmpc", {"step_init": 0.0}, "step_init"),
    ("nmpc_casadi", {"solver": "bonmin"}, "solver"),
    ("nmpc_casadi", {"max_iterations": 0}, "max_iterations"),
])
def test_bad_configuration_names_the_field(policy, config, field):
    with pytest.raises(ValueError, match=field):
        make_policy(policy, **config)
