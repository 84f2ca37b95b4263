"""Allocation mode (agents.allocation): torque conservation, limits, share extremes, observers."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import fes_gym  # noqa: F401
from agents.allocation import AllocationConfig, AllocationWrapper, TorqueAllocator
from fes_gym.errors import ConfigError
from fes_gym.plants.knee import KneePlant

HYBRID = "fes_gym/KneeHybrid-v0"


def rollout(share: float, config: AllocationConfig | None = None, duration: float = 6.0,
            reset_options: dict | None = None, **env_kwargs) -> list[dict]:
    """Constant FES share on the ch. 6 step (SCI plant, model = plant unless configured)."""
    env = AllocationWrapper(gym.make(HYBRID, duration=duration, **env_kwargs), config or AllocationConfig())
    env.reset(seed=0, options=reset_options)
    infos = []
    while True:
        _, _, terminated, truncated, info = env.step(np.array([2.0 * share - 1.0]))
        infos.append(info)
        if terminated or truncated:
            assert not terminated, info.get("termination_reason")
            return infos


def col(infos: list[dict], key: str) -> np.ndarray:
    return np.array([i[key] for i in infos])


@pytest.mark.parametrize("share", [0.0, 0.3, 0.7, 1.0])
def test_fes_plus_motor_equals_demand_without_limits(share):
    infos = rollout(share)
    free = col(infos, "allocation_limit") == ""
    assert free.mean() > 0.9
    demand = col(infos, "torque_demand")
    # By construction for the expected FES torque ...
    np.testing.assert_allclose((col(infos, "fes_torque_expected") + col(infos, "motor_torque_command"))[free],
                               demand[free], atol=1e-9)
    # ... and, with the exact model, for the torques the plant actually produced once the step
    # response has settled (during fast motion psi_v changes within a control step).
    settled = free & (col(infos, "time") > 3.0)
    delivered = col(infos, "fes_torque") + col(infos, "motor_torque")
    np.testing.assert_allclose(delivered[settled], demand[settled], atol=1e-3 * np.abs(demand).max())
    # The observers integrate eqs. 2.6 and 3.6 exactly as the plant does (same model, same inputs).
    np.testing.assert_allclose(col(infos, "activation_estimate"), col(infos, "activation"), atol=1e-12)
    np.testing.assert_allclose(col(infos, "fatigue_estimate"), col(infos, "fatigue"), atol=1e-12)
    # The split is the commanded share of the demand once the activation has caught up.
    fes_share = col(infos, "fes_torque_expected")[settled] / demand[settled]
    np.testing.assert_allclose(fes_share, share, atol=1e-6)


def test_tracks_the_step_with_the_outer_law():
    infos = rollout(0.5)
    t, err = col(infos, "time"), col(infos, "error")
    # PD + I (defaults 60, 6, 60): the integral overshoot decays at ~ki/kp = 1 rad/s.
    assert math.degrees(np.sqrt(np.mean(err[t > 4.0] ** 2))) < 1.0
    assert math.degrees(abs(err[-1])) < 0.25


def test_share_zero_is_motor_only():
    infos = rollout(0.0)
    assert np.all(col(infos, "stimulation") == 0.0)
    assert np.all(col(infos, "fes_torque") == 0.0)
    free = col(infos, "allocation_limit") == ""
    np.testing.assert_allclose(col(infos, "motor_torque")[free], col(infos, "torque_demand")[free], atol=1e-9)


def test_share_one_is_fes_only_while_feasible():
    infos = rollout(1.0)
    t, free = col(infos, "time"), col(infos, "allocation_limit") == ""
    settled = free & (t > 3.0)
    demand = col(infos, "torque_demand")
    assert np.all(col(infos, "stimulation")[settled] > 0.05)
    assert np.abs(col(infos, "motor_torque")[settled]).max() < 1e-4 * np.abs(demand[settled]).max()


def test_stimulation_limit_when_the_muscle_cannot_carry_its_share():
    # Fatigued muscle (and the observer told so): holding 40 deg needs a*mu ~ 0.18 > mu = 0.1.
    infos = rollout(1.0, AllocationConfig(initial_fatigue_estimate=0.1), reset_options={"fatigue": 0.1})
    t = col(infos, "time")
    late = t > 3.0
    limit = col(infos, "allocation_limit")
    assert np.all(limit[late] == "stimulation_max")
    assert np.all(col(infos, "stimulation")[late] == 1.0)
    demand = col(infos, "torque_demand")[late]
    motor = col(infos, "motor_torque")[late]
    assert np.all(motor > 0.2 * demand)  # the motor takes what the muscle cannot
    np.testing.assert_allclose(col(infos, "torque_delivered")[late], demand, atol=1e-9)
    np.testing.assert_allclose((col(infos, "fes_torque") + col(infos, "motor_torque"))[late], demand,
                               atol=1e-3 * np.abs(demand).max())


def test_motor_limit_when_the_demand_exceeds_capacity():
    i_max = 1.0  # 6 N m of motor against ~20 N m holding torque
    infos = rollout(0.0, i_max=i_max)
    t = col(infos, "time")
    late = t > 3.0
    assert np.all(col(infos, "allocation_limit")[late] == "motor_current_max")
    np.testing.assert_allclose(col(infos, "motor_current")[late], i_max)
    assert np.all(col(infos, "torque_delivered")[late] < col(infos, "torque_demand")[late] - 5.0)
    both = rollout(1.0, AllocationConfig(initial_fatigue_estimate=0.05), reset_options={"fatigue": 0.05},
                   i_max=i_max)
    assert np.all(col(both, "allocation_limit")[col(both, "time") > 3.0] == "stimulation_max+motor_current_max")


def test_observers_use_the_model_not_the_plant():
    # The model subject differs from the plant (P1 fatigue constants vs SCI): the estimate must
    # follow the model's eq. 3.6, so it departs from the plant's true fatigue.
    infos = rollout(1.0, AllocationConfig(model_subject="kirsch2016/P1"))
    mu, mu_hat = col(infos, "fatigue"), col(infos, "fatigue_estimate")
    assert np.abs(mu - mu_hat).max() > 0.05
    # The allocator never needs the hidden states: an info without them works.
    env = gym.make(HYBRID, duration=1.0)
    obs, info = env.reset(seed=0)
    alloc = TorqueAllocator(AllocationConfig(), env.unwrapped.description)
    hidden = ("fatigue", "activation", "fes_torque")
    alloc.start(obs[None], {k: v for k, v in info.items() if k not in hidden})
    action, _ = alloc.command(np.array([[0.0]]))
    obs, *_, info = env.step(action[0])
    alloc.update(obs[None], {k: v for k, v in info.items() if k not in hidden})


def test_observation_and_action_layout():
    env = AllocationWrapper(gym.make(HYBRID, duration=1.0), AllocationConfig(residual_torque=2.0))
    obs, info = env.reset(seed=0)
    assert env.action_space.shape == (2,)
    assert obs.shape == (10,) and env.observation_space.contains(obs)
    alloc = env.allocator
    assert alloc.observation_names[7:] == ("fatigue_estimate", "torque_demand", "fes_capacity")
    assert obs[7] == pytest.approx(1.0)  # mu_hat of a rested muscle
    assert obs[8] == pytest.approx(alloc.tau_outer[0] / (6.0 * 9.0), rel=1e-6)
    _, _, _, _, info = env.step(np.array([-1.0, 1.0]))
    assert info["residual_torque"] == pytest.approx(2.0)
    assert info["torque_demand"] == pytest.approx(info["torque_delivered"])
    with pytest.raises(ValueError, match=r"\[-1, 1\]"):
        env.step(np.array([1.5, 0.0]))


def test_feedback_linearization_demand_is_eq_5_14():
    model = KneePlant("kirsch2016/SCI")
    env = gym.make(HYBRID, duration=1.0)
    _, info = env.reset(seed=0)
    alloc = TorqueAllocator(AllocationConfig(outer_law="feedback_linearization", kp=50.0, kd=10.0),
                            env.unwrapped.description)
    info = {**info, "angle": 0.3, "angular_velocity": 0.5, "reference": 0.5, "reference_dot": 0.2,
            "reference_ddot": -1.0}
    alloc.start(np.zeros((1, 7), np.float32), info)
    J = 1.0 / model.subject["alpha"]
    expected = (-(model.gravity_torque(0.3) + model.passive_torque(0.3, 0.5))
                + J * (-1.0 + 10.0 * (0.2 - 0.5) + 50.0 * (0.5 - 0.3)))
    assert alloc.tau_outer[0] == pytest.approx(expected, rel=1e-12)


def test_config_errors_name_the_field():
    with pytest.raises(ConfigError, match="outer_law"):
        AllocationConfig(outer_law="pid")
    with pytest.raises(ConfigError, match="kp"):
        AllocationConfig(kp=-1.0)
    with pytest.raises(ConfigError, match="lag_compensation"):
        AllocationConfig(lag_compensation="smith")
    with pytest.raises(ConfigError, match="unknown key"):
        AllocationConfig.from_mapping({"gain": 1})
    with pytest.raises(ConfigError, match="motor"):
        AllocationWrapper(gym.make("fes_gym/KneeFES-v0"))
    with pytest.raises(ConfigError, match="observe"):
        AllocationWrapper(gym.make(HYBRID, observe="full"))
