"""SB3 side on the FES cycle: cycling allocation, decision interval, training, reloading, shipped model."""

from __future__ import annotations

import json
import math
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import fes_gym  # noqa: F401  (registers the envs)
from agents.config import load_config
from agents.cycle_allocation import (
    CycleAllocationConfig,
    CycleAllocationWrapper,
    CycleTorqueAllocator,
    FixedShareAllocation,
    ding_inverse,
)
from agents.policy import TrainedPolicy
from agents.train import SubjectChoice, train
from agents.vec_env import FesSB3VecEnv, make_single_env
from fes_gym.errors import ConfigError
from fes_gym.plants.cycle import CyclePlant
from fes_gym.units import RAD_S_PER_RPM as RPM

ROOT = Path(__file__).resolve().parents[1]
CYCLE = "fes_gym/Cycle-v0"
SHIPPED = {"ppo": ROOT / "models" / "ppo_cycle_allocation", "sac": ROOT / "models" / "sac_cycle_allocation"}
# At cadence from t = 0 with stimulation enabled at once: FES acts in the first steps.
FAST_TASK = {"name": "fast_power", "duration": 2.0, "ramp_time": 0.0, "fes_start": 0.0, "rider_power_W": 10.0}
B_E, I_MAX = 0.93, 10.0


def _at_cadence(rpm: float = 50.0, fatigue: float = 1.0) -> np.ndarray:
    x = CyclePlant("cousin2019/AB").initial_state(0.0, rpm * RPM)
    x[8:] = fatigue
    return x


def _run(env: gym.Env, action: np.ndarray, **reset_kwargs) -> list[dict]:
    obs, info = env.reset(seed=0, **reset_kwargs)
    infos = []
    while True:
        obs, _, terminated, truncated, info = env.step(action)
        infos.append(info)
        if terminated or truncated:
            return infos


def _wrapped(share_config: dict | None = None, **env_kwargs) -> CycleAllocationWrapper:
    kwargs = {"task": FAST_TASK, "subject": "cousin2019/AB", **env_kwargs}
    return CycleAllocationWrapper(gym.make(CYCLE, **kwargs), CycleAllocationConfig(**(share_config or {})))


# --- the allocator ----------------------------------------------------------------------------
def test_allocation_conserves_the_demanded_crank_torque_and_reports_limits():
    # A braking disturbance that starts at 1 s pushes the demand beyond the motor (9.3 N m).
    env = _wrapped(disturbance=lambda t: -12.0 if t >= 1.0 else 0.0)
    infos = _run(env, np.array([0.2]), options={"state": _at_cadence()})
    demand = np.array([i["torque_demand"] for i in infos])
    fes = np.array([i["fes_torque_expected"] for i in infos])
    motor = np.array([i["motor_torque_command"] for i in infos])
    limit = np.array([i["allocation_limit"] for i in infos])
    free = limit == ""
    assert free.sum() > 400 and np.any(fes[free] > 0.5)  # FES carries part of the demand
    np.testing.assert_allclose(fes[free] + motor[free], demand[free], atol=1e-9)
    bound = np.char.find(limit.astype(str), "motor_current_max") >= 0
    assert bound.sum() > 50
    np.testing.assert_allclose(np.abs(motor[bound]), B_E * I_MAX)
    assert np.all(np.abs(demand[bound] - fes[bound]) > B_E * I_MAX)  # the rest was not deliverable
    assert np.all(np.sign(motor[bound]) == np.sign(demand[bound] - fes[bound]))
    # The env applied exactly the commanded current.
    np.testing.assert_allclose([i["motor_torque"] for i in infos], motor, atol=1e-12)


def test_stimulation_limit_is_reported_and_pulse_widths_saturate():
    env = _wrapped(pw_max=60.0)  # AB recruitment at 60 us is only 1 - exp(-20/200) = 0.095
    infos = _run(env, np.array([1.0]), options={"state": _at_cadence()})
    limited = [i for i in infos if "stimulation_max" in i["allocation_limit"]]
    assert len(limited) > 100
    cmd = np.array([i["pulse_width_commanded"] for i in infos])
    assert cmd.max() == pytest.approx(60.0) and np.all(cmd <= 60.0 + 1e-9)


