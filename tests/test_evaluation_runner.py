"""The evaluation runner end to end: files, physics of the metrics, mismatch, resume, bad configs."""

import csv
import glob
import json
from pathlib import Path

import numpy as np
import pytest

import baselines
from baselines.simple import MotorOnlyPD, ZeroPolicy
from fes_gym.errors import ConfigError
from fes_gym.evaluation import (
    POLICY_PREFIXES,
    config_from_mapping,
    evaluate,
    load_config,
    load_trajectory,
    plan,
    policies,
    run_experiment,
)
from fes_gym.evaluation.metrics import list_metrics

REPO = Path(__file__).resolve().parents[1]
HYBRID = "fes_gym/KneeHybrid-v0"
SCI = "kirsch2016/SCI"


def quiet(msg):
    """Log sink for skip/failure messages."""


AGENT_PREFIX_PROVIDERS = list(policies.PREFIX_PROVIDERS)


@pytest.fixture(autouse=True)
def no_prefix_providers(monkeypatch):
    """Keep these tests independent of the agents package (which registers ppo:, sac:, ...)."""
    monkeypatch.setattr(policies, "PREFIX_PROVIDERS", [])


def sweep(**kw):
    base = {"name": "s", "envs": HYBRID, "subjects": SCI, "tasks": "ch6_step",
            "policies": ["zero"], "env_kwargs": {"duration": 1.0}, "ss_window": [0.5, 1.0]}
    base.update(kw)
    return base


def experiment(**sweep_kw):
    return config_from_mapping({"name": "t", "sweeps": [sweep(**sweep_kw)]})


def test_end_to_end_writes_every_file_and_the_metrics_reflect_the_physics(tmp_path):
    res = evaluate(HYBRID, ["zero", "motor_only"], tmp_path, subjects=SCI, tasks="ch6_step", seeds=[0, 1],
                   model_subjects=[None, "kirsch2016/P2"], env_kwargs={"duration": 2.5}, ss_window=[2.3, 2.5],
                   progress=False, log=quiet)
    # zero is not model-based: one run per seed; motor_only: per model subject and seed.
    assert len(res.records) == 6 and not res.failed and not res.skipped
    runs = sorted(p.name for p in (tmp_path / "runs").iterdir())
    assert len(runs) == 6
    for run in runs:
        assert (tmp_path / "runs" / run / "trajectory.npz").is_file()
        assert (tmp_path / "runs" / run / "metrics.json").is_file()
    for name in ("results.json", "results.csv", "summary.md"):
        assert (tmp_path / name).is_file()
    assert (tmp_path / "plots" / "ch6_step__kirsch2016-SCI.png").stat().st_size > 10_000

    rows = list(csv.DictReader((tmp_path / "results.csv").open()))
    assert len(rows) == 6
    assert {"env", "policy", "subject", "model_subject", "task", "seed", "ss_window_start_s",
            "failure_bound_deg"} <= set(rows[0]) and set(list_metrics()) <= set(rows[0])
    data = json.loads((tmp_path / "results.json").read_text())
    assert data["runs"][0]["metric_params"] == {"ss_window": [2.3, 2.5], "failure_bound_deg": 5.0,
                                                "failure_hold_s": 2.0}
    summary = (tmp_path / "summary.md").read_text()
    assert "| KneeHybrid-v0 | kirsch2016/SCI | kirsch2016/P2 | motor_only | 2 |" in summary
    assert "plots/ch6_step__kirsch2016-SCI.png" in summary

    by = {(r["spec"]["policy"]["label"], r["model_subject"], r["spec"]["seed"]): r for r in res.records}
    zero, motor, mismatched = by["zero", None, 0]["metrics"], by["motor_only", None, 0]["metrics"], \
        by["motor_only", "kirsch2016/P2", 0]["metrics"]
    # The passive leg stays at rest below the 40 deg step; the motor tracks it with no FES torque.
    assert zero["ss_rmse_deg"] > 35 and zero["motor_energy_J"] == 0 and zero["fes_torque_share"] is None
    assert motor["ss_rmse_deg"] < 1.0 and motor["motor_energy_J"] > 1.0 and motor["fes_torque_share"] == 0
    # A model of another subject gets gravity compensation wrong: a steady offset (mismatch is real).
    assert mismatched["ss_rmse_deg"] > 5 * motor["ss_rmse_deg"]
    assert zero["solve_ms_median"] is None and motor["act_ms_median"] > 0
    # Deterministic episodes: same seed, same result; the stored trajectory has the stated layout.
    traj = load_trajectory(tmp_path / "runs" / by["motor_only", None, 0]["run_id"])
    n = len(traj["reward"])
    assert n == 250 and traj["time"].shape == (n + 1,) and traj["action"].shape == (n, 2)
    assert traj["time"][0] == 0 and traj["time"][-1] == pytest.approx(2.5)
    assert {"angle", "reference", "motor_power_W", "fes_torque", "fatigue", "act_ms"} <= set(traj)
    assert by["motor_only", None, 1]["metrics"]["rmse_deg"] == motor["rmse_deg"]
    # The energy metric is the rectangle rule over the stored power samples k = 1..N.
    assert motor["motor_energy_J"] == pytest.approx(0.01 * np.maximum(traj["motor_power_W"][1:], 0).sum())


