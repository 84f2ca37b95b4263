"""Every reference policy declares the envs it runs on, and is refused elsewhere before a run."""

import gymnasium as gym
import pytest

import fes_gym
from baselines import POLICIES, policy_class
from fes_gym.errors import ConfigError

KNEE = ("fes_gym/KneeFES-v0", "fes_gym/KneeHybrid-v0")
EXPECTED = {
    "zero": tuple(fes_gym.env_ids()),
    "motor_only": ("fes_gym/KneeHybrid-v0",),
    "pd": KNEE, "pid": KNEE, "fatigue_compensation_nn": KNEE, "nmpc": KNEE, "nmpc_casadi": KNEE,
    "dca": ("fes_gym/KneeHybrid-v0",), "dca_casadi": ("fes_gym/KneeHybrid-v0",),
    "switching_stsmc": ("fes_gym/KneeHybrid-v0",),
    "optimal_allocation": ("fes_gym/KneeHybrid-v0",),
    "cadence_power_a": ("fes_gym/Cycle-v0",), "cadence_power_b": ("fes_gym/Cycle-v0",),
    "cadence_power_c": ("fes_gym/Cycle-v0",), "admittance": ("fes_gym/Cycle-v0",),
    "adaptive_admittance": ("fes_gym/SplitCrankCycle-v0",),
    "neuroadaptive_admittance": ("fes_gym/Cycle-v0",),
    "rnnilsc": ("fes_gym/SitToStand-v0", "fes_gym/SitToStandFES-v0", "fes_gym/SitToStandMotor-v0"),
    "nnilc_mpc": ("fes_gym/SitToStand-v0", "fes_gym/SitToStandFES-v0", "fes_gym/SitToStandMotor-v0"),
    "switching_stsmc_vc": ("fes_gym/Walker-v0", "fes_gym/Walker5-v0"),
    "switching_ilc_vc": ("fes_gym/Walker-v0", "fes_gym/Walker5-v0"),
    "fsm_seaho": ("fes_gym/GaitSEAHO-v0",),
}


def test_every_registered_policy_has_an_expectation():
    assert set(EXPECTED) == set(POLICIES)


@pytest.mark.parametrize("name", sorted(POLICIES))
def test_supported_envs_are_the_declared_ones(name):
    assert policy_class(name).supported_env_ids() == EXPECTED[name]


@pytest.mark.parametrize("name", sorted(POLICIES))
def test_other_envs_are_refused_naming_the_env_and_the_supported_ones(name):
    cls = policy_class(name)
    for env_id in fes_gym.env_ids():
        description = gym.make(env_id).unwrapped.description
        if env_id in EXPECTED[name]:
            cls.check_applicable(description)
            continue
        with pytest.raises(ConfigError, match=env_id) as err:
            cls.check_applicable(description)
        assert all(supported in str(err.value) for supported in EXPECTED[name])


def test_pd_on_the_cycle_is_refused_at_reset_not_by_a_missing_info_key():
    env = gym.make("fes_gym/Cycle-v0")
    with pytest.raises(ConfigError, match="'pd' does not run on fes_gym/Cycle-v0"):
        policy_class("pd")().reset(env.unwrapped.description)
