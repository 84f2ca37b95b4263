"""Every registered env, single and native vector, pickles and deep-copies before and after reset,
and the copy continues the original's trajectory bit for bit (in this process and in a new one).

Kernels are pickled by reference to their factory (:mod:`fes_gym.plants.kernel_cache`), so these
tests also check that a copy holds no array that a view of the original's state has become.
"""

from __future__ import annotations

import copy
import os
import pickle
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import fes_gym

ENV_IDS = fes_gym.env_ids()
EPISODE = 8  # control steps per episode: the runs below cross truncations and autoresets
COPIERS = {"pickle": lambda env: pickle.loads(pickle.dumps(env)), "deepcopy": copy.deepcopy}


def short(env_id: str) -> dict:
    return {"duration": EPISODE * gym.make(env_id).unwrapped.config.dt}


def make_vec(env_id: str, n: int = 3) -> gym.vector.VectorEnv:
    return gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", **short(env_id))


def run(env, steps: int, action_seed: int) -> list:
    """Step outputs under uniform random actions; a single env is reset (unseeded) when its episode
    ends, so the copy's generator state is part of what is compared."""
    rng = np.random.default_rng(action_seed)
    shape = env.action_space.shape
    out = []
    for _ in range(steps):
        step = env.step(rng.uniform(-1.0, 1.0, shape))
        out.append(step)
        if not isinstance(env, gym.vector.VectorEnv) and (step[2] or step[3]):
            out.append(env.reset())
    return out


def assert_same_outputs(a: list, b: list) -> None:
    assert len(a) == len(b)
    for x, y in zip(a, b, strict=True):
        assert len(x) == len(y)
        for u, v in zip(x, y, strict=True):
            if isinstance(u, dict):
                assert u.keys() == v.keys()
                bad = [k for k in u if not np.array_equal(np.asarray(u[k]), np.asarray(v[k]))]
                assert not bad, bad
            else:
                assert np.asarray(u).dtype == np.asarray(v).dtype
                assert np.array_equal(u, v), (u, v)


@pytest.mark.parametrize("how", COPIERS)
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_copy_before_reset_runs_as_the_original(env_id, how):
    env = gym.make(env_id, **short(env_id))
    twin = COPIERS[how](env)
    expected = [env.reset(seed=3), *run(env, 2 * EPISODE, action_seed=1)]
    assert_same_outputs([twin.reset(seed=3), *run(twin, 2 * EPISODE, action_seed=1)], expected)


@pytest.mark.parametrize("how", COPIERS)
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_copy_mid_episode_continues_bit_for_bit(env_id, how):
    env = gym.make(env_id, **short(env_id))
    env.reset(seed=5)
    run(env, EPISODE // 2, action_seed=2)
    twin = COPIERS[how](env)
    # the original runs first: a copy that shared state with it would then diverge
    expected = run(env, 2 * EPISODE, action_seed=3)
    assert_same_outputs(run(twin, 2 * EPISODE, action_seed=3), expected)


@pytest.mark.parametrize("how", COPIERS)
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_vector_env_copy_continues_across_autoresets(env_id, how):
    vec = make_vec(env_id)
    assert_same_outputs([COPIERS[how](vec).reset(seed=7)], [vec.reset(seed=7)])
    run(vec, EPISODE // 2, action_seed=4)
    twin = COPIERS[how](vec)
    expected = run(vec, 3 * EPISODE, action_seed=5)  # every sub-env autoresets at least twice
    assert_same_outputs(run(twin, 3 * EPISODE, action_seed=5), expected)


def test_a_pickled_env_continues_in_a_new_process():
    """The case pickling is for (subprocess workers, Ray): kernels are rebuilt there, not copied."""
    cases = []
    for env_id in ENV_IDS:
        for env in (gym.make(env_id, **short(env_id)), make_vec(env_id)):
            env.reset(seed=11)
            run(env, EPISODE // 2, action_seed=6)
            blob = pickle.dumps(env)
            cases.append((env_id, blob, run(env, 2 * EPISODE, action_seed=7)))
    root = str(Path(fes_gym.__file__).resolve().parents[1])
    tests = str(Path(__file__).resolve().parent)  # conftest registers the test session's plants
    code = ("import pickle, sys\nsys.path[:0] = [sys.argv[1], sys.argv[2]]\nimport conftest, test_env_pickle as t\n"
            "cases = pickle.load(sys.stdin.buffer)\n"
            "pickle.dump([t.run(pickle.loads(blob), 2 * t.EPISODE, action_seed=7) for _, blob, _ in cases],"
            " sys.stdout.buffer)\n")
    out = subprocess.run([sys.executable, "-c", code, root, tests], input=pickle.dumps(cases), capture_output=True,
                         timeout=600, env={**os.environ, "PYTHONPATH": os.pathsep.join([root, tests])})
    assert out.returncode == 0, out.stderr.decode()
    for (env_id, _, expected), got in zip(cases, pickle.loads(out.stdout), strict=True):
        try:
            assert_same_outputs(got, expected)
        except AssertionError as exc:
            raise AssertionError(f"{env_id}: {exc}") from exc


def test_a_task_given_as_a_lambda_does_not_pickle():
    """Documented: user functions in the config (task, disturbance, subject sampler) must be
    importable functions for the env to pickle; a lambda is not."""
    env_id = ENV_IDS[0]
    env = gym.make(env_id, disturbance=lambda t: 0.0)
    with pytest.raises((pickle.PicklingError, AttributeError, TypeError), match="lambda"):
        pickle.dumps(env)
    assert copy.deepcopy(env).unwrapped.config is not env.unwrapped.config  # deepcopy keeps the function
