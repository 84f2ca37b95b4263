"""The walker's virtual-constraint controllers (seed 002 ch. 2-3) as harness policies.

The long walks of the acceptance (90 s and 100 s with fatigue switching) are slow:
``python -m pytest tests/test_walker_controllers.py -m slow`` (about a minute).
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from baselines import make_policy
from fes_gym.errors import ConfigError

SCI = "grizzle2001/walker3-SCI"


def walk(policy_name: str, duration: float, subject: str = "grizzle2001/walker3", **config) -> tuple:
    env = gym.make("fes_gym/Walker-v0", subject=subject, duration=duration)
    policy = make_policy(policy_name, **config)
    obs, info = env.reset(seed=0)
    policy.reset(env.unwrapped.description)
    while True:
        obs, _, terminated, truncated, info = env.step(policy.act(obs, info))
        if terminated or truncated:
            return terminated, info, policy


def test_the_ilc_output_rms_falls_over_iterations_under_a_model_mismatch():
    terminated, info, policy = walk("switching_ilc_vc", 12.0, model_mass_scale=1.2)
    rms = np.array(policy.stats["rms_per_iteration"])
    assert not terminated and len(rms) >= 18
    assert rms[-3:].mean() < 0.3 * rms[:3].mean()  # seed 002 Fig. 9
    _, _, stsmc = walk("switching_stsmc_vc", 2.0, model_mass_scale=1.2)
    assert stsmc.stats["switches"] == []  # fresh muscles stay on FES


def test_a_switched_off_stimulator_stays_off_with_its_leg():
    # seed 002 ch. 3.4 / Fig. 10: a stimulator (its leg's groups) rests until it recovers, whatever
    # role its leg takes; the fatigue estimate and the modes both follow the legs at an impact
    from baselines._walker_vc import FES, MOTOR

    for links, env_id in ((3, "fes_gym/Walker-v0"), (5, "fes_gym/Walker5-v0")):
        env = gym.make(env_id)
        env.reset(seed=0)
        policy = make_policy("switching_stsmc_vc")
        policy.reset(env.unwrapped.description)
        n_j = links - 1
        policy.mode = [MOTOR] + [FES] * (n_j - 1)
        policy.mu_hat = np.array([0.2, 0.3] + [1.0] * (2 * n_j - 2))
        info = {"stimulation": np.zeros(2 * n_j), "time": 0.0, "impact": True}
        policy.observe_fatigue(info)
        assert policy.mode == [FES] * (n_j - 1) + [MOTOR]  # stance joint 0 <-> its swing mirror
        assert policy.mu_hat[-2:].tolist() == [0.2, 0.3] and set(policy.mu_hat[:-2]) == {1.0}
        policy.update_modes(0.0)
        assert policy.switches == []  # its leg's estimate keeps it off; the fresh leg stays on FES


def test_bad_controller_settings_name_the_field():
    for name, config, field in (("switching_stsmc_vc", {"eta": 0.0}, "eta"),
                                ("switching_ilc_vc", {"bins": 1}, "bins"),
                                ("switching_ilc_vc", {"mu_on": 0.3}, "mu_on"),
                                ("switching_stsmc_vc", {"model_mass_scale": 10.0}, "model_mass_scale")):
        with pytest.raises(ValueError, match=field):  # make_policy reports the ConfigError as a bad config
            make_policy(name, **config)


def test_the_controllers_run_only_on_the_walker():
    policy = make_policy("switching_stsmc_vc")
    env = gym.make("fes_gym/KneeHybrid-v0")
    with pytest.raises(ConfigError, match="Walker-v0"):
        policy.reset(env.unwrapped.description)


@pytest.mark.slow
@pytest.mark.parametrize("policy_name, duration", [("switching_stsmc_vc", 90.0), ("switching_ilc_vc", 100.0)])
@pytest.mark.parametrize("mass_scale", [1.0, 1.2])
def test_seed_002_walks_with_fatigue_switching(policy_name, duration, mass_scale):
    terminated, info, policy = walk(policy_name, duration, SCI, model_mass_scale=mass_scale)
    assert not terminated and info["steps"] > 140
    switches = policy.stats["switches"]
    assert switches and switches[0][2] == "motor"  # FES -> motor as the groups fatigue
    assert info["motor_energy_J"] > 50.0  # the motors carry the fatigued joints