class Counting(ZeroPolicy):
    """Zero policy that counts its episodes and can raise, to simulate a crash mid-sweep."""

    built = 0
    fail_on: set = set()
    solve_ms = None

    def reset(self, description, model=None):
        super().reset(description, model)
        type(self).built += 1
        if type(self).built in type(self).fail_on:
            raise RuntimeError("simulated crash")

    @property
    def stats(self):
        return {"solve_ms": self.solve_ms} if self.solve_ms is not None else {}


@pytest.fixture
def counting(monkeypatch):
    Counting.built, Counting.fail_on, Counting.solve_ms = 0, set(), None
    monkeypatch.setitem(POLICY_PREFIXES, "test", lambda arg, **cfg: Counting())
    return Counting


def test_interrupted_sweep_keeps_finished_runs_and_a_rerun_skips_them(tmp_path, counting):
    cfg = experiment(policies=["test:a"], seeds=[0, 1, 2])
    counting.fail_on = {2}
    with pytest.raises(RuntimeError, match="simulated crash"):
        run_experiment(cfg, tmp_path, progress=False, log=quiet)
    finished = glob.glob(str(tmp_path / "runs" / "*" / "metrics.json"))
    assert len(finished) == 1 and "seed0" in finished[0]
    assert not list((tmp_path / "runs").glob("*seed1*/*.npz"))  # nothing half-written
    assert not list(tmp_path.rglob("*.tmp"))
    mtime = Path(finished[0]).stat().st_mtime_ns

    counting.built, counting.fail_on = 0, set()
    res = run_experiment(cfg, tmp_path, progress=False, log=quiet)
    assert counting.built == 2 and len(res.ran) == 2 and len(res.reused) == 1
    assert Path(finished[0]).stat().st_mtime_ns == mtime
    assert len(res.records) == 3 and len(list(csv.DictReader((tmp_path / "results.csv").open()))) == 3

    counting.built = 0
    assert len(run_experiment(cfg, tmp_path, progress=False, log=quiet).reused) == 3 and counting.built == 0
    run_experiment(cfg, tmp_path, force=True, progress=False, plots=False, log=quiet)
    assert counting.built == 3


def test_changed_metric_choices_recompute_from_stored_trajectories(tmp_path, counting):
    run_experiment(experiment(policies=["test:a"]), tmp_path, progress=False, plots=False, log=quiet)
    res = run_experiment(experiment(policies=["test:a"], failure_bound_deg=50.0), tmp_path, progress=False,
                         plots=False, log=quiet)
    assert counting.built == 1 and res.reused  # no new simulation
    assert res.records[0]["metric_params"]["failure_bound_deg"] == 50.0
    stored = json.loads(next((tmp_path / "runs").glob("*/metrics.json")).read_text())
    assert stored["metric_params"]["failure_bound_deg"] == 50.0
    # A changed episode (other duration) is simulated again.
    run_experiment(experiment(policies=["test:a"], env_kwargs={"duration": 0.5}), tmp_path, progress=False,
                   plots=False, log=quiet)
    assert counting.built == 2


def test_keep_going_records_failures_and_finishes_the_rest(tmp_path, counting):
    counting.fail_on = {1}
    res = run_experiment(experiment(policies=["test:a"], seeds=[0, 1]), tmp_path, keep_going=True,
                         progress=False, plots=False, log=quiet)
    assert len(res.failed) == 1 and "simulated crash" in res.failed[0]["error"] and len(res.records) == 1
    assert "failed" in (tmp_path / "summary.md").read_text()


