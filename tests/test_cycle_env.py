"""Single FES-cycling environments ``fes_gym/Cycle-v0`` and ``fes_gym/SplitCrankCycle-v0``.

Covers what is the cycle's own: its spaces, info keys, kwargs, config fields and reset options,
disturbance noise drawn from the seed, the signal path regions -> electromechanical delay ->
muscles (seed 001 eqs. 2-4, 2-7, line 760), and the physics seen through the env: the motor
current a PI loop needs to hold 50 RPM with a passive rider (shared/spec/cycle.md sec. 14), the
power meter of spec sec. 9, fatigue under sustained stimulation (spec sec. 12), and the split crank
of ch. 5 (own motor and power meter per side, cranks free to drift out of phase), its termination
rules and renderer. The generic env behaviour (Gymnasium contract, seeding, vector env, bad
actions and kwargs every env shares, rendering) is checked for every registered id in
``tests/test_envs_generic.py``.
"""

from __future__ import annotations

import math
from dataclasses import replace

import gymnasium as gym
import numpy as np
import pytest

import fes_gym  # noqa: F401  (registers the ids)
from fes_gym.envs import CycleEnv, SplitCrankCycleEnv
from fes_gym.errors import ConfigError
from fes_gym.evaluation.policies import make_model
from fes_gym.plants.cycle import CyclePlant
from fes_gym.registry import plant_of_env
from fes_gym.tasks import CYCLE_TASKS
from fes_gym.tasks.cycle import SPIN_UP_GAINS

CYCLE, SPLIT = "fes_gym/Cycle-v0", "fes_gym/SplitCrankCycle-v0"
IDS = (CYCLE, SPLIT)
RPM = 2 * math.pi / 60
COMMON_INFO = {
    "time", "crank_angle", "cadence", "cadence_rpm", "cadence_reference", "cadence_reference_dot",
    "cadence_error_rpm", "crank_angle_reference", "pulse_width", "pulse_width_commanded", "pulse_width_muscle",
    "pulse_width_commanded_us", "pulse_width_delivered_us", "stimulation_region", "fes_enabled", "spin_up",
    "activation", "fatigue", "rider_power_W", "motor_power_W",
    "fes_power_W", "disturbance_torque", "subject",
}
COUPLED_INFO = COMMON_INFO | {"rider_torque", "motor_current", "motor_torque"}
SPLIT_INFO = COMMON_INFO | {
    "crank_angle_R", "crank_angle_L", "cadence_R", "cadence_L", "phase_difference", "rider_torque_R",
    "rider_torque_L", "rider_power_R_W", "rider_power_L_W", "motor_current_R", "motor_current_L",
    "motor_torque_R", "motor_torque_L",
}
# A short protocol for the physics checks: 2 s motor-only ramp to 50 RPM, stimulation from 2 s.
SHORT = {"name": "short", "duration": 14.0, "ramp_time": 2.0, "fes_start": 2.0}


def pi_rollout(env: gym.Env, pw_norm: float, until: float, kp: float = 5.0, ki: float = 20.0,
               options: dict | None = None) -> list[dict]:
    """Hold normalized pulse widths ``pw_norm`` on all muscles while a PI law on the motor
    current (A per rad/s, A per rad) tracks the cadence reference (coupled crank); the infos."""
    _, info = env.reset(seed=0, options=options)
    dt, i_max = env.unwrapped.config.dt, env.unwrapped.config.i_max
    integral, infos = 0.0, [info]
    a = np.r_[np.full(6, pw_norm), 0.0]
    while info["time"] < until - 1e-9:
        e = info["cadence_reference"] - info["cadence"]
        integral += e * dt
        a[6] = np.clip((kp * e + ki * integral) / i_max, -1.0, 1.0)
        _, _, term, trunc, info = env.step(a)
        assert not (term or trunc), info.get("termination_reason")
        infos.append(info)
    return infos


def window(infos: list[dict], key: str, t0: float) -> np.ndarray:
    return np.array([i[key] for i in infos if i["time"] >= t0])