def test_share_zero_never_stimulates_and_the_motor_tracks_the_cadence():
    for law, bound_rpm in (("inverse_dynamics", 0.2), ("pi", 5.0)):
        env = _wrapped({"cadence_law": law})  # stimulation enabled from t = 0
        infos = _run(env, np.array([-1.0]), options={"state": _at_cadence(45.0)})
        assert all(np.all(i["pulse_width_commanded"] == 0) and np.all(i["pulse_width"] == 0) for i in infos)
        assert all(np.all(i["fatigue"] == 1.0) for i in infos)
        err = np.array([i["cadence_error_rpm"] for i in infos[500:]])  # 5 RPM start error, then 1 s
        assert abs(infos[0]["cadence_error_rpm"]) > 4.0 and np.sqrt(np.mean(err ** 2)) < bound_rpm, law


def test_per_group_shares_stimulate_only_the_chosen_group():
    env = _wrapped({"shares": "per_group"})
    infos = _run(env, np.array([-1.0, 1.0, -1.0]), options={"state": _at_cadence()})  # hamstrings only
    pw = np.array([i["pulse_width"] for i in infos])
    assert np.all(pw[:, [0, 2, 3, 5]] == 0) and pw[:, 1].max() > 50 and pw[:, 4].max() > 50


def test_observers_follow_the_plant_from_applied_pulse_widths():
    """With the plant's own model and rested muscles the estimated FES torque matches the plant's."""
    env = _wrapped()
    obs, info = env.reset(seed=0, options={"state": _at_cadence()})
    plant = env.unwrapped.plant
    expected, actual = [], []
    for _ in range(1000):
        obs, _, _, truncated, info = env.step(np.array([0.6]))
        expected.append(info["fes_torque_expected"])
        actual.append(plant.muscle_torques(env.unwrapped._core.X[:, 0]).sum())
    expected, actual = np.array(expected), np.array(actual)
    rms = np.sqrt(np.mean(actual ** 2))
    assert rms > 1.0 and np.sqrt(np.mean((expected - actual) ** 2)) < 0.03 * rms
    np.testing.assert_allclose(info["fatigue_estimate"], info["fatigue"], atol=1e-4)
    assert np.all(info["fatigue"] < 1.0)
    # An unknown initial fatigue is not seen: the estimate starts rested and stays above the plant.
    obs, info = env.reset(seed=0, options={"state": _at_cadence(fatigue=0.6)})
    for _ in range(200):
        obs, _, _, _, info = env.step(np.array([0.6]))
    assert np.all(info["fatigue_estimate"] > 0.95) and np.all(info["fatigue"] < 0.61)


def test_ding_inverse_inverts_the_recruitment():
    r = np.array([0.0, 0.1, 0.5, 0.9])
    pw = ding_inverse(r, 40.0, 200.0)
    assert pw[0] == 0.0
    np.testing.assert_allclose(1.0 - np.exp(-(pw[1:] - 40.0) / 200.0), r[1:])


def test_allocation_validation_names_the_field():
    for bad, field in (({"cadence_law": "pd"}, "cadence_law"), ({"shares": "all"}, "shares"),
                       ({"kp": -1.0}, "kp"), ({"lead_time": 2.0}, "lead_time"),
                       ({"model_subject": "kirsch2016/SCI"}, "model_subject"),
                       ({"initial_fatigue_estimate": 0.0}, "initial_fatigue_estimate")):
        with pytest.raises(ConfigError, match=field):
            CycleAllocationConfig(**bad)
    with pytest.raises(ConfigError, match="unknown key"):
        CycleAllocationConfig.from_mapping({"outer_law": "pd"})
    split = gym.make("fes_gym/SplitCrankCycle-v0").unwrapped.description
    with pytest.raises(ConfigError, match="Cycle-v0"):
        CycleTorqueAllocator(CycleAllocationConfig(), split)
    with pytest.raises(ValueError, match=r"\[-1, 1\]"):
        env = _wrapped()
        env.reset(seed=0)
        env.step(np.array([1.5]))


