"""SB3 side (agents): the VecEnv adapter, training, saving, reloading, configs, CLI."""

from __future__ import annotations

import json
import math
import pickle
import sys
import types

import gymnasium as gym
import numpy as np
import pytest
import torch
import yaml

import fes_gym  # noqa: F401
from agents.allocation import AllocationConfig
from agents.config import TrainConfig, load_config
from agents.policy import TrainedPolicy, load_trained_policy, register_with_harness
from agents.train import train
from agents.vec_env import FesSB3VecEnv, make_single_env
from fes_gym.errors import ConfigError
from fes_gym.subjects import SubjectSampler

HYBRID = "fes_gym/KneeHybrid-v0"


# --- adapter ------------------------------------------------------------------------------
def _compare_with_single_envs(env_kwargs, allocation, initial_fatigue, actions, seed=11):
    """Run the adapter and, per sub-env, a single env seeded ``seed + j``; compare everything."""
    n_steps, n = actions.shape[:2]
    venv = FesSB3VecEnv(HYBRID, n, env_kwargs, allocation, initial_fatigue)
    venv.seed(seed)
    obs = [venv.reset()]
    rewards, dones, infos = [], [], []
    for k in range(n_steps):
        o, r, d, i = venv.step(actions[k])
        obs.append(o), rewards.append(r), dones.append(d), infos.append(i)
    ended = {"truncated": 0, "terminated": 0}
    for j in range(n):
        env = make_single_env(HYBRID, env_kwargs, allocation, initial_fatigue)
        o, _ = env.reset(seed=seed + j)
        np.testing.assert_array_equal(o, obs[0][j])
        for k in range(n_steps):
            o, r, terminated, truncated, _ = env.step(actions[k, j])
            assert dones[k][j] == (terminated or truncated)
            assert rewards[k][j] == np.float32(r)
            if terminated or truncated:
                ended["terminated" if terminated else "truncated"] += 1
                # SB3 semantics: the last observation travels in the info ...
                np.testing.assert_array_equal(infos[k][j]["terminal_observation"], o)
                assert infos[k][j]["TimeLimit.truncated"] == (truncated and not terminated)
                o, _ = env.reset()  # ... and the step already returns the next episode's start
            np.testing.assert_array_equal(o, obs[k + 1][j])
    return ended


def test_adapter_allocation_mode_matches_single_envs():
    rng = np.random.default_rng(0)
    sampler = SubjectSampler(bases=("kirsch2016/SCI",))
    actions = rng.uniform(-1, 1, (250, 3, 1)).astype(np.float32)
    ended = _compare_with_single_envs({"duration": 1.0, "subject": sampler}, AllocationConfig(), (0.3, 1.0),
                                      actions)
    assert ended["truncated"] == 6


def test_adapter_direct_mode_with_terminations_matches_single_envs():
    rng = np.random.default_rng(1)
    actions = rng.uniform(-1, 1, (300, 3, 2)).astype(np.float32)
    actions[:, :2, 1] = rng.uniform(0.6, 1.0, (300, 2))  # strong extension: the knee leaves its safe range
    actions[:, 2] = (-1.0, 0.0)  # no actuation: the third sub-env runs to the time limit
    ended = _compare_with_single_envs({"duration": 1.0, "safe_knee_angle": (0.3, 1.6)}, None, None, actions)
    assert ended["terminated"] > 0 and ended["truncated"] > 0


def test_adapter_random_initial_fatigue_and_held_out_subjects():
    venv = FesSB3VecEnv(HYBRID, 4, {"duration": 0.5}, None, (0.4, 0.9),
                         subjects=["kirsch2016/SCI", "kirsch2016/SCI", "kirsch2016/P1", "kirsch2016/P2"])
    venv.seed(3)
    venv.reset()
    mu0 = venv.step_info["fatigue"].copy()
    assert np.all((mu0 >= 0.4) & (mu0 <= 0.9)) and len(set(mu0)) == 4
    assert list(venv.step_info["subject"]) == ["kirsch2016/SCI", "kirsch2016/SCI", "kirsch2016/P1", "kirsch2016/P2"]
    venv.seed(3)
    venv.reset()
    np.testing.assert_array_equal(venv.step_info["fatigue"], mu0)  # same seed, same draws