# --- spaces and info -------------------------------------------------------------------------------
@pytest.mark.parametrize("env_id, task, n_obs", [
    (CYCLE, "cycle_cadence", 12), (CYCLE, "cycle_power", 13), (CYCLE, "cycle_admittance", 13),
    (SPLIT, "split_admittance", 19), (SPLIT, "cycle_cadence", 17),
])
@pytest.mark.parametrize("observe", ["measured", "full"])
def test_spaces_and_observation_names(env_id, task, n_obs, observe):
    env = gym.make(env_id, task=task, observe=observe).unwrapped
    extra = 12 if observe == "full" else 0
    n_act = 8 if env_id == SPLIT else 7
    assert env.action_space == gym.spaces.Box(-1.0, 1.0, (n_act,), np.float32)
    assert env.observation_space.shape == (n_obs + extra,) == (len(env.observation_names),)
    assert [a.kind for a in env.actuators] == ["stimulation"] * 6 + ["motor"] * (n_act - 6)
    assert [a.name for a in env.actuators][:6] == [f"pw_{m}" for m in ("RQ", "RH", "RG", "LQ", "LH", "LG")]
    i_max = 20.0 if env_id == SPLIT else 10.0  # the split crank's motors each carry one unbalanced leg
    assert env.actuators[0].to_physical(1.0) == 500.0 and env.actuators[6].to_physical(-1.0) == -i_max
    names = env.observation_names
    assert names[:2] == (("cos_q_R", "sin_q_R") if env_id == SPLIT else ("cos_q", "sin_q"))
    assert (names[-1] == "fatigue_LG") == (observe == "full")
    assert ("rider_power_reference" in names) == (task == "cycle_power")
    assert ("interaction_torque_reference" in names) == task.endswith("admittance")
    assert ("spin_up" in names) == (task == "split_admittance")
    obs, info = env.reset(seed=0)
    assert obs in env.observation_space
    expected = SPLIT_INFO if env_id == SPLIT else COUPLED_INFO
    expected = expected | ({"rider_power_reference_W"} if task == "cycle_power" else set())
    expected = expected | ({"interaction_torque_reference"} if task.endswith("admittance") else set())
    expected = expected | ({"spin_up_current_R", "spin_up_current_L"} if task == "split_admittance" else set())
    assert set(info) == expected
    assert env.description.env_id == env_id and env.description.K_m == 0.93


# --- seeding -------------------------------------------------------------------------------------
@pytest.mark.parametrize("env_id", IDS)
def test_disturbance_noise_follows_the_seed(env_id):
    def torques(seed):
        env = gym.make(env_id, disturbance_noise=0.3)
        env.reset(seed=seed)
        return np.array([env.step(np.zeros(env.action_space.shape))[-1]["disturbance_torque"] for _ in range(20)])

    a = torques(7)
    assert np.array_equal(a, torques(7)) and np.ptp(a, axis=0).min() > 0  # bit for bit, and it varies
    assert np.all(torques(8)[0] != a[0])


# --- input validation ------------------------------------------------------------------------------
@pytest.mark.parametrize("env_id", IDS)
def test_unknown_kwarg_lists_the_cycle_kwargs(env_id):
    with pytest.raises(ConfigError, match="unknown keyword argument.*'stimulus'.*allowed:.*'pw_max'.*'safe_cadence_rpm'"):
        gym.make(env_id, stimulus=1.0)


@pytest.mark.parametrize("kwargs, field", [
    ({"pw_max": 600.0}, "pw_max"), ({"pw_max": [100.0] * 5}, "pw_max"), ({"i_max": 0.0}, "i_max"),
    ({"motor_resistance": -1.0}, "motor_resistance"), ({"stimulation_regions": 1}, "stimulation_regions"),
    ({"t_lead": -0.1}, "t_lead"), ({"region_fraction": 0.0}, "region_fraction"),
    ({"initial_fatigue": [1.0] * 4}, "initial_fatigue"),
    ({"initial_angle_noise": 4.0}, "initial_angle_noise"), ({"disturbance": "wind"}, "disturbance"),
    ({"disturbance_noise": -0.1}, "disturbance_noise"), ({"safe_cadence_rpm": (10.0, 100.0)}, "safe_cadence_rpm"),
    ({"safe_cadence_rpm": (-20.0, 400.0)}, "safe_cadence_rpm"),
    # refused at construction (the knee refuses another plant's subject at the first reset)
    ({"subject": "kirsch2016/P1"}, "subject"), ({"task": "ch4_step"}, "unknown cycling task"),
    ({"task": "split_admittance"}, "split crank"),
])
def test_bad_config_raises_naming_the_field(kwargs, field):
    with pytest.raises(ConfigError, match=field):
        CycleEnv(**kwargs)