def test_reported_solve_times_become_solve_metrics(tmp_path, counting):
    counting.solve_ms = [1.0, 2.0, 3.0, 10.0]
    res = run_experiment(experiment(policies=["test:a"]), tmp_path, progress=False, plots=False, log=quiet)
    m = res.records[0]["metrics"]
    assert m["solve_ms_median"] == pytest.approx(2.5) and m["solve_ms_p95"] == pytest.approx(8.95)


def test_policy_whose_module_is_missing_is_skipped_with_a_message(tmp_path, monkeypatch):
    monkeypatch.setitem(baselines.POLICIES, "not_written", "baselines.not_written_yet:Controller")
    messages = []
    res = run_experiment(experiment(policies=["zero", "not_written"]), tmp_path, progress=False, plots=False,
                         log=messages.append)
    assert [r["spec"]["policy"]["label"] for r in res.records] == ["zero"]
    assert res.skipped[0]["policy"] == "not_written" and "not importable" in res.skipped[0]["reason"]
    assert any("not_written" in m and "not importable" in m for m in messages)
    assert "skipped `not_written`" in (tmp_path / "summary.md").read_text()


def test_benchmark_and_example_configs_are_valid_and_skip_only_unwritten_controllers(monkeypatch):
    monkeypatch.setattr(policies, "PREFIX_PROVIDERS", AGENT_PREFIX_PROVIDERS)  # the benchmark ships ppo:/sac: models
    paths = [REPO / "configs" / "benchmark.yaml"] + sorted((REPO / "configs" / "examples").glob("*.yaml"))
    assert len(paths) >= 3
    for path in paths:
        cfg = load_config(path)
        for c in (cfg, cfg.quick()):
            p = plan(c, log=quiet)
            planned = {(r.sweep, r.policy.label) for r in p.runs}
            for sw in c.sweeps:
                for spec in sw.policies:
                    skipped = [s for s in p.skipped if s["sweep"] == sw.name and s["policy"] == spec.label]
                    assert ((sw.name, spec.label) in planned) != bool(skipped), (path, spec)
                    assert all("not importable" in s["reason"] for s in skipped)
    bench = load_config(REPO / "configs" / "benchmark.yaml")
    names = {p.name for sw in bench.sweeps for p in sw.policies}
    assert {"pd", "nmpc", "fatigue_compensation_nn", "dca", "switching_stsmc", "motor_only"} <= names


@pytest.mark.slow
def test_quick_benchmark_runs(tmp_path):
    from fes_gym.evaluation import run_benchmark

    res = run_benchmark(tmp_path, quick=True, progress=False, log=quiet)
    assert res.records and not res.failed and res.summary_path.is_file()


@pytest.mark.parametrize("change, message", [
    ({"policies": ["nope"]}, r"unknown policy 'nope'.*'motor_only'"),
    ({"policies": ["ppox:model.zip"]}, r"unknown prefix 'ppox'"),
    ({"policies": [{"name": "zero", "lable": "Z"}]}, r"unknown key\(s\) \['lable'\]; allowed: \['name', 'config', 'label'\]"),
    ({"policies": [{"name": "motor_only", "config": {"kq": 1}}]}, r"unknown config key\(s\) \['kq'\]; allowed: \['kp', 'kd'\]"),
    ({"policies": ["zero", {"name": "zero"}]}, r"duplicate label"),
    ({"envs": "fes_gym/Knee-v9"}, r"unknown env 'fes_gym/Knee-v9'; registered envs: \['fes_gym/KneeFES-v0'"),
    ({"subjects": "kirsch2016/P9"}, r"unknown subject 'kirsch2016/P9'.*kirsch2016/P1"),
    ({"tasks": "ch9"}, r"unknown task 'ch9'; built-in tasks: \['ch3_sinusoid_30s'"),
    ({"model_subjects": ["nobody"]}, r"model_subjects: unknown subject 'nobody'"),
    ({"seeds": [-1]}, r"seeds must be non-negative integers"),
    ({"env_kwargs": {"fatgue": False}}, r"unknown keyword argument\(s\) \['fatgue'\].*allowed: .*'fatigue'"),
    ({"env_kwargs": {"subject": SCI}}, r"set by the sweep's 'subjects'/'tasks'"),
    ({"model_kwargs": {"Km": 6}}, r"unknown model_kwargs key\(s\) \['Km'\]; allowed: \['K_m', 'fatigue'\]"),
    ({"ss_window": [5, 1]}, r"ss_window must have start < end"),
    ({"envs": "fes_gym/KneeFES-v0", "policies": ["motor_only"]},
     r"'motor_only' applies to none of \['fes_gym/KneeFES-v0'\]: fes_gym/KneeFES-v0: \S"),
    ({"envs": "fes_gym/KneeFES-v0", "tasks": "ch5_sinusoid"}, r"needs the knee motor"),
    ({"colour": "red"}, r"unknown key\(s\) \['colour'\]; allowed: \['name', 'envs'"),
    ({"quick": {"duration": 2}}, r"quick: unknown key\(s\) \['duration'\]"),
])
def test_bad_sweeps_fail_with_the_problem_and_the_allowed_values(change, message):
    with pytest.raises(ConfigError, match=message):
        plan(experiment(**change), log=quiet)


