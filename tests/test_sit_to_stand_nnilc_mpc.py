"""NNILC with the MPC allocation (seed 002 ch. 5) on the sit-to-stand envs.

The 4-iteration runs of ``sts_a`` on S1, S2 and S3 take about 40 s each: ``pytest -m slow
tests/test_sit_to_stand_nnilc_mpc.py``.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from baselines import make_policy
from baselines._gradient_projection import Target
from fes_gym.evaluation.metric_common import MetricParams
from fes_gym.evaluation.runner import run_episode
from fes_gym.evaluation.sit_to_stand_metrics import hip_rmse_per_trial_deg, knee_rmse_per_trial_deg

SHORT = {"trial_s": 3.0, "iterations": 2, "start_s": 0.0, "rise_s": 2.0, "ss_window": (2.5, 3.0)}


def test_allocation_keeps_the_bounds_reports_its_solve_time_and_tracks_fatigue():
    env = gym.make("fes_gym/SitToStand-v0", task=SHORT)
    policy = make_policy("nnilc_mpc")
    traj, _ = run_episode(env, policy, seed=0)
    stim = 0.5 * (np.asarray(traj["action"])[:, :2] + 1.0)
    assert np.all((stim >= 0.0) & (stim <= 1.0)) and stim.max() > 0.1  # u_F in [0, 1] (eq. 5.22), used
    solve = np.asarray(traj["solve_ms"])
    assert solve.size > 0 and np.all(solve > 0.0)
    estimate = np.asarray(policy.stats["fatigue_estimate"])
    true = np.asarray(traj["fatigue"])[:-1]  # the state each decision saw
    assert np.max(np.abs(estimate - true)) < 1e-3  # the observer follows the plant's fatigue
    assert true[-1].max() < 1.0  # the quadriceps did fatigue


def test_the_fes_share_falls_as_the_estimated_fatigue_falls():
    env = gym.make("fes_gym/SitToStand-v0", task=SHORT)
    policy = make_policy("nnilc_mpc", max_iterations=50)
    env.reset(seed=0)
    policy.reset(env.unwrapped.description)
    psi, demand, shares = 40.0, 20.0, []
    for mu in (1.0, 0.7, 0.4):
        a_des = demand / (psi * mu * (1.0 + policy.w / (mu + policy.eps)))
        target = Target(np.array([a_des, mu]), np.array([a_des]), np.zeros((2, 2)))
        sol = policy._solvers[0].solve(np.array([a_des, mu]), target, np.full((1, policy._problem.N), a_des))
        u0 = float(sol.U[0, 0])
        assert u0 == pytest.approx(a_des, rel=0.05)  # at the optimum the activation is held
        shares.append(psi * u0 * mu / demand)
    np.testing.assert_allclose(shares, [(m + 0.05) / (m + 1.05) for m in (1.0, 0.7, 0.4)], rtol=0.05)
    assert shares[0] > shares[1] > shares[2]


def test_bad_settings_are_refused():
    for kwargs, field in (({"horizon_s": 0.0}, "horizon_s"), ({"w": -1.0}, "w"), ({"max_iterations": 0}, "max_iterations")):
        with pytest.raises(ValueError, match=field):
            make_policy("nnilc_mpc", **kwargs)


@pytest.mark.slow
@pytest.mark.parametrize("subject", ["S1", "S2", "S3"])
def test_four_iterations_reduce_the_tracking_error(subject):
    env = gym.make("fes_gym/SitToStand-v0", task="sts_a", subject=f"molazadeh2020/{subject}")
    traj, _ = run_episode(env, make_policy("nnilc_mpc"), seed=0)
    assert not traj["terminated"]
    knee, hip = knee_rmse_per_trial_deg(traj, MetricParams()), hip_rmse_per_trial_deg(traj, MetricParams())
    assert knee[-1] <= 0.5 * knee[0] and hip[-1] <= 0.5 * hip[0], (knee, hip)
    assert np.median(traj["solve_ms"]) < 1.0
