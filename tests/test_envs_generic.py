"""Checks every registered env id passes, parametrized over the plant registry.

A new plant's ids run these automatically: Gymnasium's env checker without warnings, seeding bit
for bit, the native vector env against single envs across terminations, truncations and
``NEXT_STEP`` autoresets, ``reset_at``, bad input and rendering. Plant physics stays in the plant
test files.
"""

from __future__ import annotations

import gc
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import fes_gym
from fes_gym.errors import ConfigError

ENV_IDS = fes_gym.env_ids()
STEPS = 20  # control steps per short episode, so that runs cross truncations


def short(env_id: str) -> dict:
    """Kwargs for episodes of ``STEPS`` control steps of the env's default ``dt``."""
    return {"duration": STEPS * gym.make(env_id).unwrapped.config.dt}


def make_vec(env_id: str, n: int, **kwargs) -> gym.vector.VectorEnv:
    return gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", **kwargs)


def info_equal(a, b) -> bool:
    return np.array_equal(np.asarray(a), np.asarray(b))


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_check_env_passes_without_warnings(env_id):
    gc.collect()  # finalizers of earlier tests (unclosed files) warn now, not inside the check
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(gym.make(env_id).unwrapped, skip_render_check=True)
        check_env(gym.make(env_id, render_mode="rgb_array").unwrapped)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_same_seed_same_trajectory_bit_for_bit(env_id):
    def run(seed):
        env = gym.make(env_id, initial_angle_noise=0.1)
        rng = np.random.default_rng(3)
        out = [env.reset(seed=seed)[0]]
        for _ in range(30):
            obs, r, te, tr, info = env.step(rng.uniform(-1, 1, env.action_space.shape))
            out += [obs, r, info["time"]]
            if te or tr:
                out.append(env.reset()[0])
        return out

    a, b, c = run(5), run(5), run(6)
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    assert not np.array_equal(a[0], c[0])  # the seed draws the start


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_vector_sub_env_equals_single_env_across_autoresets(env_id):
    n, seed, steps = 3, 11, 3 * STEPS
    kwargs = dict(short(env_id), initial_angle_noise=0.1)
    venv = make_vec(env_id, n, **kwargs)
    envs = [gym.make(env_id, **kwargs) for _ in range(n)]
    obs, info = venv.reset(seed=seed)
    for k, env in enumerate(envs):
        o, i = env.reset(seed=seed + k)
        assert np.array_equal(obs[k], o)
        assert all(info_equal(info[key][k], i[key]) for key in i), env_id
    rng = np.random.default_rng(0)
    done = np.zeros(n, bool)
    ends = 0
    for _ in range(steps):
        A = rng.uniform(-1, 1, venv.action_space.shape)
        obs, rew, term, trunc, info = venv.step(A)
        for k, env in enumerate(envs):
            if done[k]:  # NEXT_STEP autoreset: the action is ignored, reward 0, no flags
                o, i = env.reset()
                r, te, tr = 0.0, False, False
            else:
                o, r, te, tr, i = env.step(A[k])
            assert np.array_equal(obs[k], o) and rew[k] == r and term[k] == te and trunc[k] == tr
            assert info["termination_reason"][k] == i.pop("termination_reason", "")
            changed = [key for key in i if not info_equal(info[key][k], i[key])]
            assert not changed, f"{env_id}: sub-env {k} differs in {changed}"
            done[k] = te or tr
            ends += te or tr
    assert ends >= n  # every sub-env ended at least once


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_reset_at(env_id):
    venv = make_vec(env_id, 3, initial_angle_noise=0.1)
    with pytest.raises(gym.error.ResetNeeded):
        venv.reset_at([0])
    venv.reset(seed=1)
    for _ in range(3):
        venv.step(np.zeros(venv.action_space.shape))
    obs, info = venv.reset_at([2, 0], options=[{"fatigue": 0.5}, None], seeds=[40, 41])
    assert info["time"].tolist() == [0.0, info["time"][1], 0.0] and info["time"][1] > 0
    single = gym.make(env_id, initial_angle_noise=0.1)
    o, i = single.reset(seed=40, options={"fatigue": 0.5})
    assert np.array_equal(obs[2], o) and np.all(np.asarray(info["fatigue"][2]) == 0.5)
    o, _ = single.reset(seed=41)
    assert np.array_equal(obs[0], o)
    obs, info = venv.reset_at(1, options={"fatigue": 0.7})  # one dict for every index
    assert np.all(np.asarray(info["fatigue"][1]) == 0.7)
    for bad in ([3], [-1], ["0"]):
        with pytest.raises(ConfigError, match="reset_at index"):
            venv.reset_at(bad)
    with pytest.raises(ConfigError, match="one entry per index"):
        venv.reset_at([0, 1], options=[{}])
    with pytest.raises(ConfigError, match="one entry per index"):
        venv.reset_at([0, 1], seeds=[1])
    with pytest.raises(ConfigError, match="reset options"):
        venv.reset_at([0], options={"colour": 1})


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_vector_seeds(env_id):
    venv = make_vec(env_id, 2)
    for bad in ("0", 1.5, -1, True, [0], [0, "1"]):
        with pytest.raises(ConfigError, match="seed"):
            venv.reset(seed=bad)
    with pytest.raises(ConfigError, match="num_envs"):
        make_vec(env_id, 0)
    with pytest.raises(ConfigError, match="backend"):
        make_vec(env_id, 2, backend="cuda")
    with pytest.raises(gym.error.ResetNeeded):
        venv.step(np.zeros(venv.action_space.shape))
    noisy = make_vec(env_id, 2, initial_angle_noise=0.1)
    a, _ = noisy.reset(seed=[4, 9])
    b, _ = make_vec(env_id, 2, initial_angle_noise=0.1).reset(seed=np.int64(4))
    assert np.array_equal(a[0], b[0]) and not np.array_equal(a[1], b[1])


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_unknown_kwargs_list_the_allowed_ones(env_id):
    with pytest.raises(ConfigError, match=r"unknown keyword argument.*\['colour'\].*allowed: \[.*'dt'"):
        gym.make(env_id, colour="red")
    with pytest.raises(ConfigError, match=r"unknown keyword argument.*allowed"):
        make_vec(env_id, 2, colour="red")


