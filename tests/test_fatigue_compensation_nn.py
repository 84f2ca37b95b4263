"""The ch. 3 NN fatigue-compensation controller (seed 000, eqs. 3.12-3.45) on the simulated rig."""

from __future__ import annotations

import math
from collections.abc import Mapping

import gymnasium as gym
import numpy as np
import pytest

import fes_gym  # noqa: F401  (registers the envs)
from baselines import make_policy
from baselines.fatigue_compensation_nn import TABLE_3_1, FatigueCompensationNN
from baselines.pid import PDController
from fes_gym.plants import KneePlant

P1, P3 = "kirsch2016/P1", "kirsch2016/P3"


class GuardedInfo(Mapping):
    """An info mapping that fails the test if the plant's hidden states are read."""

    HIDDEN = ("fatigue", "activation")

    def __init__(self, info):
        self._info = info

    def __getitem__(self, key):
        if key in self.HIDDEN:
            raise AssertionError(f"controller read the plant's true info[{key!r}]")
        return self._info[key]

    def __iter__(self):
        return (k for k in self._info if k not in self.HIDDEN)

    def __len__(self):
        return len(self._info) - len(self.HIDDEN)


def run_episode(policy, task, subject=P1, model_subject=None, guard=False, **env_kwargs):
    """Run one episode; return times, errors (deg), true fatigue and the policy's mu_hat / x_hat."""
    env = gym.make("fes_gym/KneeFES-v0", subject=subject, task=task, **env_kwargs)
    obs, info = env.reset(seed=0)
    policy.reset(env.unwrapped.description, KneePlant(model_subject or subject))
    rows = []
    while True:
        action = policy.act(obs, GuardedInfo(info) if guard else info)
        obs, _, terminated, truncated, info = env.step(action)
        rows.append((info["time"], math.degrees(info["error"]), info["fatigue"], info["activation"],
                     getattr(policy, "mu_hat", np.nan), getattr(policy, "x_hat", np.nan)))
        assert not terminated, info.get("termination_reason")
        if truncated:
            break
    return tuple(np.array(c) for c in zip(*rows))


def rms(x):
    return float(np.sqrt(np.mean(np.square(x))))


@pytest.fixture(scope="module")
def sinusoid_30s():
    """Errors of PD and the NN controller on ch3_sinusoid_30s, P1, exact model."""
    _, e_pd, mu_pd, *_ = run_episode(PDController(), "ch3_sinusoid_30s")
    _, e_nn, mu_nn, *_ = run_episode(FatigueCompensationNN(), "ch3_sinusoid_30s")
    return e_pd, e_nn, mu_pd, mu_nn


def test_nn_tracks_the_30s_sinusoid_better_than_pd(sinusoid_30s):
    e_pd, e_nn, _, _ = sinusoid_30s
    # Measured on P1: NN 11.7 deg, PD 15.5 deg. The Table 2.1 P1 muscle cannot shorten faster than
    # 1/c3 = 0.78 rad/s (reference peak 1.23 rad/s), so ~4.7 deg is the best any controller can do
    # here even with perfect preview (periodic optimum, fatigue off); Table 3.2's 3.93 vs 6.73 deg
    # are experiments on people.
    assert rms(e_nn) < 13.0
    assert rms(e_nn) < 0.85 * rms(e_pd)


def test_nn_beats_pd_on_the_two_minute_sinusoid():
    """The acceptance point: Table 3.4's comparison (FC 3.78 vs PD 9.0 deg, experiments)."""
    _, e_pd, mu_pd, *_ = run_episode(PDController(), "ch3_sinusoid_120s")
    _, e_nn, mu_nn, *_ = run_episode(FatigueCompensationNN(), "ch3_sinusoid_120s")
    # measured NN 11.3 deg, PD 17.2 deg; end fatigue 0.44 (NN) and 0.55 (PD)
    assert rms(e_nn) < 12.5
    assert rms(e_nn) < 0.75 * rms(e_pd)
    # PD degrades as the muscle fatigues, the NN controller holds its error
    assert rms(e_pd) > rms(e_pd[:3000]) + 1.0
    assert rms(e_nn[-3000:]) < rms(e_nn[:3000]) + 0.5
    # compensation costs stimulation: more fatigue than PD, both well above mu_min = 0.188
    assert 0.3 < mu_nn[-1] < mu_pd[-1] < 0.7


def test_nn_tracks_closely_and_learns_where_the_muscle_can_follow():
    """P3 (c3 = 0.04 s/rad) can follow the sinusoid; the NN error shrinks as it learns."""
    t, e_nn, *_ = run_episode(FatigueCompensationNN(), "ch3_sinusoid_30s", subject=P3)
    _, e_pd, *_ = run_episode(PDController(), "ch3_sinusoid_30s", subject=P3)
    assert rms(e_nn) < 2.0  # measured 1.24 deg (PD 5.76 deg)
    assert rms(e_nn) < 0.4 * rms(e_pd)
    early, late = (t >= 4) & (t < 14), (t >= 20) & (t < 30)
    assert rms(e_nn[late]) < 0.8 * rms(e_nn[early])  # measured 0.81 vs 1.27 deg


