"""Controllers A, B, C of seed 001 ch. 3 (baselines.cadence_power) and the cycling helpers.

Fast tests run each controller for 30 s of ``cycle_power`` (10 s motor-only ramp, then 20 s of
stimulation) on the AB rider and check the cadence, the power and how the stimulation is applied;
the slow test runs the full 180 s protocol.
"""

from __future__ import annotations

import math
from types import SimpleNamespace
from typing import Any

import gymnasium as gym
import numpy as np
import pytest

import fes_gym  # noqa: F401  (registers the envs)
from baselines import make_policy
from baselines._cycling import CycleActionMap, PassiveTorqueFit, robust_cadence_torque
from baselines.cadence_power import CadencePowerA, CadencePowerB, CadencePowerC
from fes_gym.envs.actuators import Actuator

P_D = 10.0  # W, ch. 3 target
WINDOW = 15.0  # s: metrics after the ramp (10 s) and the first seconds of stimulation


class GuardedInfo(dict):
    """An info dict whose hidden muscle states cannot be read."""

    HIDDEN = ("activation", "fatigue")

    def __getitem__(self, key: str) -> Any:
        if key in self.HIDDEN:
            raise AssertionError(f"controller read info[{key!r}]")
        return super().__getitem__(key)

    def get(self, key: str, default: Any = None) -> Any:
        if key in self.HIDDEN:
            raise AssertionError(f"controller read info[{key!r}]")
        return super().get(key, default)


def run_episode(policy, duration: float, task: str = "cycle_power") -> dict[str, np.ndarray]:
    env = gym.make("fes_gym/Cycle-v0", task=task, subject="cousin2019/AB", duration=duration)
    obs, info = env.reset(seed=0)
    policy.reset(env.unwrapped.description)
    keys = ("time", "cadence_error_rpm", "rider_power_W", "rider_torque", "motor_current", "fes_enabled")
    log: dict[str, list] = {k: [] for k in keys + ("pw", "region", "pw_next")}
    done = False
    while not done:
        a = policy.act(obs, GuardedInfo(info))
        log["region"].append(info["stimulation_region"].copy())
        log["pw_next"].append(env.unwrapped.actuators[0].to_physical(a[:6]))
        obs, _, terminated, truncated, info = env.step(a)
        assert not terminated, info.get("termination_reason")
        done = truncated
        for k in keys:
            log[k].append(info[k])
        log["pw"].append(info["pulse_width"].copy())
    env.close()
    return {k: np.asarray(v) for k, v in log.items()}


def summary(log: dict[str, np.ndarray], start: float = WINDOW) -> dict[str, float]:
    k = log["time"] >= start
    i = log["motor_current"][k]
    return {"cadence_error_mean": float(log["cadence_error_rpm"][k].mean()),
            "cadence_error_std": float(log["cadence_error_rpm"][k].std()),
            "power_error_mean": float(log["rider_power_W"][k].mean() - P_D),
            "current_mean": float(i.mean()), "current_rms": float(np.sqrt(np.mean(i * i)))}


@pytest.fixture(scope="module")
def runs() -> dict[str, tuple[Any, dict[str, np.ndarray]]]:
    out = {}
    for name in ("cadence_power_a", "cadence_power_b", "cadence_power_c"):
        policy = make_policy(name)
        out[name] = (policy, run_episode(policy, 30.0))
    return out


# --- helpers --------------------------------------------------------------------------------------
def _actuators(n_motors: int, pw_max: float = 500.0) -> tuple[Actuator, ...]:
    stim = tuple(Actuator(f"pw_{m}", "stimulation", "us", 0.0, pw_max) for m in range(6))
    return stim + tuple(Actuator(f"motor_{j}", "motor", "A", -10.0, 10.0) for j in range(n_motors))


