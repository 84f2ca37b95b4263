"""Checks every registered env id passes, parametrized over the plant registry.

A new plant's ids run these automatically: the classes and variant flags of the record, spaces
that follow the declared actuators and observation names, Gymnasium's env checker without
warnings, seeding bit for bit (fixed, sampled and callable subjects), the native vector env
against single envs across truncations and ``NEXT_STEP`` autoresets on both backends, reset
options, ``reset_at``, bad input and rendering. Plant physics, the plant's own kwargs, its
termination rules (and the vector env across them, through :func:`run_side_by_side`) stay in the
plant test files.
"""

from __future__ import annotations

import gc
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from gymnasium.vector import AutoresetMode

import fes_gym
from fes_gym.errors import ConfigError
from fes_gym.registry import env_variant, load_entry
from fes_gym.subjects import SubjectSampler, list_subjects, load_subject
from fes_gym.subjects.sampler import plant_spread

ENV_IDS = fes_gym.env_ids()
STEPS = 20  # control steps per short episode, so that runs cross truncations
# The kwargs every env accepts (its own come on top; the plant files check those).
COMMON_KWARGS = ("subject", "task", "duration", "dt", "substeps", "observe", "reward_weights", "disturbance",
                 "fatigue", "initial_fatigue", "initial_angle_noise", "render_mode")


def short(env_id: str) -> dict:
    """Kwargs for episodes of ``STEPS`` control steps of the env's default ``dt``."""
    return {"duration": STEPS * gym.make(env_id).unwrapped.config.dt}


def make_vec(env_id: str, n: int, **kwargs) -> gym.vector.VectorEnv:
    return gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", **kwargs)


def sampler(env_id: str) -> SubjectSampler:
    """Virtual subjects around the plant's own sampling bases (one per episode)."""
    return SubjectSampler(bases=plant_spread(fes_gym.plant_of_env(env_id).name).bases)


def other_subject(env_id: str) -> str:
    """A shipped subject of the env's plant other than its default one."""
    default = gym.make(env_id).unwrapped.subject.id
    return next(s for s in list_subjects(fes_gym.plant_of_env(env_id).name) if s != default)


def info_equal(a, b) -> bool:
    return np.array_equal(np.asarray(a), np.asarray(b))


def random_episodes(env: gym.Env, seed: int, episodes: int, action_seed: int = 0) -> list:
    """Observations, rewards, flags and infos of ``episodes`` episodes under random actions."""
    rng = np.random.default_rng(action_seed)
    trace = []
    for ep in range(episodes):
        obs, info = env.reset(seed=seed if ep == 0 else None)
        trace.append((obs, info))
        done = False
        while not done:
            obs, r, term, trunc, info = env.step(rng.uniform(-1.0, 1.0, env.action_space.shape))
            trace.append((obs, r, term, trunc, info))
            done = term or trunc
    return trace


def assert_traces_equal(t1: list, t2: list) -> None:
    assert len(t1) == len(t2)
    for a, b in zip(t1, t2, strict=True):
        assert np.array_equal(a[0], b[0]) and a[1:-1] == b[1:-1]  # observation bit for bit, reward, flags
        assert a[-1].keys() == b[-1].keys()
        assert all(info_equal(a[-1][k], b[-1][k]) for k in a[-1]), [k for k in a[-1] if not info_equal(a[-1][k], b[-1][k])]


def _agree(value, batched, key: str, atol: float) -> bool:
    value, batched = np.asarray(value), np.asarray(batched)
    if atol == 0.0 or value.dtype.kind != "f":
        return np.array_equal(value, batched)
    # rtol: the ground (89 kN/m) turns 1e-12 m of rounding in the feet into 1e-8 N of contact force
    return bool(np.allclose(value, batched, rtol=1e-9, atol=atol))


