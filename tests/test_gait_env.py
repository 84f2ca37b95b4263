"""fes_gym/Gait-v0 beyond the generic suites: a real MuJoCo frame where the state says, the compiled
physics against MuJoCo's, the info signals and their units, the energy conventions through the
metrics, the walk's bookkeeping."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from fes_gym.errors import ConfigError
from fes_gym.evaluation.gait_metrics import GAIT_METRICS
from fes_gym.evaluation.metric_common import MetricParams
from fes_gym.plants.gait_actuators import fes_power_W, motor_power_W
from fes_gym.plants.gait_tree import q_of_theta


def _gait_step_episode(physics: str, subject: str) -> list[tuple]:
    env = gym.make("fes_gym/Gait-v0", physics=physics, subject=subject)
    env.reset(seed=0)
    rng = np.random.default_rng(5)
    out = []
    while True:
        obs, reward, terminated, truncated, info = env.step(rng.uniform(-0.3, 0.3, 10))
        out.append((obs, reward, info))
        if terminated or truncated:
            return out


@pytest.mark.parametrize("subject", ["kirsch2016/gait", "kirsch2016/gait-APknee"])
def test_compiled_physics_agrees_with_mujoco_over_a_gait_step(subject):
    """The same semi-implicit Euler steps with M and C qd + G of the same segment table (the compiled
    kernels equal MuJoCo's to about 1e-10): a whole gait_step episode, feet on the ground at first,
    agrees to 1e-9 rad (measured about 1e-13)."""
    compiled, mujoco = _gait_step_episode("compiled", subject), _gait_step_episode("mujoco", subject)
    assert len(compiled) == len(mujoco) == 75
    assert max(info["ground_force"][[1, 3]].max() for _, _, info in compiled[:5]) > 10.0  # contact, N
    for (obs_c, r_c, info_c), (obs_m, r_m, info_m) in zip(compiled, mujoco):
        np.testing.assert_allclose(info_c["q"], info_m["q"], rtol=0, atol=1e-9)
        np.testing.assert_allclose(info_c["q_dot"], info_m["q_dot"], rtol=0, atol=1e-7)
        np.testing.assert_allclose(info_c["ground_force"], info_m["ground_force"], rtol=1e-6, atol=1e-6)
        np.testing.assert_allclose(info_c["fatigue"], info_m["fatigue"], rtol=0, atol=1e-12)
        np.testing.assert_allclose(info_c["fes_energy_J"], info_m["fes_energy_J"], rtol=1e-12)
        np.testing.assert_allclose(obs_c, obs_m, rtol=0, atol=1e-6)  # float32
        assert r_c == pytest.approx(r_m, rel=1e-9)
    with pytest.raises(ConfigError, match="physics must be one of"):
        gym.make("fes_gym/Gait-v0", physics="bullet")
    assert gym.make("fes_gym/Gait-v0").unwrapped._core.plant.physics == "compiled"
    assert gym.make("fes_gym/Gait-v0", backend="numpy").unwrapped._core.plant.physics == "mujoco"  # no numba


def test_compiled_info_and_observation_follow_the_state_and_the_task():
    env = gym.make("fes_gym/Gait-v0")
    env.reset(seed=0)
    rng = np.random.default_rng(2)
    for _ in range(20):
        obs, _, _, _, info = env.step(rng.uniform(-0.5, 0.5, 10))
    core = env.unwrapped._core
    plant, task, dev = core.plant, core.cfg.task_obj, core.cfg.device
    theta = plant.theta[:, 0]
    np.testing.assert_allclose(info["q"], q_of_theta(theta), rtol=0, atol=1e-15)
    np.testing.assert_allclose(info["joint_angle"], [theta[0] + theta[1], -theta[2], theta[3]], atol=1e-15)
    ref = task.reference(task.phase(20 * 0.01), core.alpha[0])
    np.testing.assert_allclose(info["reference"], ref, rtol=0, atol=1e-14)
    np.testing.assert_allclose(info["error"], ref - np.r_[theta[0], info["joint_angle"]], atol=1e-14)
    points = plant.points()[:, :, 0]
    np.testing.assert_allclose(info["heel_xz"], points[0], atol=1e-15)
    np.testing.assert_allclose(info["toe_xz"], points[1], atol=1e-15)
    np.testing.assert_allclose(obs[[9, 10]], points[:, 1], atol=1e-7)
    np.testing.assert_allclose(info["motor_power_W"], motor_power_W(dev.K_m, dev.efficiency, info["motor_current"],
                                                                     info["joint_velocity"]), rtol=1e-12)
    I_t, I_s, R_s = plant.stimulation_calibration[:, 0]
    np.testing.assert_allclose(info["fes_power_W"], fes_power_W(info["stimulation"], I_t, I_s, R_s, dev.f_s, dev.w_p,
                                                                 "zero_at_rest"), rtol=1e-12)
    assert info["time"] == pytest.approx(0.2) and isinstance(info["steps_completed"], int)


def test_render_draws_a_mujoco_frame_with_the_legs_where_the_state_says():
    env = gym.make("fes_gym/Gait-v0", render_mode="rgb_array")
    env.reset(seed=0)
    for _ in range(5):
        env.step(np.zeros(10))
    frame = env.render()
    u = env.unwrapped
    if u._renderer.backend != "mujoco":
        pytest.skip("no OpenGL context (EGL/OSMesa) on this machine: the flat fallback drew the frame")
    sim = u._render_sim
    np.testing.assert_array_equal(sim.data.qpos, u._core.plant.theta[:, 0])  # drawn at the plant's state
    for name in ("heel", "toe", "hip"):
        r, c = u._renderer.pixel_of(sim.data, sim.site_xz(name))
        red, green, blue = (int(v) for v in frame[r, c])
        assert blue > red + 30 and blue > green + 30, (name, frame[r, c])  # on a limb (bluish)
    r, c = u._renderer.pixel_of(sim.data, sim.site_xz("hip") + np.array([0.0, 0.5]))
    assert not (int(frame[r, c, 2]) > int(frame[r, c, 0]) + 30)  # half a metre above the hip: no limb


def test_info_signals_of_an_fes_step():
    env = gym.make("fes_gym/Gait-v0", actuation="fes")
    env.reset(seed=0)
    a = -np.ones(7)
    a[0] = 0.0
    a[1 + 3] = 1.0  # quadriceps fully on
    _, _, _, _, info = env.step(a)
    assert info["stimulation"].tolist() == [0, 0, 0, 1, 0, 0]
    assert info["fes_torque"][1] < 0.0  # the extensors pull toward -phi_k
    assert info["fatigue"][3] < 1.0 and np.all(np.delete(info["fatigue"], 3) == 1.0)
    # FES energy over the 10 ms step: only the quadriceps channel at 300 mA billed in convention (a);
    # all six channels (five at the 100 mA threshold) in (b)
    assert info["fes_energy_J"][0] == pytest.approx(0.01 * 1.166e-3, rel=1e-3)
    assert info["fes_energy_J"][1] == pytest.approx(0.01 * (1.166e-3 + 5 * 1.296e-4), rel=1e-3)
    assert np.all(info["motor_energy_J"] == 0.0) and info["walker_moment"] == 0.0
    np.testing.assert_allclose(info["fes_power_W"], [0, 0, 0, 1.166e-3, 0, 0], rtol=1e-3)  # W, per channel
    np.testing.assert_allclose(info["fes_power_floor_W"], [1.296e-4] * 3 + [1.166e-3] + [1.296e-4] * 2, rtol=1e-3)


def test_energy_metrics_integrate_the_steps_per_gait_step():
    env = gym.make("fes_gym/Gait-v0", actuation="motor")
    env.reset(seed=0)
    traj: dict[str, list] = {}
    _, info = env.reset(seed=0)
    for key, value in info.items():
        traj.setdefault(key, []).append(value)
    rng = np.random.default_rng(1)
    for _ in range(75):
        _, _, terminated, truncated, info = env.step(rng.uniform(-0.3, 0.3, 4))
        info.pop("termination_reason", None)
        for key, value in info.items():
            traj[key].append(value)
        if terminated or truncated:
            break
    arrays = {k: np.asarray(v) for k, v in traj.items() if k != "subject"}
    params = MetricParams()
    energy = GAIT_METRICS["motor_energy_per_step_J"](arrays, params)
    assert energy == pytest.approx(arrays["motor_energy_J"][1:].sum() / (arrays["steps_completed"][-1] + 1))
    assert energy > 0.0 and GAIT_METRICS["fes_energy_per_step_J"](arrays, params) == 0.0
    assert GAIT_METRICS["fes_share"](arrays, params) == 0.0


@pytest.mark.slow
@pytest.mark.parametrize("subject", ["kirsch2016/gait", "kirsch2016/gait-APknee"])
def test_a_hundred_steps_of_random_inputs_stay_finite_and_on_the_ground(subject):
    """``pytest -m slow tests/test_gait_env.py``: 100 steps of 0.75 s on the stiff SCI knee row and on
    the soft one, every step handed over (a tolerance no pose misses) under random inputs; no NaN, no
    MuJoCo reset, no foot deep in the ground, fatigue inside [mu_min, 1]."""
    task = {"n_steps": 100, "terminal_tolerance_rad": 100.0}
    env = gym.make("fes_gym/Gait-v0", subject=subject, task=task, safe_stance_angle=(-3.0, 3.0))
    env.reset(seed=3)
    rng = np.random.default_rng(3)
    steps = 0
    while True:
        _, reward, terminated, truncated, info = env.step(rng.uniform(-1.0, 1.0, 10))
        steps += 1
        assert not terminated, info.get("termination_reason")
        assert np.isfinite(reward) and np.all(np.isfinite(info["q"]))
        assert np.all(info["fatigue"] >= 0.1 - 1e-12) and np.all(info["fatigue"] <= 1.0)
        if truncated:
            break
    assert steps == 7500 and info["steps_completed"] == 100
