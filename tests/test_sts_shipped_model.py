"""The shipped sit-to-stand allocation agent (models/ppo_sts_allocation, LEARNED.md) loads through the
harness and acts as its allocator documents."""

from __future__ import annotations

import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import fes_gym  # noqa: F401  (registers the envs)
from agents.sit_to_stand_allocation import StsTorqueAllocator
from fes_gym.evaluation.policies import build_policy, make_model, parse_policy_spec
from fes_gym.evaluation.runner import run_episode

ROOT = Path(__file__).resolve().parents[1]
MODEL = "models/ppo_sts_allocation"
ENV_ID = "fes_gym/SitToStand-v0"


@pytest.fixture(autouse=True)
def _repo_root(monkeypatch):
    monkeypatch.chdir(ROOT)  # the spec is a relative path, as in configs/learned/sts_allocation.yaml


def _episode(subject: str = "heldout/STS-01", duration: float = 2.0):
    policy = build_policy(parse_policy_spec(f"ppo:{MODEL}"))
    env = gym.make(ENV_ID, subject=subject, task="sts_a", duration=duration)
    try:
        traj, extras = run_episode(env, policy, seed=0,
                                   model_factory=lambda d: make_model(ENV_ID, subject, d, {}, {}))
    finally:
        env.close()
    return policy, traj, extras


def test_shipped_folder_is_complete_and_small():
    folder = ROOT / MODEL
    for name in ("model.zip", "vecnormalize.pkl", "config.yaml", "train_info.json", "training_curves.png",
                 "progress.csv", "eval.csv"):
        assert (folder / name).is_file(), name
    assert not (folder / "checkpoints").exists()
    assert sum(f.stat().st_size for f in folder.iterdir()) < 2_500_000
    info = json.loads((folder / "train_info.json").read_text())
    assert info["algo"] == "ppo" and info["mode"] == "allocation" and info["env_id"] == ENV_ID
    assert "fes-gym train" in info["command"] and info["timesteps"] >= info["n_timesteps"]


def test_shipped_model_runs_a_few_steps_with_its_allocator():
    policy, traj, extras = _episode()
    assert isinstance(policy.allocator, StsTorqueAllocator) and policy.allocator.models[0].id == "heldout/STS-01"
    actions = np.asarray(traj["action"])
    assert actions.shape == (200, 6) and np.all(np.isfinite(actions)) and np.all(np.abs(actions) <= 1.0)
    assert not traj["terminated"]
    share = extras["policy_stats"]["fes_share_mean"]
    assert 0.0 <= share <= 1.0
    # the agent's share reaches the quadriceps once the knee asks for extension
    assert np.asarray(traj["stimulation"]).max() > 0.0


def test_shipped_model_is_deterministic():
    _, a, _ = _episode(duration=0.5)
    _, b, _ = _episode(duration=0.5)
    np.testing.assert_array_equal(a["action"], b["action"])