def run_side_by_side(env_id: str, n: int, steps: int, seed: int, kwargs: dict, policy,
                     backend: str = "numba", atol: float = 0.0) -> tuple[int, int, list[str]]:
    """Step a native vector env and ``n`` single envs side by side; return (terminations,
    truncations, termination reasons).

    Sub-env ``k`` reset with ``seed`` must follow the single env reset with ``seed + k``: bit for
    bit (``atol=0``) or to ``atol`` (numpy backend). The single envs spell out ``NEXT_STEP``
    autoreset: the step after an episode ends is ``reset()`` (no seed: the rng goes on), its
    action is ignored, its reward is 0 and it sets no flag. ``policy(t)`` gives the actions of step
    ``t``, shape ``(n, n_act)``. Plant files call this with kwargs that make their episodes end.
    """
    venv = make_vec(env_id, n, backend=backend, **kwargs)
    envs = [gym.make(env_id, **kwargs) for _ in range(n)]
    obs, info = venv.reset(seed=seed)
    for k, env in enumerate(envs):
        o, i = env.reset(seed=seed + k)
        assert _agree(o, obs[k], "obs", atol)
        changed = [key for key in i if not _agree(i[key], info[key][k], key, atol)]
        assert not changed, f"{env_id}: sub-env {k} starts differently in {changed}"
    done = np.zeros(n, bool)
    n_term = n_trunc = 0
    reasons = []
    for t in range(steps):
        A = policy(t)
        obs, rew, term, trunc, info = venv.step(A)
        for k, env in enumerate(envs):
            if done[k]:
                o, i = env.reset()
                r, te, tr = 0.0, False, False
                assert info["time"][k] == 0.0 and rew[k] == 0.0
            else:
                o, r, te, tr, i = env.step(A[k])
            assert _agree(o, obs[k], "obs", atol) and _agree(r, rew[k], "reward", atol)
            assert (te, tr) == (term[k], trunc[k])
            reason = i.pop("termination_reason", "")
            assert info["termination_reason"][k] == reason
            changed = [key for key in i if not _agree(i[key], info[key][k], key, atol)]
            assert not changed, f"{env_id}: sub-env {k} differs in {changed} at step {t}"
            done[k] = te or tr
            n_term += te
            n_trunc += tr
            if te:
                reasons.append(reason)
    return n_term, n_trunc, reasons


def uniform_policy(n: int, n_act: int, low: float = -1.0, seed: int = 0):
    rng = np.random.default_rng(seed)
    return lambda t: rng.uniform(low, 1.0, (n, n_act))


# --- the record's classes, spaces ------------------------------------------------------------------
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_ids_build_the_records_class_with_the_variant_flags(env_id):
    record, flags = fes_gym.plant_of_env(env_id), dict(env_variant(env_id).kwargs)
    env = gym.make(env_id).unwrapped
    cls = load_entry(record.env)
    assert type(env) is cls and env.env_id == env_id  # one class per plant; registry kwargs pick the variant
    assert all(getattr(env, k) == v for k, v in flags.items())
    assert cls(**flags).env_id == env_id
    with pytest.raises(ConfigError, match="render_mode"):  # gym.make would wrap "human" around rgb_array
        cls(render_mode="human", **flags)


@pytest.mark.parametrize("env_id", ENV_IDS)
@pytest.mark.parametrize("observe", ["measured", "full"])
def test_spaces_follow_the_actuators_and_observation_names(env_id, observe):
    env = gym.make(env_id, observe=observe).unwrapped
    n_act = len(env.actuators)
    assert env.n_act == n_act and env.action_space == gym.spaces.Box(-1.0, 1.0, (n_act,), np.float32)
    assert env.observation_space.shape == (len(env.observation_names),)
    obs, _ = env.reset(seed=0)
    assert env.observation_space.contains(obs)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_full_observation_extends_the_measured_one(env_id):
    full, measured = gym.make(env_id, observe="full"), gym.make(env_id)
    names, m = full.unwrapped.observation_names, len(measured.unwrapped.observation_names)
    assert len(names) > m and names[:m] == measured.unwrapped.observation_names
    obs, _ = full.reset(seed=0)
    obs_m, _ = measured.reset(seed=0)
    rng = np.random.default_rng(3)
    for _ in range(STEPS):
        assert np.array_equal(obs[:m], obs_m) and full.observation_space.contains(obs)
        a = rng.uniform(-1, 1, full.action_space.shape)
        obs, obs_m = full.step(a)[0], measured.step(a)[0]


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_make_vec_gives_the_records_native_vector_env(env_id):
    n = 3
    venv = make_vec(env_id, n, observe="full")
    assert type(venv) is load_entry(fes_gym.plant_of_env(env_id).vector_env) and venv.env_id == env_id
    assert all(getattr(venv, k) == v for k, v in env_variant(env_id).kwargs.items())
    assert venv.num_envs == n and venv.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    single = gym.make(env_id, observe="full")
    assert venv.single_action_space == single.action_space
    assert venv.single_observation_space == single.observation_space
    assert venv.action_space.shape == (n, single.action_space.shape[0])
    assert venv.description.env_id == env_id
    obs, info = venv.reset(seed=0)
    _, i = single.reset(seed=0)
    assert venv.observation_space.contains(obs)
    assert info.keys() >= i.keys()
    assert all(np.shape(info[k]) == (n,) + np.shape(i[k]) for k in i)  # the batch first, every key
    assert info["subject"].tolist() == [single.unwrapped.subject.id] * n
    obs, *_ = venv.step(venv.action_space.sample())
    assert venv.observation_space.contains(obs)


