"""The gait plant's casadi model (fes_gym.plants.gait_model) against the MuJoCo plant: the same
accelerations and fatigue rates where the ground does not act (the smoothed law itself is checked in
test_gait_parts), the foot heights of the tree's sites, and the ground acting when the foot sinks."""

from __future__ import annotations

import numpy as np
import pytest

from fes_gym.plants.gait import GaitPlantBatch, GaitSubjectPlant
from fes_gym.plants.gait_actuators import GaitDevice
from fes_gym.plants.gait_model import gait_model, model_state
from fes_gym.plants.gait_subject import GROUPS
from fes_gym.subjects import load_subject


@pytest.mark.parametrize("subject", ["kirsch2016/gait", "kirsch2016/gait-APknee"])
def test_model_accelerations_match_the_mujoco_plant_off_the_ground(subject):
    s = load_subject(subject)
    model = gait_model(s, ground=False)  # off the ground the exact law gives 0; the smoothed one almost
    h = 1e-6
    plant = GaitSubjectPlant(s, h)
    rng = np.random.default_rng(5)
    checked = 0
    while checked < 10:
        theta = np.array([rng.uniform(-0.5, 0.5), rng.uniform(-0.3, 1.2), rng.uniform(-1.8, -0.2),
                          rng.uniform(-0.5, 0.4)])
        theta_dot = rng.uniform(-2.0, 2.0, 4)
        mu = rng.uniform(0.3, 1.0, 6)
        tau_w, current, u = rng.uniform(-200, 200), rng.uniform(-9, 9, 3), rng.uniform(0, 1, 6)
        batch = GaitPlantBatch(1, GaitDevice(), h, 1, True)
        batch.load(0, plant, theta, theta_dot, mu, np.ones(6))
        if np.any(batch.points()[:, 1, 0] <= 0.01):
            continue  # the foot near or in the ground: the laws differ there by design
        batch.step(np.ones(1, dtype=bool), np.array([tau_w]), current[:, None], u[:, None], np.zeros(1))
        mujoco_qdd = (batch.theta_dot[:, 0] - theta_dot) / h
        x = model_state(theta, theta_dot, mu)
        xdot = np.array(model.rhs(x, np.concatenate([[tau_w], current, u]))).ravel()
        np.testing.assert_allclose(xdot[4:8], mujoco_qdd, rtol=1e-6, atol=1e-4)
        np.testing.assert_allclose(xdot[:4], theta_dot, rtol=1e-12)
        np.testing.assert_allclose(xdot[8:], (batch.mu[:, 0] - mu) / h, rtol=1e-4, atol=1e-8)
        checked += 1


def test_model_foot_heights_and_poses():
    s = load_subject("kirsch2016/gait")
    model = gait_model(s)
    x0 = model_state(model.theta0, np.zeros(4), np.ones(len(GROUPS)))
    np.testing.assert_allclose(np.array(model.foot_heights(x0)).ravel(), 0.0, atol=1e-12)
    np.testing.assert_allclose(np.array(model.joint_rates(model_state(model.theta0, [0, 1, -2, 3], np.ones(6)))).ravel(),
                               [1.0, 2.0, 3.0])
    # the smoothed ground acts on a foot pressed 1 cm into it
    deep = model_state(model.theta0 + np.array([0.0, -0.01, 0.0, 0.0]), np.zeros(4), np.ones(6))
    free = gait_model(s, ground=False)
    u = np.zeros(10)
    assert not np.allclose(np.array(model.rhs(deep, u)), np.array(free.rhs(deep, u)))
