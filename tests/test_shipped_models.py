"""The shipped allocation agents (models/, LEARNED.md) load through the harness and act sanely."""

from __future__ import annotations

import json
import math
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import fes_gym  # noqa: F401  (registers the envs)
from fes_gym.evaluation.policies import build_policy, make_model, parse_policy_spec
from fes_gym.evaluation.runner import run_episode

ROOT = Path(__file__).resolve().parents[1]
MODELS = {"ppo": "models/ppo_knee_hybrid_allocation", "sac": "models/sac_knee_hybrid_allocation"}
SHIPPED_FILES = ("model.zip", "vecnormalize.pkl", "config.yaml", "train_info.json", "training_curves.png",
                 "progress.csv", "eval.csv")
ENV_ID = "fes_gym/KneeHybrid-v0"


@pytest.fixture(autouse=True)
def _repo_root(monkeypatch):
    monkeypatch.chdir(ROOT)  # the specs are relative paths, as in configs/learned/*.yaml


def _policy(algo: str):
    return build_policy(parse_policy_spec(f"{algo}:{MODELS[algo]}"))


def _episode(policy, duration: float = 2.0):
    env = gym.make(ENV_ID, subject="kirsch2016/SCI", task="ch6_step", duration=duration)

    def factory(description):
        return make_model(ENV_ID, "kirsch2016/SCI", description, {}, {})

    try:
        return run_episode(env, policy, seed=0, model_factory=factory)
    finally:
        env.close()


@pytest.mark.parametrize("algo", sorted(MODELS))
def test_shipped_folder_is_complete_and_small(algo):
    folder = ROOT / MODELS[algo]
    for name in SHIPPED_FILES:
        assert (folder / name).is_file(), name
    assert not (folder / "checkpoints").exists() and not list(folder.glob("*replay_buffer*"))
    assert sum(f.stat().st_size for f in folder.iterdir()) < 2_500_000
    info = json.loads((folder / "train_info.json").read_text())
    assert info["algo"] == algo and info["mode"] == "allocation"
    assert "fes-gym train" in info["command"] and isinstance(info["seed"], int)
    assert 0 < info["wall_s"] < 30 * 60  # the project's budget: < 30 min on 2 cores
    assert info["timesteps"] >= info["n_timesteps"]


@pytest.mark.parametrize("algo", sorted(MODELS))
def test_shipped_model_runs_a_short_episode_in_the_harness(algo):
    policy = _policy(algo)
    assert policy.mode == "allocation" and policy.config.algo == algo
    traj, extras = _episode(policy)
    actions = traj["action"]
    assert actions.shape == (200, 2)
    assert np.all(np.isfinite(actions)) and np.all(np.abs(actions) <= 1.0)
    assert not traj["terminated"]
    share = extras["policy_stats"]["fes_share_mean"]
    assert 0.0 <= share <= 1.0
    # before the step at t = 2 s (the last sample) the outer loop holds the rest angle within 1 deg
    before = traj["time"] < 2.0 - 1e-9
    assert before.sum() == 200 and np.max(np.abs(np.degrees(traj["error"][before]))) < 1.0


@pytest.mark.parametrize("algo", sorted(MODELS))
def test_shipped_model_is_deterministic(algo):
    first, second = _policy(algo), _policy(algo)
    a, _ = _episode(first, duration=1.0)
    b, _ = _episode(second, duration=1.0)
    np.testing.assert_array_equal(a["action"], b["action"])
    # same agent observation -> same agent action, twice, from one policy
    env = gym.make(ENV_ID, subject="kirsch2016/SCI", task="ch6_step", duration=1.0)
    obs, info = env.reset(seed=0)
    first.reset(env.unwrapped.description, make_model(ENV_ID, "kirsch2016/SCI", env.unwrapped.description, {}, {}))
    agent_obs = first.agent_observation(obs, info)
    x1, x2 = first.predict(agent_obs), first.predict(agent_obs.copy())
    np.testing.assert_array_equal(x1, x2)
    assert x1.shape == (1, 1) and math.isfinite(float(x1[0, 0])) and abs(float(x1[0, 0])) <= 1.0
    env.close()