# --- Gymnasium contract ----------------------------------------------------------------------------
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_check_env_passes_without_warnings(env_id):
    gc.collect()  # finalizers of earlier tests (unclosed files) warn now, not inside the check
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(gym.make(env_id).unwrapped, skip_render_check=True)
        check_env(gym.make(env_id, render_mode="rgb_array", observe="full").unwrapped)


# --- seeding ---------------------------------------------------------------------------------------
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
def test_sampled_subjects_follow_the_seed_bit_for_bit(env_id):
    kw = dict(short(env_id), subject=sampler(env_id), initial_angle_noise=0.1)
    t1 = random_episodes(gym.make(env_id, **kw), seed=7, episodes=3)
    assert_traces_equal(t1, random_episodes(gym.make(env_id, **kw), seed=7, episodes=3))
    subjects = {step[-1]["subject"] for step in t1}
    assert len(subjects) == 3 and all(s.startswith("sampled/") for s in subjects)  # one per episode
    t3 = random_episodes(gym.make(env_id, **kw), seed=8, episodes=1)
    assert not np.array_equal(t3[0][0], t1[0][0])  # another start
    assert t3[0][1]["subject"] != t1[0][1]["subject"]


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_callable_subject_is_drawn_from_the_env_rng(env_id):
    ids = list_subjects(fes_gym.plant_of_env(env_id).name)
    kw = dict(short(env_id), subject=lambda rng: load_subject(ids[int(rng.integers(len(ids)))]),
              initial_angle_noise=0.05)
    t1 = random_episodes(gym.make(env_id, **kw), seed=3, episodes=6)
    assert_traces_equal(t1, random_episodes(gym.make(env_id, **kw), seed=3, episodes=6))
    assert len({step[-1]["subject"] for step in t1}) > 1