@pytest.mark.parametrize("fields, message", [
    ({"cadence_rpm": "a"}, r"'cadence_rpm' must be a number in \[0, 120\] RPM, got 'a' \(str\)"),
    ({"cadence_rpm": 130.0}, r"'cadence_rpm' must be a number in \[0, 120\] RPM, got 130"),
    ({"duration": "x"}, r"'duration' must be a number in \(0, inf\) s"),
    ({"ramp_time": True}, r"'ramp_time' must be a number in \[0, inf\) s, got True \(bool\)"),
    ({"fes_start": float("nan")}, r"'fes_start' must be a number"),
    ({"rider_power_W": 600.0}, r"'rider_power_W' must be a number in \[-500, 500\] W"),
    ({"ss_window": "a"}, r"'ss_window' must be \(start, end\) s with 0 <= start <= end"),
    ({"ss_window": [5.0, "b"]}, r"'ss_window' must be \(start, end\) s with 0 <= start <= end"),
    ({"ss_window": [5.0, 2.0]}, r"'ss_window' must be \(start, end\) s with 0 <= start <= end"),
    ({"spin_up": "yes"}, r"'spin_up' must be True or False, got 'yes'"),
    ({"admittance": {"M_d": -1.0, "B_d": 1.0}, "interaction_torque": 1.0}, r"'M_d' must be a number in \(0, inf\)"),
    ({"admittance": 3, "interaction_torque": 1.0}, r"'admittance' must be an Admittance or a mapping"),
])
def test_bad_task_fields_raise_naming_the_field_and_range(fields, message):
    with pytest.raises(ConfigError, match=message):
        CycleEnv(task={"duration": 10.0, **fields})


def test_task_mapping_accepts_numpy_scalars_and_a_list_window():
    env = CycleEnv(task={"duration": np.float32(10.0), "cadence_rpm": np.int64(40), "ss_window": [2.0, 8.0]})
    task = env.config.task_obj
    assert task.cadence_rpm == 40 and task.ss_window == (2.0, 8.0)


@pytest.mark.parametrize("options, field", [
    ({"fatigue": [0.5] * 3}, "fatigue"), ({"state": [0.0, 50.0] + [0.0] * 6 + [1.0] * 6}, "state"),
])
def test_bad_reset_options_raise_naming_the_field(options, field):
    with pytest.raises(ConfigError, match=field):
        CycleEnv().reset(seed=0, options=options)


def test_reset_options_subject_fatigue_state():
    env = CycleEnv()
    _, info = env.reset(seed=0, options={"subject": "cousin2019/SCI", "fatigue": [0.5, 0.6, 0.7, 0.8, 0.9, 1.0]})
    assert info["subject"] == "cousin2019/SCI" and env.plant.subject.id == "cousin2019/SCI"
    assert np.array_equal(info["fatigue"], [0.5, 0.6, 0.7, 0.8, 0.9, 1.0])
    x = env.plant.initial_state(1.0, 2.0)
    x[2] = 0.3
    _, info = env.reset(options={"state": x})
    assert info["crank_angle"] == 1.0 and info["cadence"] == 2.0 and info["activation"][0] == 0.3
    _, info = env.reset()
    assert info["subject"] == "cousin2019/AB" and info["crank_angle"] == 0.0 and info["cadence"] == 0.0


# --- signal path: regions, fes_start, delay -------------------------------------------------------
@pytest.fixture(scope="module")
def stimulated_run():
    """PI-held 50 RPM, every muscle commanded 500 us, stimulation allowed from 2 s."""
    env = gym.make(CYCLE, task=SHORT)
    return env, pi_rollout(env, 1.0, 12.0)