@pytest.mark.filterwarnings("ignore:.*render_mode.*:UserWarning")  # Gymnasium's note on the bad mode
@pytest.mark.parametrize("env_id", ENV_IDS)
@pytest.mark.parametrize("kwargs, field", [
    ({"render_mode": "ansi"}, "render_mode"), ({"backend": "cuda"}, "backend"),
    ({"dt": "0.01"}, "dt"), ({"dt": True}, "dt"), ({"dt": 1.0}, "dt"), ({"duration": True}, "duration"),
    ({"duration": 0.0}, "duration"), ({"duration": 1e-4}, "duration"), ({"substeps": True}, "substeps"),
    ({"substeps": 2.0}, "substeps"), ({"fatigue": "false"}, "fatigue"), ({"observe": "all"}, "observe"),
    ({"reward_weights": {"nope": 1.0}}, "reward_weights"), ({"initial_angle_noise": -1.0}, "initial_angle_noise"),
])
def test_bad_kwargs_name_the_field(env_id, kwargs, field):
    with pytest.raises(ConfigError, match=field):
        gym.make(env_id, **kwargs)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_numpy_scalars_are_accepted(env_id):
    dt = gym.make(env_id).unwrapped.config.dt
    env = gym.make(env_id, dt=np.float64(dt), substeps=np.int64(2), duration=np.int64(1), fatigue=np.bool_(True))
    env.reset(seed=0)
    assert env.unwrapped.config.substeps == 2 and type(env.unwrapped.config.substeps) is int
    assert env.unwrapped.config.dt == dt and type(env.unwrapped.config.dt) is float


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_bad_actions_raise(env_id):
    env = gym.make(env_id)
    n = env.action_space.shape[0]
    with pytest.raises(gym.error.ResetNeeded):
        env.unwrapped.step(np.zeros(n))
    env.reset(seed=0)
    for bad in ([np.nan] * n, [np.inf] * n, [1.5] * n, [-1.01] * n, [0.0] * (n + 1), [[0.0] * n], ["a"] * n):
        with pytest.raises(ValueError, match="action"):
            env.unwrapped.step(bad)
    venv = make_vec(env_id, 2)
    venv.reset(seed=0)
    for bad in (np.full((2, n), np.nan), np.full((2, n), 2.0), np.zeros((3, n)), np.zeros(n)):
        with pytest.raises(ValueError, match="action"):
            venv.step(bad)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_bad_reset_options_raise(env_id):
    env = gym.make(env_id)
    with pytest.raises(ConfigError, match=r"reset options.*\['colour'\].*allowed"):
        env.reset(seed=0, options={"colour": 1})
    for value in (0.0, 1.5, np.nan):
        with pytest.raises(ConfigError, match="fatigue"):
            env.reset(seed=0, options={"fatigue": value})
    with pytest.raises(ConfigError, match="state"):
        env.reset(seed=0, options={"state": [0.0]})
    with pytest.raises(ConfigError, match="subject"):
        env.reset(seed=0, options={"subject": "nobody/none"})
    other = [i for i in ENV_IDS if fes_gym.plant_of_env(i) is not fes_gym.plant_of_env(env_id)]
    if other:  # a subject of another plant is refused by name
        foreign = gym.make(other[0]).unwrapped.subject
        with pytest.raises(ConfigError, match="plant"):
            env.reset(seed=0, options={"subject": foreign})


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_step_after_truncation_raises(env_id):
    env = gym.make(env_id, **short(env_id))
    env.reset(seed=0)
    rest = np.zeros(env.action_space.shape)
    truncated = False
    for _ in range(STEPS):
        *_, terminated, truncated, _ = env.step(rest)
        if terminated:
            pytest.skip("terminated before the end of the episode")
    assert truncated
    with pytest.raises(gym.error.ResetNeeded, match="truncated"):
        env.unwrapped.step(rest)
    env.reset()
    env.step(rest)  # a reset starts over


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_rendering(env_id):
    pytest.importorskip("pygame")
    env = gym.make(env_id, render_mode="rgb_array")
    with pytest.raises(gym.error.ResetNeeded):
        env.unwrapped.render()
    env.reset(seed=0)
    frame = env.render()
    assert frame.ndim == 3 and frame.shape[2] == 3 and frame.dtype == np.uint8 and frame.shape[0] > 0
    env.step(env.action_space.sample())
    assert env.render().shape == frame.shape
    plain = gym.make(env_id)
    plain.reset(seed=0)
    assert plain.render() is None
    # one frame per control step: a recorded video plays in real time
    assert env.metadata["render_fps"] == 1.0 / env.unwrapped.config.dt
    assert gym.make(env_id, dt=0.004).metadata["render_fps"] == 250.0


def test_without_numba_every_env_falls_back_to_numpy():
    """One backend resolution for single and vector envs (make_vec once refused the knee's fallback)."""
    import os
    import subprocess
    import sys
    from pathlib import Path

    root = str(Path(fes_gym.__file__).resolve().parents[1])
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([root, os.environ.get("PYTHONPATH", "")])}

    code = ("import sys; sys.modules['numba'] = None\n"
            "import gymnasium as gym, numpy as np, fes_gym\n"
            "for e in fes_gym.env_ids():\n"
            "    v = gym.make_vec(e, num_envs=2, vectorization_mode='vector_entry_point', duration=0.1)\n"
            "    v.reset(seed=0); v.step(np.zeros(v.action_space.shape))\n"
            "    s = gym.make(e); s.reset(seed=0); s.step(np.zeros(s.action_space.shape))\n"
            "    print(e, v.unwrapped.backend, s.unwrapped.backend)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, env=env)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == [w for e in ENV_IDS for w in (e, "numpy", "numpy")]