# --- the adapter: decision interval -----------------------------------------------------------
def test_adapter_with_action_repeat_matches_single_envs():
    kwargs = {"task": FAST_TASK, "duration": 0.4}  # 200 env steps = 20 decisions per episode
    alloc = CycleAllocationConfig(shares="per_group")
    n, seed = 2, 7
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (45, n, 3)).astype(np.float32)
    subjects = ["cousin2019/AB", "cousin2019/SCI"]
    venv = FesSB3VecEnv(CYCLE, n, kwargs, alloc, (0.6, 1.0), subjects=subjects, action_repeat=10)
    venv.seed(seed)
    obs = [venv.reset()]
    out = [venv.step(a) for a in actions]
    for j in range(n):
        env = make_single_env(CYCLE, {**kwargs, "subject": subjects[j]}, alloc, (0.6, 1.0), action_repeat=10)
        o, _ = env.reset(seed=seed + j)
        np.testing.assert_array_equal(o, obs[0][j])
        ends = 0
        for k, a in enumerate(actions[:, j]):
            o, r, terminated, truncated, _ = env.step(a)
            v_obs, v_rew, v_done, v_infos = out[k]
            assert v_rew[j] == np.float32(r) and v_done[j] == (terminated or truncated)
            if truncated:
                ends += 1
                np.testing.assert_array_equal(v_infos[j]["terminal_observation"], o)
                assert v_infos[j]["TimeLimit.truncated"]
                o, _ = env.reset()
            np.testing.assert_array_equal(o, v_obs[j])
        assert ends == 2  # 45 decisions: two aligned truncations at 20 and 40


def test_termination_inside_a_decision_ends_the_episode_at_once():
    kwargs = {"task": FAST_TASK, "safe_cadence_rpm": (-20.0, 52.0)}
    venv = FesSB3VecEnv(CYCLE, 1, kwargs, None, None, action_repeat=10)
    venv.seed(0)
    venv.reset()
    venv.native.reset_at([0], [{"state": _at_cadence(50.0)}])
    single = make_single_env(CYCLE, kwargs, None, None, action_repeat=10)
    single.reset(seed=0, options={"state": _at_cadence(50.0)})
    push = np.array([[-1.0] * 6 + [1.0]], dtype=np.float32)  # full motor: past 52 RPM within ~0.1 s
    for _ in range(20):
        obs, rew, dones, infos = venv.step(push)
        o, r, terminated, truncated, info = single.step(push[0])
        assert rew[0] == np.float32(r)  # the decision's reward stops at the end
        if dones[0]:
            break
    assert dones[0] and terminated and "termination_reason" in infos[0] and not infos[0]["TimeLimit.truncated"]
    np.testing.assert_array_equal(infos[0]["terminal_observation"], o)
    assert round(info["time"] / 0.002) % 10 != 0  # the end fell inside the decision ...
    assert abs(obs[0, 2]) < 0.5  # ... and the new episode started at rest (then idled: motor off)


def test_action_repeat_must_divide_the_episode():
    with pytest.raises(ConfigError, match="action_repeat"):
        FesSB3VecEnv(CYCLE, 1, {"task": FAST_TASK, "duration": 0.41}, None, action_repeat=10)
    with pytest.raises(ConfigError, match="action_repeat"):
        FesSB3VecEnv(CYCLE, 1, {"task": FAST_TASK}, None, action_repeat=0)


def test_subject_choice_draws_both_presets():
    choice = SubjectChoice(["cousin2019/AB", "cousin2019/SCI"])
    rng = np.random.default_rng(0)
    ids = [choice(rng).id for _ in range(40)]
    assert set(ids) == {"cousin2019/AB", "cousin2019/SCI"}
    venv = FesSB3VecEnv(CYCLE, 4, {"task": FAST_TASK, "subject": choice}, CycleAllocationConfig(), None,
                        action_repeat=10)
    venv.seed(1)
    venv.reset()
    models = {m.subject.id for m in venv.allocator.models}
    assert models == set(venv.step_info["subject"])  # each sub-env's model is its episode's rider