# --- the vector env --------------------------------------------------------------------------------
@pytest.mark.parametrize("env_id", ENV_IDS)
@pytest.mark.parametrize("backend, atol", [("numba", 0.0), ("numpy", 1e-8)])
def test_vector_sub_env_equals_single_env_across_autoresets(env_id, backend, atol):
    """Bit for bit on numba; the numpy backend to rounding (so it agrees with numba too)."""
    n = 3
    kwargs = dict(short(env_id), initial_angle_noise=0.1, subject=sampler(env_id), observe="full")
    n_act = gym.make(env_id).action_space.shape[0]
    n_term, n_trunc, _ = run_side_by_side(env_id, n, 3 * (STEPS + 1), 11, kwargs, uniform_policy(n, n_act),
                                          backend=backend, atol=atol)
    assert n_term + n_trunc >= n and (n_term > 0 or n_trunc == 3 * n)  # every sub-env truncated each duration


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_reset_at(env_id):
    dt = gym.make(env_id).unwrapped.config.dt
    other = other_subject(env_id)
    venv = make_vec(env_id, 3, initial_angle_noise=0.1)
    with pytest.raises(gym.error.ResetNeeded):
        venv.reset_at([0])
    venv.reset(seed=1)
    for _ in range(3):
        venv.step(np.zeros(venv.action_space.shape))
    obs, info = venv.reset_at([2, 0], options=[{"fatigue": 0.5}, {"subject": other}], seeds=[40, 41])
    assert info["time"].tolist() == [0.0, info["time"][1], 0.0] and info["time"][1] == pytest.approx(3 * dt)
    default = gym.make(env_id).unwrapped.subject.id
    assert info["subject"].tolist() == [other, default, default]
    single = gym.make(env_id, initial_angle_noise=0.1)
    o, i = single.reset(seed=40, options={"fatigue": 0.5})
    assert np.array_equal(obs[2], o) and np.all(np.asarray(info["fatigue"][2]) == 0.5)
    assert all(info_equal(info[key][2], i[key]) for key in i)
    o, i = single.reset(seed=41, options={"subject": other})
    assert np.array_equal(obs[0], o) and all(info_equal(info[key][0], i[key]) for key in i)
    assert np.all(np.asarray(info["fatigue"][0]) == 1.0)  # options are per index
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
def test_vector_reset_with_a_seed_list_and_options(env_id):
    kwargs = dict(subject=sampler(env_id), initial_angle_noise=0.1)
    venv = make_vec(env_id, 3, **kwargs)
    obs, info = venv.reset(seed=[40, 7, 12])
    for k, s in enumerate([40, 7, 12]):
        o, i = gym.make(env_id, **kwargs).reset(seed=s)
        assert np.array_equal(obs[k], o) and all(info_equal(info[key][k], i[key]) for key in i)
    obs, _ = venv.reset(seed=[10, 10, 10])
    assert np.array_equal(obs[0], obs[1]) and np.array_equal(obs[0], obs[2])
    other = other_subject(env_id)
    obs, info = venv.reset(options={"subject": other, "fatigue": 0.7})  # options hold for every sub-env
    assert info["subject"].tolist() == [other] * 3 and all(np.all(np.asarray(f) == 0.7) for f in info["fatigue"])
    with pytest.raises(ConfigError, match="seeds"):
        venv.reset(seed=[1, 2])
    with pytest.raises(ConfigError, match="allowed"):
        venv.reset(options={"seed": 1})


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
    with pytest.raises(ConfigError, match="dt"):
        make_vec(env_id, 2, dt=1.0)
    with pytest.raises(gym.error.ResetNeeded):
        venv.step(np.zeros(venv.action_space.shape))
    noisy = make_vec(env_id, 2, initial_angle_noise=0.1)
    a, _ = noisy.reset(seed=[4, 9])
    b, _ = make_vec(env_id, 2, initial_angle_noise=0.1).reset(seed=np.int64(4))
    assert np.array_equal(a[0], b[0]) and not np.array_equal(a[1], b[1])


# --- bad input -------------------------------------------------------------------------------------
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_unknown_kwargs_list_the_allowed_ones(env_id):
    for make in (lambda **kw: gym.make(env_id, **kw), lambda **kw: make_vec(env_id, 2, **kw)):
        with pytest.raises(ConfigError, match=r"unknown keyword argument.*\['colour'\].*allowed: \[.*'dt'") as exc:
            make(colour="red")
        assert isinstance(exc.value, ValueError) and isinstance(exc.value, TypeError)
        assert all(f"'{name}'" in str(exc.value) for name in COMMON_KWARGS)


def _foreign(env_id: str) -> list[str]:
    """Ids of the other plants."""
    return [i for i in ENV_IDS if fes_gym.plant_of_env(i) is not fes_gym.plant_of_env(env_id)]