def test_online_learning_is_what_improves_on_feedback_alone(sinusoid_30s):
    _, e_nn, _, _ = sinusoid_30s
    _, e_fixed, *_ = run_episode(FatigueCompensationNN(gamma_w=0.0, gamma_u=0.0), "ch3_sinusoid_30s")
    assert rms(e_nn) < 0.9 * rms(e_fixed)  # measured 11.7 vs 14.9 deg


def test_observers_follow_the_plant_when_the_model_is_exact():
    t, _, mu, a, mu_hat, x_hat = run_episode(FatigueCompensationNN(), "ch3_sinusoid_120s", guard=True)
    assert mu[-1] < 0.6  # the muscle did fatigue
    assert np.abs(mu_hat - mu).max() < 1e-4  # measured 2e-9
    assert np.abs(x_hat - a).max() < 1e-4


def test_fatigue_observer_with_table_3_1_estimates_stays_within_a_few_percent():
    # Table 3.1 S1-RL: w = 12.5 (T_a 0.16 s) against the plant's T_a = 0.18 s; v_min/v_max 30/80 mA
    # against I_t/I_s 23.2/76.8 mA. The fatigue constants equal P1's (both Table 3.1 S1-RL).
    t, e, mu, _, mu_hat, _ = run_episode(FatigueCompensationNN(leg="S1-RL"), "ch3_sinusoid_120s")
    assert np.abs(mu_hat - mu).max() < 0.03  # measured 0.007
    assert rms(e) < 12.5


def test_controller_never_reads_true_fatigue_or_activation():
    # guard=True raises inside act() on info["fatigue"] / info["activation"]
    _, e, *_ = run_episode(FatigueCompensationNN(), "ch3_sinusoid_30s", guard=True, duration=3.0)
    assert np.isfinite(e).all()
    assert not FatigueCompensationNN.needs_full_state


def test_first_step_is_the_backstepping_law():
    """W(0) = 0, x_hat = 0, mu_hat = 1, x_d_dot = 0: v = span (1 + k k_s) r / (w/2) + v_min (3.45)."""
    env = gym.make("fes_gym/KneeFES-v0", subject=P1, task="ch3_sinusoid_30s")
    env.reset(seed=0)
    nn = FatigueCompensationNN()
    nn.reset(env.unwrapped.description, KneePlant(P1))
    info = {"reference": 0.02, "angle": 0.0, "reference_dot": 0.1, "angular_velocity": 0.0, "reference_ddot": 0.0}
    a = nn.act(None, info)
    r = 0.1 + 10.0 * 0.02
    half_w = 1.0 / 0.18  # w = 2 / T_a of P1
    drive = (1.0 + 6.25 * 0.1) * r / half_w
    assert nn.last_current_mA == pytest.approx((76.8 - 23.2) * drive + 23.2)
    assert 0.5 * (a[0] + 1.0) == pytest.approx(drive, abs=1e-6)
    assert nn.x_hat == pytest.approx(drive * (1.0 - math.exp(-half_w * 0.01)))


def test_act_is_deterministic_per_seed():
    env = gym.make("fes_gym/KneeFES-v0", subject=P1, task="ch3_sinusoid_30s")
    obs, info = env.reset(seed=0)
    model = KneePlant(P1)
    runs = []
    for seed in (0, 0, 1):
        nn = FatigueCompensationNN(seed=seed)
        nn.reset(env.unwrapped.description, model)
        for k in range(50):
            nn.act(obs, {**info, "angle": info["angle"] + 1e-3 * k})
        runs.append(nn.W.copy())
    # the initial input layer is drawn from ``seed``; it shapes what the output layer learns
    assert np.array_equal(runs[0], runs[1]) and not np.allclose(runs[0], runs[2])


@pytest.mark.parametrize("kwargs, field", [
    ({"k_s": 0.0}, "k_s"), ({"alpha": -1.0}, "alpha"), ({"k": float("inf")}, "k"),
    ({"hidden": 0}, "hidden"), ({"gamma_w": -0.1}, "gamma_w"), ({"w_bound": 0.0}, "w_bound"),
    ({"seed": -1}, "seed"), ({"leg": "S4-RL"}, "leg"), ({"w_hat": 0.0}, "w_hat"),
    ({"mu_min_hat": 1.0}, "mu_min_hat"), ({"mu_hat0": 0.0}, "mu_hat0"),
    ({"current_range": (80.0, 30.0)}, "current_range"),
])
def test_bad_configuration_raises_value_error_naming_the_field(kwargs, field):
    with pytest.raises(ValueError, match=field):
        FatigueCompensationNN(**kwargs)


def test_reset_needs_a_model_and_table_3_1_is_complete():
    env = gym.make("fes_gym/KneeFES-v0", subject=P1, task="ch3_sinusoid_30s")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="model"):
        make_policy("fatigue_compensation_nn").reset(env.unwrapped.description, None)
    assert sorted(TABLE_3_1) == ["S1-LL", "S1-RL", "S2-LL", "S2-RL", "S3-LL", "S3-RL"]
    for leg, col in TABLE_3_1.items():
        # Table 3.1's K equals w/2 for every leg (why w enters (3.28) in 1/s)
        assert col["k"] == pytest.approx(col["w_hat"] / 2, abs=0.06), leg