def test_stimulation_is_gated_by_the_regions_and_zero_before_fes_start(stimulated_run):
    env, infos = stimulated_run
    region = np.array([i["stimulation_region"] for i in infos])
    pw = np.array([i["pulse_width"] for i in infos])
    cmd = np.array([i["pulse_width_commanded"] for i in infos])
    fes = np.array([i["fes_enabled"] for i in infos])
    # the action taken after info k is gated by info k's regions and fes flag
    expected = np.where(region[:-1] & fes[:-1, None], cmd[1:], 0.0)
    assert np.array_equal(pw[1:], expected)
    assert all(np.array_equal(i["pulse_width_delivered_us"], i["pulse_width"])
               and np.array_equal(i["pulse_width_commanded_us"], i["pulse_width_commanded"]) for i in infos)
    assert np.all(cmd[1:] == 500.0) and not fes[:999].any() and fes[1000:].all()  # fes_start = 2 s
    after = region[1000:]
    assert np.all(after.any(axis=0)) and np.all((~after).any(axis=0))  # each muscle is switched on and off
    duty = after.mean(axis=0)
    assert np.all((duty > 0.2) & (duty < 0.45))  # 94-121 deg regions (spec sec. 8)


def test_delay_line_feeds_the_muscles_t_emd_late_and_nothing_outside_the_regions(stimulated_run):
    env, infos = stimulated_run
    d = round(env.unwrapped.plant.emd / env.unwrapped.config.dt)
    assert d == 50  # 0.1 s at 500 Hz
    pw = np.array([i["pulse_width"] for i in infos])
    muscle = np.array([i["pulse_width_muscle"] for i in infos])
    assert np.array_equal(muscle[d:], pw[:-d]) and not muscle[:d].any()
    act = np.array([i["activation"] for i in infos])
    # a muscle is never activated before its first pulse arrives
    first = np.argmax(muscle > 0.0, axis=0)
    for m in range(6):
        assert np.all(act[:first[m], m] == 0.0) and act[first[m]:, m].max() > 0.3


def test_without_regions_the_commanded_pulse_width_passes():
    env = gym.make(CYCLE, task={**SHORT, "fes_start": 0.0}, stimulation_regions=False, pw_max=[100, 200, 300, 400, 500, 60])
    env.reset(seed=0)
    a = np.r_[np.linspace(-1, 1, 6), 0.0]
    for _ in range(60):
        _, _, _, _, info = env.step(a)
    assert np.allclose(info["pulse_width"], (a[:6] + 1) / 2 * [100, 200, 300, 400, 500, 60])
    assert np.array_equal(info["pulse_width"], info["pulse_width_commanded"])
    assert info["pulse_width_muscle"][5] == 60.0


# --- physics through the env ------------------------------------------------------------------------
def test_pi_motor_holds_50_rpm_on_a_passive_rider_with_about_3_A():
    """spec sec. 14: 2.74 A at exactly constant 50 RPM, 2.82 N m / 3.0 A with a PI loop; Cousin
    measured 1.9-2.7 A with a passive or lightly stimulated rider (Tables 4-2, 4-3)."""
    env = gym.make(CYCLE, task={**SHORT, "fes_start": 100.0})
    infos = pi_rollout(env, -1.0, 10.0)
    current = window(infos, "motor_current", 4.0)
    cadence = window(infos, "cadence_rpm", 4.0)
    assert abs(cadence.mean() - 50.0) < 0.3 and 3.0 < cadence.std() < 9.0
    assert 2.6 < current.mean() < 3.3
    assert np.allclose(window(infos, "motor_torque", 4.0), 0.93 * current)
    assert not window(infos, "pulse_width", 0.0).any()
    # passive rider: the legs take power from the crank (Cousin's tau_p < 0, about -0.56 N m)
    assert -4.0 < window(infos, "rider_power_W", 4.0).mean() < -1.5


def test_power_meter_and_rider_power_match_the_plant(stimulated_run):
    env, infos = stimulated_run
    plant = CyclePlant("cousin2019/AB")
    for info in infos[1000::397]:
        x = np.r_[info["crank_angle"], info["cadence"], info["activation"], info["fatigue"]]
        u = np.r_[info["pulse_width_muscle"], info["motor_current"]]
        assert info["rider_torque"] == pytest.approx(plant.power_meter(x, u), rel=1e-9, abs=1e-9)
        assert info["rider_power_W"] == pytest.approx(plant.rider_power(x, u), rel=1e-9, abs=1e-9)
        i = info["motor_current"]
        assert info["motor_power_W"] == pytest.approx(0.3 * i * i + 0.93 * i * info["cadence"])
    # full stimulation: the AB rider delivers tens of watts (spec sec. 14: 32 W at 500 us, fresh)
    assert 20.0 < window(infos, "rider_power_W", 4.0).mean() < 40.0