@pytest.mark.filterwarnings("ignore:.*render_mode.*:UserWarning")  # Gymnasium's note on the bad mode
@pytest.mark.parametrize("env_id", ENV_IDS)
@pytest.mark.parametrize("kwargs, field", [
    ({"render_mode": "ansi"}, "render_mode"), ({"backend": "cuda"}, "backend"),
    ({"dt": "0.01"}, "dt"), ({"dt": True}, "dt"), ({"dt": 1.0}, "dt"), ({"dt": 0.5}, "dt"), ({"dt": 0.0}, "dt"),
    ({"dt": -0.01}, "dt"), ({"dt": float("nan")}, "dt"), ({"duration": True}, "duration"),
    ({"duration": 0.0}, "duration"), ({"duration": -1.0}, "duration"), ({"duration": 1e-4}, "duration"),
    ({"substeps": True}, "substeps"), ({"substeps": 2.0}, "substeps"), ({"substeps": 0}, "substeps"),
    ({"fatigue": "false"}, "fatigue"), ({"observe": "all"}, "observe"),
    ({"reward_weights": {"nope": 1.0}}, "reward_weights"), ({"initial_angle_noise": -1.0}, "initial_angle_noise"),
    ({"initial_fatigue": 0.0}, "initial_fatigue"), ({"subject": "nobody/X"}, "subject"),
    ({"task": {"speed": 3}}, r"task.*unknown field"),
])
def test_bad_kwargs_name_the_field(env_id, kwargs, field):
    with pytest.raises(ConfigError, match=field):
        gym.make(env_id, **kwargs)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_bad_reward_weights_and_tasks_name_the_allowed_ones(env_id):
    terms = list(gym.make(env_id).unwrapped.config.weights)
    with pytest.raises(ConfigError, match="reward_weights") as exc:
        gym.make(env_id, reward_weights={"nope": 1.0})
    assert all(f"'{t}'" in str(exc.value) for t in terms)
    for t in terms:
        with pytest.raises(ConfigError, match="reward_weights"):
            gym.make(env_id, reward_weights={t: -1.0})
    tasks = list(load_entry(fes_gym.plant_of_env(env_id).tasks))
    with pytest.raises(ConfigError, match="task") as exc:
        gym.make(env_id, task="no_such_task")
    assert all(f"'{t}'" in str(exc.value) for t in tasks)
    for other in _foreign(env_id)[:1]:  # another plant's task and subject are refused
        foreign_task = gym.make(other).unwrapped.config.task_obj.name
        with pytest.raises(ConfigError, match="task"):
            gym.make(env_id, task=foreign_task)
        with pytest.raises(ConfigError, match="subject"):  # at construction or at the first reset
            gym.make(env_id, subject=gym.make(other).unwrapped.subject.id).reset(seed=0)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_numpy_scalars_are_accepted(env_id):
    dt = gym.make(env_id).unwrapped.config.dt
    env = gym.make(env_id, dt=np.float64(dt), substeps=np.int64(2), duration=np.int64(1), fatigue=np.bool_(True))
    env.reset(seed=0)
    assert env.unwrapped.config.substeps == 2 and type(env.unwrapped.config.substeps) is int
    assert env.unwrapped.config.dt == dt and type(env.unwrapped.config.dt) is float


BAD_VALUES = [np.nan, np.inf, -np.inf, 1.0001, 1.5, -1.01, -1.5]


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_bad_actions_raise_and_leave_the_state_alone(env_id):
    env = gym.make(env_id)
    n = env.action_space.shape[0]
    with pytest.raises(gym.error.ResetNeeded):
        env.unwrapped.step(np.zeros(n))
    env.reset(seed=0)
    for index in range(n):  # a bad value on every actuator, the others fine
        for value in BAD_VALUES:
            a = np.zeros(n)
            a[index] = value
            with pytest.raises(ValueError, match="action must be"):
                env.step(a)
    for bad in (np.zeros(n + 1), np.zeros(n - 1), np.zeros((1, n)), 0.0, []):
        with pytest.raises(ValueError, match="action.*shape"):
            env.step(bad)
    with pytest.raises(ValueError, match="action must be"):
        env.step(["a"] * n)
    ref = gym.make(env_id)
    ref.reset(seed=0)
    a = np.full(n, 0.3)
    (o, r, *_, i), (o_ref, r_ref, *_, i_ref) = env.step(a), ref.step(a)
    assert np.array_equal(o, o_ref) and r == r_ref  # nothing was applied
    assert all(info_equal(i[k], i_ref[k]) for k in i_ref)
    venv = make_vec(env_id, 2)
    venv.reset(seed=0)
    for row, col in ((0, 0), (1, n - 1)):  # one bad value in one sub-env
        for value in (np.nan, np.inf, 1.01, -2.0):
            A = np.zeros((2, n))
            A[row, col] = value
            with pytest.raises(ValueError, match="action must be"):
                venv.step(A)
    for shape in ((2, n + 1), (2, n - 1), (3, n), (1, n), (n,), (2, 1, n)):
        with pytest.raises(ValueError, match="action.*shape"):
            venv.step(np.zeros(shape))
    for bad in (np.full((2, n), np.nan), np.full((2, n), 2.0)):
        with pytest.raises(ValueError, match="action"):
            venv.step(bad)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_bad_reset_options_raise(env_id):
    env = gym.make(env_id)
    with pytest.raises(ConfigError, match=r"reset options: unknown key.*\['colour'\].*allowed"):
        env.reset(seed=0, options={"colour": 1})
    with pytest.raises(ConfigError, match="allowed"):
        env.reset(seed=0, options={"seed": 3})
    for value in (0.0, 1.5, np.nan):
        with pytest.raises(ConfigError, match="fatigue"):
            env.reset(seed=0, options={"fatigue": value})
    with pytest.raises(ConfigError, match="state"):
        env.reset(seed=0, options={"state": [0.0]})
    with pytest.raises(ConfigError, match="subject"):
        env.reset(seed=0, options={"subject": "nobody/none"})
    for other in _foreign(env_id)[:1]:  # a subject of another plant is refused, naming this plant
        foreign = gym.make(other).unwrapped.subject
        with pytest.raises(ConfigError, match=f"plant.*{fes_gym.plant_of_env(env_id).name}"):
            env.reset(seed=0, options={"subject": foreign})


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_reset_options_hold_for_one_reset(env_id):
    env = gym.make(env_id, observe="full")
    default, other = env.unwrapped.subject.id, other_subject(env_id)
    _, info = env.reset(seed=0, options={"subject": other})
    assert info["subject"] == other and env.unwrapped.plant.subject.id == other
    obs, info = env.reset(options={"fatigue": 0.6})
    assert info["subject"] == default  # options hold for one reset only
    assert np.all(np.asarray(info["fatigue"]) == 0.6)
    observed = [k for k, name in enumerate(env.unwrapped.observation_names) if name.startswith("fatigue")]
    assert observed and np.all(obs[observed] == np.float32(0.6))
    _, info = env.reset()
    assert np.all(np.asarray(info["fatigue"]) == 1.0)


