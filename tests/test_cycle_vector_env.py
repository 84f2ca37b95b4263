"""Native vector cycling environments (``gym.make_vec(..., vectorization_mode="vector_entry_point")``).

Sub-environment ``k`` reset with seed ``s`` must follow the single env reset with ``s + k`` (the
``SyncVectorEnv`` convention) bit for bit on the numba path, including ``NEXT_STEP`` autoresets,
per-episode riders, random starts and disturbance noise; the numpy backend must agree to rounding.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import fes_gym  # noqa: F401  (registers the ids)
from fes_gym.envs import CycleVectorEnv
from fes_gym.errors import ConfigError
from fes_gym.subjects import load_subject

CYCLE, SPLIT = "fes_gym/Cycle-v0", "fes_gym/SplitCrankCycle-v0"
N_ACT = {CYCLE: 7, SPLIT: 8}


def sampler(rng: np.random.Generator):
    base = load_subject(("cousin2019/AB", "cousin2019/SCI")[int(rng.integers(2))])
    f = float(rng.uniform(0.7, 1.3))
    return base.with_values(id=f"{base.id}x{f:.3f}", tau_max_G=f * base["tau_max_G"])


def make_vec(env_id: str, n: int, **kwargs) -> gym.vector.VectorEnv:
    return gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", **kwargs)


# Random riders, starts and noise so every reset and step draws from the rngs; narrow safe
# cadences and a forward motor bias so that episodes terminate at different steps.
KWARGS = dict(subject=sampler, initial_angle_noise=math.pi, disturbance_noise=0.2, duration=0.3,
              safe_cadence_rpm=(-3.0, 4.0), task={"name": "t", "duration": 0.3, "ramp_time": 0.1, "fes_start": 0.05})


def actions(n: int, n_act: int, seed: int = 0):
    rng = np.random.default_rng(seed)
    bias = np.linspace(-0.3, 0.6, n)[:, None]
    return lambda t: np.clip(rng.uniform(-1.0, 1.0, (n, n_act)) * 0.5 + bias, -1.0, 1.0)


def check_agree(o, r, te, tr, i, obs, rew, term, trunc, info, k, atol):
    if atol == 0.0:
        assert np.array_equal(o, obs[k]) and r == rew[k]
    else:
        assert np.allclose(o, obs[k], rtol=0, atol=atol) and r == pytest.approx(rew[k], abs=atol)
    assert (te, tr) == (term[k], trunc[k])
    for key, value in i.items():
        if key == "termination_reason":
            assert value == info[key][k]
        elif atol == 0.0 or isinstance(value, (str, bool)) or key == "stimulation_region":
            assert np.array_equal(value, info[key][k]), key
        else:
            assert np.allclose(value, info[key][k], rtol=0, atol=atol), key
    assert info["termination_reason"][k] == i.get("termination_reason", "")


def compare_with_single_envs(env_id, n, steps, seed, kwargs, policy, backend="numba", atol=0.0):
    """Step a vector env and ``n`` single envs side by side (the singles emulate NEXT_STEP
    autoreset: the step after an episode ends is ``reset()`` with reward 0); return counts."""
    venv = make_vec(env_id, n, backend=backend, **kwargs)
    envs = [gym.make(env_id, **kwargs) for _ in range(n)]
    obs, info = venv.reset(seed=seed)
    for k, env in enumerate(envs):
        o, i = env.reset(seed=seed + k)
        info_k = {**info, "termination_reason": np.full(n, "", dtype=object)}
        check_agree(o, 0.0, False, False, i, obs, np.zeros(n), np.zeros(n, bool), np.zeros(n, bool), info_k, k, atol)
    done = np.zeros(n, bool)
    n_term = n_trunc = 0
    for t in range(steps):
        A = policy(t)
        obs, rew, term, trunc, info = venv.step(A)
        for k, env in enumerate(envs):
            if done[k]:
                o, i = env.reset()
                r, te, tr = 0.0, False, False
            else:
                o, r, te, tr, i = env.step(A[k])
            check_agree(o, r, te, tr, i, obs, rew, term, trunc, info, k, atol)
            done[k] = te or tr
            n_term += te
            n_trunc += tr
    return n_term, n_trunc


@pytest.mark.parametrize("env_id, split", [(CYCLE, False), (SPLIT, True)])
def test_make_vec_gives_the_native_vector_env(env_id, split):
    venv = make_vec(env_id, 3, observe="full")
    assert type(venv) is CycleVectorEnv and venv.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    assert venv.split == split and venv.env_id == env_id
    single = gym.make(env_id, observe="full")
    assert venv.single_observation_space == single.observation_space
    assert venv.single_action_space == single.action_space
    obs, info = venv.reset(seed=0)
    assert obs.shape == (3,) + single.observation_space.shape and obs in venv.observation_space
    assert info["pulse_width"].shape == (3, 6) and info["fatigue"].shape == (3, 6)
    assert info["subject"].tolist() == ["cousin2019/AB"] * 3
    assert venv.description.env_id == env_id


@pytest.mark.parametrize("env_id", [CYCLE, SPLIT])
def test_sub_envs_match_single_envs_bit_for_bit_across_autoresets(env_id):
    n = 4
    # each split crank swings with its leg's unbalanced gravity: wider safe cadences there
    kwargs = {**KWARGS, "safe_cadence_rpm": (-40.0, 40.0)} if env_id == SPLIT else KWARGS
    n_term, n_trunc = compare_with_single_envs(env_id, n, 400, 11, kwargs, actions(n, N_ACT[env_id]))
    assert n_term >= 2 and n_trunc >= 1  # both kinds of episode end happened, with resets after them


def test_numpy_backend_agrees_with_numba():
    n = 3
    policy = actions(n, 7, seed=3)
    batch = [policy(t) for t in range(150)]
    runs = {}
    for backend in ("numba", "numpy"):
        venv = make_vec(CYCLE, n, backend=backend, **KWARGS, observe="full")
        runs[backend] = [venv.reset(seed=5)] + [venv.step(A) for A in batch]
    for a, b in zip(runs["numba"], runs["numpy"]):
        assert np.allclose(a[0], b[0], rtol=0, atol=1e-5)
        for key in ("crank_angle", "cadence", "rider_torque", "activation", "fatigue", "pulse_width"):
            assert np.allclose(a[-1][key], b[-1][key], rtol=1e-9, atol=1e-9), key
        if len(a) == 5:
            assert np.array_equal(a[2], b[2]) and np.array_equal(a[3], b[3])


def test_numpy_backend_matches_single_envs():
    n = 3
    kwargs = {**KWARGS, "safe_cadence_rpm": (-40.0, 40.0)}
    compare_with_single_envs(SPLIT, n, 120, 2, kwargs, actions(n, 8, seed=4), backend="numpy", atol=1e-8)


def test_next_step_autoreset_returns_reset_obs_and_zero_reward():
    venv = make_vec(CYCLE, 2)
    venv.reset(seed=0)
    rest_obs, _ = gym.make(CYCLE).reset(seed=0)
    A = np.array([np.r_[-np.ones(6), 1.0], np.r_[-np.ones(6), 0.0]])  # env 0 speeds past 100 RPM
    for _ in range(3000):
        obs, rew, term, trunc, info = venv.step(A)
        if term[0]:
            break
    assert term[0] and not term[1] and "safe" in info["termination_reason"][0]
    assert info["termination_reason"][1] == "" and info["cadence_rpm"][0] > 100.0
    obs, rew, term, trunc, info = venv.step(A)  # the action of env 0 is ignored
    assert np.array_equal(obs[0], rest_obs) and rew[0] == 0.0 and not term[0] and not trunc[0]
    assert info["time"][0] == 0.0 and info["motor_current"][0] == 0.0 and info["time"][1] > 0.0
    obs, rew, *_ = venv.step(A)
    assert rew[0] < 0.0 and obs[0, 11] == 1.0  # stepping again, motor command observed


def test_reset_at_resets_chosen_envs_with_options_and_seeds():
    venv = make_vec(SPLIT, 3, initial_angle_noise=1.0)
    venv.reset(seed=[1, 2, 3])
    for _ in range(20):
        venv.step(np.zeros((3, 8)))
    obs, info = venv.reset_at([2, 0], options=[{"fatigue": 0.5}, {"subject": "cousin2019/SCI"}], seeds=[40, 41])
    assert info["time"].tolist() == [0.0, 0.04, 0.0]
    assert info["subject"].tolist() == ["cousin2019/SCI", "cousin2019/AB", "cousin2019/AB"]
    assert np.all(info["fatigue"][2] == 0.5) and np.all(info["fatigue"][0] == 1.0)
    single = gym.make(SPLIT, initial_angle_noise=1.0)
    o, i = single.reset(seed=40, options={"fatigue": 0.5})
    assert np.array_equal(obs[2], o) and i["crank_angle_R"] == info["crank_angle_R"][2]
    with pytest.raises(ConfigError, match="one entry per index"):
        venv.reset_at([0, 1], options=[{}])
    with pytest.raises(ConfigError, match="index"):
        venv.reset_at([3])


def test_reset_with_a_seed_list_and_options():
    venv = make_vec(CYCLE, 2, initial_angle_noise=1.0)
    obs, info = venv.reset(seed=[10, 10], options={"fatigue": 0.7})
    assert np.array_equal(obs[0], obs[1]) and np.all(info["fatigue"] == 0.7)
    with pytest.raises(ConfigError, match="seeds"):
        venv.reset(seed=[1, 2, 3])


@pytest.mark.parametrize("bad", [np.nan, np.inf, 1.01])
def test_bad_actions_raise(bad):
    venv = make_vec(CYCLE, 2)
    venv.reset(seed=0)
    A = np.zeros((2, 7))
    A[1, 6] = bad
    with pytest.raises(ValueError, match="action must be"):
        venv.step(A)
    with pytest.raises(ValueError, match="shape"):
        venv.step(np.zeros((2, 8)))


def test_bad_vector_config_raises():
    with pytest.raises(ConfigError, match="num_envs"):
        CycleVectorEnv(num_envs=0)
    with pytest.raises(ConfigError, match="backend"):
        CycleVectorEnv(num_envs=2, backend="cuda")
    with pytest.raises(ConfigError, match="unknown keyword"):
        make_vec(CYCLE, 2, stimulus=1)
    venv = make_vec(CYCLE, 2)
    slow = load_subject("cousin2019/AB").with_values(id="slow-emd", t_emd=0.2)
    venv.reset(seed=0)
    with pytest.raises(ConfigError, match="electromechanical delay"):
        venv.reset_at([1], options={"subject": slow})


def test_step_before_reset_raises():
    with pytest.raises(gym.error.ResetNeeded):
        make_vec(SPLIT, 2).step(np.zeros((2, 8)))