def test_action_map_round_trip_and_saturation():
    acts = _actuators(1, pw_max=120.0)
    amap = CycleActionMap(acts, n_motors=1)
    pw = np.array([0.0, 30.0, 60.0, 90.0, 120.0, 200.0])  # the last is beyond the comfort limit
    a = amap(pw, 12.0)
    assert a.dtype == np.float32 and a.shape == (7,)
    back = np.array([act.to_physical(v) for act, v in zip(acts, a)])
    np.testing.assert_allclose(back, [0.0, 30.0, 60.0, 90.0, 120.0, 120.0, 10.0], atol=1e-4)
    split = CycleActionMap(_actuators(2), n_motors=2)
    a2 = split(np.zeros(6), [-3.0, 4.0])
    np.testing.assert_allclose(a2[6:], [-0.3, 0.4], atol=1e-6)
    with pytest.raises(ValueError, match="motor"):
        CycleActionMap(_actuators(2), n_motors=1)
    with pytest.raises(ValueError, match="stimulation"):
        CycleActionMap(_actuators(1)[1:], n_motors=1)


def test_robust_cadence_torque_is_eq_3_7():
    e1, e2 = 0.3, -0.4  # ||z|| = 0.5
    r = robust_cadence_torque(e1, e2, k1=2.0, k2=1.0, k3=4.0, k4=8.0, k5_u=0.5)
    assert r == pytest.approx(-(1.0 + 4.0 * 0.5 + 8.0 * 0.25 + 0.5) + 2.0 * -0.4)


def test_passive_fit_recovers_a_fourier_series_and_needs_a_revolution():
    fit = PassiveTorqueFit(order=8, revolutions=1.0)
    truth = lambda q: -0.5 + 3.0 * np.cos(2 * q) - 1.5 * np.sin(q) + 0.7 * np.sin(5 * q)  # noqa: E731
    for q in np.linspace(0.0, 3.0 * 2 * math.pi, 2000):
        fit.record(q, truth(q))
    fit.fit()
    qs = np.linspace(0.0, 2 * math.pi, 37)
    np.testing.assert_allclose([fit(q) for q in qs], truth(qs), atol=1e-9)
    short = PassiveTorqueFit()
    for q in np.linspace(0.0, 3.0, 100):
        short.record(q, 1.0)
    with pytest.raises(RuntimeError, match="revolution"):
        short.fit()


# --- configuration --------------------------------------------------------------------------------
@pytest.mark.parametrize("cls, kwargs, field", [
    (CadencePowerA, {"k1": -1.0}, "k1"),
    (CadencePowerA, {"alpha": 0.0}, "alpha"),
    (CadencePowerA, {"k6": float("nan")}, "k6"),
    (CadencePowerA, {"b_sigma": 0.0}, "b_sigma"),
    (CadencePowerA, {"muscle_gains": [1.0] * 5}, "muscle_gains"),
    (CadencePowerA, {"torque_estimate": "motor"}, "torque_estimate"),
    (CadencePowerA, {"error_signal": "energy"}, "error_signal"),
    (CadencePowerA, {"power_W": -5.0}, "power_W"),
    (CadencePowerA, {"fourier_order": 2.5}, "fourier_order"),
    (CadencePowerB, {"motor_cadence_gains": (1.0, 2.0)}, "motor_cadence_gains"),
    (CadencePowerB, {"motor_cadence_gains": (1.0, 2.0, -3.0, 4.0)}, "motor_cadence_gains"),
    (CadencePowerC, {"k7": True}, "k7"),
])
def test_bad_config_raises_naming_the_field(cls, kwargs, field):
    with pytest.raises(ValueError, match=field):
        cls(**kwargs)


def test_registry_and_split_crank_rejected():
    assert isinstance(make_policy("cadence_power_b"), CadencePowerB)
    with pytest.raises(ValueError, match="unexpected|bad config"):
        make_policy("cadence_power_a", gain=1.0)
    desc = SimpleNamespace(env_id="fes_gym/SplitCrankCycle-v0", actuators=_actuators(2), dt=0.002, K_m=0.93, task=SimpleNamespace(fes_start=10.0))
    with pytest.raises(ValueError, match="motor"):
        CadencePowerA().reset(desc)


def test_passive_fit_needs_a_motor_only_phase():
    policy = CadencePowerA(torque_estimate="passive_removed")
    env = gym.make("fes_gym/Cycle-v0", task={"name": "no_ramp", "duration": 1.0, "ramp_time": 0.0,
                                              "fes_start": 0.0, "rider_power_W": 10.0})
    obs, info = env.reset(seed=0)
    policy.reset(env.unwrapped.description)
    with pytest.raises(RuntimeError, match="motor-only"):
        policy.act(obs, info)