@pytest.mark.parametrize("env_id", ENV_IDS)
@pytest.mark.parametrize("dt_factor", [1.0, 0.5])
def test_truncation_after_duration_over_dt_steps(env_id, dt_factor):
    dt = dt_factor * gym.make(env_id).unwrapped.config.dt
    env = gym.make(env_id, dt=dt, duration=STEPS * dt)
    env.reset(seed=0)
    rest = np.zeros(env.action_space.shape)
    for k in range(1, STEPS + 1):
        *_, terminated, truncated, info = env.step(rest)
        if terminated:
            pytest.skip("terminated before the end of the episode")
        assert truncated == (k == STEPS)
    assert info["time"] == pytest.approx(STEPS * dt)
    with pytest.raises(gym.error.ResetNeeded, match="truncated"):
        env.unwrapped.step(rest)
    env.reset()
    env.step(rest)  # a reset starts over


# --- rendering -------------------------------------------------------------------------------------
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_rendering(env_id):
    pytest.importorskip("pygame")
    env = gym.make(env_id, render_mode="rgb_array")
    with pytest.raises(gym.error.ResetNeeded):
        env.unwrapped.render()
    env.reset(seed=0)
    frame = env.render()
    assert isinstance(frame, np.ndarray) and frame.dtype == np.uint8 and frame.flags["C_CONTIGUOUS"]
    assert frame.ndim == 3 and frame.shape[2] == 3 and min(frame.shape[:2]) > 0
    kept = frame.copy()
    for _ in range(STEPS):
        env.step(np.ones(env.action_space.shape))
    moved = env.render()
    assert moved.shape == frame.shape and not np.array_equal(moved, frame)  # the frame follows the state
    assert np.array_equal(frame, kept)  # a returned frame is a copy, not the renderer's buffer
    assert gym.make(env_id).unwrapped.render() is None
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
    tests = str(Path(__file__).resolve().parent)  # conftest registers the test session's plants
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([root, tests, os.environ.get("PYTHONPATH", "")])}

    code = ("import sys; sys.modules['numba'] = None\n"
            "import gymnasium as gym, numpy as np, fes_gym, conftest\n"
            "for e in fes_gym.env_ids():\n"
            "    v = gym.make_vec(e, num_envs=2, vectorization_mode='vector_entry_point', duration=0.1)\n"
            "    v.reset(seed=0); v.step(np.zeros(v.action_space.shape))\n"
            "    s = gym.make(e); s.reset(seed=0); s.step(np.zeros(s.action_space.shape))\n"
            "    print(e, v.unwrapped.backend, s.unwrapped.backend)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, env=env)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == [w for e in ENV_IDS for w in (e, "numpy", "numpy")]
