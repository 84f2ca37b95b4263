"""fes_gym/Walker-v0 beyond the generic suites: impacts and steps, the groups following the legs,
energy bookkeeping, termination rules, the vector env across falls, disturbances."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from test_envs_generic import run_side_by_side, uniform_policy

from fes_gym.subjects import load_subject

ENV = "fes_gym/Walker-v0"


def walk(env: gym.Env, steps: int, seed: int = 0, options: dict | None = None) -> list[dict]:
    from baselines import make_policy

    policy = make_policy("switching_stsmc_vc")
    obs, info = env.reset(seed=seed, options=options)
    policy.reset(env.unwrapped.description)
    infos = [info]
    for _ in range(steps):
        obs, _, terminated, truncated, info = env.step(policy.act(obs, info))
        infos.append(info)
        if terminated or truncated:
            break
    return infos


def test_impacts_are_counted_with_their_step_and_impulse():
    infos = walk(gym.make(ENV, duration=3.0), 300)
    impacts = [i for i in infos if i["impact"]]
    assert len(impacts) == infos[-1]["steps"] >= 4
    assert [i["steps"] for i in impacts] == list(range(1, len(impacts) + 1))
    for i in impacts:
        assert i["last_impact_step_length_m"] == pytest.approx(0.349, abs=0.01)  # the designed step
        F_T, F_N = i["last_impact_impulse_Ns"]
        assert F_N > 0 and abs(F_T) < 0.7 * F_N
        assert i["last_impact_energy_loss_J"] > 0
        assert i["last_impact_post_hip_speed_mps"] != i["last_impact_pre_hip_speed_mps"]
    legs = [i["stance_leg"] for i in impacts]
    assert legs == [(k + 1) % 2 for k in range(len(legs))]  # the legs take turns


def test_the_fes_groups_follow_the_legs_at_an_impact():
    mu = [1.0, 0.9, 0.8, 0.7]  # stance hip flexor, extensor, swing hip flexor, extensor
    infos = walk(gym.make(ENV, duration=1.0, fatigue=False), 100, options={"fatigue": mu})
    first = next(k for k, i in enumerate(infos) if i["impact"])
    assert np.array_equal(infos[first - 1]["fatigue"], mu)
    assert np.array_equal(infos[first]["fatigue"], [0.8, 0.7, 1.0, 0.9])


def test_energy_is_the_sum_of_power_over_the_steps():
    env = gym.make(ENV, duration=1.0)
    infos = walk(env, 100)
    dt = env.unwrapped.config.dt
    for key in ("fes", "motor"):
        power = np.array([i[f"{key}_power_W"] for i in infos[1:]])
        assert infos[-1][f"{key}_energy_J"] == pytest.approx(dt * power.sum(), rel=1e-12)
    # spec gait.md sec. 10: 1.17 mW per channel at saturation, none at u = 0
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.r_[np.ones(4), np.zeros(2)])
    assert info["fes_power_W"] == pytest.approx(4 * (24 * 150e-6 * 0.3) ** 2 * 1000)
    _, _, _, _, info = env.step(np.r_[-np.ones(4), np.zeros(2)])
    assert info["fes_power_W"] == 0.0 and info["motor_power_W"] == 0.0


def test_unactuated_walker_falls_and_a_slippery_ground_refuses_the_impact():
    env = gym.make(ENV, duration=5.0)
    env.reset(seed=0)
    rest = np.r_[-np.ones(4), np.zeros(2)]  # no stimulation, no motor
    for _ in range(500):
        *_, terminated, truncated, info = env.step(rest)
        if terminated or truncated:
            break
    assert terminated and info["termination_reason"].startswith("fall")
    slippery = load_subject("grizzle2001/walker3").with_values(friction_coefficient=0.01)
    infos = walk(gym.make(ENV, duration=2.0, subject=slippery), 200)
    assert infos[-1]["steps"] == 1 and "inadmissible impact" in infos[-1]["termination_reason"]


def test_a_torso_disturbance_changes_the_walk():
    plain = walk(gym.make(ENV, duration=1.0), 100)
    pushed = walk(gym.make(ENV, duration=1.0, disturbance=lambda t: 20.0 if t < 0.2 else 0.0), 100)
    assert not np.array_equal(plain[30]["q"], pushed[30]["q"])
    assert np.array_equal(plain[0]["q"], pushed[0]["q"])


def test_vector_env_follows_single_envs_across_falls():
    n_term, _, reasons = run_side_by_side(ENV, 2, 260, 4, {"duration": 3.0, "initial_angle_noise": 0.05},
                                          uniform_policy(2, 6, seed=1))
    assert n_term >= 2 and all(r.startswith("fall") or "impact" in r for r in reasons)