def test_fatigue_falls_under_sustained_stimulation(stimulated_run):
    env, infos = stimulated_run
    mu = window(infos, "fatigue", 0.0)
    assert np.all(mu[:1000] == 1.0)  # rested before fes_start
    assert np.all(np.diff(mu[1000::500], axis=0) < 0.0)  # (it recovers a little between regions)
    assert np.all(mu[-1] < 0.97) and np.all(mu[-1] > 0.8)
    p = window(infos, "rider_power_W", 4.0)
    half = len(p) // 2
    assert p[half:].mean() < p[:half].mean()  # the fatigued rider delivers less power
    env2 = gym.make(CYCLE, task=SHORT, fatigue=False)
    assert np.all(window(pi_rollout(env2, 1.0, 5.0), "fatigue", 0.0) == 1.0)


def test_reward_is_the_documented_weighted_sum():
    w = {"cadence": 0.7, "stimulation": 0.3, "motor_power": 0.01, "fatigue": 2.0, "rider_power": 0.05}
    env = gym.make(CYCLE, task=replace(CYCLE_TASKS["cycle_power"], fes_start=0.0),
                   reward_weights=w, initial_fatigue=0.9, pw_max=300.0)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(80):
        a = rng.uniform(-1, 1, 7)
        _, r, _, _, info = env.step(a)
        pm = max(info["motor_power_W"], 0.0)
        e = info["cadence_reference"] - info["cadence"]
        expected = -(0.7 * e * e + 0.3 * np.mean((info["pulse_width"] / 300.0) ** 2) + 0.01 * pm
                     + 2.0 * np.mean(1 - info["fatigue"]) + 0.05 * (info["rider_power_W"] - 10.0) ** 2)
        assert r == pytest.approx(expected, rel=1e-12)
        assert info["rider_power_reference_W"] == 10.0


def test_motor_current_limit_and_truncation():
    env = gym.make(CYCLE, i_max=5.0, duration=0.1)
    env.reset(seed=0)
    for k in range(50):
        _, _, term, trunc, info = env.step(np.r_[-np.ones(6), 0.4])
        assert info["motor_current"] == pytest.approx(2.0) and not term
        assert trunc == (k == 49)
    assert info["time"] == pytest.approx(0.1)


@pytest.mark.parametrize("motor, reason", [(1.0, "beyond the safe 100.0 RPM"), (-1.0, "runs backwards")])
def test_termination_on_unsafe_cadence(motor, reason):
    env = gym.make(CYCLE)
    env.reset(seed=0)
    for _ in range(5000):
        _, _, term, trunc, info = env.step(np.r_[-np.ones(6), motor])
        if term:
            break
    assert term and reason in info["termination_reason"]
    assert (info["cadence_rpm"] > 100.0) if motor > 0 else (info["cadence_rpm"] < -20.0)


def test_disturbance_function_and_task_references():
    env = gym.make(CYCLE, task="cycle_admittance", disturbance=lambda t: -1.5 if t >= 0.01 else 0.0)
    _, info = env.reset(seed=0)
    assert info["interaction_torque_reference"] == 0.5 and info["disturbance_torque"] == 0.0
    for _ in range(10):
        _, _, _, _, info = env.step(np.r_[-np.ones(6), 0.0])
    assert info["disturbance_torque"] == -1.5
    task = env.unwrapped.config.task_obj
    assert (task.duration, task.fes_start, task.admittance.M_d, task.admittance.B_d) == (120.0, 20.0, 2.0, 2.5)
    q, qd, qdd = task.reference(np.array([0.0, 10.0, 20.0, 30.0]))
    assert qd[0] == 0.0 and qd[2] == qd[3] == pytest.approx(50 * RPM) and q[3] - q[2] == pytest.approx(50 * RPM * 10)
    assert qdd[1] > 0 and qdd[3] == 0.0
    assert {t.name: t.duration for t in CYCLE_TASKS.values()} == {
        "cycle_cadence": 120.0, "cycle_power": 180.0, "cycle_admittance": 120.0, "split_admittance": 180.0}


