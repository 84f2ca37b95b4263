"""The bad-input matrix of issue 9, parametrized over every registered env id: each bad value gets a
``ConfigError`` naming the field and the allowed range or form (or ``ResetNeeded`` where the episode
is over), never an IndexError, KeyError, AttributeError or bare TypeError. Plant-specific fields come
from the env itself (its default subject, reward terms and config), not from plant names. Cases of
one plant only live in its tests (safe_knee_angle: test_knee_env; ss_window: test_cycle_env; the RK4
limit and the knee's task forms: test_stability, test_knee_tasks)."""

from __future__ import annotations

from dataclasses import fields

import gymnasium as gym
import numpy as np
import pytest

import fes_gym
from fes_gym.errors import ConfigError

ENV_IDS = fes_gym.env_ids()


def _env(env_id, **kwargs):
    return gym.make(env_id, disable_env_checker=True, **kwargs).unwrapped


def _rest(env) -> np.ndarray:
    return np.zeros(env.action_space.shape)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_numpy_scalars_are_accepted(env_id):
    dt = _env(env_id).config.dt
    env = _env(env_id, dt=np.float64(dt), substeps=np.int64(2), duration=np.int64(1), fatigue=np.bool_(True))
    assert env.config.dt == dt and env.config.substeps == 2 and env.config.duration == 1.0
    env = _env(env_id, dt=np.float32(dt))
    assert env.config.dt == pytest.approx(dt, rel=1e-6)


@pytest.mark.parametrize("env_id", ENV_IDS)
@pytest.mark.parametrize("kwargs, field", [
    ({"duration": True}, "duration"), ({"substeps": True}, "substeps"), ({"dt": "0.01"}, "dt"),
    ({"fatigue": "false"}, "fatigue"), ({"fatigue": 0}, "fatigue"), ({"substeps": 2.0}, "substeps"),
    ({"duration": float("nan")}, "duration"), ({"dt": float("inf")}, "dt"),
])
def test_wrong_types_name_the_field(env_id, kwargs, field):
    with pytest.raises(ConfigError, match=field):
        _env(env_id, **kwargs)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_duration_below_dt_names_duration(env_id):
    dt = _env(env_id).config.dt
    with pytest.raises(ConfigError, match=r"duration must be at least one control step dt"):
        _env(env_id, duration=dt / 2)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_reward_weight_strings_name_the_term(env_id):
    term = next(iter(_env(env_id).config.weights))
    with pytest.raises(ConfigError, match=rf"reward_weights\['{term}'\] must be a number"):
        _env(env_id, reward_weights={term: "a"})


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_a_task_mapping_with_a_wrong_value_names_the_task(env_id):
    with pytest.raises(ConfigError, match="task"):
        _env(env_id, task={"reference": "step"})


@pytest.mark.parametrize("env_id", ENV_IDS)
@pytest.mark.parametrize("value", [float("nan"), float("inf"), -float("inf"), 1e6, 1e12, -1e12])
def test_every_subject_parameter_outside_its_range_is_refused(env_id, value):
    base = _env(env_id).subject.to_mapping()
    for name in base["parameters"]:
        mapping = {**base, "id": "bad", "parameters": {**base["parameters"], name: {"value": value}}}
        with pytest.raises(ConfigError, match=rf"'?{name}'?"):
            _env(env_id, subject=mapping)


def _safe_range_fields(env_id) -> list[str]:
    """The env's safe-range kwargs (``safe_*`` fields of its config: the knee's ``safe_knee_angle``,
    the cycle's ``safe_cadence_rpm`` ...)."""
    return [f.name for f in fields(_env(env_id).config) if f.init and f.name.startswith("safe_")]


@pytest.mark.parametrize("env_id", ENV_IDS)
@pytest.mark.parametrize("value", [5, "a", (1.0,), (1.0, 0.5), (0.0, float("nan")), ("a", 1.0)])
def test_safe_ranges_name_the_field_and_the_form(env_id, value):
    names = _safe_range_fields(env_id)
    assert names, "every env has a safe range that ends its episodes"
    for name in names:
        with pytest.raises(ConfigError, match=rf"{name}.* must be .*\(low, high\)|{name} (low|high) must be a number"):
            _env(env_id, **{name: value})


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_a_nan_disturbance_is_refused(env_id):
    with pytest.raises(ConfigError, match="disturbance"):
        _env(env_id, disturbance=lambda t: float("nan"))


