"""``fes-gym reproduce``: the reproduce configs, the REPRODUCTION.md generator, and the acceptance claims.

The default tests validate every config in ``configs/reproduce`` and render the report from a
synthetic results set. The ``slow`` tests run the configs' sweeps and check the claims the
reproduction makes (seed 000 ch. 4-6 with exact model knowledge, ch. 3 on the one plant on which
its task is feasible).
"""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from fes_gym.cli import main
from fes_gym.envs.knee_config import subject_with_load
from fes_gym.errors import ConfigError
from fes_gym.evaluation import config_from_mapping, plan, policies, run_experiment
from fes_gym.evaluation.reproduce import (
    ExperimentReport,
    derived_values,
    load_reproduction,
    render_reproduction,
    reproduction_configs,
    subject_means,
)
from fes_gym.subjects import load_subject
from fes_gym.tasks import KNEE_TASKS, list_tasks

REPO = Path(__file__).resolve().parents[1]
CONFIGS = REPO / "configs" / "reproduce"
HYBRID = "fes_gym/KneeHybrid-v0"
EXPECTED = {"ch3_sinusoid_30s", "ch3_sinusoid_120s", "ch4_step", "ch4_setpoints", "ch4_disturbance",
            "ch4_load_60s", "ch5_sinusoid", "ch6_step", "mismatch"}


def knee_configs():
    """The knee part's configs: experiment name -> file."""
    return {name: path for name, (part, path) in reproduction_configs(CONFIGS).items() if part == "kirsch2016"}


def quiet(msg):
    """Log sink."""


@pytest.fixture(autouse=True)
def no_prefix_providers(monkeypatch):
    """The reproduce configs use registered controllers only; keep the agents package out."""
    monkeypatch.setattr(policies, "PREFIX_PROVIDERS", [])


# --- the configs ------------------------------------------------------------------------------------
def test_every_reproduce_config_validates_and_plans_with_known_policies_tasks_and_subjects():
    files = knee_configs()
    assert set(files) == EXPECTED
    for name, path in files.items():
        cfg = load_reproduction(path)
        assert cfg.name == name and cfg.paper is not None and cfg.paper.rows
        for sw in cfg.sweeps:
            assert all(t in list_tasks() for t in sw.tasks), (name, sw.name)
            assert all(s is not None and load_subject(s) for s in sw.subjects), (name, sw.name)
        the_plan = plan(cfg, log=quiet)
        the_plan.envs.close()
        # every controller is importable and applies to its env: nothing would be skipped
        assert the_plan.runs and not the_plan.skipped, (name, the_plan.skipped)
        for row in cfg.paper.rows:
            assert row.note and (row.ratio is not None or row.sweeps)
            if row.paper:
                assert (row.kind or cfg.paper.kind) in ("experiment", "simulation")


def test_loaded_model_subjects_are_the_task_load_added_to_each_participant():
    """The ch. 4.3 loaded NMPC knows the weight (the text adjusted its model); the files must match the task."""
    load = KNEE_TASKS["ch4_load_60s"].added_load
    cfg = load_reproduction(CONFIGS / "ch4_load_60s.yaml")
    for sw in cfg.sweeps:
        (plant,) = sw.subjects
        model_file = next(m for m in sw.model_subjects if m is not None)
        expected = subject_with_load(load_subject(plant), load).values
        got = load_subject(model_file).values
        assert got.keys() == expected.keys()
        for key in expected:
            assert got[key] == pytest.approx(expected[key], rel=1e-12), (
                f"{model_file}: {key}; regenerate it with subject_with_load({plant}, the task's load)")
        assert got["alpha"] < load_subject(plant)["alpha"]  # heavier leg


def test_the_committed_report_has_a_section_for_every_config():
    """Adding or renaming a reproduce config without running `fes-gym reproduce` is caught here."""
    text = (REPO / "REPRODUCTION.md").read_text()
    for path in knee_configs().values():
        assert f"## {load_reproduction(path).paper.title}" in text, path.name


