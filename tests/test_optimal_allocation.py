"""The optimal_allocation oracle: the full-horizon optimum solves, replays within its bound, and is cached.

The default tests use a 4 s step so that each solve takes seconds. The issue 10 figures on
``kirsch2016/SCI``, ``ch6_step`` (600 intervals over 60 s) are ``@pytest.mark.slow``:
``python -m pytest tests/test_optimal_allocation.py -m slow``.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import baselines._allocation_ocp as ocp
import fes_gym  # noqa: F401  (registers the envs)
from baselines import make_policy
from fes_gym.errors import ConfigError
from fes_gym.evaluation.knee_metrics import motor_energy_J
from fes_gym.evaluation.metric_common import MetricParams
from fes_gym.evaluation.policies import make_model
from fes_gym.evaluation.runner import run_episode

ENV = "fes_gym/KneeHybrid-v0"
SHORT_TASK = {"name": "short_step", "duration": 4.0, "ss_window": [2.0, 4.0],
              "reference": {"type": "setpoints", "times": [0.5], "values_deg": [0.0, 40.0]}}
GRID_SLACK = 1.05  # the bound holds on the plan's 0.02 s grid; the 0.01 s samples between may exceed it by a few %
TIRED = 0.1  # initial fatigue of the short runs: the tired muscle alone cannot hold 40 deg


def run(subject="kirsch2016/SCI", task=SHORT_TASK, model_subject=None, initial_fatigue=TIRED, **config):
    env = gym.make(ENV, subject=subject, task=task, initial_fatigue=initial_fatigue)
    policy = make_policy("optimal_allocation", **config)
    traj, extras = run_episode(env, policy, 0, model_factory=lambda d: make_model(
        ENV, model_subject or d.subject, d, {}, {}))
    env.close()
    return traj, extras, policy


def after_rise_max_error_deg(traj, rise_s):
    t = traj["time"]
    return float(np.max(np.abs(traj["error"][t >= rise_s - 1e-9])) * 180 / math.pi)


def energy_J(traj):
    return motor_energy_J(traj, MetricParams())


@pytest.fixture(autouse=True, scope="module")
def module_memory_cache():
    """The tests share the module's solves (equal problems are solved once), not other modules'."""
    ocp.clear_memory_cache()
    yield
    ocp.clear_memory_cache()


def test_replay_keeps_the_bound_and_spends_what_the_plan_predicts():
    traj, extras, policy = run(bound_deg=1.0)
    assert policy.plan.success
    assert after_rise_max_error_deg(traj, 2.0) <= 1.0 * GRID_SLACK
    assert energy_J(traj) == pytest.approx(policy.plan.motor_energy_J, rel=0.02)
    assert extras["policy_stats"]["oracle"] is True


def test_a_reserve_is_kept_and_costs_motor_energy():
    free, _, p_free = run(bound_deg=1.0)
    mu_free = free["fatigue"][-1]
    reserve = mu_free + 0.03  # a rest of the 4 s lifts mu by at most ~0.1
    kept, _, p_kept = run(bound_deg=1.0, reserve=reserve)
    assert p_kept.plan.success
    assert kept["fatigue"][-1] >= reserve - 1e-4
    assert energy_J(kept) > energy_J(free)


def test_fes_saves_motor_energy_against_the_motor_only_optimum():
    both, _, _ = run(bound_deg=1.0)
    motor, _, p_motor = run(bound_deg=1.0, max_stimulation=0.0)
    assert np.all(motor["stimulation"] == 0.0)
    assert energy_J(both) < 0.8 * energy_J(motor)
    assert after_rise_max_error_deg(motor, 2.0) <= GRID_SLACK


def test_a_looser_bound_never_costs_more():
    tight, _, _ = run(bound_deg=0.5)
    loose, _, _ = run(bound_deg=2.0)
    assert energy_J(loose) <= energy_J(tight) * 1.01


def test_equal_problems_are_solved_once_and_the_disk_cache_replays_them(tmp_path, monkeypatch):
    calls = []
    solve = ocp._solve
    monkeypatch.setattr(ocp, "_solve", lambda problem: calls.append(problem) or solve(problem))
    ocp.clear_memory_cache()
    first, _, p1 = run(bound_deg=1.5, cache_dir=str(tmp_path))
    second, _, p2 = run(bound_deg=1.5, cache_dir=str(tmp_path))
    assert len(calls) == 1 and p2.plan is p1.plan
    np.testing.assert_array_equal(first["action"], second["action"])
    ocp.clear_memory_cache()  # a new process: the plan comes from disk, bit for bit
    third, _, p3 = run(bound_deg=1.5, cache_dir=str(tmp_path))
    assert len(calls) == 1 and len(list(tmp_path.glob("*.npz"))) == 1
    np.testing.assert_array_equal(p3.plan.motor_current_A, p1.plan.motor_current_A)
    np.testing.assert_array_equal(first["action"], third["action"])
    run(bound_deg=1.5, max_stimulation=0.5, cache_dir=str(tmp_path))  # another problem: a new solve
    assert len(calls) == 2


def test_the_cache_dir_defaults_to_the_environment_variable(tmp_path, monkeypatch):
    monkeypatch.setenv("FES_GYM_CACHE_DIR", str(tmp_path))
    assert make_policy("optimal_allocation").cache_dir == tmp_path / "optimal_allocation"
    monkeypatch.delenv("FES_GYM_CACHE_DIR")
    assert make_policy("optimal_allocation").cache_dir is None


def test_the_oracle_refuses_a_model_that_is_not_the_plant():
    with pytest.raises(ConfigError, match="model_subjects.*oracle"):
        run(model_subject="kirsch2016/P2")


def test_the_oracle_refuses_a_task_with_disturbances():
    task = dict(SHORT_TASK, impulses=[{"time": 1.0, "torque": 5.0}])
    with pytest.raises(ConfigError, match="task: optimal_allocation plans without disturbances"):
        run(task=task)


@pytest.mark.parametrize("config, field", [
    ({"bound_deg": 0.0}, "bound_deg"), ({"reserve": 1.5}, "reserve"), ({"substeps": 0}, "substeps"),
    ({"w_motor": 0.0}, "w_motor"), ({"max_stimulation": -0.1}, "max_stimulation"),
    ({"interval_s": 0.3}, "interval_s"),
])
def test_bad_options_raise_naming_the_field(config, field):
    with pytest.raises(ValueError, match=field):  # make_policy re-raises the ConfigError as ValueError
        run(**config)


# --- the figures of issue 10 (kirsch2016/SCI, ch6_step, 600 intervals over 60 s) ------------------
@pytest.mark.slow
@pytest.mark.parametrize("config, energy_J_issue, final_mu_issue", [
    ({"bound_deg": 1.0}, 120.0, 0.06),
    ({"bound_deg": 1.0, "max_stimulation": 0.0}, 590.0, None),
    ({"bound_deg": 0.5, "reserve": 0.3}, 164.0, 0.3),
    ({"bound_deg": 0.5, "reserve": 0.5}, 224.0, 0.5),
    ({"bound_deg": 0.5, "reserve": 0.7}, 313.0, 0.7),
    ({"bound_deg": 0.5, "reserve": 0.95}, 519.0, 0.95),
])
def test_issue_figures_on_the_sci_participant(config, energy_J_issue, final_mu_issue):
    traj, _, policy = run(task="ch6_step", initial_fatigue=1.0, **config)
    assert policy.plan.success
    assert energy_J(traj) == pytest.approx(energy_J_issue, rel=0.05)
    if final_mu_issue is not None:
        assert traj["fatigue"][-1] == pytest.approx(final_mu_issue, abs=0.01)
    assert after_rise_max_error_deg(traj, 5.0) <= config["bound_deg"] * GRID_SLACK


# --- the protocol task: repeated holds with rests -------------------------------------------------
def test_repeated_holds_ramp_hold_and_rest_with_consistent_rates():
    from fes_gym.tasks import make_task
    from fes_gym.tasks.references import RepeatedHolds

    task = make_task("protocol_holds")
    assert task.duration == 600.0
    ref = task.reference
    deg = math.radians
    for t, want in [(0.0, 0.0), (3.0, 20.0), (4.0, 40.0), (29.9, 40.0), (31.0, 20.0), (45.0, 0.0), (63.0, 20.0),
                    (599.0, 0.0)]:
        assert ref(t)[0] == pytest.approx(deg(want), abs=1e-12), t
    t = np.arange(0.0, 130.0, 1e-3)
    r, rd, _ = ref(t)
    assert np.max(np.abs(np.gradient(r, t) - rd)) < 1e-3  # the rate is the derivative (continuous ramps)
    mapped = make_task({"reference": {"type": "repeated_holds", "low_deg": 0, "high_deg": 40, "hold": 26, "rest": 30},
                        "duration": 600})
    np.testing.assert_array_equal(mapped.reference(t)[0], r)
    with pytest.raises(ValueError, match="'rest' must be > 0"):
        RepeatedHolds(0.0, 1.0, hold=1.0, rest=0.0)


def test_the_oracle_uses_the_rests_to_recover_on_a_short_protocol():
    task = {"name": "short_protocol", "duration": 12.0, "ss_window": [1.0, 12.0],
            "reference": {"type": "repeated_holds", "low_deg": 0, "high_deg": 40, "hold": 3, "rest": 3,
                          "ramp": 1, "start": 1}}
    traj, _, policy = run(task=task, initial_fatigue=0.3, bound_deg=1.0, reserve=0.4)
    assert policy.plan.success
    assert after_rise_max_error_deg(traj, 1.0) <= GRID_SLACK
    assert traj["fatigue"][-1] >= 0.4 - 1e-4
    t, mu = traj["time"], traj["fatigue"]
    rest = (t >= 6.0) & (t <= 9.0)  # the first rest at 0 deg
    assert mu[rest][-1] > mu[rest][0]  # the muscle recovers while the motor holds the rest
    assert np.any(traj["stimulation"][(t >= 2.0) & (t <= 5.0)] > 0.05)  # and works in the hold