# --- split crank ---------------------------------------------------------------------------------
def test_split_crank_has_a_motor_and_a_power_meter_per_side():
    """ch. 5 (seed 001 line 279): the right motor and the right muscles move only the right crank."""
    plant = CyclePlant("cousin2019/AB", split=True)
    runs = []
    for right_motor, right_quads in ((0.5, 1.0), (-0.5, -1.0)):
        env = gym.make(SPLIT, task={**SHORT, "fes_start": 0.0}, safe_cadence_rpm=(-200.0, 200.0))
        env.reset(seed=0)
        a = np.r_[right_quads, -np.ones(5), right_motor, 0.2]
        infos = []
        for k in range(500):
            _, _, term, _, info = env.step(a)
            assert not term
            infos.append(info)
            if k % 97 == 0:
                x = np.r_[info["crank_angle_R"], info["cadence_R"], info["crank_angle_L"], info["cadence_L"],
                          info["activation"], info["fatigue"]]
                u = np.r_[info["pulse_width_muscle"], info["motor_current_R"], info["motor_current_L"]]
                assert np.allclose([info["rider_torque_R"], info["rider_torque_L"]], plant.power_meter(x, u),
                                   rtol=1e-9, atol=1e-9)
        assert info["motor_current_R"] == pytest.approx(20 * right_motor) and info["motor_current_L"] == pytest.approx(4.0)
        assert info["motor_torque_R"] == pytest.approx(18.6 * right_motor)
        assert info["rider_power_W"] == pytest.approx(info["rider_power_R_W"] + info["rider_power_L_W"])
        runs.append(infos)
    for key in ("crank_angle_L", "cadence_L", "rider_torque_L", "rider_power_L_W", "motor_torque_L"):
        assert [i[key] for i in runs[0]] == [i[key] for i in runs[1]], key
    for key in ("crank_angle_R", "rider_torque_R"):
        assert abs(runs[0][-1][key] - runs[1][-1][key]) > 0.1, key
    assert max(i["activation"][0] for i in runs[0]) > 0.3 and max(i["activation"][0] for i in runs[1]) == 0.0


def test_split_cranks_drift_out_of_phase_without_control():
    """spec sec. 11: each leg's gravity (up to 13 N m) is no longer balanced by the other leg, so
    equal open-loop motor currents from an in-phase start do not keep the pedals half a turn apart;
    the spin-up controller, which tracks each crank's own angle, does."""
    x0 = np.r_[0.0, 50 * RPM, math.pi, 50 * RPM, np.zeros(6), np.ones(6)]
    drift = {}
    for spin_up in (False, True):
        env = gym.make(SPLIT, task=replace(CYCLE_TASKS["split_admittance"], spin_up=spin_up),
                       safe_cadence_rpm=(-200.0, 200.0))
        _, info = env.reset(seed=0, options={"state": x0})
        assert info["phase_difference"] == math.pi and info["crank_angle"] == 0.0
        for _ in range(1500):
            _, _, term, _, info = env.step(np.r_[-np.ones(6), 0.2, 0.2])
            assert not term
        drift[spin_up] = abs(math.degrees(info["phase_difference"] - math.pi))
    assert drift[False] > 90.0 and drift[True] < 20.0
    coupled = gym.make(CYCLE)
    coupled.reset(seed=0)  # the coupled crank has no such freedom: one angle for both legs
    assert "phase_difference" not in coupled.step(np.r_[-np.ones(6), 0.2])[-1]


# --- rendering and model factory -------------------------------------------------------------------
@pytest.mark.parametrize("env_id", IDS)
def test_rgb_array_render_shows_the_stimulated_muscles(env_id):
    env = gym.make(env_id, render_mode="rgb_array", task={**SHORT, "fes_start": 0.0}, stimulation_regions=False)
    env.reset(seed=0)
    rest = env.render()
    assert rest.shape == (400, 400, 3) and rest.dtype == np.uint8
    env.step(np.r_[np.ones(6), np.zeros(env.unwrapped.n_act - 6)])
    red = env.render()
    is_red = lambda img: (img[..., 0] > 200) & (img[..., 1] < 80)  # noqa: E731
    assert is_red(red).sum() > 200 and is_red(rest).sum() < 10