# --- closed loop ----------------------------------------------------------------------------------
@pytest.mark.parametrize("name, std_bound", [("cadence_power_a", 4.0), ("cadence_power_b", 16.0),
                                             ("cadence_power_c", 3.0)])
def test_holds_50_rpm(runs, name, std_bound):
    policy, log = runs[name]
    s = summary(log)
    print(name, {k: round(v, 3) for k, v in s.items()}, policy.stats.get("motor_saturated_steps"))
    assert abs(s["cadence_error_mean"]) < 1.0
    assert s["cadence_error_std"] < std_bound
    # the motor does part of the work but the rider provides torque: the passive rider alone
    # needs 2.7 A on average at 50 RPM (spec sec. 14)
    assert abs(s["current_mean"]) < 1.5


def test_a_tracks_10_w(runs):
    _, log = runs["cadence_power_a"]
    s = summary(log)
    # torque tracking (3-9): the mean power-meter torque meets tau_d = P_d / q_dot_d ...
    k = log["time"] >= 20.0
    assert np.mean(log["rider_torque"][k]) == pytest.approx(P_D / (50 * 2 * math.pi / 60), abs=0.25)
    # ... and the power is off only by the torque-cadence covariance (module docstring)
    assert abs(s["power_error_mean"]) < 2.5


@pytest.mark.parametrize("name", ["cadence_power_b", "cadence_power_c"])
def test_b_and_c_deliver_power(runs, name):
    _, log = runs[name]
    s = summary(log)
    assert abs(s["power_error_mean"]) < 3.0


def test_c_updates_once_per_cycle_and_converges(runs):
    policy, log = runs["cadence_power_c"]
    errors = policy.stats["cycle_torque_error"]
    # about 20 s of stimulation at 50 RPM: 15-17 completed revolutions
    assert 14 <= len(errors) <= 18
    assert abs(errors[0]) > 1.0 and abs(errors[-1]) < 0.1
    # identical stimulation for both legs within one cycle: the commanded level is piecewise constant
    level = log["pw_next"][log["time"] >= WINDOW].max(axis=1)
    assert len(np.unique(np.round(level[level > 0], 6))) <= len(errors) + 1


@pytest.mark.parametrize("name", ["cadence_power_a", "cadence_power_b", "cadence_power_c"])
def test_stimulation_only_in_regions_after_fes_start(runs, name):
    _, log = runs[name]
    commanded = log["pw_next"]
    assert np.all(commanded[~log["region"]] == 0.0)  # (2-5): k_m sigma_m u_M
    ramp = log["time"] <= 10.0
    assert np.all(log["pw"][ramp] == 0.0)
    assert np.any(log["pw"][~ramp] > 40.0)  # above the AB rider's recruitment threshold


def test_passive_removed_tracks_power_above_the_passive_rider():
    policy = CadencePowerA(torque_estimate="passive_removed")
    log = run_episode(policy, 30.0)
    assert policy.stats["passive_fit_rms"] < 0.5
    s = summary(log)
    assert abs(s["cadence_error_mean"]) < 1.0 and s["cadence_error_std"] < 2.5
    # the power meter now reads the muscle power above the passive legs' absorption (about 3 W less)
    assert -5.0 < s["power_error_mean"] < -1.5


@pytest.mark.slow
@pytest.mark.parametrize("name, std_bound, power_bound", [("cadence_power_a", 3.0, 2.5),
                                                          ("cadence_power_b", 14.0, 1.0),
                                                          ("cadence_power_c", 2.5, 2.0)])
def test_full_protocol(name, std_bound, power_bound):
    policy = make_policy(name)
    log = run_episode(policy, 180.0)
    s = summary(log, start=20.0)
    print(name, {k: round(v, 3) for k, v in s.items()})
    assert abs(s["cadence_error_mean"]) < 0.5
    assert s["cadence_error_std"] < std_bound
    assert abs(s["power_error_mean"]) < power_bound


@pytest.mark.slow
def test_cadence_task_uses_the_chapters_10_w():
    log = run_episode(CadencePowerA(), 40.0, task="cycle_cadence")
    k = log["time"] >= 20.0
    assert np.mean(log["rider_torque"][k]) == pytest.approx(P_D / (50 * 2 * math.pi / 60), abs=0.25)