@pytest.mark.parametrize("data, message", [
    ({"sweeps": [sweep()], "metric": ["rmse_deg"]}, r"unknown key\(s\) \['metric'\]; allowed: \['name'"),
    ({"sweeps": [sweep()], "metrics": ["rmse"]}, r"unknown metric\(s\) \['rmse'\]; allowed: \['rmse_deg'"),
    ({"sweeps": [sweep()], "metrics": ["rmse_deg"], "summary_metrics": ["stim_rms"]}, r"not among the computed"),
    ({"sweeps": []}, r"sweeps must be a non-empty list"),
    ({"sweeps": [sweep(), sweep()]}, r"duplicate sweep name"),
    ({"sweeps": [{"policies": ["zero"]}]}, r"missing 'envs'; registered envs"),
    ({"sweeps": [sweep()], "failure_hold_s": -2}, r"failure_hold_s must be a non-negative number"),
])
def test_bad_experiments_fail_with_the_problem_and_the_allowed_values(data, message):
    with pytest.raises(ConfigError, match=message):
        config_from_mapping(data)


def test_a_window_beyond_a_shortened_episode_is_reported_and_gives_no_ss_rmse(tmp_path):
    messages = []
    res = run_experiment(experiment(ss_window=None), tmp_path, progress=False, plots=False, log=messages.append)
    assert any("beyond the 1 s episode" in m for m in messages)
    assert res.records[0]["metrics"]["ss_rmse_deg"] is None and res.records[0]["metrics"]["rmse_deg"] > 0
    # Within the episode the task's window is clipped to the episode and stated as such.
    res = run_experiment(experiment(ss_window=None, tasks="ch4_step", env_kwargs={"duration": 12.0},
                                    envs="fes_gym/KneeFES-v0", subjects="kirsch2016/P1"),
                         tmp_path / "b", progress=False, plots=False, log=quiet)
    assert res.records[0]["metric_params"]["ss_window"] == [10.0, 12.0]


def test_model_based_policies_get_a_model_of_the_requested_subject(tmp_path, monkeypatch):
    seen = []

    class Recorder(MotorOnlyPD):
        def reset(self, description, model=None):
            super().reset(description, model)
            seen.append((model.subject.id, model.K_m, description.subject.id))

    monkeypatch.setitem(POLICY_PREFIXES, "rec", lambda arg, **cfg: Recorder(**cfg))
    cfg = experiment(policies=["motor_only", {"name": "rec:x", "config": {"kp": 50}}],
                     model_subjects=["same", "kirsch2016/P3"], model_kwargs={"K_m": 5.0})
    res = run_experiment(cfg, tmp_path, progress=False, plots=False, log=quiet)
    # One run per model subject for both: a prefixed (trained) policy that declares model_based
    # gets the requested model too.
    assert sorted(r["model_subject"] or "same" for r in res.records if r["spec"]["policy"]["label"] == "motor_only") \
        == ["kirsch2016/P3", "same"]
    assert sorted(seen) == sorted([(SCI, 5.0, SCI), ("kirsch2016/P3", 5.0, SCI)])


def test_metric_params_state_the_window_evaluated_and_an_empty_window_gives_no_samples():
    import math

    from fes_gym.evaluation.runner import metric_params_for
    from fes_gym.tasks import make_cycle_task

    full, reached = metric_params_for(make_cycle_task("cycle_power"), 0.002)
    assert full.ss_window == (20.0, 180.0) and reached
    clipped, _ = metric_params_for(make_cycle_task("cycle_power"), 0.002, ss_window=(5.0, 500.0))
    assert clipped.ss_window == (5.0, 180.0)
    short = make_cycle_task("cycle_power", duration=10.0)  # the task cuts its window to [10, 10]
    params, reached = metric_params_for(short, 0.002)
    assert not reached and params.ss_window == (10.002, math.inf)
