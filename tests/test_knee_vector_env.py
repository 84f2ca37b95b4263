"""Native vector knee environments (``gym.make_vec(..., vectorization_mode="vector_entry_point")``).

Sub-environment ``k`` reset with seed ``s`` must follow the single env reset with ``s + k`` (the
``SyncVectorEnv`` convention) bit for bit on the numba path, including ``NEXT_STEP`` autoresets,
and the numpy backend must agree with it to rounding.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import fes_gym  # noqa: F401  (registers the ids)
from fes_gym.envs import KneeFESVectorEnv, KneeVectorEnv
from fes_gym.errors import ConfigError
from fes_gym.subjects import SubjectSampler

FES, HYBRID = "fes_gym/KneeFES-v0", "fes_gym/KneeHybrid-v0"
BASES = {FES: ("kirsch2016/P1", "kirsch2016/P2", "kirsch2016/P3"), HYBRID: ("kirsch2016/SCI",)}


def make_vec(env_id: str, n: int, **kwargs) -> gym.vector.VectorEnv:
    return gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", **kwargs)


def random_kwargs(env_id: str, **extra) -> dict:
    """Per-episode sampled subjects and a random start, so every reset draws from the rng."""
    return dict(subject=SubjectSampler(bases=BASES[env_id]), initial_angle_noise=0.05, **extra)


def compare_with_single_envs(env_id, n, steps, seed, kwargs, actions, backend="numba", atol=0.0):
    """Step a vector env and ``n`` single envs side by side; return (terminations, truncations).

    The single envs emulate ``NEXT_STEP`` autoreset: after an episode ends, the next step is
    ``reset()`` (no seed: the rng continues) with reward 0 and no termination.
    """
    venv = make_vec(env_id, n, backend=backend, **kwargs)
    envs = [gym.make(env_id, **kwargs) for _ in range(n)]
    obs, info = venv.reset(seed=seed)
    for k, env in enumerate(envs):
        o, i = env.reset(seed=seed + k)
        check_agree(o, 0.0, False, False, i, obs, np.zeros(n), np.zeros(n, bool), np.zeros(n, bool), info, k, atol,
                    reset=True)
    done = np.zeros(n, bool)
    n_term = n_trunc = 0
    for t in range(steps):
        A = actions(t)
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


def check_agree(o, r, te, tr, i, obs, rew, term, trunc, info, k, atol, reset=False):
    if atol == 0.0:
        assert np.array_equal(o, obs[k]) and r == rew[k]
    else:
        assert np.allclose(o, obs[k], rtol=0, atol=atol) and r == pytest.approx(rew[k], abs=atol)
    assert (te, tr) == (term[k], trunc[k])
    for key, value in i.items():
        if key in ("subject", "termination_reason"):
            assert value == info[key][k]
        elif atol == 0.0:
            assert value == info[key][k], key
        else:
            assert value == pytest.approx(info[key][k], abs=atol), key
    if not reset:
        assert info["termination_reason"][k] == i.get("termination_reason", "")


def uniform_actions(n, n_act, low=-1.0, seed=0):
    rng = np.random.default_rng(seed)
    return lambda t: rng.uniform(low, 1.0, (n, n_act)).astype(np.float32)


# --- construction ----------------------------------------------------------------------------------
@pytest.mark.parametrize("env_id, n_act", [(FES, 1), (HYBRID, 2)])
def test_make_vec_gives_the_native_vector_env(env_id, n_act):
    venv = make_vec(env_id, 5, observe="full")
    assert type(venv) is KneeVectorEnv and venv.hybrid == (n_act == 2) and venv.env_id == env_id
    assert venv.num_envs == 5 and venv.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    single = gym.make(env_id, observe="full")
    assert venv.single_action_space == single.action_space
    assert venv.single_observation_space == single.observation_space
    assert venv.action_space.shape == (5, n_act)
    obs, info = venv.reset(seed=0)
    assert venv.observation_space.contains(obs)
    obs, *_ = venv.step(venv.action_space.sample())
    assert venv.observation_space.contains(obs)


# --- agreement with the single env -----------------------------------------------------------------
@pytest.mark.parametrize("env_id", [FES, HYBRID])
def test_sub_envs_match_single_envs_bit_for_bit_across_terminations(env_id):
    n = 6
    # A narrow safe range makes random stimulation end episodes at different steps.
    safe = (math.radians(-5.0), math.radians(75.0)) if env_id == FES else (math.radians(20.0), math.radians(100.0))
    kwargs = random_kwargs(env_id, safe_knee_angle=safe, duration=5.0)
    n_act = 1 if env_id == FES else 2
    n_term, n_trunc = compare_with_single_envs(env_id, n, 250, 11, kwargs, uniform_actions(n, n_act, low=-0.2))
    assert n_term >= 3 and n_trunc == 0  # autoresets after termination were exercised


@pytest.mark.parametrize("env_id", [FES, HYBRID])
def test_sub_envs_match_single_envs_across_truncation(env_id):
    n = 3
    kwargs = random_kwargs(env_id, duration=0.3)  # 30 steps per episode
    n_term, n_trunc = compare_with_single_envs(env_id, n, 100, 4, kwargs, uniform_actions(n, 2 if env_id == HYBRID else 1))
    assert n_trunc == 3 * n


def test_next_step_autoreset_returns_reset_obs_and_zero_reward():
    lo = math.radians(30.0)
    venv = make_vec(FES, 2, safe_knee_angle=(lo, math.radians(115.0)))
    venv.reset(seed=0)
    reference = gym.make(FES, safe_knee_angle=(lo, math.radians(115.0)))
    rest_obs, _ = reference.reset(seed=0)
    A = np.array([[1.0], [-1.0]])  # env 0 extends out of the safe range, env 1 rests
    for _ in range(300):
        obs, rew, term, trunc, info = venv.step(A)
        if term[0]:
            break
    assert term[0] and not term[1] and "safe range" in info["termination_reason"][0]
    assert info["termination_reason"][1] == ""
    assert info["knee_angle"][0] < lo
    obs, rew, term, trunc, info = venv.step(A)  # the action of env 0 is ignored
    assert np.array_equal(obs[0], rest_obs) and rew[0] == 0.0 and not term[0] and not trunc[0]
    assert info["time"][0] == 0.0 and info["stimulation"][0] == 0.0 and info["time"][1] > 0.0
    obs, rew, *_ = venv.step(A)
    assert rew[0] < 0.0 and obs[0, 5] == 1.0  # stepping again


@pytest.mark.parametrize("env_id", [FES, HYBRID])
def test_numpy_backend_agrees_with_numba(env_id):
    n = 5
    safe = (math.radians(-5.0), math.radians(75.0)) if env_id == FES else (math.radians(20.0), math.radians(100.0))
    kwargs = random_kwargs(env_id, safe_knee_angle=safe, observe="full", duration=5.0)
    n_act = 1 if env_id == FES else 2
    actions = uniform_actions(n, n_act, low=-0.2, seed=1)
    batch = [actions(t) for t in range(200)]
    runs = {}
    for backend in ("numba", "numpy"):
        venv = make_vec(env_id, n, backend=backend, **kwargs)
        trace = [venv.reset(seed=5)]
        trace += [venv.step(A) for A in batch]
        runs[backend] = trace
    n_term = 0
    for a, b in zip(runs["numba"], runs["numpy"]):
        assert np.allclose(a[0], b[0], rtol=0, atol=1e-6)  # float32 observations
        info_a, info_b = a[-1], b[-1]
        for key in info_a:
            if info_a[key].dtype == object:
                assert np.array_equal(info_a[key], info_b[key]), key
            else:
                assert np.allclose(info_a[key], info_b[key], rtol=0, atol=1e-9), key
        if len(a) == 5:
            assert np.allclose(a[1], b[1], rtol=0, atol=1e-9)
            assert np.array_equal(a[2], b[2]) and np.array_equal(a[3], b[3])
            n_term += a[2].sum()
    assert n_term >= 2


def test_numpy_backend_matches_single_envs():
    n = 4
    kwargs = random_kwargs(FES, safe_knee_angle=(math.radians(-5.0), math.radians(75.0)), duration=5.0)
    compare_with_single_envs(FES, n, 150, 2, kwargs, uniform_actions(n, 1, low=-0.2), backend="numpy", atol=1e-9)


def test_reset_with_a_seed_list_and_options():
    kwargs = random_kwargs(FES)
    venv = make_vec(FES, 3, **kwargs)
    obs, info = venv.reset(seed=[40, 7, 12])
    for k, s in enumerate([40, 7, 12]):
        o, i = gym.make(FES, **kwargs).reset(seed=s)
        assert np.array_equal(obs[k], o) and info["subject"][k] == i["subject"]
    obs, info = venv.reset(options={"subject": "kirsch2016/P2", "fatigue": 0.7})
    assert list(info["subject"]) == ["kirsch2016/P2"] * 3 and np.all(info["fatigue"] == 0.7)
    with pytest.raises(ConfigError, match="seeds"):
        venv.reset(seed=[1, 2])
    with pytest.raises(ConfigError, match="allowed"):
        venv.reset(options={"seed": 1})


# --- bad input -----------------------------------------------------------------------------------
@pytest.mark.parametrize("bad", [
    [[math.nan], [0.0]], [[0.0], [math.inf]], [[0.0], [1.01]], [[-2.0], [0.0]],  # values
    [0.0, 0.0], [[0.0, 0.0], [0.0, 0.0]], [[0.0]], [[[0.0]], [[0.0]]],  # shapes
], ids=str)
def test_bad_actions_raise(bad):
    venv = make_vec(FES, 2)
    venv.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        venv.step(np.array(bad))


def test_bad_hybrid_actions_raise():
    venv = make_vec(HYBRID, 2)
    venv.reset(seed=0)
    for bad in ([[0.0, 0.0], [0.0, math.nan]], [[0.0, -1.5], [0.0, 0.0]], [[0.0], [0.0]]):
        with pytest.raises(ValueError, match="action"):
            venv.step(np.array(bad))


def test_bad_vector_config_raises():
    with pytest.raises(ConfigError, match="allowed") as exc:
        make_vec(FES, 2, i_max=3.0)
    assert "'duration'" in str(exc.value) and isinstance(exc.value, TypeError)
    with pytest.raises(ConfigError, match="backend"):
        make_vec(FES, 2, backend="cuda")
    with pytest.raises(ConfigError, match="num_envs"):
        KneeFESVectorEnv(num_envs=0)
    with pytest.raises(ConfigError, match="dt"):
        make_vec(HYBRID, 2, dt=1.0)


def test_step_before_reset_raises():
    with pytest.raises(gym.error.ResetNeeded):
        make_vec(FES, 2).step(np.zeros((2, 1)))