# --- the generator on synthetic results ---------------------------------------------------------------
def synthetic_config(**row_overrides):
    rows = [
        {"id": "a", "quantity": "SS error (deg)", "sweeps": "s", "policy": "A", "metric": "ss_rmse_deg",
         "paper": {"mean": 2.0, "kirsch2016/P1": 1.0, "kirsch2016/P2": 3.0}, "ref": "Table 9.9",
         "acceptance": {"op": "<", "value": 1.5}, "note": "A note."},
        {"id": "b", "quantity": "SS error (deg)", "sweeps": "s", "policy": "B", "metric": "ss_rmse_deg",
         "paper": {"kirsch2016/P1": 4.0, "kirsch2016/P2": 8.0}, "kind": "simulation", "note": "B note."},
        {"quantity": "B / A", "ratio": ["b", "a"], "paper": 4.0, "acceptance": {"op": ">=", "value": 3},
         "note": "Ratio note."},
        {"quantity": "window 2-4 s", "sweeps": "s", "policy": "A", "metric": "ss_rmse_deg", "window": [2, 4],
         "model_subject": "kirsch2016/P3", "note": "Window note."},
        {"quantity": "switches", "sweeps": "s", "policy": "A", "metric": "switches_to_motor", "note": "Count."},
        {"quantity": "log", "sweeps": "s", "policy": "A", "metric": "switch_log", "note": "Log note."},
    ]
    rows[0].update(row_overrides)
    return config_from_mapping({
        "name": "synthetic",
        "sweeps": [{"name": "s", "envs": HYBRID, "subjects": ["kirsch2016/P1", "kirsch2016/P2"],
                    "tasks": "ch6_step", "policies": [{"name": "motor_only", "label": "A"},
                                                       {"name": "zero", "label": "B"}],
                    "model_subjects": ["same", "kirsch2016/P3"], "seeds": [0, 1]}],
        "paper": {"title": "Synthetic experiment", "source": "nowhere", "kind": "experiment",
                  "notes": ["General note."], "rows": rows},
    })


def record(label, subject, seed, ss, model=None):
    run_id = f"{label}-{subject}-{model}-{seed}"
    return {"run_id": run_id, "spec": {"sweep": "s", "env": HYBRID, "policy": {"label": label}, "seed": seed},
            "subject": subject, "model_subject": model, "metrics": {"ss_rmse_deg": ss},
            "metric_params": {"ss_window": [0.0, None], "failure_bound_deg": 5.0, "failure_hold_s": 2.0},
            "wall_s": 0.5}


