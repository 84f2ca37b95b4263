"""Coupled-crank admittance controllers of seed 001: ch. 4 (``admittance``) and ch. 6
(``neuroadaptive_admittance``) on ``fes_gym/Cycle-v0`` with rider ``cousin2019/AB``.

Fast runs shorten the protocols (10 s motor-only ramp instead of 20/30 s, 40-50 s episodes) and
batch the compared controllers in one native vector env (sub-envs are bit-for-bit single envs);
the full protocols are ``@pytest.mark.slow``.
"""

from __future__ import annotations

import math
from dataclasses import replace

import gymnasium as gym
import numpy as np
import pytest

import fes_gym  # noqa: F401  (registers the envs)
from baselines import make_policy
from baselines.admittance import DAMPING_PRESETS, AdmittanceController, AdmittanceFilter
from baselines.neuroadaptive_admittance import NeuroadaptiveAdmittance, coupled_regressor
from fes_gym.envs.actuators import ActionMap
from fes_gym.tasks.cycle import Admittance, make_cycle_task

CYCLE = "fes_gym/Cycle-v0"


class GuardedInfo(dict):
    """An env info that fails the test if a controller reads the hidden muscle states."""

    HIDDEN = ("activation", "fatigue")

    def __getitem__(self, key):
        assert key not in self.HIDDEN, f"controller read info[{key!r}]"
        return super().__getitem__(key)

    def get(self, key, default=None):
        assert key not in self.HIDDEN, f"controller read info[{key!r}]"
        return super().get(key, default)


def shortened(name: str, duration: float, ramp: float, **fields):
    """A built-in task with a shorter ramp (= FES start) and duration."""
    return replace(make_cycle_task(name), duration=duration, ramp_time=ramp, fes_start=ramp,
                   ss_window=(ramp, duration), **fields)


def run_batch(env_id: str, policies, **env_kwargs) -> dict[str, np.ndarray]:
    """One episode per policy in a vector env; env signals per step, shape (n_policies, n_steps)."""
    n = len(policies)
    env = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", **env_kwargs)
    obs, info = env.reset(seed=0)
    for p in policies:
        p.reset(env.unwrapped.description)
    rec = {k: [] for k in ("time", "rider_power_W", "cadence_error_rpm")}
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


def window(rec, stats, t0: float):
    """Masks of the env record and of the policy stats from ``t0`` on."""
    return rec["time"][0] >= t0, stats["time"] >= t0


# --- building blocks -------------------------------------------------------------------------
def test_admittance_filter_is_the_exact_mass_damper_solution():
    M_d, B_d, h, e = 2.0, 2.5, 0.002, -0.8
    f = AdmittanceFilter(M_d, B_d, h)
    for _ in range(1000):
        f.advance(e)
    t, tau = 1000 * h, M_d / B_d
    assert f.q_a_dot == pytest.approx(e / B_d * (1.0 - math.exp(-t / tau)), rel=1e-9)
    assert f.q_a == pytest.approx(e / B_d * (t - tau * (1.0 - math.exp(-t / tau))), rel=1e-9)
    assert f.acceleration(e) == pytest.approx((e - B_d * f.q_a_dot) / M_d)
    stiff = AdmittanceFilter(2.0, 2.0, 0.01, K_d=4.0)  # (6-7) with K_d > 0 settles at e / K_d
    for _ in range(3000):
        stiff.advance(1.0)
    assert stiff.q_a == pytest.approx(0.25, abs=1e-6) and abs(stiff.q_a_dot) < 1e-6


def test_action_map_saturates_and_uses_the_actuator_maps():
    env = gym.make(CYCLE)
    env.reset(seed=0)
    desc = env.unwrapped.description
    amap = ActionMap(desc.actuators)
    a = amap([0.0, 250.0, 500.0, 900.0, -5.0, 125.0], (-30.0,))
    np.testing.assert_allclose(a, [-1.0, 0.0, 1.0, 1.0, -1.0, -0.5, -1.0], atol=1e-6)
    physical = [act.to_physical(v) for act, v in zip(desc.actuators, amap([10.0] * 6, (2.5,)))]
    np.testing.assert_allclose(physical, [10.0] * 6 + [2.5], rtol=1e-6)