# --- training, saving, reloading ------------------------------------------------------------
def _base_config(algo: str, **extra) -> dict:
    cfg = {
        "env_id": HYBRID, "algo": algo, "n_timesteps": 2048, "n_envs": 4, "seed": 3, "mode": "allocation",
        "allocation": {"outer_law": "pd", "residual_torque": 1.0},
        "env_kwargs": {"task": "ch6_step", "duration": 3.0},
        "domain_randomization": {"subjects": {"bases": ["kirsch2016/SCI"]}, "initial_fatigue": [0.6, 1.0]},
        "normalize": True,
        "evaluation": {"freq": 1024, "n_subjects": 2},
        "policy_kwargs": {"net_arch": [32, 32]},
    }
    cfg.update(extra)
    return cfg


def _observation_batch(policy: TrainedPolicy, n: int = 64) -> np.ndarray:
    rng = np.random.default_rng(0)
    space = policy.agent.observation_space
    low, high = np.maximum(space.low, -3.0), np.minimum(space.high, 3.0)
    return rng.uniform(low, high, (n, space.shape[0])).astype(np.float32)


def _plain_env_rollout(policy: TrainedPolicy, env_kwargs: dict, subject, seed: int) -> np.ndarray:
    env = gym.make(HYBRID, **{**env_kwargs, "subject": subject})
    obs, info = env.reset(seed=seed)
    policy.reset(env.unwrapped.description)
    actions = []
    while True:
        a = policy.act(obs, info)
        actions.append(a)
        obs, _, terminated, truncated, info = env.step(a)
        if terminated or truncated:
            return np.array(actions)


def _adapter_rollout(policy: TrainedPolicy, env_kwargs: dict, subject, seed: int, allocation) -> np.ndarray:
    """The saved model through the training adapter (1 sub-env): env actions per step."""
    venv = FesSB3VecEnv(HYBRID, 1, {**env_kwargs, "subject": subject}, allocation)
    venv.seed(seed)
    obs = venv.reset()
    actions = []
    for _ in range(venv.native._n_steps):
        agent_action = policy.predict(obs)
        env_action, _ = venv.allocator.command(agent_action)
        actions.append(env_action[0])
        obs, _, dones, _ = venv.step(agent_action)
    assert dones[0]
    return np.array(actions)


def test_ppo_allocation_train_save_reload(tmp_path):
    train(_base_config("ppo", n_steps=256, batch_size=256, n_epochs=2), tmp_path, command="pytest")
    for name in ("model.zip", "vecnormalize.pkl", "config.yaml", "progress.csv", "monitor.csv", "eval.csv",
                 "training_curves.png", "train_info.json", "best_model.zip"):
        assert (tmp_path / name).is_file(), name
    info = json.loads((tmp_path / "train_info.json").read_text())
    assert info["command"] == "pytest" and info["seed"] == 3 and info["timesteps"] == 2048
    assert info["steps_per_s"] > 0 and info["versions"]["stable_baselines3"]
    assert math.isfinite(info["final_evaluation"]["rmse_deg"])
    evals = (tmp_path / "eval.csv").read_text().splitlines()
    assert len(evals) == 1 + 2 + 1  # header, two periodic evaluations, the final one
    # The resolved config reloads to the same configuration.
    resolved = load_config(tmp_path / "config.yaml")
    assert resolved.to_dict() == yaml.safe_load((tmp_path / "config.yaml").read_text())

    from stable_baselines3 import PPO

    saved = PPO.load(tmp_path / "model.zip")
    policy = load_trained_policy(f"ppo:{tmp_path}")
    x = _observation_batch(policy)
    a_saved, _ = saved.predict(x, deterministic=True)
    a_loaded, _ = policy.agent.predict(x, deterministic=True)
    np.testing.assert_array_equal(a_saved, a_loaded)
    assert not np.allclose(a_loaded, a_loaded[0])  # the batch really varies the action

    # On the plain env the trained policy rebuilds the wrapper itself: same env actions as the
    # saved model through the training adapter, and the outer law tracks the step.
    env_kwargs = {"task": "ch6_step", "duration": 3.0}
    plain = _plain_env_rollout(policy, env_kwargs, "kirsch2016/SCI", seed=5)
    through_adapter = _adapter_rollout(policy, env_kwargs, "kirsch2016/SCI", 5, policy.config.allocation)
    np.testing.assert_array_equal(plain, through_adapter)
    assert policy.stats["fes_share_mean"] > 0.0
    # A model given by the harness replaces the config's model subject (mismatch studies).
    from fes_gym.plants.knee import KneePlant

    harness_model = KneePlant("kirsch2016/P1")
    policy.reset(gym.make(HYBRID).unwrapped.description, harness_model)
    assert policy.allocator.model is harness_model
    # The best model loads through the harness's policy specs with its own normalization file.
    policies = pytest.importorskip("fes_gym.evaluation.policies")
    best = policies.build_policy(policies.parse_policy_spec(f"ppo:{tmp_path / 'best_model.zip'}"))
    assert isinstance(best, TrainedPolicy) and best.path.name == "best_model.zip"
    with (tmp_path / "best_vecnormalize.pkl").open("rb") as fh:
        np.testing.assert_array_equal(best.obs_normalizer.obs_rms.mean, pickle.load(fh).obs_rms.mean)


