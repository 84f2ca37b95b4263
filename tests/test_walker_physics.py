"""Walker-v0's two physics: the compiled swing phase (fes_gym.plants.walker_kernels on the planar
core's kernels) against MuJoCo through steps with impacts, the kernels' forces and fatigue against
the actuation model, and the ``physics`` option."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from test_envs_generic import run_side_by_side, uniform_policy

from fes_gym.errors import ConfigError
from fes_gym.physiology import fatigue_after
from fes_gym.plants.walker_actuation import joint_torque
from fes_gym.plants.walker_kernels import swing_functions
from fes_gym.subjects import load_subject

ENV = "fes_gym/Walker-v0"


def _controlled_run(steps: int, **kwargs) -> tuple[list[np.ndarray], list[dict]]:
    """The paper controller's actions and infos on the compiled physics."""
    from baselines import make_policy

    env = gym.make(ENV, **kwargs)
    policy = make_policy("switching_stsmc_vc")
    obs, info = env.reset(seed=0)
    policy.reset(env.unwrapped.description)
    actions, infos = [], [info]
    for _ in range(steps):
        actions.append(policy.act(obs, info))
        obs, _, terminated, truncated, info = env.step(actions[-1])
        infos.append(info)
        assert not (terminated or truncated)
    return actions, infos


@pytest.mark.parametrize("substeps", [1, 3])
def test_compiled_swing_phase_follows_mujoco_through_impacts(substeps):
    kwargs = {"duration": 2.0, "substeps": substeps}
    actions, compiled = _controlled_run(130, **kwargs)
    env = gym.make(ENV, physics="mujoco", **kwargs)
    _, info = env.reset(seed=0)
    assert env.unwrapped._core.step_kernel is None
    mujoco = [info]
    for a in actions:
        mujoco.append(env.step(a)[4])
    impacts = [k for k, i in enumerate(compiled) if i["impact"]]
    assert len(impacts) == 2 and impacts == [k for k, i in enumerate(mujoco) if i["impact"]]
    for c, m in zip(compiled, mujoco):
        np.testing.assert_allclose(c["q"], m["q"], rtol=0, atol=1e-11)
        np.testing.assert_allclose(c["qd"], m["qd"], rtol=0, atol=1e-10)
        np.testing.assert_allclose(c["fatigue"], m["fatigue"], rtol=0, atol=1e-14)
        for key in ("hip_x_m", "hip_height_m", "hip_velocity_mps", "torso_angle_rad", "motor_power_W"):
            assert c[key] == pytest.approx(m[key], rel=0, abs=1e-10), key
        np.testing.assert_allclose(c["last_impact_impulse_Ns"], m["last_impact_impulse_Ns"], rtol=0, atol=1e-10)
        np.testing.assert_allclose(c["last_impact_post_qd"], m["last_impact_post_qd"], rtol=0, atol=1e-10)
        assert (c["steps"], c["stance_leg"]) == (m["steps"], m["stance_leg"])


@pytest.mark.parametrize("physics", ["compiled", "mujoco"])
def test_an_inadmissible_impact_ends_the_episode_in_either_physics(physics):
    from baselines import make_policy

    slippery = load_subject("grizzle2001/walker3").with_values(friction_coefficient=0.01)
    env = gym.make(ENV, duration=2.0, subject=slippery, physics=physics)
    policy = make_policy("switching_stsmc_vc")
    obs, info = env.reset(seed=0)
    policy.reset(env.unwrapped.description)
    for _ in range(200):
        obs, _, terminated, _, info = env.step(policy.act(obs, info))
        if terminated:
            break
    assert terminated and info["steps"] == 1 and "inadmissible impact" in info["termination_reason"]


def test_kernel_forces_and_fatigue_are_the_actuation_models():
    forces, fatigue_step = swing_functions("numba")
    rng = np.random.default_rng(4)
    subject = load_subject("grizzle2001/walker3")
    env = gym.make(ENV)
    env.reset(seed=0)
    plant = env.unwrapped.plant
    nq, ng = 3, 4
    Q, QD = rng.uniform(-0.5, 0.5, (2, nq)), rng.uniform(-3, 3, (2, nq))
    MU, U = rng.uniform(0.3, 1, (2, ng)), rng.uniform(0, 1, (2, ng))
    MOTOR, MOMENT = rng.uniform(-50, 50, (2, nq - 1)), np.array([0.0, 7.0])
    COEF = np.stack([plant.coefficients] * 2)
    qfrc, fes = np.zeros((2, nq)), np.zeros((2, nq - 1))
    for j in range(2):
        forces(j, Q, QD, MU, U, MOTOR, MOMENT, plant.signs, plant.torso_row, COEF, qfrc, fes)
        want = np.zeros(nq)
        for a, s in enumerate(plant.signs):
            f, e = 2 * a, 2 * a + 1
            want[a + 1] = s * joint_torque(s * Q[j, a + 1], s * QD[j, a + 1], U[j, f], U[j, e], MU[j, f], MU[j, e],
                                           MOTOR[j, a], COEF[j, f], COEF[j, e])
        want += MOMENT[j] * plant.torso_row
        np.testing.assert_allclose(qfrc[j], want, rtol=1e-13, atol=1e-12)
    FAT = np.array([[subject["T_f"], subject["T_r"], subject["mu_min"]]] * 2)
    mu0 = MU.copy()
    fatigue_step(1, 0.01, MU, U, FAT)
    np.testing.assert_array_equal(MU[0], mu0[0])  # only row 1 moves
    want = [fatigue_after(0.01, m, u, *FAT[1]) for m, u in zip(mu0[1], U[1])]
    np.testing.assert_allclose(MU[1], want, rtol=1e-14)


def test_physics_option():
    with pytest.raises(ConfigError, match="physics must be one of"):
        gym.make(ENV, physics="bullet")
    with pytest.raises(ConfigError, match="physics='compiled' needs backend='numba'"):
        gym.make(ENV, physics="compiled", backend="numpy")
    assert gym.make(ENV).unwrapped.config.physics == "compiled"
    assert gym.make(ENV, backend="numpy").unwrapped.config.physics == "mujoco"


def test_the_mujoco_vector_env_follows_single_envs_across_falls():
    n_term, _, _ = run_side_by_side(ENV, 2, 120, 4, {"duration": 3.0, "initial_angle_noise": 0.05,
                                                     "physics": "mujoco"}, uniform_policy(2, 6, seed=1))
    assert n_term >= 1
