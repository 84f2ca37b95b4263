"""Training evaluation (agents.train.evaluate) scores episodes with the harness's own metrics: the same
model on the same episode gives the harness's numbers, in the units the metric names state."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecNormalize

from agents.config import TrainConfig, load_config
from agents.train import eval_metric_names, evaluate, make_eval_venv
from fes_gym.evaluation import config_from_mapping, headline_metrics, run_experiment

ROOT = Path(__file__).resolve().parents[1]
MODEL = ROOT / "models" / "ppo_knee_hybrid_allocation"
SUBJECT = "kirsch2016/SCI"
SEED = 5


def test_training_evaluation_and_the_harness_agree_on_the_same_model_and_episode(tmp_path):
    shipped = load_config(MODEL / "config.yaml")
    env_kwargs = {**shipped.env_kwargs, "duration": 3.0}
    cfg = TrainConfig.from_mapping({**shipped.to_dict(), "env_kwargs": env_kwargs,
                                    "evaluation": {**shipped.evaluation, "subjects": [SUBJECT]}})
    venv = VecNormalize.load(str(MODEL / "vecnormalize.pkl"), make_eval_venv(cfg))
    venv.training, venv.norm_reward = False, False
    ours = evaluate(PPO.load(MODEL / "model.zip", device="cpu"), venv, SEED)
    venv.close()

    task = env_kwargs.pop("task")
    experiment = config_from_mapping({"name": "agree", "sweeps": [{
        "name": "s", "envs": cfg.env_id, "subjects": [SUBJECT], "tasks": [task], "seeds": [SEED],
        "policies": [f"ppo:{MODEL}"], "env_kwargs": env_kwargs}]})
    (record,) = run_experiment(experiment, tmp_path, progress=False, plots=False, log=lambda m: None).records

    names = headline_metrics("knee")
    assert eval_metric_names(cfg.env_id)[:len(names)] == names and "rmse_deg" in names
    for name in names:
        theirs = record["metrics"][name]
        if theirs is None:  # e.g. no solve times: both say so
            assert ours["per_subject"][name] == [None] and math.isnan(ours[name]), name
            continue
        assert ours["per_subject"][name] == [pytest.approx(theirs, rel=1e-9, abs=1e-12)], name
        assert ours[name] == pytest.approx(theirs, rel=1e-9, abs=1e-12), name
    # degrees, not radians: a 3 s step response of this agent is off by degrees, not by hundredths
    assert 0.5 < ours["rmse_deg"] < 60.0 and math.isfinite(ours["mean_reward"])