def test_sac_allocation_train_and_reload(tmp_path):
    cfg = _base_config("sac", n_timesteps=1000, n_envs=2, learning_starts=200, batch_size=64, buffer_size=5000,
                       evaluation={"freq": 0, "n_subjects": 1}, checkpoint_freq=500)
    train(cfg, tmp_path, command="pytest")
    assert (tmp_path / "checkpoints" / "rl_model_500_steps.zip").is_file()
    assert (tmp_path / "checkpoints" / "rl_model_replay_buffer_500_steps.pkl").is_file()
    from stable_baselines3 import SAC

    saved = SAC.load(tmp_path / "model.zip")
    policy = TrainedPolicy(tmp_path, algo="sac")
    x = _observation_batch(policy)
    np.testing.assert_array_equal(saved.predict(x, deterministic=True)[0], policy.agent.predict(x, deterministic=True)[0])
    # Resume from the checkpoint: continues to the configured total, replay buffer restored.
    out2 = tmp_path / "resumed"
    res = train(cfg | {"n_timesteps": 700}, out2, resume=tmp_path / "checkpoints" / "rl_model_500_steps.zip",
                command="pytest")
    assert res.timesteps == 700
    info = json.loads((out2 / "train_info.json").read_text())
    assert info["timesteps_this_run"] == 200 and info["resumed_from"].endswith("rl_model_500_steps.zip")
    with pytest.raises(ConfigError, match="trained with 'sac'"):
        TrainedPolicy(tmp_path, algo="ppo")


def test_cli_direct_mode_is_reproducible(tmp_path):
    from agents.cli import main

    cfg = {"env_id": HYBRID, "algo": "ppo", "n_timesteps": 256, "n_envs": 2, "n_steps": 64, "batch_size": 64,
           "n_epochs": 1, "env_kwargs": {"duration": 1.0}, "policy_kwargs": {"net_arch": [16]},
           "learning_rate": "lin_3e-4"}
    path = tmp_path / "direct.yaml"
    path.write_text(yaml.safe_dump(cfg))
    params = []
    for run, bar in (("a", ["--no-progress"]), ("b", [])):
        assert main(["train", "--config", str(path), "--out", str(tmp_path / run), "--seed", "9", *bar]) == 0
        policy = TrainedPolicy(tmp_path / run)
        params.append(torch.cat([p.flatten() for p in policy.agent.policy.parameters()]))
        assert policy.mode == "direct" and not (tmp_path / run / "vecnormalize.pkl").exists()
    assert torch.equal(params[0], params[1])
    env = gym.make(HYBRID, duration=1.0)
    obs, info = env.reset(seed=0)
    policy.reset(env.unwrapped.description)
    a = policy.act(obs, info)
    assert a.shape == (2,) and np.all(np.abs(a) <= 1.0)
    assert main(["train", "--config", str(tmp_path / "missing.yaml"), "--no-progress"]) == 2


# --- configuration errors -------------------------------------------------------------------
@pytest.mark.parametrize("name", ["ppo_knee_hybrid_allocation", "ppo_knee_hybrid_direct",
                                  "sac_knee_hybrid_allocation", "sac_knee_hybrid_direct"])
def test_shipped_configs_load(name):
    from pathlib import Path

    cfg = load_config(Path(__file__).resolve().parents[1] / "configs" / "agents" / f"{name}.yaml")
    assert cfg.env_kwargs["task"] == "ch6_step" and cfg.domain_randomization["subjects"]
    assert (cfg.allocation is not None) == name.endswith("allocation")
    cfg.algo_kwargs()


def _minimal(**extra) -> dict:
    return {"env_id": HYBRID, "algo": "ppo", "n_timesteps": 100, **extra}