@pytest.mark.parametrize("env_id", ENV_IDS)
@pytest.mark.parametrize("action", ["a", ["0.1"] * 3, None])
def test_string_and_missing_actions_name_the_action(env_id, action):
    env = _env(env_id)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(action)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_step_and_render_before_reset_need_a_reset(env_id):
    env = _env(env_id, render_mode="rgb_array")
    with pytest.raises(gym.error.ResetNeeded, match=r"reset\(\)"):
        env.step(_rest(env))
    with pytest.raises(gym.error.ResetNeeded, match=r"reset\(\)"):
        env.render()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_step_after_truncation_needs_a_reset(env_id):
    env = _env(env_id)
    env = _env(env_id, duration=3 * env.config.dt)
    env.reset(seed=0)
    assert env.max_episode_steps == 3
    for _ in range(3):
        *_, terminated, truncated, _ = env.step(_rest(env))
    assert truncated and not terminated
    with pytest.raises(gym.error.ResetNeeded, match="truncated"):
        env.step(_rest(env))
    env.reset(seed=0)
    env.step(_rest(env))  # a reset starts a new episode


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_step_after_termination_needs_a_reset(env_id):
    env = _env(env_id, disturbance=lambda t: 500.0)  # N m: throws any limb or crank out of its safe range
    env.reset(seed=0)
    for _ in range(env.max_episode_steps):
        *_, terminated, truncated, info = env.step(_rest(env))
        if terminated or truncated:
            break
    assert terminated, "a 500 N m push must end the episode"
    with pytest.raises(gym.error.ResetNeeded, match=rf"terminated \({info['termination_reason'][:20]}"):
        env.step(_rest(env))
    env.reset(seed=0)
    env.step(_rest(env))


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_vector_autoreset_after_termination_still_runs(env_id):
    venv = gym.make_vec(env_id, num_envs=2, vectorization_mode="vector_entry_point", disturbance=lambda t: 500.0)
    venv.reset(seed=0)
    ended, after = 0, 0
    for _ in range(venv.unwrapped.max_episode_steps + 2):
        _, reward, terminated, truncated, _ = venv.step(np.zeros(venv.action_space.shape))
        ended += int(np.sum(terminated | truncated))
        after += ended >= 2
        if after == 3:
            break
    assert after == 3  # both episodes ended and the envs went on (NEXT_STEP autoreset), no ResetNeeded


@pytest.mark.parametrize("env_id", ENV_IDS)
@pytest.mark.parametrize("seed", ["0", 1.5, -1, True])
def test_vector_reset_seeds_are_checked(env_id, seed):
    venv = gym.make_vec(env_id, num_envs=2, vectorization_mode="vector_entry_point")
    with pytest.raises(ConfigError, match="seed"):
        venv.reset(seed=seed)
    with pytest.raises(ConfigError, match="seed"):
        venv.reset(seed=[0, seed])


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_max_episode_steps_follows_duration_and_survives_a_spec_round_trip(env_id):
    env = gym.make(env_id, duration=1.0)
    assert env.spec.max_episode_steps is None  # the env truncates itself; no TimeLimit that could disagree
    n = env.unwrapped.max_episode_steps
    assert n == round(1.0 / env.unwrapped.config.dt)
    again = gym.make(env.spec)
    assert again.unwrapped.max_episode_steps == n and again.spec.max_episode_steps is None
    assert again.unwrapped.spec.kwargs.get("duration") == 1.0
    default = gym.make(env_id).unwrapped
    assert default.max_episode_steps == round(default.config.task_obj.duration / default.config.dt)
    assert gym.make_vec(env_id, 2, vectorization_mode="vector_entry_point", duration=1.0).unwrapped.max_episode_steps == n



def test_readme_dt_table_matches_the_envs():
    from pathlib import Path

    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    rows = {}
    for line in readme.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 5 and cells[0].startswith("`fes_gym/") and cells[1].replace(".", "").isdigit():
            rows[cells[0].strip("`")] = cells[1:]
    shipped = {i for i in ENV_IDS if fes_gym.plant_of_env(i).env.startswith("fes_gym.")}  # not tests' plants
    assert set(rows) == shipped
    for env_id, (dt, substeps, task, steps) in rows.items():
        env = gym.make(env_id).unwrapped
        assert (float(dt), int(substeps), task, int(steps)) == (
            env.config.dt, env.config.substeps, env.config.task_obj.name, env.max_episode_steps), env_id


@pytest.mark.parametrize("env_id", ENV_IDS)
@pytest.mark.parametrize("options, field", [
    ({"fatigue": "a"}, "fatigue"), ({"fatigue": True}, "fatigue"), ({"fatigue": float("nan")}, "fatigue"),
    ({"fatigue": 0.0}, "fatigue"), ({"fatigue": [[0.5]]}, "fatigue"), ({"state": "abc"}, "state"),
    ({"state": None}, "state"), ({"state": 1.0}, "state"), ({"state": [1.0, 2.0]}, "state"),
    ({"subject": 5}, "subject"), ({"subject": "nope/x"}, "subject"), ({"colour": 1}, "colour"),
])
def test_bad_reset_options_name_the_option(env_id, options, field):
    env = _env(env_id)
    with pytest.raises(ConfigError, match=field):
        env.reset(seed=0, options=options)
    env.reset(seed=0)  # the env is still usable
