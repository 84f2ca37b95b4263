"""The RK4 step limit (fes_gym.plants.stability) and the envs' check of dt/substeps against it."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

from fes_gym.errors import ConfigError
from fes_gym.plants.stability import max_rk4_step, rk4_step_limits


def test_rk4_limits_on_the_real_and_imaginary_axes():
    h = rk4_step_limits(np.array([-1.0, 1j * 1.0 - 1e-12, -100.0, 2.0, 0.0]))
    assert h[0] == pytest.approx(2.785293563, rel=1e-6)  # the classic real-axis bound
    assert h[1] == pytest.approx(2.0 * math.sqrt(2.0), rel=1e-5)
    assert h[2] == pytest.approx(0.02785293563, rel=1e-6)
    assert np.isinf(h[3]) and np.isinf(h[4])  # growing or neutral modes set no limit


def test_max_rk4_step_of_a_damped_oscillator():
    # x'' = -k x - c x': eigenvalues of [[0, 1], [-k, -c]] per column
    k, c = np.array([100.0, 1e4]), np.array([1.0, 1.0])

    def rates(X, U):
        n = X.shape[1] // 2
        kk, cc = np.tile(k, n), np.tile(c, n)
        return np.array([X[1], -kk * X[0] - cc * X[1]])

    h, j, rate = max_rk4_step(rates, np.zeros((2, 2)), np.zeros((1, 2)))
    lam = np.linalg.eigvals(np.array([[0.0, 1.0], [-1e4, -1.0]]))
    assert j == 1 and rate == pytest.approx(abs(lam[0]), rel=1e-4)
    assert h == pytest.approx(rk4_step_limits(lam).min(), rel=1e-4)


def test_knee_dt_beyond_the_subjects_limit_names_dt_substeps_and_the_fix():
    with pytest.raises(ConfigError, match=r"dt = 0.03 s with substeps = 2 .* stability limit .* 'kirsch2016/SCI'.*"
                                          r"use substeps >= (\d+) or dt <="):
        gym.make("fes_gym/KneeHybrid-v0", dt=0.03)
    with pytest.raises(ConfigError) as exc:
        gym.make("fes_gym/KneeHybrid-v0", dt=0.03)
    need = int(str(exc.value).split("substeps >= ")[1].split()[0])
    env = gym.make("fes_gym/KneeHybrid-v0", dt=0.03, substeps=need)  # the suggested fix is accepted
    env.reset(seed=0)
    for _ in range(200):
        _, _, terminated, truncated, info = env.step(np.array([1.0, 0.0]))
        assert np.isfinite(info["angular_velocity"]) and not terminated


def test_a_samplers_bases_are_checked_at_construction():
    from fes_gym.subjects import SubjectSampler
    with pytest.raises(ConfigError, match="kirsch2016/SCI"):
        gym.make("fes_gym/KneeFES-v0", dt=0.05, subject=SubjectSampler(bases=["kirsch2016/SCI"]))


@pytest.mark.parametrize("env_id", ["fes_gym/Cycle-v0", "fes_gym/SplitCrankCycle-v0"])
def test_cycle_dt_beyond_a_stiff_riders_limit_is_refused(env_id):
    # a crank with little inertia and much friction: b_c / J_c = 5000 1/s needs h < 0.56 ms
    stiff = {"J_c": {"value": 0.01}, "b_c": {"value": 10.0}, "I_t": {"value": 0.0}, "I_s": {"value": 0.0},
             "m_t": {"value": 0.5}, "m_s": {"value": 0.3}}
    from fes_gym.subjects import load_subject
    base = load_subject("cousin2019/AB").to_mapping()
    rider = {**base, "id": "stiff", "parameters": {**base["parameters"], **stiff}}
    with pytest.raises(ConfigError, match=r"dt = 0.05 s with substeps = 1 .* 'stiff'.*crank angle"):
        gym.make(env_id, subject=rider, dt=0.05, substeps=1)
    gym.make(env_id, dt=0.05, substeps=1)  # the shipped rider is not stiff: the whole dt range is stable
