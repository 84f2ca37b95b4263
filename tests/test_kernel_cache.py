"""numba's disk cache serves every kernel: once a process has run an env, the next compiles nothing
(no clock is read: numba's dispatcher statistics count loads from the cache and compilations).

The fingerprint that keys the cache (:func:`fes_gym.plants._jit.kernel_fingerprint`) must change
with anything the compiled code depends on, and only with that.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import fes_gym
from fes_gym.plants._jit import kernel_fingerprint

ENV_IDS = fes_gym.env_ids()

# Runs every env id (single and native vector env) a few steps and reports, per id, a digest of the
# outputs and the kernels' cache loads and compilations made for that id.
SCRIPT = """
import gc, hashlib, json, sys
import gymnasium as gym, numpy as np
import conftest, fes_gym
from numba.core.dispatcher import Dispatcher

def counts():
    ds = [d for d in gc.get_objects() if isinstance(d, Dispatcher) and d.py_func.__module__.startswith("fes_gym")]
    return (sum(sum(d.stats.cache_hits.values()) for d in ds), sum(sum(d.stats.cache_misses.values()) for d in ds))

report = {}
for env_id in fes_gym.env_ids():
    before = counts()
    h = hashlib.sha256()
    env = gym.make(env_id)
    vec = gym.make_vec(env_id, num_envs=2, vectorization_mode="vector_entry_point")
    h.update(env.reset(seed=0)[0].tobytes() + vec.reset(seed=0)[0].tobytes())
    rng = np.random.default_rng(0)
    for _ in range(5):
        a = rng.uniform(-1.0, 1.0, env.action_space.shape)
        h.update(env.step(a)[0].tobytes() + env.step(a.astype(np.float32))[0].tobytes())
        h.update(vec.step(np.stack([a, -a]))[0].tobytes())
    after = counts()
    report[env_id] = [h.hexdigest(), after[0] - before[0], after[1] - before[1]]
print(json.dumps(report))
"""


@pytest.fixture(scope="module")
def two_runs() -> tuple[dict, dict]:
    """The report of a process that warms the cache (it may find it warm already), then of the next."""
    root = str(Path(fes_gym.__file__).resolve().parents[1])
    tests = str(Path(__file__).resolve().parent)  # conftest registers the test session's plants
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([root, tests, os.environ.get("PYTHONPATH", "")])}
    reports = []
    for _ in range(2):
        out = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, timeout=600, env=env)
        assert out.returncode == 0, out.stderr
        assert "Cannot cache" not in out.stderr, out.stderr
        reports.append(json.loads(out.stdout))
    return reports[0], reports[1]


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_a_second_process_loads_every_kernel_from_the_cache(env_id, two_runs):
    first, second = two_runs
    digest, hits, misses = second[env_id]
    assert misses == 0, f"{misses} kernels compiled again"
    # (a cold first process also counts the callees it compiled; a warm one loads only the callers)
    assert hits > 0 or sum(first[env_id][1:]) == 0
    assert digest == first[env_id][0]  # loaded kernels compute what freshly compiled ones did


def test_at_least_the_shipped_plants_use_compiled_kernels(two_runs):
    """The check above is not vacuous: the shipped envs run numba kernels."""
    _, second = two_runs
    assert all(second[e][1] > 0 for e in ("fes_gym/KneeFES-v0", "fes_gym/Cycle-v0"))


def _closure(scale, callee):
    def f(x):
        return callee(x) * scale
    return f


def _square(x):
    return x * x


def _cube(x):
    return x * x * x


def test_the_fingerprint_follows_closure_values_callees_and_code():
    base = kernel_fingerprint(_closure(2.0, _square))
    assert kernel_fingerprint(_closure(2.0, _square)) == base  # a rebuilt closure: same key
    assert kernel_fingerprint(_closure(3.0, _square)) != base  # another closure value
    assert kernel_fingerprint(_closure(2.0, _cube)) != base  # another callee
    assert kernel_fingerprint(_square) != kernel_fingerprint(_cube)


def test_the_fingerprint_follows_the_globals_a_kernel_reads():
    namespace: dict = {"GAIN": 1.0}
    exec("def g(x):\n    return GAIN * x.real", namespace)  # .real: an attribute, not a global
    before = kernel_fingerprint(namespace["g"])
    namespace["GAIN"] = 2.0
    assert kernel_fingerprint(namespace["g"]) != before


def test_an_unknown_closure_value_refuses_a_key():
    with pytest.raises(TypeError, match="cannot fingerprint"):
        kernel_fingerprint(_closure(object(), _square))
