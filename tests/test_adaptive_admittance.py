"""Ch. 5 adaptive admittance on the split crank (``adaptive_admittance``, seed 001), rider
``cousin2019/AB``.

The env runs with ``i_max = 20`` A: one leg on its own crank needs up to 12.9 N m against
gravity (spec sec. 11), more than the default 10 A x 0.93 N m/A, so with 10 A the cranks cannot
leave the bottom from rest. The fast run shortens ch. 5.3.2's protocol (10 s ramp, 70 s) and
batches Protocols A (adaptive) and B (``Gamma = 0``) in one native vector env; the full 180 s
protocol is ``@pytest.mark.slow``.
"""

from __future__ import annotations

import math
from dataclasses import replace

import gymnasium as gym
import numpy as np
import pytest

import fes_gym  # noqa: F401  (registers the envs)
from baselines import make_policy
from baselines.adaptive_admittance import THETA_BOUNDS, AdaptiveAdmittance, split_regressor
from fes_gym.tasks.cycle import make_cycle_task

SPLIT = "fes_gym/SplitCrankCycle-v0"
I_MAX = 20.0


class GuardedInfo(dict):
    """An env info that fails the test if a controller reads the hidden muscle states."""

    HIDDEN = ("activation", "fatigue")

    def __getitem__(self, key):
        assert key not in self.HIDDEN, f"controller read info[{key!r}]"
        return super().__getitem__(key)

    def get(self, key, default=None):
        assert key not in self.HIDDEN, f"controller read info[{key!r}]"
        return super().get(key, default)


def run_batch(policies, task) -> dict[str, np.ndarray]:
    """One split-crank episode per policy in a vector env; env signals (n_policies, n_steps)."""
    n = len(policies)
    env = gym.make_vec(SPLIT, num_envs=n, vectorization_mode="vector_entry_point", task=task, i_max=I_MAX)
    obs, info = env.reset(seed=0)
    for p in policies:
        p.reset(env.unwrapped.description)
    rec = {k: [] for k in ("time", "cadence_R", "cadence_L", "cadence_reference")}
    while True:
        acts = np.stack([p.act(obs[j], GuardedInfo({k: v[j] for k, v in info.items()}))
                         for j, p in enumerate(policies)])
        obs, _, term, trunc, info = env.step(acts)
        assert not term.any(), info["termination_reason"]
        for k in rec:
            rec[k].append(np.asarray(info[k], dtype=float))
        if trunc.any():
            break
    env.close()
    return {k: np.array(v).T for k, v in rec.items()}


def summary(p: AdaptiveAdmittance, t0: float) -> dict[str, float]:
    """Means/stds from ``t0`` on: per-side admitted cadence error and cadence error (RPM)."""
    s = p.stats
    w = s["time"] >= t0
    out = {}
    for side in "RL":
        xi, e = s[f"admitted_cadence_error_rpm_{side}"][w], s[f"cadence_error_rpm_{side}"][w]
        out |= {f"xi_mean_{side}": xi.mean(), f"xi_std_{side}": xi.std(), f"e_mean_{side}": e.mean(),
                f"e_std_{side}": e.std()}
    out["phase_mean"] = s["phase_deg"][w].mean()
    return out


def test_split_regressor_is_linear_in_m_c_g_bc():
    """``Y theta = M a + (M'/2) q_dot v + G + b_c q_dot`` for Fourier ``M``, ``G`` (one leg)."""
    theta = np.array([0.34, 0.04, 0.08, 0.24, -9.7, -8.0, -0.4, -1.6])
    rng = np.random.default_rng(2)
    for q, q_dot, a, v in rng.uniform([-7, 0.5, -3, 0], [7, 8, 3, 8], size=(20, 4)):
        M = lambda x: theta[0] + theta[1] * math.cos(2 * x) + theta[2] * math.sin(2 * x)  # noqa: E731
        dM = (M(q + 1e-6) - M(q - 1e-6)) / 2e-6
        G = theta[4] * math.cos(q) + theta[5] * math.sin(q) + theta[6] * math.cos(2 * q) + theta[7] * math.sin(2 * q)
        expected = M(q) * a + 0.5 * dM * q_dot * v + G + theta[3] * q_dot
        assert split_regressor(q, q_dot, a, v) @ theta == pytest.approx(expected, rel=1e-7, abs=1e-7)


