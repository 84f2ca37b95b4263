"""RL Baselines3 Zoo trains on the registered ids with the project's own hyperparameter files.

``configs/rl_zoo/<algo>.yaml`` are generated from ``configs/agents/*.yaml`` (``python -m
agents.rl_zoo``); these tests check that the shipped files are the generated ones and carry the
training configs' numbers, and run ``rl_zoo3.train`` for a few hundred steps (skipped where
rl_zoo3 is not installed: ``pip install -e '.[zoo]'``). ``pytest -m slow tests/test_rl_zoo.py``
adds the SAC run on ``fes_gym/Cycle-v0`` (its kernels take a while to compile).
"""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import yaml

from agents.config import algo_hyperparameters, load_config
from agents.rl_zoo import WRAPPER, ZOO_DIR, ZOO_SOURCES, render_zoo_file, training_setup
from agents.vec_env import make_single_env
from fes_gym.errors import ConfigError

REPO = Path(__file__).resolve().parents[1]
HYBRID, CYCLE = "fes_gym/KneeHybrid-v0", "fes_gym/Cycle-v0"
PPO_KNEE = "configs/agents/ppo_knee_hybrid_allocation.yaml"


def _zoo(algo: str) -> dict:
    return yaml.safe_load((REPO / ZOO_DIR / f"{algo}.yaml").read_text())


@pytest.mark.parametrize("algo", sorted(ZOO_SOURCES))
def test_the_shipped_zoo_files_are_the_generated_ones(algo):
    assert (REPO / ZOO_DIR / f"{algo}.yaml").read_text() == render_zoo_file(algo), \
        "configs/agents changed: regenerate with `python -m agents.rl_zoo`"


@pytest.mark.parametrize("algo", sorted(ZOO_SOURCES))
def test_zoo_entries_carry_the_numbers_of_the_training_configs(algo):
    import torch.nn as nn

    zoo = _zoo(algo)
    trained_ids = {load_config(f).env_id for f in (REPO / "configs/agents").glob(f"{algo}_*.yaml")}
    assert set(zoo) == trained_ids  # every registered id the project trains this algorithm on
    for name in ZOO_SOURCES[algo]:
        source = f"configs/agents/{name}.yaml"
        raw = yaml.safe_load((REPO / source).read_text())
        entry = zoo[raw["env_id"]]
        assert entry["env_wrapper"] == [{WRAPPER: {"config": source}}]
        assert (entry["policy"], entry["n_timesteps"], entry["n_envs"]) == \
            (raw.get("policy", "MlpPolicy"), raw["n_timesteps"], raw.get("n_envs", 1))
        assert entry["env_kwargs"] == {**raw.get("env_kwargs", {}), **raw.get("train_env_kwargs", {})}
        assert {k: entry["normalize"][k] for k in raw["normalize"]} == raw["normalize"]
        hyper = {k: v for k, v in raw.items() if k in algo_hyperparameters(algo)}
        assert hyper and {k: entry[k] for k in hyper if k != "policy_kwargs"} == \
            {k: v for k, v in hyper.items() if k != "policy_kwargs"}
        # RL Zoo evaluates policy_kwargs with torch.nn as `nn`
        policy_kwargs = eval(entry["policy_kwargs"], {"nn": nn})
        activations = {"tanh": nn.Tanh}
        expected = dict(raw["policy_kwargs"])
        if "activation_fn" in expected:
            expected["activation_fn"] = activations[expected["activation_fn"]]
        assert policy_kwargs == expected


def test_training_setup_is_a_training_sub_env_of_the_config():
    cfg = load_config(REPO / PPO_KNEE)
    entry = _zoo("ppo")[HYBRID]
    env = training_setup(gym.make(HYBRID, **entry["env_kwargs"]), PPO_KNEE)
    twin = make_single_env(HYBRID, cfg.env_kwargs, cfg.allocation, cfg.domain_randomization["initial_fatigue"])
    assert env.observation_space == twin.observation_space and env.action_space == twin.action_space
    env.reset(seed=3)
    first = env.unwrapped.subject
    assert first.id != "kirsch2016/SCI"  # a virtual subject drawn around the base
    env.reset()
    assert env.unwrapped.subject != first  # a new one every episode
    env.reset(seed=3)
    assert env.unwrapped.subject == first  # reproducible from the seed
    with pytest.raises(ConfigError, match="a training config of fes_gym/KneeHybrid-v0, used on fes_gym/Cycle-v0"):
        training_setup(gym.make(CYCLE), PPO_KNEE)


@pytest.mark.skipif(importlib.util.find_spec("rl_zoo3") is None,
                    reason="rl_zoo3 is not installed (pip install -e '.[zoo]')")
@pytest.mark.parametrize("algo, env_id, budget", [
    ("ppo", HYBRID, ["-n", "256", "-params", "n_envs:1", "n_steps:256", "batch_size:64"]),
    pytest.param("sac", CYCLE, ["-n", "64", "-params", "n_envs:1", "learning_starts:16"], marks=pytest.mark.slow),
])
def test_rl_zoo_trains_with_the_project_file_and_the_model_loads_and_steps(algo, env_id, budget, tmp_path):
    from stable_baselines3 import PPO, SAC
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    env = {**os.environ, "PYTHONPATH": str(REPO)}
    cmd = [sys.executable, "-m", "rl_zoo3.train", "--algo", algo, "--env", env_id, "--gym-packages", "fes_gym",
           "--conf-file", str(REPO / ZOO_DIR / f"{algo}.yaml"), "-f", "logs", "--eval-freq", "-1", "--seed", "0",
           "--num-threads", "1", "--device", "cpu", *budget]
    proc = subprocess.run(cmd, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    run = tmp_path / "logs" / algo / f"{env_id.replace('/', '-')}_1"
    model = {"ppo": PPO, "sac": SAC}[algo].load(run / f"{env_id.replace('/', '-')}.zip", device="cpu")
    entry = _zoo(algo)[env_id]
    config = entry["env_wrapper"][0][WRAPPER]["config"]
    venv = VecNormalize.load(str(run / env_id.replace("/", "-") / "vecnormalize.pkl"),
                             DummyVecEnv([lambda: training_setup(gym.make(env_id, **entry["env_kwargs"]), config)]))
    venv.training, venv.norm_reward = False, False
    assert model.observation_space == venv.observation_space and model.action_space == venv.action_space
    venv.seed(0)
    obs = venv.reset()
    for _ in range(10):
        action, _ = model.predict(obs, deterministic=True)
        obs, reward, done, _ = venv.step(action)
        assert np.isfinite(obs).all() and np.isfinite(reward).all()
    assert not done.any()  # ten decisions into an episode of a minute
