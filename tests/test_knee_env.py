"""Single knee environments ``fes_gym/KneeFES-v0`` and ``fes_gym/KneeHybrid-v0``.

Covers what is the knee's own: its spaces and observation names, its kwargs, config fields and
reset states, and the physics seen through the env: the passive rest, the equilibrium stimulation
of seed 000 ch. 4.2 (eq. 4.1 at rest), fatigue (eq. 3.6), the FES torque (2.3), the motor map
``tau = K_m i`` (Table 5.1), the stimulation current (4.5 inverse), the ch. 4.3 impulse
disturbances and the added load of the ch. 4 60 s experiment, and its termination rules. The
generic env behaviour (Gymnasium contract, seeding, vector env, bad actions and kwargs every env
shares, rendering) is checked for every registered id in ``tests/test_envs_generic.py``.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import fes_gym  # noqa: F401  (registers the ids)
from fes_gym.envs import KneeFESEnv
from fes_gym.envs.knee_config import ELECTRODE_RESISTANCE_OHM, PULSE_WIDTH_S, STIM_FREQUENCY_HZ
from fes_gym.errors import ConfigError
from fes_gym.plants.knee import KneePlant

FES, HYBRID = "fes_gym/KneeFES-v0", "fes_gym/KneeHybrid-v0"
IDS = (FES, HYBRID)
INFO_KEYS = {
    "time", "angle", "knee_angle", "angular_velocity", "reference", "reference_dot", "reference_ddot",
    "error", "stimulation", "stimulation_mA", "activation", "fatigue", "fes_torque", "motor_current",
    "motor_torque", "motor_power_W", "fes_power_W", "disturbance_torque", "subject",
}
KNEE_KWARGS = ["added_load", "safe_knee_angle"]  # on top of the kwargs every env accepts
HYBRID_ONLY_KWARGS = ["i_max", "K_m", "motor_resistance"]
DEG40 = math.radians(40.0)


def action(env: gym.Env, u: float, i: float = 0.0) -> np.ndarray:
    """Normalized action for stimulation ``u`` in [0, 1] and motor current ``i`` (A)."""
    a = [2.0 * u - 1.0]
    if env.unwrapped.hybrid:
        a.append(i / env.unwrapped.config.i_max)
    return np.array(a)


def rollout(env: gym.Env, a: np.ndarray, n: int) -> list[dict]:
    """Hold action ``a`` for ``n`` steps; return the infos."""
    infos = []
    for _ in range(n):
        _, _, terminated, truncated, info = env.step(a)
        assert not (terminated or truncated)
        infos.append(info)
    return infos


# --- spaces --------------------------------------------------------------------------------------
@pytest.mark.parametrize("env_id, n_act, n_obs", [(FES, 1, 6), (HYBRID, 2, 7)])
@pytest.mark.parametrize("observe", ["measured", "full"])
def test_spaces_and_observation_names(env_id, n_act, n_obs, observe):
    env = gym.make(env_id, observe=observe)
    extra = 2 if observe == "full" else 0
    assert env.action_space == gym.spaces.Box(-1.0, 1.0, (n_act,), np.float32)
    assert env.observation_space.shape == (n_obs + extra,)
    names = env.unwrapped.observation_names
    assert len(names) == n_obs + extra
    assert names[:2] == ("theta", "theta_dot")
    assert (names[-2:] == ("activation", "fatigue")) == (observe == "full")
    assert [a.kind for a in env.unwrapped.actuators] == ["stimulation", "motor"][:n_act]


# --- bad input -----------------------------------------------------------------------------------
@pytest.mark.parametrize("env_id", IDS)
def test_unknown_kwarg_lists_the_knee_kwargs(env_id):
    with pytest.raises(ConfigError, match="stimulation_gain") as exc:
        gym.make(env_id, stimulation_gain=2.0)
    allowed = KNEE_KWARGS + (HYBRID_ONLY_KWARGS if env_id == HYBRID else [])
    assert all(f"'{name}'" in str(exc.value) for name in allowed)


@pytest.mark.parametrize("name, value", [("i_max", 5.0), ("K_m", 4.0), ("motor_resistance", 0.5)])
def test_hybrid_only_kwargs_rejected_on_fes_env(name, value):
    with pytest.raises(ConfigError, match=name):
        gym.make(FES, **{name: value})
    assert getattr(gym.make(HYBRID, **{name: value}).unwrapped.config, name) == value


@pytest.mark.parametrize("kwargs, field", [
    (dict(safe_knee_angle=(1.0, 0.5)), "safe_knee_angle"),
    (dict(disturbance=3.0), "disturbance"),
    (dict(disturbance=[{"at": 1.0}]), "disturbance"),
], ids=lambda v: str(v) if isinstance(v, str) else None)
def test_bad_config_raises_naming_the_field(kwargs, field):
    with pytest.raises(ConfigError, match=field):
        gym.make(FES, **kwargs)


def test_added_load_missing_field_raises_config_error():
    with pytest.raises(ConfigError, match="added_load"):
        gym.make(FES, added_load={"mass": 1.0})


def test_hybrid_kwarg_ranges():
    for name in ("i_max", "K_m"):
        for bad in (0.0, -1.0, math.inf):
            with pytest.raises(ConfigError, match=name):
                gym.make(HYBRID, **{name: bad})
    with pytest.raises(ConfigError, match="motor_resistance"):
        gym.make(HYBRID, motor_resistance=-1.0)


@pytest.mark.parametrize("options, field", [  # the knee's state [theta, theta_dot, a, mu]
    ({"state": [0.0, 0.0, 0.0]}, "state"),
    ({"state": [0.0, math.nan, 0.0, 1.0]}, "state"),
    ({"state": [0.0, 0.0, 1.5, 1.0]}, "state"),
    ({"state": [0.0, 0.0, 0.0, 0.0]}, "state"),
])
def test_bad_reset_states_raise_naming_the_field(options, field):
    env = gym.make(FES)
    with pytest.raises(ValueError, match=field):
        env.reset(options=options)


# --- reset options -------------------------------------------------------------------------------
def test_reset_options_subject_fatigue_state():
    env = gym.make(FES, observe="full")
    obs, info = env.reset(seed=0, options={"subject": "kirsch2016/P2"})
    assert info["subject"] == "kirsch2016/P2"
    assert env.unwrapped.plant.subject.id == "kirsch2016/P2"
    assert info["angle"] == pytest.approx(KneePlant("kirsch2016/P2").equilibrium_angle(), abs=1e-12)

    obs, info = env.reset(options={"fatigue": 0.6})
    assert info["subject"] == "kirsch2016/P1"  # options hold for one reset only
    assert info["fatigue"] == 0.6 and obs[-1] == np.float32(0.6)

    state = [0.3, -0.2, 0.25, 0.7]
    obs, info = env.reset(options={"state": state})
    assert [info[k] for k in ("angle", "angular_velocity", "activation", "fatigue")] == state
    assert np.array_equal(obs[[0, 1, -2, -1]], np.float32(state))
    # The state is the one integrated: a released leg at 0.3 rad with -0.2 rad/s moves on from there.
    plant = env.unwrapped.plant
    expected = plant.step(state, [0.0, 0.0], 0.01, substeps=2)
    _, _, _, _, info = env.step(np.array([-1.0]))
    assert info["angle"] == pytest.approx(expected[0], abs=1e-12)
    assert info["fatigue"] == pytest.approx(expected[3], abs=1e-12)


def test_initial_fatigue_and_angle_noise():
    env = gym.make(FES, initial_fatigue=0.8, initial_angle_noise=0.1)
    rest = KneePlant("kirsch2016/P1").equilibrium_angle()
    angles = []
    for seed in range(20):
        _, info = env.reset(seed=seed)
        assert info["fatigue"] == 0.8 and info["angular_velocity"] == 0.0 and info["activation"] == 0.0
        angles.append(info["angle"] - rest)
    assert max(np.abs(angles)) <= 0.1 and np.std(angles) > 0.02


# --- physics through the env ---------------------------------------------------------------------
@pytest.mark.parametrize("env_id", IDS)
def test_zero_action_keeps_the_leg_at_the_passive_equilibrium(env_id):
    env = gym.make(env_id)
    _, info = env.reset(seed=0)
    rest = env.unwrapped.plant.equilibrium_angle()
    assert info["angle"] == rest
    infos = rollout(env, action(env, 0.0), 500)
    assert max(abs(i["angle"] - rest) for i in infos) < 1e-9
    assert max(abs(i["angular_velocity"]) for i in infos) < 1e-9
    assert infos[-1]["fatigue"] == 1.0 and infos[-1]["activation"] == 0.0


@pytest.mark.parametrize("subject", ["kirsch2016/P1", "kirsch2016/P2", "kirsch2016/P3"])
def test_equilibrium_stimulation_settles_at_40_deg(subject):
    env = gym.make(FES, subject=subject, fatigue=False)
    env.reset(seed=0)
    u, i = env.unwrapped.plant.equilibrium_input(DEG40)
    assert i == 0.0 and 0.0 < u < 1.0
    infos = rollout(env, action(env, u), 2000)
    assert abs(math.degrees(infos[0]["angle"]) - 40.0) > 5.0  # it starts elsewhere
    late = [math.degrees(i["angle"]) for i in infos[1500:]]  # 15-20 s
    assert max(abs(d - 40.0) for d in late) < 0.1
    assert infos[-1]["fatigue"] == 1.0  # fatigue=False holds mu


@pytest.mark.parametrize("fes_share", [1.0, 0.5, 0.0])
def test_hybrid_equilibrium_input_settles_at_40_deg(fes_share):
    env = gym.make(HYBRID, fatigue=False, duration=20.0)
    env.reset(seed=0)
    u, i = env.unwrapped.plant.equilibrium_input(DEG40, fes_share=fes_share)
    infos = rollout(env, action(env, u, i), 1500)
    # Motor alone rings longest (no activation lag, light damping d2 of Table 6.1): judge 10-15 s.
    assert max(abs(math.degrees(x["angle"]) - 40.0) for x in infos[1000:]) < 0.1
    tau_fes, tau_m = infos[-1]["fes_torque"], infos[-1]["motor_torque"]
    hold = env.unwrapped.plant.holding_torque(DEG40)
    assert tau_fes + tau_m == pytest.approx(hold, rel=1e-6)
    assert tau_fes == pytest.approx(fes_share * hold, rel=1e-6, abs=1e-9)


def test_fatigue_makes_constant_stimulation_lose_the_angle():
    env = gym.make(FES, duration=60.0)
    env.reset(seed=0)
    u, _ = env.unwrapped.plant.equilibrium_input(DEG40)
    infos = rollout(env, action(env, u), 5999)
    angle = [math.degrees(infos[k]["angle"]) for k in (999, 2999, 5998)]  # 10 s, 30 s, 60 s
    mu = [infos[k]["fatigue"] for k in (999, 2999, 5998)]
    assert angle[0] > angle[1] + 2.0 > angle[2] + 4.0
    assert 1.0 > mu[0] > mu[1] > mu[2]
    assert all(np.diff([i["fatigue"] for i in infos]) < 0)


@pytest.mark.parametrize("env_id", IDS)
def test_info_keys_units_and_fes_torque(env_id):
    env = gym.make(env_id, duration=8.0)
    _, info = env.reset(seed=0)
    assert set(info) == INFO_KEYS
    plant = env.unwrapped.plant
    theta_eq = plant.subject["theta_eq"]
    rng = np.random.default_rng(1)
    for k in range(1, 701):
        obs, _, _, _, info = env.step(rng.uniform(-1, 1, env.action_space.shape))
        assert set(info) == INFO_KEYS
        assert info["time"] == pytest.approx(0.01 * k, abs=1e-12)
        assert info["angle"] == pytest.approx(obs[0], abs=1e-6) and info["angular_velocity"] == pytest.approx(obs[1], abs=1e-5)
        assert info["knee_angle"] == pytest.approx(math.pi / 2 - info["angle"] - theta_eq, abs=1e-12)
        assert info["error"] == pytest.approx(info["reference"] - info["angle"], abs=1e-15)
        theta, theta_dot, a, mu = (info[n] for n in ("angle", "angular_velocity", "activation", "fatigue"))
        assert info["fes_torque"] == pytest.approx(plant.fes_gain(theta, theta_dot) * a * mu, rel=1e-12, abs=1e-12)
        assert all(isinstance(v, float) for n, v in info.items() if n != "subject")
    # References in rad: the ch. 4/6 steps go to 40 deg (t = 5 s resp. 2 s).
    assert info["reference"] == pytest.approx(DEG40) and info["reference_dot"] == 0.0


@pytest.mark.parametrize("i_max, K_m, R", [(9.0, 6.0, 1.0), (4.0, 2.5, 0.3)])
def test_motor_current_torque_and_power(i_max, K_m, R):
    env = gym.make(HYBRID, i_max=i_max, K_m=K_m, motor_resistance=R)
    env.reset(seed=0)
    assert env.unwrapped.actuators[1].high == i_max
    rng = np.random.default_rng(2)
    for _ in range(200):
        a = rng.uniform(-1, 1, 2)
        _, _, _, _, info = env.step(a)
        i = a[1] * i_max
        assert info["motor_current"] == pytest.approx(i, rel=1e-15)
        assert info["motor_torque"] == pytest.approx(K_m * i, rel=1e-15)
        assert info["motor_power_W"] == pytest.approx(R * i * i + K_m * i * info["angular_velocity"], rel=1e-12)
    _, _, _, _, info = env.step(np.array([-1.0, 1.0]))
    assert info["motor_current"] == i_max


def test_fes_env_reports_no_motor():
    env = gym.make(FES)
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.array([0.5]))
    assert info["motor_current"] == info["motor_torque"] == info["motor_power_W"] == 0.0


@pytest.mark.parametrize("subject", ["kirsch2016/P1", "kirsch2016/P3"])
def test_stimulation_current_and_power(subject):
    env = gym.make(FES, subject=subject)
    env.reset(seed=0)
    s = env.unwrapped.plant.subject
    for a in (-1.0, -0.999, -0.5, 0.0, 0.37, 1.0):
        _, _, _, _, info = env.step(np.array([a]))
        u = (a + 1.0) / 2.0
        assert info["stimulation"] == pytest.approx(u, abs=1e-15)
        mA = s["I_t"] + u * (s["I_s"] - s["I_t"]) if u > 0 else 0.0  # stimulator off at u = 0
        assert info["stimulation_mA"] == pytest.approx(mA, rel=1e-12)
        amps = info["stimulation_mA"] * 1e-3
        p = (STIM_FREQUENCY_HZ * PULSE_WIDTH_S * amps) ** 2 * ELECTRODE_RESISTANCE_OHM
        assert info["fes_power_W"] == pytest.approx(p, rel=1e-12)
    assert info["stimulation_mA"] == s["I_s"]


def test_ch4_impulse_disturbances_appear_at_15_s():
    kw = dict(fatigue=False)
    env = gym.make(FES, task="ch4_disturbance", **kw)
    quiet = gym.make(FES, task="ch4_step", **kw)
    env.reset(seed=0)
    quiet.reset(seed=0)
    a = action(env, env.unwrapped.plant.equilibrium_input(DEG40)[0])
    infos = rollout(env, a, 1700)
    quiet_infos = rollout(quiet, a, 1700)
    tau = np.array([i["disturbance_torque"] for i in infos])
    times = np.array([i["time"] for i in infos])
    pulse = np.flatnonzero(tau != 0.0)
    # The torque applied over the step that ends at info["time"]: 10 N m over [15, 15.1) s.
    assert np.allclose(times[pulse], 15.01 + 0.01 * np.arange(10))
    assert np.all(tau[pulse] == 10.0)
    assert [i["angle"] for i in infos[:1500]] == [i["angle"] for i in quiet_infos[:1500]]
    kick = max(math.degrees(i["angle"] - q["angle"]) for i, q in zip(infos[1500:], quiet_infos[1500:]))
    assert 0.5 < kick < 10.0  # an extension tap pushes the shank up, then it returns
    assert abs(math.degrees(infos[-1]["angle"] - quiet_infos[-1]["angle"])) < kick / 2


def test_added_load_lowers_the_equilibrium_angle():
    angles = {}
    for mass in (0.0, 2.0, 5.0):
        env = gym.make(FES, fatigue=False, added_load={"mass": mass, "distance": 0.3})
        env.reset(seed=0)
        u = 0.4
        infos = rollout(env, action(env, u), 2000)
        angles[mass] = infos[-1]["angle"]
        assert angles[mass] == pytest.approx(env.unwrapped.plant.equilibrium_angle(u=u), abs=math.radians(0.01))
    assert angles[0.0] > angles[2.0] + math.radians(3) > angles[5.0] + math.radians(6)
    assert angles[0.0] == pytest.approx(KneePlant("kirsch2016/P1", fatigue=False).equilibrium_angle(u=0.4),
                                        abs=math.radians(0.01))


@pytest.mark.parametrize("env_id", IDS)
def test_reward_is_the_documented_weighted_sum(env_id):
    documented = {"tracking": 1.0, "stimulation": 0.05, "motor_power": 0.002, "fatigue": 0.1}
    custom = {"tracking": 2.0, "stimulation": 0.3, "motor_power": 0.01, "fatigue": 0.7}
    rng = np.random.default_rng(5)
    for w in (documented, custom):
        env = gym.make(env_id) if w is documented else gym.make(env_id, reward_weights=w)
        env.reset(seed=0, options={"fatigue": 0.9})
        negative_power = 0
        for _ in range(300):
            _, r, _, _, info = env.step(rng.uniform(-1, 1, env.action_space.shape))
            negative_power += info["motor_power_W"] < 0
            expected = -(w["tracking"] * info["error"] ** 2 + w["stimulation"] * info["stimulation"] ** 2
                         + w["motor_power"] * max(info["motor_power_W"], 0.0) + w["fatigue"] * (1 - info["fatigue"]))
            assert r == pytest.approx(expected, rel=1e-12, abs=1e-15)
        if env_id == HYBRID:
            assert negative_power > 0  # the max(P, 0) branch was exercised


@pytest.mark.parametrize("env_id", IDS)
def test_full_observation_appends_activation_and_fatigue(env_id):
    env = gym.make(env_id, observe="full")
    measured = gym.make(env_id)
    obs, info = env.reset(seed=0)
    obs_m, _ = measured.reset(seed=0)
    rng = np.random.default_rng(3)
    for _ in range(100):
        a = rng.uniform(-1, 1, env.action_space.shape)
        obs, _, _, _, info = env.step(a)
        obs_m, _, _, _, _ = measured.step(a)
        assert np.array_equal(obs[:-2], obs_m)
        assert np.array_equal(obs[-2:], np.float32([info["activation"], info["fatigue"]]))
        assert env.observation_space.contains(obs)
    assert info["activation"] > 0 and info["fatigue"] < 1


def test_termination_when_fes_extends_past_the_safe_range():
    lo = math.radians(30.0)
    env = gym.make(FES, safe_knee_angle=(lo, math.radians(115.0)))
    env.reset(seed=0)
    prev = None
    for k in range(500):
        _, _, terminated, truncated, info = env.step(np.array([1.0]))
        if terminated:
            break
        assert "termination_reason" not in info
        prev = info
    assert terminated and not truncated
    assert info["knee_angle"] < lo <= prev["knee_angle"]
    assert "safe range" in info["termination_reason"]


def test_termination_when_the_motor_flexes_past_115_deg():
    env = gym.make(HYBRID)
    env.reset(seed=0)
    for _ in range(500):
        _, _, terminated, _, info = env.step(np.array([-1.0, -1.0]))
        if terminated:
            break
    assert terminated and info["knee_angle"] > math.radians(115.0)
    assert "safe range" in info["termination_reason"] and "115.0] deg" in info["termination_reason"]


def test_reset_state_beyond_velocity_bound_is_rejected():
    with pytest.raises(ConfigError, match="theta_dot"):
        KneeFESEnv().reset(seed=0, options={"state": [0.2, 60.0, 0.0, 1.0]})


def test_termination_on_runaway_velocity():
    # A fast start plus a 1000 N m kick exceeds 50 rad/s within one step; the widened safe range
    # keeps the angle check from ending the episode first.
    env = KneeFESEnv(safe_knee_angle=(-10.0, 10.0), disturbance=[{"time": 0.0, "torque": 1000.0, "duration": 0.05}])
    env.reset(seed=0, options={"state": [0.2, 49.0, 0.0, 1.0]})
    _, _, terminated, _, info = env.step(np.array([-1.0]))
    assert terminated and "rad/s" in info["termination_reason"]

