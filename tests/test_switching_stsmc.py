"""Ch. 5 fatigue-switched feedback-linearizing super-twisting controller on KneeHybrid-v0.

Seed 000 ch. 5.4: sinusoid 10-50 deg, period 4 s; FES -> motor at mu < 0.5, back at mu > 0.9.
All numbers are simulation results on the exact (or a deliberately mismatched) model.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import fes_gym  # noqa: F401  (registers the envs)
from baselines import make_policy
from baselines.switching_stsmc import SwitchingSTSMC, vgsta_flow
from fes_gym.plants.knee import KneePlant

CH5 = "kirsch2016/SCI-ch5"


def run_episode(plant: str = CH5, model: str = CH5, duration: float = 90.0, **config):
    """Run the controller for one episode; returns per-step signals and the policy."""
    env = gym.make("fes_gym/KneeHybrid-v0", subject=plant, task="ch5_sinusoid", duration=duration)
    policy = SwitchingSTSMC(**config)
    obs, info = env.reset(seed=0)
    policy.reset(env.unwrapped.description, KneePlant(model))
    rows, observer_error = [], []
    terminated = truncated = False
    while not (terminated or truncated):
        action = policy.act(obs, info)
        observer_error.append(policy.mu_hat - info["fatigue"])  # test-side check only
        obs, _, terminated, truncated, info = env.step(action)
        rows.append((info["time"], info["error"], info["fatigue"], info["stimulation"], info["motor_current"]))
    t, e, mu, u, i = (np.array(c) for c in zip(*rows))
    return dict(t=t, e_deg=np.degrees(e), mu=mu, u=u, i=i, terminated=terminated,
                observer_error=np.array(observer_error), stats=policy.stats)


def rmse(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(x ** 2)))


@pytest.fixture(scope="module")
def exact():
    return run_episode()


# --- the ch. 5.4 experiment with the exact model ------------------------------------------------
def test_exact_model_tracks_the_ch5_sinusoid(exact):
    assert not exact["terminated"]
    assert exact["t"][-1] == pytest.approx(90.0)
    assert rmse(exact["e_deg"]) < 1.5  # whole episode, including the start 12.7 deg off the reference
    steady = exact["t"] >= 4.0  # the task's ss window (4, 90) s
    assert rmse(exact["e_deg"][steady]) < 0.1
    assert np.abs(exact["e_deg"][steady]).max() < 1.0  # switching transients included


def test_switches_fes_to_motor_and_back_at_the_true_fatigue_thresholds(exact):
    stats = exact["stats"]
    assert stats["modes"][:2] == ["motor", "fes"]
    t, mu = exact["t"], exact["mu"]
    for time, mode in zip(stats["switch_times"], stats["modes"]):
        k = int(np.argmin(np.abs(t - time)))  # the true fatigue when the switch was decided
        assert mu[k] == pytest.approx(0.5 if mode == "motor" else 0.9, abs=0.01)
    # FES fatigues from 1 to 0.5 in ~17 s; recovery 0.5 -> 0.9 with T_r = 28.5 s takes ~46 s.
    first, back = stats["switch_times"][:2]
    assert 10.0 < first < 25.0
    assert back - first == pytest.approx(28.5 * math.log(0.5 / 0.1), rel=0.05)


def test_hysteresis_prevents_chattering(exact):
    times = np.array(exact["stats"]["switch_times"])
    assert len(times) >= 2
    assert np.diff(times).min() > 1.0
    modes = exact["stats"]["modes"]
    assert all(a != b for a, b in zip(modes, modes[1:]))  # strictly alternating


def test_fes_and_motor_are_never_commanded_together(exact):
    trace = np.array(exact["stats"]["mode_trace"])
    assert set(trace) == {"fes", "motor"}
    assert np.all(exact["i"][trace == "fes"] == 0.0)
    assert np.all(exact["u"][trace == "motor"] == 0.0)
    assert exact["u"].max() < 1.0  # the demand stays inside the muscle's range


def test_fatigue_observer_matches_the_true_fatigue_with_the_exact_model(exact):
    assert np.abs(exact["observer_error"]).max() < 1e-3
    np.testing.assert_allclose(exact["stats"]["fatigue_estimate"][0], 1.0)


def test_hysteresis_logic_ignores_estimate_noise_around_a_threshold():
    env = gym.make("fes_gym/KneeHybrid-v0", subject=CH5, task="ch5_sinusoid", duration=1.0)
    obs, info = env.reset(seed=0)
    policy = SwitchingSTSMC()
    policy.reset(env.unwrapped.description, KneePlant(CH5))
    info = dict(info, stimulation=0.0)
    for k in range(40):  # estimate jitters +-0.02 around mu_off, then around mu_on
        policy.mu_hat = (0.5 if k < 20 else 0.9) + (0.02 if k % 2 else -0.02)
        policy.act(obs, dict(info, time=0.01 * k))
    assert policy.stats["modes"] == ["motor", "fes"]
    assert policy.stats["switch_times"] == pytest.approx([0.0, 0.21])


# --- discretization at 100 Hz -------------------------------------------------------------------
def test_paper_gains_sampled_with_forward_euler_are_unstable_and_the_predictive_form_is_not():
    euler = run_episode(duration=5.0, discretization="euler")
    predictive = run_episode(duration=5.0)
    assert euler["terminated"] or rmse(euler["e_deg"]) > 10.0
    assert euler["stats"]["saturated_steps"] > 0.9 * len(euler["t"])
    assert rmse(predictive["e_deg"][predictive["t"] >= 1.0]) < 0.1


def test_plain_super_twisting_is_stable_at_100_hz_but_less_accurate():
    plain = run_episode(duration=20.0, discretization="euler", k3=0.0)
    assert not plain["terminated"]
    steady = plain["t"] >= 4.0
    assert 0.3 < rmse(plain["e_deg"][steady]) < 5.0


def test_internal_vgsta_flow_is_converged():
    gains = (0.58, 97.6, 59.6)
    for s0, z0 in ((3.6, 0.0), (0.1, -5.0), (-0.02, 40.0)):
        fine = vgsta_flow(s0, z0, *gains, 0.01, 5000)
        coarse = vgsta_flow(s0, z0, *gains, 0.01, 20)
        assert coarse[0] == pytest.approx(fine[0], abs=1e-3 * abs(s0) + 1e-4)
        assert coarse[1] == pytest.approx(fine[1], rel=0.02, abs=0.5)


def test_activation_compensation_improves_tracking():
    with_comp = run_episode(duration=20.0)
    without = run_episode(duration=20.0, activation_compensation=False)
    steady = with_comp["t"] >= 4.0
    assert rmse(with_comp["e_deg"][steady]) < 0.25 * rmse(without["e_deg"][steady])


# --- parameter mismatch ---------------------------------------------------------------------------
def test_mismatched_model_still_tracks_and_switches():
    # Controller model: the same person as parameterized in ch. 6 (Table 6.1: quadratic muscle,
    # beta 64.1 instead of 77.6, mu_min 0, T_r 30 s) while the plant is the ch. 5 one.
    run = run_episode(model="kirsch2016/SCI")
    assert not run["terminated"]
    assert rmse(run["e_deg"]) < 2.0
    assert run["stats"]["modes"][:2] == ["motor", "fes"]
    # The estimate now drifts from the truth (mu_min 0 vs 0.1), so the switches come earlier.
    assert 0.01 < np.abs(run["observer_error"]).max() < 0.1
    assert run["stats"]["switch_times"][0] < 16.0


# --- configuration and protocol -------------------------------------------------------------------
@pytest.mark.parametrize("config, field", [
    ({"k3": -1.0}, "k3"), ({"alpha": 0.0}, "alpha"), ({"k2": math.nan}, "k2"),
    ({"mu_off": 0.9, "mu_on": 0.5}, "mu_off"), ({"initial_fatigue": 0.0}, "initial_fatigue"),
    ({"discretization": "tustin"}, "discretization"), ({"internal_substeps": 0}, "internal_substeps"),
])
def test_bad_configuration_names_the_field(config, field):
    with pytest.raises(ValueError, match=field):
        SwitchingSTSMC(**config)


def test_registry_and_reset_requirements():
    policy = make_policy("switching_stsmc", k3=10.0)
    assert isinstance(policy, SwitchingSTSMC) and policy.k3 == 10.0
    hybrid = gym.make("fes_gym/KneeHybrid-v0", subject=CH5, task="ch5_sinusoid")
    hybrid.reset(seed=0)
    with pytest.raises(ValueError, match="model"):
        policy.reset(hybrid.unwrapped.description)
    fes_only = gym.make("fes_gym/KneeFES-v0", subject=CH5)
    fes_only.reset(seed=0)
    with pytest.raises(ValueError, match="motor"):
        policy.reset(fes_only.unwrapped.description, KneePlant(CH5))