def test_model_factory_builds_the_controllers_cycle_plant():
    assert all(plant_of_env(e).model_factory is not None for e in (CYCLE, SPLIT))
    env = gym.make(SPLIT, t_lead=0.05).unwrapped
    model = make_model(SPLIT, "cousin2019/SCI", env.description, {"t_lead": 0.05}, {"fatigue": False})
    assert isinstance(model, CyclePlant) and model.split and model.t_lead == 0.05 and not model.fatigue
    assert model.subject.id == "cousin2019/SCI"
    assert not make_model(CYCLE, "cousin2019/AB", gym.make(CYCLE).unwrapped.description, {}, {}).split


def test_split_crank_class_is_the_split_variant():
    assert SplitCrankCycleEnv().split and SplitCrankCycleEnv().env_id == SPLIT


# --- delivered and commanded stimulation --------------------------------------------------------------
def plant_gate(plant: CyclePlant, info: dict) -> np.ndarray:
    """``sigma_m(q + t_lead q_dot)`` of the plant (seed 001 eq. 2-7, line 760) at ``info``'s state."""
    if plant.split:
        mask = plant.stimulation_mask(info["crank_angle_R"], info["cadence_R"], info["crank_angle_L"], info["cadence_L"])
    else:
        mask = plant.stimulation_mask(info["crank_angle"], info["cadence"])
    return mask > 0.5


def test_sci_rider_stalled_in_the_dead_zone_receives_none_of_a_full_command():
    """Issue 9: ``cousin2019/SCI``, every muscle commanded 500 us, motor off. The crank comes to rest
    near the far dead centre (83.8 deg, spec sec. 2), in the kinematic dead zone between the gluteal
    and hamstring regions (spec sec. 8), so the stimulator emits nothing; the info says so."""
    env = gym.make(CYCLE, subject="cousin2019/SCI", duration=12.0)  # cycle_cadence: FES from 10 s
    _, info = env.reset(seed=0)
    plant, infos = env.unwrapped.plant, [info]
    for _ in range(6000):
        _, _, term, _, info = env.step(np.r_[np.ones(6), 0.0])
        assert not term
        infos.append(info)
    stim = infos[5001:]  # actions taken from fes_start
    assert all(i["fes_enabled"] for i in infos[5000:])
    assert all(np.all(i["pulse_width_commanded_us"] == 500.0) for i in stim)
    assert all(np.all(i["pulse_width_delivered_us"] == 0.0) for i in stim)
    assert not any(plant_gate(plant, i).any() or i["stimulation_region"].any() for i in infos[5000:])
    assert 76.0 < math.degrees(info["crank_angle"]) % 360.0 < 90.0 and abs(info["cadence_rpm"]) < 2.0


@pytest.mark.parametrize("env_id", IDS)
def test_delivered_pulse_width_is_the_command_through_the_region_gate(env_id):
    """eqs. 2-4, 2-7: inside its region a muscle gets the whole command, outside nothing; the gate is
    the plant's ``sigma_m(q + t_lead q_dot)`` at the state where the action is taken, and fes_start."""
    env = gym.make(env_id, subject="cousin2019/SCI", task={**SHORT, "fes_start": 0.5}, initial_angle_noise=math.pi,
                   safe_cadence_rpm=(-250.0, 250.0))
    _, info = env.reset(seed=3)
    plant, rng = env.unwrapped.plant, np.random.default_rng(0)
    inside = outside = 0
    for _ in range(1000):
        a = rng.uniform(-1.0, 1.0, env.action_space.shape)
        _, _, term, _, new = env.step(a)
        assert not term
        cmd = (a[:6] + 1.0) * 250.0
        gate = plant_gate(plant, info) & info["fes_enabled"]
        assert np.array_equal(new["pulse_width_commanded_us"], cmd)
        assert np.array_equal(new["pulse_width_delivered_us"], np.where(gate, cmd, 0.0))
        inside, outside, info = inside + gate.sum(), outside + (~gate).sum(), new
    assert inside > 500 and outside > 500


# --- motor-assisted spin-up ------------------------------------------------------------------------
def run_actions(env: gym.Env, mode: str, steps: int, seed: int = 0) -> list[dict]:
    """Zero or seeded uniform random actions for ``steps`` steps (fewer if the episode ends)."""
    rng = np.random.default_rng(seed)
    _, info = env.reset(seed=seed)
    infos = [info]
    for _ in range(steps):
        a = np.zeros(env.action_space.shape) if mode == "zero" else rng.uniform(-1.0, 1.0, env.action_space.shape)
        _, _, term, trunc, info = env.step(a)
        infos.append(info)
        if term or trunc:
            break
    return infos