def test_the_report_puts_each_printed_number_beside_ours_with_difference_and_explanation():
    cfg = synthetic_config()
    records = [record("A", "kirsch2016/P1", 0, 0.5), record("A", "kirsch2016/P1", 1, 0.7),
               record("A", "kirsch2016/P2", 0, 1.0), record("A", "kirsch2016/P2", 1, 1.0),
               record("B", "kirsch2016/P1", 0, 3.0), record("B", "kirsch2016/P2", 0, 4.0),
               record("A", "kirsch2016/P1", 0, 9.0, model="kirsch2016/P3")]
    # A window metric and the switch metrics come from the stored trajectory.
    t = np.arange(0, 501) * 0.01
    traj = {"time": t, "error": np.where((t >= 2) & (t <= 4), math.radians(2.0), 0.0), "dt": 0.01,
            "stats__modes": np.array(["motor", "fes", "motor"]), "stats__switch_times": np.array([1.5, 2.5, 3.5])}
    mismatched = records[-1]
    derived = {mismatched["run_id"]: derived_values(cfg.paper, mismatched, lambda: traj)}
    assert derived[mismatched["run_id"]]["ss_rmse_deg@2-4"] == pytest.approx(2.0)
    assert derived_values(cfg.paper, records[0], lambda: traj) == {
        "switches_to_motor": 2, "switches_to_fes": 1,
        "switch_log": "to motor at 1.50 s; to fes at 2.50 s; to motor at 3.50 s"}
    for rec in records[:4]:  # the exact-model runs of policy A
        derived[rec["run_id"]] = derived_values(cfg.paper, rec, lambda: traj)
    report = ExperimentReport(name="synthetic", config=cfg, records=records, derived=derived)

    by_id = {r.id: r for r in cfg.paper.rows if r.id}
    assert subject_means(cfg.paper.rows[0], by_id, records, derived) == {
        "kirsch2016/P1": pytest.approx(0.6), "kirsch2016/P2": pytest.approx(1.0)}  # exact model only
    assert subject_means(cfg.paper.rows[2], by_id, records, derived) == {
        "kirsch2016/P1": pytest.approx(5.0), "kirsch2016/P2": pytest.approx(4.0)}

    text = render_reproduction([report])
    lines = text.splitlines()
    # row a: printed mean beside our mean over subjects (0.8), then each subject (mean +/- std over seeds)
    assert "| 1 | SS error (deg) | A | mean of 2 subjects | 2 | experiment, Table 9.9 | 0.800 | -1.20 |" in lines
    assert "| | | | kirsch2016/P1 | 1 | | 0.600 ± 0.141 | -0.400 |" in lines
    assert "| | | | kirsch2016/P2 | 3 | | 1.00 ± 0 | -2.00 |" in lines
    # row b: no printed mean, so the mean of the printed rows, marked as such
    assert "| 2 | SS error (deg) | B | mean of 2 subjects | 6.00 (mean of rows) | simulation | 3.50 | -2.50 |" in lines
    assert "| 3 | B / A | B / A | mean of 2 subjects | 4 | experiment | 4.50 | +0.500 |" in lines
    assert ("| 4 | window 2-4 s | A (model kirsch2016/P3) | kirsch2016/P1 | – | – | 2.00 | – |") in lines
    assert "| 5 | switches | A | mean of 2 subjects | – | – | 2.00 | – |" in lines
    assert "| | | | kirsch2016/P2 | – | | 2 | – |" in lines
    assert "to motor at 1.50 s; to fes at 2.50 s; to motor at 3.50 s" in text
    # acceptance is evaluated on our per-subject values (0.6 and 1.0 < 1.5; ratios 5 and 4 >= 3)
    assert "- PASS: SS error (deg) (A) < 1.50 on kirsch2016/P1, kirsch2016/P2" in text
    assert "- PASS: B / A (ratio) >= 3.00" in text
    assert "Acceptance claims: 2 of 2 pass." in text
    for note in ("1. A note.", "2. B note.", "3. Ratio note.", "- General note."):
        assert note in lines
    # a failing claim is reported as such
    failing = ExperimentReport(name="synthetic", config=synthetic_config(acceptance={"op": "<", "value": 0.9}),
                               records=records, derived=derived)
    assert "**FAIL**: SS error (deg) (A) < 0.900" in render_reproduction([failing])


def test_missing_runs_are_listed_not_invented():
    cfg = synthetic_config()
    report = ExperimentReport(name="synthetic", config=cfg, records=[], missing=["run-x"])
    text = render_reproduction([report])
    assert "1 planned run(s) have no results yet" in text and "`run-x`" in text
    assert "| 1 | SS error (deg) | A | mean of 0 subjects | 2 | experiment, Table 9.9 | – | – |" in text
    assert "NO DATA" in text


