"""The allocation front: oracle points become a Pareto front, policies are placed on it, the report shows it.

Synthetic records test the front logic; one short harness experiment (a 4 s step from a tired
muscle, seconds per oracle solve) checks that ``summary.md`` and the figure come out of a run.
The shipped configs' figures are in LEARNED.md (FRONT section), measured by
``fes-gym benchmark --config configs/allocation_front.yaml``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import baselines._allocation_ocp as ocp
from fes_gym.evaluation import allocation_front as af
from fes_gym.evaluation.config import load_config
from fes_gym.evaluation.config_paths import shipped_path
from fes_gym.evaluation.metrics import MetricParams, compute_metrics
from fes_gym.evaluation.runner import run_experiment


def record(label, energy, mu, tracking, *, oracle=False, bound=None, subject="s1", success=True):
    stats = {"oracle": True, "ocp_success": success, "bound_deg": bound} if oracle else {}
    return {"spec": {"env": "fes_gym/KneeHybrid-v0", "policy": {"label": label}, "sweep": "x", "seed": 0},
            "task": "ch6_step", "subject": subject, "policy_stats": stats,
            "metrics": {"motor_energy_J": energy, "final_fatigue": mu, "ss_max_abs_error_deg": tracking}}


ORACLE = [record("o1", 120.0, 0.06, 1.0, oracle=True, bound=1.0),
          record("o2", 224.0, 0.5, 1.0, oracle=True, bound=1.0),
          record("o3", 400.0, 0.8, 1.0, oracle=True, bound=1.0),
          record("o4", 100.0, 0.05, 2.0, oracle=True, bound=2.0),
          record("o5", 180.0, 0.5, 2.0, oracle=True, bound=2.0)]


def test_the_front_keeps_pareto_points_sorted_by_reserve():
    dominated = record("o6", 300.0, 0.4, 1.0, oracle=True, bound=1.0)  # more energy than o2 for less reserve
    failed = record("o7", 1.0, 0.9, 1.0, oracle=True, bound=1.0, success=False)
    (front_1, front_2), = af.fronts([*ORACLE, dominated, failed]).values()
    assert front_1.bound_deg == 1.0 and front_2.bound_deg == 2.0
    np.testing.assert_array_equal(front_1.reserve, [0.06, 0.5, 0.8])
    np.testing.assert_array_equal(front_1.energy_J, [120.0, 224.0, 400.0])


def test_energy_at_interpolates_is_flat_below_the_free_optimum_and_unknown_beyond():
    front = af.fronts(ORACLE)[("fes_gym/KneeHybrid-v0", "ch6_step", "s1")][0]
    assert front.energy_at(0.0) == 120.0
    assert front.energy_at(0.65) == pytest.approx(312.0)
    assert front.energy_at(0.9) is None


def test_policies_are_compared_with_the_tightest_bound_they_meet_at_their_own_reserve():
    tight = record("a", 336.0, 0.5, 0.9)      # meets 1 deg: front 224 J at mu 0.5
    loose = record("b", 270.0, 0.5, 1.8)      # meets 2 deg only: front 180 J
    sagging = record("c", 100.0, 0.5, 5.4)    # meets no traced bound
    beyond = record("d", 700.0, 0.95, 0.5)    # more reserve than the front reaches
    other = record("e", 1.0, 0.5, 0.5, subject="s2")  # no front for its subject
    placed = {p.record["spec"]["policy"]["label"]: p for p in af.place([*ORACLE, tight, loose, sagging, beyond, other])}
    assert set(placed) == {"a", "b", "c", "d"}
    assert placed["a"].bound_deg == 1.0 and placed["a"].excess == pytest.approx(0.5)
    assert placed["b"].bound_deg == 2.0 and placed["b"].excess == pytest.approx(0.5)
    assert placed["c"].bound_deg is None and placed["c"].excess is None
    assert placed["d"].front_J is None and placed["d"].excess is None


def test_the_summary_section_lists_fronts_and_excess_and_is_empty_without_an_oracle():
    lines = af.front_section([*ORACLE, record("share 0.2", 336.0, 0.5, 0.9)])
    text = "\n".join(lines)
    assert "## Allocation front" in text and "ORACLE" in text
    assert "| ch6_step | s1 | share 0.2 | 0.900 | 1.00 | 0.500 | 336 | 224 | +50.0 % |" in text
    assert af.front_section([record("share 0.2", 336.0, 0.5, 0.9)]) == []


def test_ss_max_abs_error_is_the_largest_error_inside_the_window():
    n, dt = 1000, 0.01
    t = np.arange(n + 1) * dt
    e = np.where(t < 5.0, math.radians(30.0), math.radians(0.5) * np.sin(t))
    traj = {"time": t, "error": e, "dt": dt, "reward": np.zeros(n), "action": np.zeros((n, 2)),
            "metric_kind": "knee"}
    m = compute_metrics(traj, MetricParams(ss_window=(5.0, 10.0)), ["ss_max_abs_error_deg", "max_abs_error_deg"],
                        kind="knee")
    assert m["ss_max_abs_error_deg"] == pytest.approx(0.5 * np.abs(np.sin(t[t >= 5.0])).max())
    assert m["max_abs_error_deg"] == pytest.approx(30.0)


@pytest.mark.parametrize("name", ["configs/allocation_front.yaml", "configs/allocation_front_full.yaml"])
def test_the_shipped_configs_trace_the_front_on_the_heldout_subjects(name):
    cfg = load_config(shipped_path(name, directory=False, flag="--config FILE"))
    front, placed = cfg.sweeps
    assert {p.name for p in front.policies} == {"optimal_allocation"}
    assert {p.config["bound_deg"] for p in front.policies} == {1.0, 2.0}
    assert {"dca", "switching_stsmc", "share:0.0"} <= {p.name for p in placed.policies}
    assert all(s.startswith("heldout/SCI-") for s in front.subjects) and front.subjects == placed.subjects
    assert set(af.FRONT_METRICS) <= set(cfg.metrics)


def test_an_experiment_with_the_oracle_writes_the_front_table_and_figure(tmp_path):
    ocp.clear_memory_cache()
    task = {"name": "short_step", "duration": 4.0, "ss_window": [2.0, 4.0],
            "reference": {"type": "setpoints", "times": [0.5], "values_deg": [0.0, 40.0]}}
    config = {
        "name": "front_smoke", "seeds": [0], "metrics": list(af.FRONT_METRICS),
        "sweeps": [{"name": "front", "envs": "fes_gym/KneeHybrid-v0", "subjects": "kirsch2016/SCI", "tasks": task,
                    "env_kwargs": {"initial_fatigue": 0.1},
                    "policies": [{"name": "optimal_allocation", "config": {"bound_deg": 2.0}, "label": "oracle free"},
                                 # resting the whole 4 s would end at mu = 0.212
                                 {"name": "optimal_allocation", "config": {"bound_deg": 2.0, "reserve": 0.205},
                                  "label": "oracle 0.205"},
                                 {"name": "share:0.2", "label": "share 0.2"}]}],
    }
    from fes_gym.evaluation.config import config_from_mapping

    result = run_experiment(config_from_mapping(config), tmp_path, progress=False, log=lambda m: None)
    assert not result.failed
    summary = (tmp_path / "summary.md").read_text()
    assert "## Allocation front" in summary
    row = next(line for line in summary.splitlines() if "| share 0.2 |" in line and "%" in line)
    assert float(row.split("|")[-2].strip().split()[0]) > 0  # a constant share spends more than the oracle
    assert (tmp_path / "plots" / "front__short_step__2deg.png").exists()
    ocp.clear_memory_cache()


def test_the_constant_share_baseline_is_a_harness_spec_and_share_0_never_stimulates():
    import gymnasium as gym

    from fes_gym.errors import ConfigError
    from fes_gym.evaluation.policies import build_policy, make_model, parse_policy_spec
    from fes_gym.evaluation.runner import run_episode

    env = gym.make("fes_gym/KneeHybrid-v0", subject="kirsch2016/SCI", task="ch6_step", duration=3.0)
    traj, _ = run_episode(env, build_policy(parse_policy_spec("share:0.0")), 0, model_factory=lambda d: make_model(
        "fes_gym/KneeHybrid-v0", d.subject, d, {}, {}))
    assert np.all(traj["stimulation"] == 0.0) and np.any(traj["motor_current"] != 0.0)
    with pytest.raises(ConfigError, match="share"):
        build_policy(parse_policy_spec("share:lots"))
    with pytest.raises(ConfigError, match="share must be a number in \\[0, 1\\]"):
        build_policy(parse_policy_spec("share:1.5"))