# --- training, saving, reloading --------------------------------------------------------------
# Motor-only ramp to 50 RPM over 0.5 s, then FES; cadence errors over the last 0.4 s.
TRAIN_TASK = {**FAST_TASK, "duration": 1.0, "ramp_time": 0.5, "fes_start": 0.5, "ss_window": [0.6, 1.0]}


def _config(**extra) -> dict:
    cfg = {
        "env_id": CYCLE, "algo": "ppo", "n_timesteps": 1024, "n_envs": 4, "seed": 2, "mode": "allocation",
        "allocation": {"shares": "per_group"}, "action_repeat": 10,
        "env_kwargs": {"task": TRAIN_TASK}, "train_env_kwargs": {"duration": 0.6},
        "domain_randomization": {"subjects": {"choice": ["cousin2019/AB", "cousin2019/SCI"]},
                                 "initial_fatigue": [0.5, 1.0]},
        "normalize": True, "evaluation": {"freq": 512},
        "n_steps": 64, "batch_size": 128, "n_epochs": 2, "policy_kwargs": {"net_arch": [16, 16]},
    }
    cfg.update(extra)
    return cfg


def test_config_validation_for_cycle_envs():
    # the sampler draws riders around cycle bases (plant-aware); knee bases on the cycle are refused
    assert load_config(_config(domain_randomization={"subjects": {"bases": ["cousin2019/AB"]}}))
    with pytest.raises(ConfigError, match="choice"):
        load_config(_config(domain_randomization={"subjects": {"bases": ["kirsch2016/P1"]}}))
    with pytest.raises(ConfigError, match="action_repeat"):
        load_config(_config(action_repeat=0))
    with pytest.raises(ConfigError, match="cadence_law"):
        load_config(_config(allocation={"cadence_law": "pd"}))
    with pytest.raises(ConfigError, match="train_env_kwargs"):
        load_config(_config(train_env_kwargs=[1]))
    for name in ("ppo_cycle_allocation", "ppo_cycle_direct", "sac_cycle_allocation", "sac_cycle_direct"):
        cfg = load_config(ROOT / "configs" / "agents" / f"{name}.yaml")
        assert cfg.env_id == CYCLE and cfg.action_repeat == 10


def test_tiny_ppo_run_saves_and_reloads_with_identical_actions(tmp_path):
    result = train(_config(), tmp_path, command="pytest")
    info = json.loads((tmp_path / "train_info.json").read_text())
    assert info["timesteps"] == 1024 and info["action_repeat"] == 10
    assert info["env_steps_per_s"] == pytest.approx(10 * info["steps_per_s"])
    ev = result.evaluation
    assert ev["subjects"] == ["cousin2019/AB", "cousin2019/SCI"]
    assert ev["cadence_rmse_rpm"] < 3.0 and 0.0 <= ev["fes_share_commanded"] <= 1.0 and ev["final_fatigue_min"] < 1.0
    assert (tmp_path / "eval.csv").read_text().splitlines()[0].startswith(
        "timesteps,mean_reward,cadence_error_mean_rpm,cadence_error_std_rpm,cadence_rmse_rpm")

    from stable_baselines3 import PPO

    saved = PPO.load(tmp_path / "model.zip")
    policy = TrainedPolicy(tmp_path, algo="ppo")
    rng = np.random.default_rng(0)
    space = policy.agent.observation_space
    x = rng.uniform(np.maximum(space.low, -3), np.minimum(space.high, 3), (32, space.shape[0])).astype(np.float32)
    np.testing.assert_array_equal(saved.predict(x, deterministic=True)[0], policy.agent.predict(x, deterministic=True)[0])

    # On the plain env the policy rebuilds the allocator and the decision interval itself: the
    # same env actions as the saved model through the training adapter.
    env_kwargs = {"task": TRAIN_TASK, "subject": "cousin2019/SCI"}
    env = gym.make(CYCLE, **env_kwargs)
    obs, info = env.reset(seed=4)
    policy.reset(env.unwrapped.description, CyclePlant("cousin2019/SCI"))
    plain = []
    for _ in range(500):
        a = policy.act(obs, info)
        plain.append(a)
        obs, _, _, truncated, info = env.step(a)
    venv = FesSB3VecEnv(CYCLE, 1, env_kwargs, policy.config.allocation, action_repeat=10)
    venv.seed(4)
    obs = venv.reset()
    adapter = []
    venv.record_steps = True
    for _ in range(50):
        agent_action = policy.predict(obs)
        obs, _, dones, _ = venv.step(agent_action)
        adapter += [np.concatenate([i["pulse_width_commanded"][0] / 250.0 - 1.0, [i["motor_current"][0] / 10.0]])
                    for i, *_ in venv.env_steps]
    assert dones[0] and truncated
    np.testing.assert_allclose(np.array(plain), np.array(adapter), atol=1e-12)
    assert np.any(np.array(plain)[:, :6] > -1.0)  # it stimulated
    # A policy trained with a power target refuses a task without one (other observation).
    with pytest.raises(ConfigError, match="observes"):
        policy.reset(gym.make(CYCLE, task="cycle_cadence").unwrapped.description)