def test_coupled_regressor_is_linear_in_m_c_g_bc():
    """``Y theta = M a + (M'/2) q_dot v + G + b_c q_dot + f_c`` for Fourier ``M``, ``G``."""
    theta = np.array([0.7, 0.08, 0.16, 0.48, -0.9, -3.2, 0.3])
    rng = np.random.default_rng(1)
    for q, q_dot, a, v in rng.uniform([-7, 0.5, -3, 0], [7, 8, 3, 8], size=(20, 4)):
        M = lambda x: theta[0] + theta[1] * math.cos(2 * x) + theta[2] * math.sin(2 * x)  # noqa: E731
        dM = (M(q + 1e-6) - M(q - 1e-6)) / 2e-6
        G = theta[4] * math.cos(2 * q) + theta[5] * math.sin(2 * q)
        expected = M(q) * a + 0.5 * dM * q_dot * v + G + theta[3] * q_dot + theta[6]
        assert coupled_regressor(q, q_dot, a, v) @ theta == pytest.approx(expected, rel=1e-7, abs=1e-7)


@pytest.mark.parametrize("name, config, field", [
    ("admittance", {"damping": "extreme"}, "damping"),
    ("admittance", {"damping": -1.0}, "damping"),
    ("admittance", {"k1": 0.0}, "k1"),
    ("admittance", {"alpha": float("nan")}, "alpha"),
    ("admittance", {"k_m": [1.0, 1.0]}, "k_m"),
    ("admittance", {"pw_max": 600.0}, "pw_max"),
    ("admittance", {"B_M": 0}, "B_M"),
    ("neuroadaptive_admittance", {"gamma1": [1.0] * 6}, "gamma1"),
    ("neuroadaptive_admittance", {"gamma2": [-1e-6] * 6}, "gamma2"),
    ("neuroadaptive_admittance", {"adaptation": "yes"}, "adaptation"),
    ("neuroadaptive_admittance", {"K_d": -1.0}, "K_d"),
    ("neuroadaptive_admittance", {"v_max": 1.0}, "v_max"),
    ("neuroadaptive_admittance", {"theta_bounds": [(1.0, 0.0)] * 7}, "theta_bounds"),
])
def test_bad_config_raises_naming_the_field(name, config, field):
    with pytest.raises(ValueError, match=field):
        make_policy(name, **config)


@pytest.mark.parametrize("cls", [AdmittanceController, NeuroadaptiveAdmittance])
def test_rejects_the_split_crank(cls):
    env = gym.make("fes_gym/SplitCrankCycle-v0")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="description"):
        cls().reset(env.unwrapped.description)


# --- ch. 4: damping presets ------------------------------------------------------------------
@pytest.fixture(scope="module")
def presets():
    """Protocols A, B, C (low/medium/high damping) with a 10 s ramp, 40 s."""
    policies = [AdmittanceController(damping=d) for d in DAMPING_PRESETS]
    rec = run_batch(CYCLE, policies, task=shortened("cycle_admittance", 40.0, 10.0))
    return policies, rec


def test_task_parameters_are_used_unless_configured(presets):
    policies, _ = presets
    assert [p.filter.B_d for p in policies] == [1.0, 2.5, 5.0]
    assert AdmittanceController(damping=None).B_d is None  # the task's B_d at reset
    assert all(p.filter.M_d == 2.0 for p in policies)


def test_admittance_holds_50_rpm_and_tracks_the_admitted_cadence(presets):
    """Measured (40 s, 10 s ramp, window 20-40 s): cadence error mean 0.5 / 1.5 / 1.9 RPM,
    std 5.9 / 5.6 / 5.1 RPM; admitted cadence error ``xi_dot`` -0.01 / -0.07 / -0.04 +-
    4.6 / 4.2 / 3.8 RPM (low / medium / high)."""
    policies, rec = presets
    for j, p in enumerate(policies):
        w, sw = window(rec, p.stats, 20.0)
        e = rec["cadence_error_rpm"][j][w]
        xi_dot = p.stats["admitted_cadence_error_rpm"][sw]
        assert abs(e.mean()) < 3.0 and e.std() < 7.0, (p.B_d, e.mean(), e.std())
        # the motor emulates the filter (Table 4-2 column 5: mean xi_dot ~ -0.06 RPM)
        assert abs(xi_dot.mean()) < 0.5 and xi_dot.std() < 6.0, (p.B_d, xi_dot.mean(), xi_dot.std())
        # assist-as-needed: after the FES start the admitted cadence lags 50 RPM
        assert p.stats["admitted_cadence_rpm"][sw].mean() < 50.0