@pytest.mark.parametrize("mode", ["zero", "random"])
def test_split_crank_spin_up_carries_an_untrained_policy_to_fes_start(mode):
    """Default split crank, default rider: without the spin-up an episode ended after ~40 steps; with
    it, zero or random actions ride the motor-only ramp to 50 RPM with the pedals half a turn apart.
    From fes_start the motors carry only the policy's current: a zero policy loses the cranks."""
    env = gym.make(SPLIT)
    task, dt = env.unwrapped.config.task_obj, env.unwrapped.config.dt
    n = round(task.fes_start / dt)
    infos = run_actions(env, mode, n + 500)
    assert all(i["spin_up"] for i in infos[:n]) and not any(i["spin_up"] for i in infos[n:])
    assert "termination_reason" not in infos[n - 1] and len(infos) > n  # survived the spin-up
    at = infos[n]
    assert abs(at["cadence_R"] / RPM - 50.0) < 12.0 and abs(at["cadence_L"] / RPM - 50.0) < 12.0
    assert abs(math.degrees(at["phase_difference"] - math.pi)) < 30.0
    if mode == "zero":  # each leg's gravity swings a crank left without current (spec sec. 11)
        assert "termination_reason" in infos[-1] and len(infos) < n + 500


@pytest.mark.parametrize("mode", ["zero", "random"])
def test_coupled_crank_survives_a_whole_episode(mode):
    """Coupled crank, default rider: zero actions survive the default task (the legs balance each
    other); random actions survive it with the spin-up (without, a random motor can swing the crank
    from its start beyond -20 RPM within ~2 s for some seeds)."""
    task = CYCLE_TASKS["cycle_cadence"] if mode == "zero" else replace(CYCLE_TASKS["cycle_cadence"], spin_up=True)
    env = gym.make(CYCLE, task=task)
    n = round(task.duration / env.unwrapped.config.dt)
    for seed in (0, 2):
        infos = run_actions(env, mode, n, seed)
        assert len(infos) == n + 1 and "termination_reason" not in infos[-1]


@pytest.mark.parametrize("env_id", IDS)
def test_spin_up_current_is_the_documented_law_and_ends_at_fes_start(env_id):
    """``i = clip(i_policy + K_q (q_d + q_s(0) - q_s) + K_v (q_d' - q_dot_s), +-i_max)`` per crank
    before fes_start, from the state where the action is taken; afterwards the policy's alone."""
    task = {**SHORT, "duration": 1.0, "fes_start": 0.5, "spin_up": True, "split": env_id == SPLIT}
    env = gym.make(env_id, task=task, initial_angle_noise=1.0, safe_cadence_rpm=(-250.0, 250.0))
    sides = ("_R", "_L") if env_id == SPLIT else ("",)
    i_max, (kq, kv) = env.unwrapped.config.i_max, SPIN_UP_GAINS
    obs, info = env.reset(seed=1)
    spin_obs = env.unwrapped.observation_names.index("spin_up")
    q0 = [info[f"crank_angle{s}"] if s else info["crank_angle"] for s in sides]
    rng = np.random.default_rng(0)
    clipped = 0
    for k in range(500):
        assert obs[spin_obs] == float(info["spin_up"]) and info["spin_up"] == (k < 250)
        a = rng.uniform(-1.0, 1.0, env.action_space.shape)
        obs, _, term, _, new = env.step(a)
        assert not term
        for s, (side, q_s0) in enumerate(zip(sides, q0)):
            q, qd = (info[f"crank_angle{side}"], info[f"cadence{side}"]) if side else (info["crank_angle"], info["cadence"])
            assist = kq * (info["crank_angle_reference"] + q_s0 - q) + kv * (info["cadence_reference"] - qd) if k < 250 else 0.0
            assert new[f"spin_up_current{side}"] == pytest.approx(assist, rel=1e-12, abs=1e-12)
            total = a[6 + s] * i_max + assist
            clipped += abs(total) > i_max
            assert new[f"motor_current{side}"] == pytest.approx(min(max(total, -i_max), i_max), rel=1e-12)
        info = new
    assert clipped > 0