# --- the shipped model ------------------------------------------------------------------------
@pytest.mark.parametrize("algo", sorted(SHIPPED))
def test_shipped_model_folder_is_complete_and_small(algo):
    folder = SHIPPED[algo]
    for name in ("model.zip", "vecnormalize.pkl", "config.yaml", "train_info.json", "training_curves.png",
                 "progress.csv", "eval.csv"):
        assert (folder / name).is_file(), name
    assert sum(f.stat().st_size for f in folder.iterdir()) < 2_000_000
    info = json.loads((folder / "train_info.json").read_text())
    assert info["algo"] == algo and info["mode"] == "allocation" and info["env_id"] == CYCLE
    assert "fes-gym train" in info["command"] and isinstance(info["seed"], int)
    assert 0 < info["wall_s"] < 20 * 60 and info["timesteps"] >= info["n_timesteps"]


@pytest.mark.parametrize("algo", sorted(SHIPPED))
def test_shipped_model_cycles_one_second_in_the_harness(algo, monkeypatch):
    monkeypatch.chdir(ROOT)
    from fes_gym.evaluation.policies import build_policy, make_model, parse_policy_spec
    from fes_gym.evaluation.runner import run_episode

    policy = build_policy(parse_policy_spec(f"{algo}:models/{SHIPPED[algo].name}"))
    env = gym.make(CYCLE, subject="cousin2019/AB", task="cycle_power", duration=1.0)
    traj, _ = run_episode(env, policy, seed=0,
                          model_factory=lambda d: make_model(CYCLE, "cousin2019/AB", d, {}, {}))
    actions = traj["action"]
    assert actions.shape == (500, 7) and np.all(np.isfinite(actions)) and np.all(np.abs(actions) <= 1.0)
    # the cadence loop follows the motor-only ramp (0.15 rad/s at 1 s)
    np.testing.assert_allclose(traj["cadence"][-1], traj["cadence_reference"][-1], atol=0.05)
    # With FES enabled at once, the learned shares drive the muscles.
    fast = gym.make(CYCLE, subject="cousin2019/AB", task={**FAST_TASK, "duration": 1.0})
    traj, _ = run_episode(fast, policy, seed=0, model_factory=lambda d: make_model(CYCLE, "cousin2019/AB", d, {}, {}))
    assert np.all(np.isfinite(traj["action"])) and 0.0 <= policy.stats["fes_share_mean"] <= 1.0
    assert traj["pulse_width"].max() > 0.0


def test_fixed_share_baseline_in_the_harness():
    from fes_gym.evaluation.runner import run_episode

    env = gym.make(CYCLE, subject="cousin2019/SCI", task={**FAST_TASK, "duration": 1.0})
    traj, extras = run_episode(env, FixedShareAllocation(share=0.0), seed=0, model=CyclePlant("cousin2019/SCI"))
    assert np.all(traj["pulse_width"] == 0.0) and math.isfinite(traj["motor_current"].sum())
    with pytest.raises(ConfigError, match="share"):
        FixedShareAllocation(share=[0.5, 0.5])
