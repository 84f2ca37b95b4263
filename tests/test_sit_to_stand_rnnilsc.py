"""RNNILSC (seed 002 ch. 4) on the sit-to-stand envs: allocation, learning between iterations.

The acceptance runs on S1, S2 and S3 (4 iterations of ``sts_a``, about 30 s each; 12 trials with
the ratio switched between sets, about 100 s each) are slow: ``pytest -m slow
tests/test_sit_to_stand_rnnilsc.py``.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from baselines import make_policy
from fes_gym.errors import ConfigError
from fes_gym.evaluation.metric_common import MetricParams
from fes_gym.evaluation.runner import run_episode
from fes_gym.evaluation.sit_to_stand_metrics import hip_rmse_per_trial_deg, knee_rmse_per_trial_deg

SHORT = {"trial_s": 3.0, "iterations": 3, "start_s": 0.0, "rise_s": 2.0, "ss_window": (2.5, 3.0)}


def _run(env_id: str, task, subject: str | None = None, **policy):
    env = gym.make(env_id, task=task, **({} if subject is None else {"subject": subject}))
    traj, _ = run_episode(env, make_policy("rnnilsc", **policy), seed=0)
    return traj


def test_fixed_ratios_split_the_knee_between_fes_and_motor_and_follow_the_schedule():
    traj = _run("fes_gym/SitToStand-v0", SHORT, iota=[0.3, 0.2, 0.1])
    trial = np.asarray(traj["trial"]).astype(int)[:-1]  # the trial of each step's decision
    iota = np.asarray(traj["stats__iota"])
    np.testing.assert_array_equal(iota, np.array([0.3, 0.2, 0.1])[trial])
    stim = 0.5 * (np.asarray(traj["action"])[:, :2] + 1.0)
    assert np.all((stim >= 0.0) & (stim <= 1.0)) and stim.max() > 0.0  # |u_F| <= 1, and used
    knee_motor = np.asarray(traj["knee_motor_torque_Nm"])[1:]
    assert np.abs(knee_motor).max() > 1.0  # the motor takes varsigma = 1 - iota


def test_without_fes_the_knee_is_all_motor_and_without_knee_motors_all_fes():
    motor = _run("fes_gym/SitToStandMotor-v0", {**SHORT, "iterations": 1})
    assert np.all(np.asarray(motor["stats__iota"]) == 0.0)
    fes = _run("fes_gym/SitToStandFES-v0", {**SHORT, "iterations": 1})
    assert np.all(np.asarray(fes["stats__iota"]) == 1.0)


def test_learning_between_iterations_lowers_the_error_on_a_short_protocol():
    traj = _run("fes_gym/SitToStand-v0", SHORT)
    knee = knee_rmse_per_trial_deg(traj, MetricParams())
    hip = hip_rmse_per_trial_deg(traj, MetricParams())
    assert len(knee) == 3 and knee[-1] < knee[0] and hip[-1] < hip[0], (knee, hip)


def test_bad_ratios_are_refused():
    for bad in (-0.1, 1.5, [0.2, 2.0], "a"):
        with pytest.raises(ValueError, match="iota"):
            make_policy("rnnilsc", iota=bad)


def test_the_trial_ends_standing_in_the_env_and_in_the_policy_reference():
    env = gym.make("fes_gym/SitToStand-v0", task={**SHORT, "iterations": 2})
    policy = make_policy("rnnilsc")
    traj, _ = run_episode(env, policy, seed=0)
    task = env.unwrapped.description.task
    standing = task.trial_reference(np.array([task.trial_s]))[:, 0]
    np.testing.assert_allclose(standing, [task.stand_knee_rad, task.stand_hip_rad])
    np.testing.assert_array_equal(np.asarray(traj["reference"])[-1], standing)  # the episode's last sample
    steps = policy.trial_steps
    np.testing.assert_array_equal(np.asarray(traj["reference"])[steps], task.trial_reference(np.zeros(1))[:, 0])
    assert np.abs(policy._ref_d).max() < 2.0 and np.abs(policy._ref_dd).max() < 10.0  # no wrap at t = trial_s
    action = np.asarray(traj["action"])
    assert np.all(np.abs(action[steps - 2:steps, 2:]) < 0.9)  # no kick at the trial's end


@pytest.mark.slow
@pytest.mark.parametrize("subject", ["S1", "S2", "S3"])
def test_four_iterations_at_0_1_improve_knee_and_hip_by_half(subject):
    """Issue 14 acceptance: iota / varsigma = 0.1 / 0.9, 4 iterations of ``sts_a``, >= 50 % per joint."""
    traj = _run("fes_gym/SitToStand-v0", "sts_a", subject=f"molazadeh2020/{subject}", iota=0.1)
    assert not traj["terminated"]
    for per_trial in (knee_rmse_per_trial_deg(traj, MetricParams()), hip_rmse_per_trial_deg(traj, MetricParams())):
        assert len(per_trial) == 4
        assert per_trial[-1] <= 0.5 * per_trial[0], per_trial


def test_robust_update_options_are_checked():
    for field, bad in (("forgetting", 1.0), ("forgetting", -0.1), ("q_cutoff_hz", -1.0), ("sigma_bound", 0.0),
                       ("sigma_bound", "a")):
        with pytest.raises(ConfigError, match=field):
            make_policy("rnnilsc", **{field: bad})
    env = gym.make("fes_gym/SitToStand-v0", task=SHORT)
    with pytest.raises(ConfigError, match="q_cutoff_hz"):
        run_episode(env, make_policy("rnnilsc", q_cutoff_hz=1e6), seed=0)


def _learned_sigma(**opts) -> np.ndarray:
    """``sigma_hat`` after the first iteration update of a 2-trial short protocol."""
    env = gym.make("fes_gym/SitToStand-v0", task={**SHORT, "iterations": 2})
    policy = make_policy("rnnilsc", **opts)
    run_episode(env, policy, seed=0)
    return policy.sigma.copy()


def test_projection_bounds_and_q_filter_smooths_the_learned_term():
    free = _learned_sigma(q_cutoff_hz=0.0)
    bound = 0.5 * np.abs(free).max()
    projected = _learned_sigma(q_cutoff_hz=0.0, sigma_bound=bound)
    assert np.abs(projected).max() <= bound and np.abs(free).max() > bound
    filtered = _learned_sigma(q_cutoff_hz=1.0)
    roughness = [np.abs(np.diff(x, n=2, axis=-1)).sum() for x in (free, filtered)]
    assert roughness[1] < 0.5 * roughness[0], roughness


@pytest.mark.slow
@pytest.mark.parametrize("subject", ["S1", "S2", "S3"])
def test_ratio_switched_between_sets_completes_and_learns_again_within_each_set(subject):
    """Issue 14 / ch. 4 Fig. 21: iota 0.3 -> 0.2 -> 0.1 between sets of 4 trials, 12 trials of 20 s,
    with the default robust update: no termination, bounded, and each set ends below its first trial."""
    task = {"iterations": 12, "trial_s": 20.0, "start_s": 0.0, "rise_s": 10.0, "ss_window": (11.0, 20.0)}
    traj = _run("fes_gym/SitToStand-v0", task, subject=f"molazadeh2020/{subject}",
                iota=[0.3] * 4 + [0.2] * 4 + [0.1] * 4)
    assert not traj["terminated"]
    knee = knee_rmse_per_trial_deg(traj, MetricParams())
    hip = hip_rmse_per_trial_deg(traj, MetricParams())
    assert len(knee) == 12 and max(knee) <= knee[0] and max(hip) <= hip[0], (knee, hip)
    for first in (0, 4, 8):
        assert knee[first + 3] < knee[first], knee


def _gain_estimates(**opts) -> np.ndarray:
    """``Omega_hat`` each step used (both legs) over a 2-trial short protocol."""
    env = gym.make("fes_gym/SitToStand-v0", task={**SHORT, "iterations": 2})
    policy = make_policy("rnnilsc", **opts)
    seen: list[float] = []
    projected = policy._projected_gain

    def record(leg, X):
        seen.append(projected(leg, X))
        return seen[-1]

    policy._projected_gain = record
    run_episode(env, policy, seed=0)
    return np.array(seen)


def test_the_fes_gain_estimate_is_projected_onto_its_interval():
    free = _gain_estimates()
    low, high = 14.96, 14.99
    assert free.min() < low and free.max() > high  # eq. 4.33 alone leaves the interval
    bounded = _gain_estimates(omega_bounds=(low, high))
    assert np.all((bounded >= low - 1e-9) & (bounded <= high + 1e-9))
    assert np.any(bounded == high) and np.any(bounded > low)
    for bad in ((5.0, 1.0), (-1.0, 2.0), ("a", 1.0), 3.0):
        with pytest.raises(ConfigError, match="omega_bounds"):
            make_policy("rnnilsc", omega_bounds=bad)