@pytest.mark.parametrize("change, message", [
    ({"policy": "C"}, "policy must be a policy label of sweep 's'"),
    ({"metric": "rms"}, "unknown metric 'rms'"),
    ({"metric": "rmse_deg", "window": [1, 2]}, "window recomputes ss_rmse_deg"),
    ({"window": [3, 2]}, "window must satisfy 0 <= start < end"),
    ({"note": ""}, "rows[0].note must be a non-empty string"),
    ({"paper": {"kirsch2016/P3": 1.0}}, "unknown key(s) ['kirsch2016/P3']"),
    ({"model_subject": "kirsch2016/SCI"}, "names no model subject of sweep 's'"),
    ({"acceptance": {"op": "=", "value": 1}}, "acceptance.op must be one of"),
    ({"kind": "measured"}, "kind must be one of ['experiment', 'simulation']"),
    ({"sweeps": "t"}, "sweeps must be one or more sweep names"),
    ({"colour": "red"}, "unknown key(s) ['colour']"),
])
def test_bad_paper_rows_raise_naming_the_field(change, message):
    with pytest.raises(ConfigError) as info:
        synthetic_config(**change)
    assert message in str(info.value)


PASS, FAIL = '{op: "<", value: 90}', '{op: ">", value: 1.0e+9}'


def test_reproduce_cli_runs_resumes_and_writes_the_report(tmp_path, capsys):
    configs = tmp_path / "configs" / "reproduce"
    configs.mkdir(parents=True)
    base = f"""
seeds: [0]
sweeps:
  - name: hold
    envs: {HYBRID}
    subjects: kirsch2016/SCI
    tasks: ch6_step
    policies: [{{name: motor_only, label: motor PD}}, zero]
    env_kwargs: {{duration: 3.0, fatigue: false}}
    ss_window: [2.5, 3.0]
paper:
  title: Tiny {{name}}
  source: none
  kind: simulation
  rows:
    - quantity: SS error (deg)
      sweeps: hold
      policy: motor PD
      metric: ss_rmse_deg
      paper: 1.0
      acceptance: {{claim}}
      note: Motor PD holds the step.
    - quantity: SS error (deg)
      sweeps: hold
      policy: zero
      metric: ss_rmse_deg
      note: The passive leg stays at rest.
"""
    (configs / "tiny.yaml").write_text("name: tiny\n" + base.replace("{name}", "tiny").replace("{claim}", PASS))
    (configs / "other.yaml").write_text("name: other\n" + base.replace("{name}", "other").replace("{claim}", PASS))
    out = tmp_path / "out"
    argv = ["reproduce", "--configs", str(configs), "--out", str(out), "--no-progress", "--no-plots"]
    assert main(argv + ["--only", "tiny"]) == 0
    printed = capsys.readouterr().out
    assert "tiny: 2 runs (2 simulated, 0 reused)" in printed
    assert "other: 0 runs (0 simulated, 0 reused, 2 missing)" in printed
    report = (out / "REPRODUCTION.md").read_text()
    assert "## Tiny tiny" in report and "## Tiny other" in report and "have no results yet" in report
    tiny = report.split("## Tiny tiny")[1]
    zero_row = next(line for line in tiny.splitlines() if line.startswith("| 2 | SS error (deg) | zero |"))
    assert float(zero_row.split("|")[7]) > 30  # the passive leg is 40 deg below the reference
    # Everything now: tiny is reused from the stored runs, other is simulated.
    assert main(argv) == 0
    assert "tiny: 2 runs (0 simulated, 2 reused)" in capsys.readouterr().out
    assert "have no results yet" not in (out / "REPRODUCTION.md").read_text()
    # A claim that does not hold makes the exit status 1; unknown names are a usage error.
    (configs / "tiny.yaml").write_text("name: tiny\n" + base.replace("{name}", "tiny").replace("{claim}", FAIL))
    assert main(argv) == 1
    assert "acceptance not met: tiny: SS error (deg)" in capsys.readouterr().out
    assert main(argv + ["--only", "nope"]) == 2
    assert "unknown experiment(s) ['nope']; available: ['other', 'tiny']" in capsys.readouterr().err