@pytest.mark.parametrize("config, field", [
    ({"gamma": [0.1] * 7}, "gamma"),
    ({"gamma": [-0.1] * 8}, "gamma"),
    ({"adaptation": 1}, "adaptation"),
    ({"theta_bounds": [(0.0, 1.0)] * 7}, "theta_bounds"),
    ({"theta_bounds": [(0.5, 1.0)] * 8}, "theta_bounds"),
    ({"B_d": 0.0}, "B_d"),
    ({"k5": -1.0}, "k5"),
    ({"pw_max": 0.0}, "pw_max"),
])
def test_bad_config_raises_naming_the_field(config, field):
    with pytest.raises(ValueError, match=field):
        make_policy("adaptive_admittance", **config)


def test_rejects_the_coupled_crank():
    env = gym.make("fes_gym/Cycle-v0")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="description"):
        AdaptiveAdmittance().reset(env.unwrapped.description)


def test_projection_keeps_estimates_in_the_box():
    env = gym.make(SPLIT, i_max=I_MAX)
    _, info = env.reset(seed=0)
    p = AdaptiveAdmittance(gamma=[1e6] * 8)
    p.reset(env.unwrapped.description)
    info = dict(info, fes_enabled=True, crank_angle_R=0.3, cadence_R=2.0, crank_angle_L=math.pi + 0.3,
                cadence_L=2.0, crank_angle_reference=1.0, cadence_reference=5.0)
    for _ in range(5):
        p.act(None, info)
    low, high = np.array(THETA_BOUNDS).T
    for th in p.theta_hat:
        assert np.all(th >= low) and np.all(th <= high)
        assert np.any(th == low) or np.any(th == high)  # the huge gain drove estimates to the box


@pytest.fixture(scope="module")
def protocols():
    """Protocol B (Gamma = 0) and A (adaptive), 10 s ramp, 70 s."""
    task = replace(make_cycle_task("split_admittance"), duration=70.0, ramp_time=10.0, fes_start=10.0,
                   ss_window=(10.0, 70.0))
    policies = [AdaptiveAdmittance(adaptation=False), AdaptiveAdmittance(adaptation=True)]
    return policies, run_batch(policies, task)


def test_adaptation_reduces_the_admitted_cadence_error_std(protocols):
    """Table 5-1: adaptation reduced the std of ``xi_dot`` by 19-75 %. Measured over 30-70 s:
    7.3 -> 4.6 RPM on both sides (-37 %)."""
    policies, _ = protocols
    b, a = summary(policies[0], 30.0), summary(policies[1], 30.0)
    for side in "RL":
        assert a[f"xi_std_{side}"] < 0.8 * b[f"xi_std_{side}"], (side, a, b)
        assert abs(a[f"xi_mean_{side}"]) < 0.5 and abs(b[f"xi_mean_{side}"]) < 1.0, (a, b)
    assert policies[0].stats["theta_hat_R"].max() == 0.0  # Protocol B keeps theta_hat(0) = 0


def test_split_crank_cycles_in_phase_towards_50_rpm(protocols):
    """Measured over 30-70 s (adaptive): cadence error 5.1 +- 3.0 RPM (mean of the sides),
    phase 180.0 +- 11 deg; without adaptation 11.8 +- 4.2 RPM. The admitted cadence starts well
    below 50 RPM (the per-side power meter's time average is pulled down by the one-leg gravity
    ripple) and converges with the stimulation; see the slow test for the full protocol."""
    policies, rec = protocols
    a, b = summary(policies[1], 30.0), summary(policies[0], 30.0)
    assert abs(a["phase_mean"] - 180.0) < 5.0 and abs(b["phase_mean"] - 180.0) < 5.0
    for side in "RL":
        assert 0.0 < a[f"e_mean_{side}"] < 8.0 and a[f"e_std_{side}"] < 6.0, a
        assert a[f"e_mean_{side}"] < b[f"e_mean_{side}"], (a, b)
    w = rec["time"][1] >= 30.0
    assert np.all(rec["cadence_R"][1][w] > 0.0) and np.all(rec["cadence_L"][1][w] > 0.0)  # never stalls


@pytest.mark.slow
def test_full_ch5_protocol():
    """Ch. 5.3.2 (20 s ramp, 180 s). Last 60 s with adaptation: cadence error within 2 RPM."""
    policies = [AdaptiveAdmittance(adaptation=False), AdaptiveAdmittance(adaptation=True)]
    run_batch(policies, "split_admittance")
    b, a = summary(policies[0], 30.0), summary(policies[1], 30.0)
    late = summary(policies[1], 120.0)
    for side in "RL":
        assert a[f"xi_std_{side}"] < 0.7 * b[f"xi_std_{side}"], (a, b)
        assert abs(late[f"e_mean_{side}"]) < 2.0 and late[f"e_std_{side}"] < 3.0, late
