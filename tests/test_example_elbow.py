"""The example plant of docs/adding_a_plant.md behaves as its physics says and runs in the harness.

Its generic env behaviour (check_env, seeding, vector == single, bad input, rendering) is covered
by tests/test_envs_generic.py, which runs every registered id, this one included.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from example_elbow.env import DEMO_SUBJECT
from example_elbow.plant import NAMES, elbow_step, rest_angle

from fes_gym.errors import ConfigError
from fes_gym.evaluation.runner import evaluate
from fes_gym.physiology import fatigue_after
from fes_gym.subjects import load_subject

ENV_ID = "fes_gym/ExampleElbow-v0"
SUBJECT = load_subject(DEMO_SUBJECT)
P = np.array([SUBJECT[n] for n in NAMES])


def test_passive_equilibrium_holds():
    th0 = rest_angle(SUBJECT.values)
    assert abs(SUBJECT["mgl"] * math.sin(th0) + SUBJECT["k_p"] * (th0 - SUBJECT["theta_p"])) < 1e-12
    x = elbow_step((th0, 0.0, 0.0, 1.0), 0.0, 0.0, 0.0, P, 2.0, True, 0.005, 400)
    assert abs(x[0] - th0) < 1e-12 and abs(x[1]) < 1e-12 and x[3] == 1.0


def test_stimulation_that_balances_gravity_holds_the_angle():
    target = math.radians(60.0)
    need = SUBJECT["mgl"] * math.sin(target) + SUBJECT["k_p"] * (target - SUBJECT["theta_p"])
    a = need / SUBJECT["g_m"]
    x = elbow_step((target, 0.0, a, 1.0), a, 0.0, 0.0, P, 2.0, False, 0.005, 400)  # fatigue off
    assert abs(x[0] - target) < 1e-9 and abs(x[2] - a) < 1e-12


def test_fatigue_follows_the_exact_solution_of_eq_3_6():
    # full, steady activation: mu(t) = fatigue_after(t, ...) exactly; RK4 error only
    x = elbow_step((1.0, 0.0, 1.0, 1.0), 1.0, 0.0, 0.0, P, 2.0, True, 0.01, 1000)  # 10 s
    want = fatigue_after(10.0, 1.0, 1.0, SUBJECT["T_f"], SUBJECT["T_r"], SUBJECT["mu_min"])
    assert abs(x[3] - want) < 1e-9 and want < 0.8


def test_bad_subject_and_task_name_the_field():
    with pytest.raises(ValueError, match="g_m"):
        SUBJECT.with_values(g_m=-1.0)
    with pytest.raises(ConfigError, match="elbow task"):
        gym.make(ENV_ID, task="ch4_step")


def test_harness_scores_the_example_with_its_own_metrics(tmp_path):
    result = evaluate(ENV_ID, "zero", tmp_path, subjects=DEMO_SUBJECT, tasks="elbow_hold", env_kwargs={"duration": 3.0},
                      progress=False, plots=False, log=lambda msg: None)
    (record,) = result.records
    metrics = record["metrics"]
    assert record["plant"] == "elbow" and record["metric_kind"] == "elbow"
    # no stimulation: fresh muscle at the end, the arm stays at rest 60 deg below the 60 deg target
    assert metrics["final_fatigue"] == 1.0 and metrics["motor_energy_J"] == 0.0
    rest = math.degrees(rest_angle(SUBJECT.values))
    assert metrics["ss_rmse_deg"] == pytest.approx(60.0 - rest, abs=1e-6)
