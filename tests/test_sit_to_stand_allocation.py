"""Allocation mode of the sit-to-stand (agents.sit_to_stand_allocation): spaces, the documented split of
each leg's knee demand, observers, nnilc_mpc's top level, the SB3 adapter, bad input."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import fes_gym  # noqa: F401  (registers the envs)
from agents.allocation_base import allocation_config_for, allocation_kind, make_allocation_wrapper, make_allocator
from agents.sit_to_stand_allocation import EXTRA_OBS, STS_ALLOCATION, StsAllocationConfig, StsTorqueAllocator
from agents.vec_env import FesSB3VecEnv, make_single_env
from baselines.nnilc_mpc import NNILCMPC
from fes_gym.errors import ConfigError
from fes_gym.subjects import SubjectSampler

ENV = "fes_gym/SitToStand-v0"
SHORT = {"trial_s": 3.0, "iterations": 2, "start_s": 0.0, "rise_s": 2.0, "ss_window": (2.5, 3.0)}
TWO_RISES = {"trial_s": 11.0, "iterations": 2, "start_s": 0.0, "rise_s": 10.0, "ss_window": (10.0, 11.0)}
"""Two 10 s rises (sts_a's pace: the top level ends faster rises, the trunk falling back)."""


def _wrapper(shares: str = "per_leg", task=SHORT, **env_kwargs):
    env = gym.make(ENV, task=task, **env_kwargs)
    return make_allocation_wrapper(env, allocation_config_for(ENV, {"shares": shares}))


def _allocator(shares: str = "per_leg") -> StsTorqueAllocator:
    env = gym.make(ENV, task=SHORT)
    obs, info = env.reset(seed=0)
    alloc = make_allocator(StsAllocationConfig(shares=shares), env.unwrapped.description, 1)
    alloc.start(obs[None], info)
    return alloc


def test_the_record_names_the_allocation_and_the_spaces_extend_the_env():
    assert allocation_kind(ENV) is STS_ALLOCATION
    env = _wrapper()
    base = env.env.observation_space
    assert env.action_space.shape == (2,) and _wrapper("single").action_space.shape == (1,)
    assert env.observation_space.shape == (base.shape[0] + len(EXTRA_OBS),)
    assert env.allocator.observation_names[-len(EXTRA_OBS):] == EXTRA_OBS
    obs, info = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    extra = dict(zip(EXTRA_OBS, obs[-len(EXTRA_OBS):]))
    assert extra["fatigue_estimate_L"] == 1.0 and extra["iteration"] == 0.0
    assert extra["fes_capacity_L"] >= 0.0  # 0 seated: psi_l of these quadriceps vanishes at ~90 deg of knee flexion
    np.testing.assert_array_equal(info["fatigue_estimate"], [1.0, 1.0])


def test_the_share_maps_to_stimulation_and_knee_motor_as_documented():
    alloc = _allocator()
    tau_max = alloc.tau_max
    alloc.knee_demand[:] = (-40.0, 10.0)  # the left knee asks extension, the right flexion
    alloc.gain[:], alloc.mu_hat[:], alloc.a_hat[:] = 60.0, 0.5, 0.2
    hip = alloc._env_action[0, 4:].copy()
    action, diag = alloc.command(np.array([[0.0, 1.0]]))  # shares 0.5 and 1
    u = 0.5 * (action[0, :2] + 1.0)
    assert u[0] == pytest.approx(0.5 * 40.0 / (60.0 * 0.5))  # u = s U / (psi mu_hat)
    assert u[1] == 0.0  # the quadriceps do not flex
    fes_now = 60.0 * 0.2 * 0.5  # psi a_hat mu_hat
    np.testing.assert_allclose(action[0, 2:4] * tau_max, [-40.0 + fes_now, 10.0 + fes_now])
    np.testing.assert_array_equal(action[0, 4:], hip)  # the hip motors are the top level's
    # expected FES + motor = demand, leg by leg (summed in the diagnostics)
    assert diag["torque_delivered"][0] == pytest.approx(-30.0) and diag["allocation_limit"][0] == ""
    assert diag["fes_share"][0] == 0.75 and diag["fes_torque_requested"][0] == pytest.approx(20.0)
    # share 0: no stimulation, the motor takes the whole demand
    action, _ = alloc.command(np.array([[-1.0, -1.0]]))
    np.testing.assert_array_equal(action[0, :2], [-1.0, -1.0])


def test_limits_are_named_and_the_motor_excess_goes_to_the_quadriceps():
    alloc = _allocator("single")
    tau_max = alloc.tau_max
    alloc.gain[:], alloc.mu_hat[:], alloc.a_hat[:] = 60.0, 0.5, 0.0
    alloc.knee_demand[:] = -100.0  # s U = 100 N m with 30 N m of capacity
    action, diag = alloc.command(np.array([[1.0]]))
    np.testing.assert_array_equal(action[0, :2], [1.0, 1.0])
    assert diag["allocation_limit"][0] == "stimulation_max"
    alloc.knee_demand[:] = -(tau_max + 6.0)  # beyond the knee motor: 6 N m of it asked of the muscle
    action, diag = alloc.command(np.array([[-1.0]]))  # share 0
    np.testing.assert_allclose(0.5 * (action[0, :2] + 1.0), 6.0 / 30.0)
    np.testing.assert_allclose(action[0, 2:4], -1.0)
    assert diag["allocation_limit"][0] == "motor_current_max"


def test_observers_follow_the_plant_through_the_rest_and_the_top_level_is_nnilc_mpcs():
    env = _wrapper(task=TWO_RISES)
    obs, info = env.reset(seed=0)
    reference = NNILCMPC()
    reference.reset(env.unwrapped.description)
    first, _ = env.allocator.command(np.zeros((1, 2)))
    np.testing.assert_array_equal(first[0, 4:], reference.act(obs[:11], info)[4:])  # same hip commands
    errors, rested, capacity = [], False, 0.0
    while True:
        previous = info["trial"]
        obs, _, terminated, truncated, info = env.step(np.array([0.6, 0.2], dtype=np.float32))
        rested |= info["trial"] != previous
        errors.append(np.abs(info["fatigue_estimate"] - info["fatigue"]).max())
        capacity = max(capacity, float(obs[-3]))
        if terminated or truncated:
            break
    assert rested and truncated and not terminated
    assert max(errors) < 1e-3 and info["fatigue"].max() < 1.0  # exact model: the estimate is the plant's
    assert info["fatigue"][0] < info["fatigue"][1]  # the larger left share tires the left leg more
    assert obs[-1] == 1.0  # the last trial
    assert capacity > 0.1  # the quadriceps can carry a share once the knee extends


def test_the_adapter_matches_single_envs_with_per_episode_subjects():
    sampler = SubjectSampler(bases=("molazadeh2020/S1", "molazadeh2020/S2"))
    kwargs = {"task": SHORT, "duration": 0.5, "subject": sampler}
    allocation = StsAllocationConfig()
    actions = np.random.default_rng(0).uniform(-1, 1, (60, 2, 2)).astype(np.float32)
    venv = FesSB3VecEnv(ENV, 2, kwargs, allocation, (0.8, 1.0))
    venv.seed(5)
    obs = [venv.reset()]
    rewards = []
    for k in range(len(actions)):
        o, r, _, _ = venv.step(actions[k])
        obs.append(o), rewards.append(r)
    assert [m.id for m in venv.allocator.models] == [s.id for s in venv.native.subjects]
    for j in range(2):
        env = make_single_env(ENV, kwargs, allocation, (0.8, 1.0))
        o, _ = env.reset(seed=5 + j)
        np.testing.assert_array_equal(o, obs[0][j])
        for k in range(len(actions)):
            o, r, terminated, truncated, _ = env.step(actions[k, j])
            assert rewards[k][j] == np.float32(r)
            if terminated or truncated:
                o, _ = env.reset()
            np.testing.assert_array_equal(o, obs[k + 1][j])


@pytest.mark.parametrize("values, match", [
    ({"shares": "per_joint"}, "allocation.shares"),
    ({"model_subject": "kirsch2016/SCI"}, "plant 'sit_to_stand'"),
    ({"model_subject": "nobody/X"}, "allocation.model_subject"),
    ({"top_level": {"iota": 0.3}}, "allocation.top_level"),
    ({"top_level": {"lambda1": -1.0}}, "lambda1"),
    ({"initial_fatigue_estimate": 0.0}, "initial_fatigue_estimate"),
    ({"horizon_s": 0.5}, "allocation"),
])
def test_bad_settings_name_the_field(values, match):
    with pytest.raises(ConfigError, match=match):
        allocation_config_for(ENV, values)


def test_bad_actions_and_envs_are_refused():
    alloc = _allocator()
    for bad in (np.array([[np.nan, 0.0]]), np.array([[1.5, 0.0]]), np.zeros((1, 1))):
        with pytest.raises(ValueError, match="allocation action"):
            alloc.command(bad)
    for env_id in ("fes_gym/SitToStandFES-v0", "fes_gym/SitToStandMotor-v0"):
        with pytest.raises(ConfigError, match="knee and hip motors per leg"):
            make_allocator(StsAllocationConfig(), gym.make(env_id).unwrapped.description)
    with pytest.raises(ConfigError, match="observe='measured'"):
        make_allocator(StsAllocationConfig(), gym.make(ENV, observe="full").unwrapped.description)
    description = gym.make(ENV, subject=SubjectSampler(bases=("molazadeh2020/S1",))).unwrapped.description
    batch = make_allocator(StsAllocationConfig(), description, 2)
    with pytest.raises(ConfigError, match="use_subjects"):  # a batch without its episodes' subjects
        batch.start(np.zeros((2, 11)), {k: np.zeros((2, 3)) for k in ("trial", "trial_time", "angle",
                                                                         "angular_velocity", "reference")})
