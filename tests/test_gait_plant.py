"""The gait plant on the planar core (seed 000 ch. 7; shared/spec/gait.md sec. 2-6, 9, 11): the
MuJoCo/casadi twins of the subject's tree, the spec's poses and actuator signs, the kernel's contact
kinematics against MuJoCo, the ground law, energy, fatigue and the walk's leg swap."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

from fes_gym.errors import ConfigError
from fes_gym.physiology import fatigue_after
from fes_gym.plants.gait import PHYSICS, GaitPlantBatch, GaitSubjectPlant, initial_fatigue
from fes_gym.plants.gait_actuators import GaitDevice
from fes_gym.plants.gait_tree import gait_tree, q_of_theta, step_poses, theta_of_q
from fes_gym.plants.planar import SymbolicTree
from fes_gym.plants.planar.agreement import twin_errors
from fes_gym.subjects import load_subject

SUBJECTS = ("kirsch2016/gait", "kirsch2016/gait-APknee")


def _batch(subject="kirsch2016/gait", n=1, h=1e-3, substeps=1, fatigue=True, physics="mujoco",
           **changes) -> tuple[GaitPlantBatch, GaitSubjectPlant]:
    s = load_subject(subject)
    if changes:
        s = s.with_values(**changes)
    plant = GaitSubjectPlant(s, h)
    batch = GaitPlantBatch(n, GaitDevice(), h * substeps, substeps, fatigue, physics=physics)
    theta0, _ = plant.poses
    for j in range(n):
        batch.load(j, plant, theta0, np.zeros(4), np.ones(6), np.ones(6))
    return batch, plant


@pytest.mark.parametrize("subject", SUBJECTS)
def test_mujoco_and_casadi_twins_of_the_subjects_tree_agree(subject):
    errors = twin_errors(gait_tree(load_subject(subject).values), np.random.default_rng(12), n_states=25)
    assert max(errors.values()) < 1e-8, errors


def test_step_poses_put_the_feet_a_step_apart_flat_on_the_ground():
    p = load_subject("kirsch2016/gait").values
    theta0, thetaf = step_poses(p)
    a = 0.47259
    np.testing.assert_allclose(theta0, [a, -2 * a, 0.0, a], atol=1e-5)  # spec sec. 2
    np.testing.assert_allclose(q_of_theta(thetaf), [-a, a, a, math.pi / 2], atol=1e-5)
    np.testing.assert_allclose(theta_of_q(q_of_theta(thetaf)), thetaf, atol=1e-15)
    sym = SymbolicTree(gait_tree(p))
    heel, toe = sym.site_position("heel"), sym.site_position("toe")
    np.testing.assert_allclose(np.array(heel(theta0)).ravel(), [-0.8046, 0.0], atol=1e-4)  # spec sec. 5
    np.testing.assert_allclose(np.array(toe(theta0)).ravel(), [-0.531, 0.0], atol=1e-3)
    np.testing.assert_allclose(np.array(heel(thetaf)).ravel(), [0.8046, 0.0], atol=1e-4)
    assert gait_tree(p).total_mass_kg == pytest.approx(89.68, abs=0.01)


def test_kernel_contact_kinematics_match_mujocos_sites():
    batch, plant = _batch(heel_m=0.05, n=3)
    rng = np.random.default_rng(4)
    sym = SymbolicTree(plant.tree)
    for j in range(3):
        batch.set_state(j, rng.uniform(-1.5, 1.5, 4), rng.uniform(-3, 3, 4))
    pts = batch.points()
    for j in range(3):
        sim = batch.sims[j]
        for k, name in enumerate(("heel", "toe")):
            np.testing.assert_allclose(pts[k, :, j], sim.site_xz(name), atol=1e-12)
            np.testing.assert_allclose(pts[k, :, j], np.array(sym.site_position(name)(batch.theta[:, j])).ravel(),
                                       atol=1e-12)


def _forces_after_one_step(batch, **inputs):
    n = batch.n
    args = dict(tau_w=np.zeros(n), current_A=np.zeros((3, n)), u=np.zeros((6, n)), tau_dist=np.zeros(n)) | inputs
    return batch.step(np.ones(n, dtype=bool), **args)


def _applied(**inputs) -> np.ndarray:
    """The generalized force ``M dv / h`` that ``inputs`` add over one MuJoCo step from a pose with
    the foot in the air (knee flexed), against the same step without them."""
    runs = []
    for extra in (inputs, {}):
        batch, _ = _batch()
        batch.set_state(0, np.array([0.0, 0.3, -1.2, 0.2]), np.zeros(4))
        assert np.all(batch.points()[:, 1, 0] > 0.0)
        _forces_after_one_step(batch, **extra)
        runs.append(batch)
    a, b = runs
    return a.sims[0].mass_matrix() @ (a.theta_dot[:, 0] - b.theta_dot[:, 0]) / a.h


def test_actuator_signs_of_spec_sec_5():
    # +1 A: +6 N m on the hip hinge and on th1 (the hip moment's missing reaction, spec sec. 5),
    # -6 on the knee hinge (= +phi_k), +6 on the ankle; the walker acts on th1 alone
    for row, expect in ((0, [6, 6, 0, 0]), (1, [0, 0, -6, 0]), (2, [0, 0, 0, 6])):
        i = np.zeros((3, 1))
        i[row] = 1.0
        np.testing.assert_allclose(_applied(current_A=i), expect, atol=1e-9)
    np.testing.assert_allclose(_applied(tau_w=np.array([10.0])), [10, 0, 0, 0], atol=1e-9)
    u = np.zeros((6, 1))
    u[3] = 1.0  # quadriceps: extends the knee, +theta_3
    assert _applied(u=u)[2] > 0.0


@pytest.mark.parametrize("physics", PHYSICS)
def test_ground_force_follows_the_spec_law_at_the_end_of_the_step(physics):
    # heel 3 mm below the ground, moving down at 0.2 m/s and forward at 0.5 m/s; the toe in the air
    batch, plant = _batch(physics=physics)
    theta0, _ = plant.poses
    sym = SymbolicTree(plant.tree)
    jac = np.array(sym.site_jacobian("heel")(theta0))
    want_v = np.array([0.5, -0.2])
    thetad = np.linalg.lstsq(jac, want_v, rcond=None)[0]
    theta = theta0.copy()
    theta[3] += 0.2  # toe up (dorsiflexed), heel stays at the ground
    theta[1] -= 0.0
    batch.set_state(0, theta, thetad)
    z0 = batch.points()[0, 1, 0]
    shift = np.linalg.lstsq(np.array(sym.site_jacobian("heel")(theta))[1:], [-0.003 - z0], rcond=None)[0]
    batch.set_state(0, theta + shift, thetad)
    depth = -batch.points()[0, 1, 0]
    assert depth == pytest.approx(0.003, abs=2e-4) and batch.points()[1, 1, 0] > 0.0
    p = plant.subject.values
    k, v_max, mu = p["k_ground"], p["v_ground_max"], p["mu_ground"]
    vel0 = np.array(sym.site_velocity("heel")(batch.theta[:, 0], batch.theta_dot[:, 0])).ravel()
    s = _forces_after_one_step(batch)
    fx, fz, toe_fx, toe_fz = s.ground_force[:, 0]
    assert toe_fx == 0.0 and toe_fz == 0.0
    # the normal force is the law at the end-of-step vertical velocity (backward Euler on the damping)
    vz1 = float(np.array(sym.site_velocity("heel")(batch.theta[:, 0], batch.theta_dot[:, 0])).ravel()[1])
    assert fz == pytest.approx(k * depth * (1.0 - vz1 / v_max), rel=2e-2)
    assert fz > k * depth  # moving down: damping adds to the spring
    assert fx == pytest.approx(-mu * fz * np.sign(vel0[0]), rel=1e-12)  # Coulomb, against the slip
    # as h -> 0 the force tends to the law at the start-of-step velocity
    fine, _ = _batch(h=1e-7, physics=physics)
    fine.set_state(0, theta + shift, thetad)
    f_fine = _forces_after_one_step(fine).ground_force[1, 0]
    assert f_fine == pytest.approx(k * depth * (1.0 - vel0[1] / v_max), rel=1e-3)


def _energy(sym, theta, thetad):
    return float(sym.kinetic_energy(theta, thetad) + sym.potential_energy(theta))


@pytest.mark.parametrize("physics", PHYSICS)
def test_free_swing_without_passive_moments_or_ground_conserves_energy(physics):
    zero_passive = {f"{k}_{j}": 0.0 for j in "hka" for k in ("d1", "d2", "d3", "d5")}
    batch, plant = _batch(h=1e-4, substeps=100, physics=physics, **zero_passive)
    sym = SymbolicTree(plant.tree)
    theta, thetad = np.array([0.0, 0.6, -1.4, 0.3]), np.array([0.0, 1.0, 0.5, -1.0])  # foot well above
    batch.set_state(0, theta, thetad)
    e0 = _energy(sym, theta, thetad)
    for _ in range(5):  # 0.05 s
        s = _forces_after_one_step(batch)
        assert np.all(s.ground_force == 0.0)
    assert np.abs(batch.theta[:, 0] - theta).max() > 0.01
    assert _energy(sym, batch.theta[:, 0], batch.theta_dot[:, 0]) == pytest.approx(e0, rel=1e-4)


@pytest.mark.parametrize("physics", PHYSICS)
def test_passive_damping_only_takes_energy_out(physics):
    no_walls = {f"{k}_{j}": 0.0 for j in "hka" for k in ("d1", "d3", "d5")}
    batch, plant = _batch(h=1e-4, substeps=100, physics=physics, **no_walls)
    sym = SymbolicTree(plant.tree)
    theta, thetad = np.array([0.0, 0.6, -1.4, 0.3]), np.array([0.0, 1.0, 0.5, -1.0])
    batch.set_state(0, theta, thetad)
    energies = [_energy(sym, theta, thetad)]
    for _ in range(5):
        _forces_after_one_step(batch)
        energies.append(_energy(sym, batch.theta[:, 0], batch.theta_dot[:, 0]))
    assert np.all(np.diff(energies) < 0.0)


@pytest.mark.parametrize("physics", PHYSICS)
def test_fatigue_follows_eq_7_5_and_the_stance_leg_recovers(physics):
    batch, plant = _batch(substeps=10, physics=physics)
    batch.mu[:, 0], batch.mu_stance[:, 0] = 1.0, 0.5
    u = np.array([[1.0], [0.0], [0.5], [0.0], [0.2], [0.0]])
    for _ in range(75):  # one 0.75 s step
        _forces_after_one_step(batch, u=u)
    T_f, T_r, mu_min = plant.muscles.fatigue[0]
    for g in range(6):
        assert batch.mu[g, 0] == pytest.approx(fatigue_after(0.75, 1.0, u[g, 0], T_f, T_r, mu_min), rel=1e-12)
    # spec sec. 11.2: mu <- 1 - (1 - mu) exp(-0.75 / T_r)
    np.testing.assert_allclose(batch.mu_stance[:, 0], 1.0 - 0.5 * math.exp(-0.75 / T_r), rtol=1e-12)
    batch.swap_legs(0)
    np.testing.assert_allclose(batch.mu_stance[0, 0], fatigue_after(0.75, 1.0, 1.0, T_f, T_r, mu_min))


def test_fatigue_option_forms():
    mu, stance = initial_fatigue(0.5)
    assert np.all(mu == 0.5) and np.all(stance == 0.5)
    mu, stance = initial_fatigue(np.linspace(0.1, 0.6, 6))
    np.testing.assert_array_equal(mu, stance)
    mu, stance = initial_fatigue(np.linspace(0.1, 1.0, 12))
    assert mu[0] == 0.1 and stance[-1] == 1.0
    for bad in (0.0, [0.5] * 5, [1.2] * 6):
        with pytest.raises(ValueError, match="fatigue"):
            initial_fatigue(bad)


def test_a_completed_step_hands_over_to_the_other_leg_and_a_missed_one_ends_the_walk():
    task = {"n_steps": 3, "step_time_s": 0.01, "terminal_tolerance_rad": 0.05}
    env = gym.make("fes_gym/Gait-v0", task=task)
    plant = GaitSubjectPlant(load_subject("kirsch2016/gait"), 1e-3)
    theta0, thetaf = plant.poses
    fatigue = np.concatenate([np.full(6, 0.9), np.full(6, 0.6)])
    env.reset(seed=0, options={"state": np.concatenate([thetaf, np.zeros(4)]), "fatigue": fatigue})
    a = np.zeros(10)
    a[4:] = -1.0  # no stimulation, no motor: the pose barely moves in 10 ms
    _, _, terminated, truncated, info = env.step(a)
    assert not terminated and info["steps_completed"] == 1 and info["swing_leg"] == 1
    np.testing.assert_allclose(info["q"], q_of_theta(theta0))  # the next step from q0 at rest
    assert np.all(info["fatigue"] > 0.6) and np.all(info["fatigue"] < 0.61)  # the stance set swings now
    assert np.all((info["fatigue_stance"] > 0.9) & (info["fatigue_stance"] < 0.9001))  # the swing set, rested a bit
    _, _, terminated, truncated, info = env.step(a)  # from q0, 10 ms cannot reach qf
    assert terminated and "step not completed" in info["termination_reason"] and info["steps_completed"] == 1


def test_actuation_variants_and_bad_input():
    sizes = {"hybrid": 10, "fes": 7, "motor": 4}
    for actuation, n in sizes.items():
        env = gym.make("fes_gym/Gait-v0", actuation=actuation)
        assert env.action_space.shape == (n,)
        env.reset(seed=0)
        _, _, _, _, info = env.step(np.zeros(n))
        if actuation == "fes":
            assert np.all(info["motor_torque"] == 0.0)
        if actuation == "motor":
            assert np.all(info["stimulation"] == 0.0) and np.all(info["fes_torque"] == 0.0)
    with pytest.raises(ConfigError, match="actuation must be one of"):
        gym.make("fes_gym/Gait-v0", actuation="hydraulic")
    p = load_subject("kirsch2016/gait").to_mapping()
    del p["parameters"]["c0_kf"]
    with pytest.raises(ConfigError, match="missing parameter.*c0_kf"):
        gym.make("fes_gym/Gait-v0", subject=p)
    env = gym.make("fes_gym/Gait-v0")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action must be finite"):
        env.step(np.full(10, np.nan))
