"""Dynamic control allocation of the hybrid knee by NMPC (seed 000 ch. 6.2-6.3).

The target of (6.11) (50/50 split, extension-positive motor torque, ``mu_des = 1``), the Riccati
weight at that point (compare 6.13), the motor box, the casadi solver against the gradient
projection, and the ch. 6.3 comparison on the SCI subject: DCA holds 40 deg with the muscle
fatiguing to about 0.5, the FES-only NMPC (fatigue in its model, ``R = 20``) loses the knee as the
muscle fatigues (text: 5.28 vs 28.7 deg SS-RMSE over 5-60 s; acceptance: DCA at least 3x better).
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from test_nmpc import FES, HYBRID, SCI, run_episode, ss_rmse_deg

from baselines import make_policy
from baselines._gradient_projection import GradientProjectionSolver, ShootingNLPSolver
from fes_gym.plants import KneePlant

DEG40 = math.radians(40.0)


def reset_dca(policy: str = "dca", env_kwargs: dict | None = None, **config):
    env = gym.make(HYBRID, subject=SCI, task="ch6_step", **(env_kwargs or {}))
    pol = make_policy(policy, **config)
    env.reset(seed=0)
    pol.reset(env.unwrapped.description, KneePlant(SCI))
    return env, pol


def test_dca_target_splits_the_holding_torque():
    _, pol = reset_dca()
    model = pol.model
    tg = pol.target(DEG40)
    tau_m, stim = tg.u_des
    hold = model.holding_torque(DEG40)
    assert tau_m == pytest.approx(0.5 * hold)  # ~ +10 N m: (6.11) prints -10 N m with the wrong sign
    assert tau_m > 0
    assert stim * model.fes_gain(DEG40) == pytest.approx(0.5 * hold)
    assert stim == pytest.approx(0.083, abs=1e-3)  # (6.11)
    assert list(tg.x_des) == pytest.approx([DEG40, 0.0, stim, 1.0])  # mu_des = 1, not the printed 0
    # The Riccati weight at the 50/50 point is close to (6.13) on the diagonal.
    assert np.diag(tg.P) == pytest.approx([65.5, 0.162, 1.20, 424.0], rel=0.25)


def test_dca_falls_back_to_the_motor_limit():
    """With i_max = 1 A the motor cannot give half of ~20 N m: it gives K_m i_max, FES the rest."""
    _, pol = reset_dca(env_kwargs={"i_max": 1.0})
    model = pol.model
    tau_m, stim = pol.target(DEG40).u_des
    assert tau_m == pytest.approx(model.K_m * 1.0, rel=1e-6)
    assert tau_m + stim * model.fes_gain(DEG40) == pytest.approx(model.holding_torque(DEG40))


def test_dca_respects_the_motor_box():
    run = run_episode(HYBRID, SCI, "ch6_step", "dca", env_kwargs={"i_max": 1.0, "duration": 6.0})
    pol = run["policy"]
    tau_max = pol.model.K_m * 1.0
    U = pol.last_solution.U
    assert np.abs(U[0]).max() <= tau_max and U[1].min() >= 0.0 and U[1].max() <= 1.0
    assert np.abs(run["current"]).max() == pytest.approx(1.0)  # the bound is reached and not passed
    assert np.abs(run["current"]).max() <= 1.0


def test_dca_casadi_solver_matches_gradient_projection_on_the_same_problem():
    _, pol = reset_dca()
    pb, p = pol._problem, pol._params
    lb, ub = pol._solver.u_lb, pol._solver.u_ub
    tg = pol.target(DEG40)
    x0 = np.array([math.radians(25.0), 2.0, 0.1, 0.9])
    U0 = np.repeat(tg.u_des[:, None], pb.N, axis=1)
    J_gp = pb.cost(GradientProjectionSolver(pb, p, lb, ub, max_iterations=300, tolerance=0.0).solve(x0, tg, U0).U,
                   x0, tg, p)
    sol = ShootingNLPSolver(pb, p, lb, ub, solver="sqpmethod").solve(x0, tg, U0)
    J_nlp = pb.cost(sol.U, x0, tg, p)
    assert sol.converged
    assert J_nlp <= J_gp * (1 + 1e-6) and J_gp <= J_nlp * (1 + 1e-3)


def test_dca_vs_fes_only_nmpc_ch6_step_60_s():
    """Acceptance (ch. 6.3, Figs. 6.2-6.3): DCA SS-RMSE (5-60 s) at least 3x below FES-only NMPC (~7 s)."""
    dca = run_episode(HYBRID, SCI, "ch6_step", "dca")
    fes = run_episode(FES, SCI, "ch6_step", "nmpc", fatigue_model=True)
    e_dca, e_fes = ss_rmse_deg(dca, (5.0, 60.0)), ss_rmse_deg(fes, (5.0, 60.0))
    assert e_dca < 8.0  # text: 5.28 deg
    assert 3.0 * e_dca <= e_fes  # text: 28.7 deg
    assert dca["mu"][-1] > 0.4  # text: mu barely drops below 0.5
    assert fes["mu"][-1] < 0.2  # text: mu approaches 0 around 40 s
    # Both actuators work: the motor carries about half of the holding torque.
    model = dca["policy"].model
    assert 0.3 < dca["current"][-1] * model.K_m / model.holding_torque(DEG40) < 0.7


def test_dca_needs_the_hybrid_env():
    env = gym.make(FES, subject=SCI, task="ch6_step")
    env.reset(seed=0)
    for name in ("dca", "dca_casadi"):
        with pytest.raises(ValueError, match="KneeHybrid"):
            make_policy(name).reset(env.unwrapped.description, KneePlant(SCI))


@pytest.mark.parametrize("name", ["dca", "dca_casadi"])
def test_dca_bad_fes_share(name):
    with pytest.raises(ValueError, match="fes_share"):
        make_policy(name, fes_share=1.5)