def test_lower_damping_gives_more_rider_power(presets):
    """Ch. 4.3.3 / Tables 4-2, 4-3: lower damping -> more position error -> more stimulation and
    power. Measured (window 20-40 s): 4.4 / 2.1 / -1.0 W (low / medium / high)."""
    policies, rec = presets
    power = [rec["rider_power_W"][j][window(rec, p.stats, 20.0)[0]].mean() for j, p in enumerate(policies)]
    stim = [np.clip(p.stats["u_M"][p.stats["time"] >= 20.0], 0.0, p.pw_max).mean() for p in policies]
    assert power[0] > power[1] + 1.0 and power[1] > power[2] + 1.0, power
    assert stim[0] > stim[1] > stim[2], stim


# --- ch. 6: neuroadaptive admittance -----------------------------------------------------------
@pytest.fixture(scope="module")
def neuro():
    """Protocols A (adaptive) and B (feedforward off), ch. 6.3.2 filter, 10 s ramp, 50 s."""
    policies = [NeuroadaptiveAdmittance(adaptation=False), NeuroadaptiveAdmittance(adaptation=True)]
    task = shortened("cycle_admittance", 50.0, 10.0, interaction_torque=0.2, admittance=Admittance(2.0, 2.0, 0.0))
    return policies, run_batch(CYCLE, policies, task=task)


def test_neuroadaptive_holds_50_rpm_and_adaptation_smooths_tracking(neuro):
    """Measured (window 30-50 s): cadence error -0.15 +- 6.4 RPM without and 0.09 +- 2.5 RPM
    with adaptation; ``xi_dot`` std 5.0 -> 1.6 RPM (ch. 6: 1.18 -> 1.10 RPM on average)."""
    policies, rec = neuro
    out = []
    for j, p in enumerate(policies):
        w, sw = window(rec, p.stats, 30.0)
        e = rec["cadence_error_rpm"][j][w]
        out.append((e.mean(), e.std(), p.stats["admitted_cadence_error_rpm"][sw].std()))
    (m0, s0, x0), (m1, s1, x1) = out
    assert abs(m1) < 2.0 and s1 < 4.0, out
    assert abs(m0) < 3.0 and s0 < 8.0, out
    assert x1 < 0.6 * x0, out
    stats = policies[1].stats
    assert np.all(stats["theta_hat"][stats["time"] < 10.0] == 0.0)  # updates start with the FES
    assert np.any(stats["f_m_hat"][-1] != 0.0) and np.ptp(stats["theta_hat"][-1]) > 0.0
    assert np.all(policies[0].stats["f_m_hat"] == 0.0)  # Protocol B: no NN compensation


# --- full protocols ------------------------------------------------------------------------
@pytest.mark.slow
def test_full_ch4_protocol_power_order():
    """Ch. 4.3.2 timing (20 s ramp, 120 s). Measured over 30-120 s: rider power 4.6 / 4.1 / 2.9 W
    (Table 4-2 able-bodied means: 4.17 / 3.60 / 2.78 W)."""
    policies = [AdmittanceController(damping=d) for d in DAMPING_PRESETS]
    rec = run_batch(CYCLE, policies, task="cycle_admittance")
    power = [rec["rider_power_W"][j][rec["time"][j] >= 30.0].mean() for j in range(3)]
    assert power[0] > power[1] > power[2], power


@pytest.mark.slow
def test_full_ch6_protocol():
    """Ch. 6.3.2 timing (30 s ramp, 180 s, B_d = 2, tau_d = 0.2 N m)."""
    policies = [NeuroadaptiveAdmittance(adaptation=False), NeuroadaptiveAdmittance(adaptation=True)]
    task = shortened("cycle_admittance", 180.0, 30.0, interaction_torque=0.2, admittance=Admittance(2.0, 2.0, 0.0))
    rec = run_batch(CYCLE, policies, task=task)
    xi = [p.stats["admitted_cadence_error_rpm"][p.stats["time"] >= 40.0].std() for p in policies]
    e = rec["cadence_error_rpm"][1][rec["time"][1] >= 40.0]
    assert xi[1] < 0.5 * xi[0], xi
    assert abs(e.mean()) < 1.5 and e.std() < 3.5, (e.mean(), e.std())