# --- the acceptance claims, from actual runs ---------------------------------------------------------
def run_sweeps(config, sweeps, out):
    """Run some sweeps of a reproduce config; returns {(sweep, label, subject): metrics}."""
    cfg = load_reproduction(CONFIGS / f"{config}.yaml")
    chosen = tuple(sw for sw in cfg.sweeps if sw.name in sweeps)
    res = run_experiment(dataclasses.replace(cfg, sweeps=chosen), out, progress=False, plots=False, log=quiet)
    assert not res.failed
    return {(r["spec"]["sweep"], r["spec"]["policy"]["label"], r["subject"], r["model_subject"]): r["metrics"]
            | {"run_id": r["run_id"]} for r in res.records}


@pytest.mark.slow
def test_nmpc_with_exact_model_holds_40_deg_within_2_deg_on_every_participant(tmp_path):
    """Ch. 4.3 / Table 4.1: with the time-invariant model exact (no plant fatigue), SS-RMS 10-30 s < 2 deg."""
    runs = run_sweeps("ch4_step", ["exact"], tmp_path)
    assert len(runs) == 3
    for (_, _, subject, _), m in runs.items():
        assert m["ss_rmse_deg"] < 2.0, subject
        assert m["final_fatigue"] == 1.0 and m["stim_rms"] > 0.1  # fatigue off; the muscle does the work


@pytest.mark.slow
def test_dca_tracks_at_least_three_times_better_than_fes_only_nmpc_on_the_sci_participant(tmp_path):
    """Ch. 6.3: the motor lets DCA hold 40 deg for a minute; FES alone fatigues (mu falls far lower)."""
    runs = run_sweeps("ch6_step", ["dca", "fes_only"], tmp_path)
    dca = runs["dca", "DCA", "kirsch2016/SCI", None]
    fes = runs["fes_only", "FES-only NMPC", "kirsch2016/SCI", None]
    assert fes["ss_rmse_deg"] >= 3.0 * dca["ss_rmse_deg"]
    assert dca["min_fatigue"] > 0.4 > 0.2 > fes["final_fatigue"]
    assert 0.0 < dca["fes_torque_share"] < 1.0 and fes["fes_torque_share"] == 1.0


@pytest.mark.slow
def test_fatigue_switched_stsmc_tracks_within_1p5_deg_and_switches_both_ways(tmp_path):
    """Ch. 5.4: RMS over the 90 s run < 1.5 deg, with at least one FES -> motor and one motor -> FES switch."""
    runs = run_sweeps("ch5_sinusoid", ["switching"], tmp_path)
    ((key, m),) = runs.items()
    assert m["rmse_deg"] < 1.5
    cfg = load_reproduction(CONFIGS / "ch5_sinusoid.yaml")
    rec = {"spec": {"sweep": key[0], "policy": {"label": key[1]}}, "model_subject": None, "metric_params": {}}
    from fes_gym.evaluation import load_trajectory

    switches = derived_values(cfg.paper, rec, lambda: load_trajectory(tmp_path / "runs" / m["run_id"]))
    assert switches["switches_to_motor"] >= 1 and switches["switches_to_fes"] >= 1
    assert 0.45 < m["min_fatigue"] < 0.55  # the observer is exact: the 0.5 threshold bounds the plant's mu


@pytest.mark.slow
def test_fc_controller_beats_pd_on_the_two_minute_sinusoid_where_the_task_is_feasible(tmp_path):
    """Ch. 3.5 / Table 3.4 on P3, the one plant (c3 = 0.04 s) that can extend the knee as fast as the
    sinusoid demands; on P1/P2 (1/c3 = 0.78, 1.01 rad/s < 1.23 rad/s) both controllers fail the task."""
    runs = run_sweeps("ch3_sinusoid_120s", ["P3"], tmp_path)
    fc, pd = runs["P3", "FC", "kirsch2016/P3", None], runs["P3", "PD", "kirsch2016/P3", None]
    assert fc["rmse_deg"] < pd["rmse_deg"]
    assert fc["rmse_deg"] < 3.78  # better than the text's experimental mean (Table 3.4): exact model