@pytest.mark.parametrize("values, match", [
    (_minimal(algo="dqn"), "algo must be one of"),
    (_minimal(n_step=64), r"unknown key\(s\) \['n_step'\]"),
    ({"env_id": HYBRID, "algo": "ppo"}, "missing required key 'n_timesteps'"),
    (_minimal(n_timesteps=0), "n_timesteps must be an integer >= 1"),
    (_minimal(mode="hybrid"), "mode must be one of"),
    (_minimal(allocation={"kp": 1.0}), "mode is 'direct'"),
    (_minimal(mode="allocation", allocation={"kq": 1.0}), r"allocation: unknown key"),
    (_minimal(domain_randomization={"initial_fatigue": [0.5, 1.5]}), "initial_fatigue"),
    (_minimal(domain_randomization={"initial_fatigue": True}), r"initial_fatigue must be a number or \[low, high\]"),
    (_minimal(normalize={"norm_obs": True, "clip": 5}), r"normalize: unknown key"),
    (_minimal(learning_rate="fast"), "learning_rate must be a number"),
    (_minimal(policy_kwargs={"activation_fn": "swish"}), "activation_fn"),
    (_minimal(env_id="fes_gym/Bike-v0"), "env_id must be one of"),
    (_minimal(evaluation={"initial_fatigue": [0.5, 1.0]}), "evaluation.initial_fatigue"),
])
def test_config_errors_are_clear(values, match):
    with pytest.raises(ValueError, match=match):
        TrainConfig.from_mapping(values)


def test_bad_env_kwargs_fail_before_training(tmp_path):
    with pytest.raises(ConfigError, match="env_kwargs"):
        train(_minimal(env_kwargs={"durration": 3.0}), tmp_path)


def test_policy_spec_and_harness_registration(monkeypatch, tmp_path):
    with pytest.raises(ConfigError, match="<algo>:<path>"):
        load_trained_policy("runs/model")
    with pytest.raises(ConfigError, match="algo must be one of"):
        load_trained_policy("dqn:runs/model")
    registered = {}
    fake = types.ModuleType("fes_gym.evaluation")
    fake.register_policy_prefix = lambda prefix, loader: registered.__setitem__(prefix, loader)
    monkeypatch.setitem(sys.modules, "fes_gym.evaluation", fake)
    assert register_with_harness()
    assert {"ppo", "sac"} <= set(registered)
    with pytest.raises(ConfigError, match="no model file"):
        registered["ppo"](f"ppo:{tmp_path}")
    (tmp_path / "model.zip").write_bytes(b"")
    with pytest.raises(ConfigError, match="no config.yaml"):
        registered["sac"](str(tmp_path / "model.zip"))
    monkeypatch.setitem(sys.modules, "fes_gym.evaluation", types.ModuleType("fes_gym.evaluation"))
    assert not register_with_harness()


def test_termination_penalty_is_charged_on_terminating_steps_only():
    rng = np.random.default_rng(1)
    actions = rng.uniform(-1, 1, (300, 2, 2)).astype(np.float32)
    actions[:, 0, 1] = rng.uniform(0.6, 1.0, 300)  # strong extension: the knee leaves its safe range
    actions[:, 1] = (-1.0, 0.0)  # no actuation: the second sub-env runs to the time limit
    kwargs = {"duration": 1.0, "safe_knee_angle": (0.3, 1.6)}
    plain, charged = (FesSB3VecEnv(HYBRID, 2, kwargs, termination_penalty=c) for c in (0.0, 50.0))
    single = make_single_env(HYBRID, kwargs, termination_penalty=50.0)
    for venv in (plain, charged):
        venv.seed(2)
        venv.reset()
    single.reset(seed=2)
    ends = {"terminated": 0, "truncated": 0}
    for k in range(len(actions)):
        _, r0, dones, infos = plain.step(actions[k])
        _, r1, _, _ = charged.step(actions[k])
        _, r, terminated, truncated, _ = single.step(actions[k, 0])
        assert r1[0] == np.float32(r)  # the single-env twin charges the same
        if terminated or truncated:
            single.reset()
        for j in range(2):
            ended = bool(dones[j]) and not infos[j]["TimeLimit.truncated"]
            ends["terminated" if ended else "truncated"] += bool(dones[j])
            assert r1[j] == pytest.approx(r0[j] - 50.0 * ended, abs=1e-3)  # float32 rewards
    assert ends["terminated"] > 0 and ends["truncated"] > 0
    with pytest.raises(ConfigError, match="termination_penalty"):
        load_config({**_base_config("ppo"), "termination_penalty": -1.0})
