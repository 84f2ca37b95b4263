"""PD (ch. 3.5) and PID (ch. 4.3) stimulation feedback on the simulated knee rig (seed 000)."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import fes_gym  # noqa: F401  (registers the envs)
from baselines import make_policy
from baselines.pid import PDController, PIDController
from fes_gym.plants import KneePlant

P1 = "kirsch2016/P1"
I_T, I_S = 23.2, 76.8  # P1, Table 2.1


def run_episode(policy, task, subject=P1, env_id="fes_gym/KneeFES-v0", model=True, **env_kwargs):
    """Run one episode; return times, errors (deg), fatigue, currents (mA) and the last action."""
    env = gym.make(env_id, subject=subject, task=task, **env_kwargs)
    obs, info = env.reset(seed=0)
    policy.reset(env.unwrapped.description, KneePlant(subject) if model else None)
    rows, action = [], None
    while True:
        action = policy.act(obs, info)
        obs, _, terminated, truncated, info = env.step(action)
        rows.append((info["time"], math.degrees(info["error"]), info["fatigue"], info["stimulation_mA"]))
        assert not terminated, info.get("termination_reason")
        if truncated:
            break
    t, e, mu, current = (np.array(c) for c in zip(*rows))
    return t, e, mu, current, action


def rms(x):
    return float(np.sqrt(np.mean(np.square(x))))


def test_pd_law_is_threshold_plus_gains_in_mA_per_degree():
    env = gym.make("fes_gym/KneeFES-v0", subject=P1, task="ch4_step")
    env.reset(seed=0)
    pd = PDController()
    pd.reset(env.unwrapped.description)
    info = {"reference": math.radians(12.0), "angle": math.radians(10.0),
            "reference_dot": 0.0, "angular_velocity": math.radians(-3.0)}
    a = pd.act(None, info)
    current = I_T + 1.9 * 2.0 + 0.5 * 3.0  # Table 3.1 Subject 1 RL gains
    assert pd.last_current_mA == pytest.approx(current)
    assert 0.5 * (a[0] + 1.0) == pytest.approx((current - I_T) / (I_S - I_T), abs=1e-6)
    # negative demand: no current at all; large demand: saturation current
    assert pd.act(None, {**info, "reference": math.radians(5.0)})[0] == -1.0
    assert pd.act(None, {**info, "reference": math.radians(60.0)})[0] == 1.0
    assert pd.last_current_mA == pytest.approx(I_S)


def test_pd_tracks_the_ch3_sinusoid_far_better_than_no_stimulation():
    t, e_pd, mu, current, _ = run_episode(PDController(), "ch3_sinusoid_30s")
    _, e_zero, *_ = run_episode(make_policy("zero"), "ch3_sinusoid_30s")
    # Measured 15.5 deg (zero stimulation 44.0 deg). The P1 muscle (Table 2.1, c3 = 1.28 s/rad)
    # cannot shorten faster than 1/c3 = 0.78 rad/s, below the reference's 1.23 rad/s peak, so even a
    # perfect-model periodic optimum leaves ~4.7 deg; the text's 5.4 deg is an experiment.
    assert rms(e_pd) < 17.0
    assert rms(e_pd) < 0.4 * rms(e_zero)
    assert 0.7 < mu[-1] < 0.9  # stimulation fatigues the muscle over 30 s
    assert 35.0 < rms(current) < 65.0  # mA, within the rig's 20-80 mA range


def test_pid_reaches_the_ch4_step_with_under_one_degree_steady_state_error():
    t, e, *_ = run_episode(PIDController(), "ch4_step", fatigue=False)
    window = (t >= 10.0) & (t <= 30.0)
    assert np.abs(e[window]).max() < 1.0  # measured 0.06 deg
    # the integral is what removes the offset: PD alone settles ~7 deg short
    t, e_pd, *_ = run_episode(PDController(), "ch4_step", fatigue=False)
    assert np.abs(e_pd[window]).min() > 3.0


def test_pid_compensates_fatigue_on_the_loaded_minute_by_raising_the_current():
    t, e, mu, current, _ = run_episode(PIDController(), "ch4_load_60s")
    window = (t >= 10.0) & (t <= 60.0)
    assert rms(e[window]) < 1.0  # measured 0.24 deg
    assert mu[-1] < 0.6  # the muscle fatigues (measured 0.52) ...
    assert current[-1] > current[t.searchsorted(10.0)] + 10.0  # ... and the current rises to compensate (ch. 4.3)


def test_pd_feedforward_removes_the_static_offset():
    t, e, *_ = run_episode(PDController(feedforward=True), "ch4_step", fatigue=False)
    assert np.abs(e[(t >= 10.0) & (t <= 30.0)]).max() < 0.5


def test_pid_integrator_holds_while_saturated():
    env = gym.make("fes_gym/KneeFES-v0", subject=P1, task="ch4_step")
    env.reset(seed=0)
    pid = PIDController(ki=2.0)
    pid.reset(env.unwrapped.description)
    far = {"reference": math.radians(40.0), "angle": 0.0, "reference_dot": 0.0, "angular_velocity": 0.0}
    for _ in range(1000):  # 40 deg error: 76 mA of P action alone saturates the 53.6 mA span
        assert pid.act(None, far)[0] == 1.0
    assert pid.stats["integral_mA"] == 0.0
    near = {**far, "angle": math.radians(39.0)}  # 1 deg error: unsaturated, integrates Ki e dt
    for _ in range(100):
        pid.act(None, near)
    assert pid.stats["integral_mA"] == pytest.approx(2.0 * 1.0 * 1.0, rel=1e-9)


def test_pd_leaves_the_motor_off_on_the_hybrid_env_unless_configured():
    *_, action = run_episode(PDController(), "ch6_step", subject="kirsch2016/SCI",
                             env_id="fes_gym/KneeHybrid-v0", duration=5.0)
    assert action.shape == (2,) and action[1] == 0.0
    *_, action = run_episode(PDController(motor_gains=(0.1, 0.01)), "ch6_step", subject="kirsch2016/SCI",
                             env_id="fes_gym/KneeHybrid-v0", duration=5.0)
    assert action[1] != 0.0


@pytest.mark.parametrize("kwargs, field", [
    ({"kp": -1.0}, "kp"), ({"kd": float("nan")}, "kd"), ({"ki": -0.1}, "ki"),
    ({"integral_limit": 0.0}, "integral_limit"), ({"current_range": (50.0, 20.0)}, "current_range"),
    ({"current_range": (10.0,)}, "current_range"), ({"feedforward": "yes"}, "feedforward"),
    ({"motor_gains": (1.0, -1.0)}, "motor_gains"),
])
def test_bad_gains_raise_value_error_naming_the_field(kwargs, field):
    with pytest.raises(ValueError, match=field):
        PIDController(**kwargs)


def test_configuration_errors_at_reset_and_in_the_registry():
    env = gym.make("fes_gym/KneeFES-v0", subject=P1, task="ch4_step")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="feedforward"):
        PDController(feedforward=True).reset(env.unwrapped.description, None)
    with pytest.raises(ValueError, match="motor_gains"):
        PDController(motor_gains=(0.1, 0.0)).reset(env.unwrapped.description, None)
    with pytest.raises(ValueError, match="bad config"):
        make_policy("pd", ki=1.0)  # PD has no integral gain
    assert isinstance(make_policy("pid", ki=0.5), PIDController)
