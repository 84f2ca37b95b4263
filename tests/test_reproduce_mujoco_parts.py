"""The walker, sit-to-stand and gait parts of ``fes-gym reproduce``: their configs, the per-iteration
(``index``) rows, analyses (computations that are not env episodes), opt-in configs, and (slow) the
acceptance claims from actual runs.

The fast tests validate and plan every config of ``configs/reproduce/molazadeh2020`` and
``configs/reproduce/kirsch2016_gait`` and exercise the new row kinds on synthetic results and a
cheap analysis defined here. The slow tests run the walker's ILC walk, the sit-to-stand RNNILSC
protocol on S1, the zero-dynamics Poincare analysis and the 3-step gait optimization (a few minutes
in all): ``python -m pytest -m slow tests/test_reproduce_mujoco_parts.py``.
"""

import dataclasses
import json
import math
from pathlib import Path

import pytest

from fes_gym.cli import main
from fes_gym.errors import ConfigError
from fes_gym.evaluation import config_from_mapping, plan, policies, run_experiment
from fes_gym.evaluation.metrics import env_metric_kind, metric_table
from fes_gym.evaluation.reproduce import (
    PARTS,
    ExperimentReport,
    load_reproduction,
    render_reproduction,
    reproduction_configs,
    subject_means,
)
from fes_gym.evaluation.reproduce_analyses import analysis, run_analysis

REPO = Path(__file__).resolve().parents[1]
CONFIGS = REPO / "configs" / "reproduce"
EXPECTED = {"molazadeh2020": {"walker_ch2_ch3_switching", "sts_ch4_rnnilsc", "sts_ch5_nnilc_mpc"},
            "kirsch2016_gait": {"gait_ch7_table71", "gait_ch7_table71_100steps"}}
CALLS: list[dict] = []


@analysis("value", "per_step")
def counting_analysis(scale: float, steps: int = 3) -> dict:
    """A cheap analysis for the tests: records its calls."""
    CALLS.append({"scale": scale, "steps": steps})
    return {"value": scale * steps, "per_step": [scale * (k + 1) for k in range(steps)], "extra": 0}


def not_an_analysis(scale: float) -> dict:
    """Undecorated: a config naming it is refused."""
    return {"value": scale}


ENTRY = f"{__name__}:counting_analysis"


def quiet(msg):
    """Log sink."""


@pytest.fixture(autouse=True)
def no_prefix_providers(monkeypatch):
    """The reproduce configs use registered controllers only; keep the agents package out."""
    monkeypatch.setattr(policies, "PREFIX_PROVIDERS", [])


# --- the configs --------------------------------------------------------------------------------------
def test_the_new_parts_follow_the_knee_and_cycle_parts_and_hold_their_configs():
    assert [p.key for p in PARTS] == ["kirsch2016", "cousin2019", "molazadeh2020", "kirsch2016_gait"]
    parts = reproduction_configs(CONFIGS)
    for key, names in EXPECTED.items():
        assert {n for n, (p, _) in parts.items() if p == key} == names, key


@pytest.mark.parametrize("part, name", sorted((p, n) for p, names in EXPECTED.items() for n in names))
def test_every_new_config_validates_plans_and_names_existing_metrics(part, name):
    cfg = load_reproduction(CONFIGS / part / f"{name}.yaml")
    assert cfg.name == name and cfg.paper.rows
    if cfg.sweeps:
        the_plan = plan(cfg, log=quiet)
        the_plan.envs.close()
        assert the_plan.runs and not the_plan.skipped, the_plan.skipped  # every controller applies
    analyses = {a.name: a for a in cfg.paper.analyses}
    for row in cfg.paper.rows:
        assert row.note
        if row.analysis is not None:
            assert row.metric in analyses[row.analysis].outputs
        elif row.ratio is None:
            for sw in (s for s in cfg.sweeps if s.name in row.sweeps):
                assert all(row.metric in metric_table(env_metric_kind(e)) for e in sw.envs), (row.quantity, sw.name)
    assert any(row.acceptance is not None for row in cfg.paper.rows), name
    assert cfg.paper.opt_in == name.endswith("_100steps")  # only the 100-step gait walk is opt-in


def test_the_sit_to_stand_configs_print_the_per_participant_tables_as_leg_means():
    rows = {r.quantity: r for r in load_reproduction(CONFIGS / "molazadeh2020" / "sts_ch4_rnnilsc.yaml").paper.rows}
    # Table 1, participant 1: RK 53.32 %, LK 59.02 %; Table 2, participant 4: RH 41.67 %, LH 63.90 %
    assert rows["knee RMSE improvement, iteration 1 -> 4 (%)"].paper["molazadeh2020/S1"] == pytest.approx(
        (53.32 + 59.02) / 2)
    assert rows["hip RMSE improvement, iteration 1 -> 4 (%)"].paper["molazadeh2020/P4"] == pytest.approx(
        (41.67 + 63.90) / 2)
    assert rows["knee RMSE, iteration 1 (deg)"].index == 0 and rows["knee RMSE, iteration 4 (deg)"].index == -1


def test_the_committed_report_has_the_new_parts_with_a_section_for_every_config():
    text = (REPO / "REPRODUCTION.md").read_text()
    _, sep, rest = text.partition("\n# Molazadeh (2020), ch. 2-5, on the fes-gym walker and sit-to-stand plants\n")
    assert sep, "REPRODUCTION.md has no Molazadeh part: run `fes-gym reproduce`"
    molazadeh, sep, gait = rest.partition("\n# Kirsch (2016), ch. 7, on the fes-gym gait plant\n")
    assert sep, "REPRODUCTION.md has no gait part: run `fes-gym reproduce`"
    for part, body in (("molazadeh2020", molazadeh), ("kirsch2016_gait", gait)):
        for name in EXPECTED[part]:
            assert f"## {load_reproduction(CONFIGS / part / f'{name}.yaml').paper.title}" in body, name
    assert "planned run(s) have no results yet" not in molazadeh


# --- per-iteration rows and analyses on synthetic results ----------------------------------------------
WALKER = "fes_gym/Walker-v0"


def walker_config(rows, analyses=(), opt_in=False):
    return config_from_mapping({
        "name": "w", "sweeps": [{"name": "s", "envs": WALKER, "subjects": "grizzle2001/walker3-SCI",
                                 "tasks": "walk_ilc", "policies": [{"name": "switching_ilc_vc", "label": "ILC"}]}],
        "paper": {"title": "Walker experiment", "source": "seed 002", "kind": "simulation", "opt_in": opt_in,
                  "analyses": list(analyses), "rows": rows}})


def index_row(index, **extra):
    return {"quantity": f"RMS [{index}]", "sweeps": "s", "policy": "ILC", "metric": "output_rms_per_step_rad",
            "index": index, "note": "n", **extra}


def walker_record(per_step, seed=0):
    return {"run_id": f"w-{seed}", "spec": {"sweep": "s", "env": WALKER, "policy": {"label": "ILC"}, "seed": seed},
            "subject": "grizzle2001/walker3-SCI", "model_subject": None,
            "metrics": {"output_rms_per_step_rad": per_step, "switch_times_s": [50.77, 96.65]}, "wall_s": 1.0}


def test_index_rows_pick_an_element_of_a_per_step_metric_and_a_ratio_divides_them():
    cfg = walker_config([index_row(0, id="first"), index_row(-1, id="last"), index_row(9),
                         {"quantity": "last / first", "ratio": ["last", "first"], "note": "n",
                          "acceptance": {"op": "<", "value": 1}},
                         {"quantity": "switches", "sweeps": "s", "policy": "ILC", "metric": "switch_times_s",
                          "note": "n"}])
    rows = cfg.paper.rows
    by_id = {r.id: r for r in rows if r.id}
    records = [walker_record([0.8, 0.4, 0.2]), walker_record([0.6, 0.3, 0.1], seed=1)]
    s = "grizzle2001/walker3-SCI"
    assert subject_means(rows[0], by_id, records, {})[s] == pytest.approx(0.7)
    assert subject_means(rows[1], by_id, records, {})[s] == pytest.approx(0.15)
    assert subject_means(rows[2], by_id, records, {})[s] is None  # shorter than index 9: no value
    assert subject_means(rows[3], by_id, records, {})[s] == pytest.approx(0.15 / 0.7)
    report = ExperimentReport(name="w", config=cfg, records=records, part="molazadeh2020")
    text = render_reproduction([report])
    assert "| 5 | switches | ILC | grizzle2001/walker3-SCI | – | – | [50.77, 96.65]; [50.77, 96.65] | – |" in text
    assert "- PASS: last / first (ratio) < 1.00" in text
    assert text.startswith("# Molazadeh (2020)")


@pytest.mark.parametrize("row, analyses, message", [
    (index_row(True), (), "index must be an integer"),
    ({**index_row(0), "metric": "ss_rmse_deg", "window": [1, 2]}, (), "index picks an element"),
    ({"quantity": "q", "analysis": "a", "metric": "value", "sweeps": "s", "note": "n"},
     ({"name": "a", "entry": ENTRY, "args": {"scale": 1.0}},), "an analysis row reads its analysis, not runs"),
    ({"quantity": "q", "analysis": "b", "metric": "value", "note": "n"},
     ({"name": "a", "entry": ENTRY},), "analysis must name an analysis of the section"),
    ({"quantity": "q", "analysis": "a", "metric": "extra", "note": "n"},
     ({"name": "a", "entry": ENTRY},), "gives ['value', 'per_step'], got 'extra'"),
    ({"quantity": "q", "analysis": "a", "metric": "value", "note": "n"},
     ({"name": "a", "entry": f"{__name__}:not_an_analysis"},), "is not a reproduce analysis"),
    ({"quantity": "q", "analysis": "a", "metric": "value", "note": "n"},
     ({"name": "a", "entry": "fes_gym.nowhere:fn"},), "cannot be imported"),
    ({"quantity": "q", "analysis": "a", "metric": "value", "note": "n"},
     ({"name": "a", "entry": ENTRY, "colour": "red"},), "unknown key(s) ['colour']"),
    ({"quantity": "q", "analysis": "a", "metric": "value", "note": "n"},
     ({"name": "a", "entry": ENTRY}, {"name": "a", "entry": ENTRY}), "is used by an earlier analysis"),
])
def test_bad_index_and_analysis_rows_raise_naming_the_field(row, analyses, message):
    with pytest.raises(ConfigError) as info:
        walker_config([row], analyses)
    assert message in str(info.value)


def test_an_analysis_is_stored_reused_and_rerun_when_its_arguments_change(tmp_path):
    cfg = walker_config([{"quantity": "q", "analysis": "a", "metric": "value", "note": "n"}],
                        [{"name": "a", "entry": ENTRY, "args": {"scale": 2.0}}])
    (a,) = cfg.paper.analyses
    CALLS.clear()
    first, ran = run_analysis(a, tmp_path)
    assert ran and first["metrics"] == {"value": 6.0, "per_step": [2.0, 4.0, 6.0]}  # only the declared values
    again, ran = run_analysis(a, tmp_path)
    assert not ran and again == first and len(CALLS) == 1
    _, ran = run_analysis(dataclasses.replace(a, args={"scale": 3.0}), tmp_path)
    assert ran and len(CALLS) == 2
    assert json.loads((tmp_path / "analyses" / "a.json").read_text())["metrics"]["value"] == 9.0
    _, ran = run_analysis(dataclasses.replace(a, args={"scale": 3.0}), tmp_path, force=True)
    assert ran and len(CALLS) == 3


def test_an_analysis_that_omits_a_declared_value_is_an_error(tmp_path):
    cfg = walker_config([{"quantity": "q", "analysis": "a", "metric": "value", "note": "n"}],
                        [{"name": "a", "entry": ENTRY, "args": {"scale": 1.0}}])
    (a,) = cfg.paper.analyses
    with pytest.raises(ConfigError, match=r"returned no \['missing'\]"):
        run_analysis(dataclasses.replace(a, outputs=("value", "missing")), tmp_path)


ANALYSIS_ONLY = f"""
paper:
  title: Tiny {{name}}
  source: none
  kind: simulation
{{opt_in}}  analyses:
    - {{{{name: a, entry: "{ENTRY}", args: {{{{scale: 1.5, steps: 2}}}}, label: tiny analysis}}}}
  rows:
    - quantity: value
      analysis: a
      metric: value
      paper: 3.0
      acceptance: {{{{op: "<", value: 4}}}}
      note: The analysis gives scale x steps.
    - quantity: last step
      analysis: a
      metric: per_step
      index: -1
      note: The last element.
"""


def test_opt_in_configs_run_only_when_named_and_analysis_only_configs_report(tmp_path, capsys):
    configs = tmp_path / "configs" / "reproduce"
    configs.mkdir(parents=True)
    for name, opt_in in (("quick", ""), ("long", "  opt_in: true\n")):
        (configs / f"{name}.yaml").write_text(f"name: {name}\n"
                                              + ANALYSIS_ONLY.format(name=name, opt_in=opt_in))
    out = tmp_path / "out"
    argv = ["reproduce", "--configs", str(configs), "--out", str(out), "--no-progress", "--no-plots"]
    CALLS.clear()
    assert main(argv) == 0
    assert "quick: 1 runs (1 simulated, 0 reused)" in capsys.readouterr().out
    assert len(CALLS) == 1  # the opt-in config did not run
    report = (out / "REPRODUCTION.md").read_text()
    long, quick = report.split("## Tiny long")[1].split("## Tiny quick")  # by name: long first
    assert "| 1 | value | tiny analysis | – | 3 | simulation | 3.00 | 0 |" in quick
    assert "| 2 | last step | tiny analysis | – | – | – | 3.00 | – |" in quick  # [1.5, 3.0][-1]
    assert "- PASS: value (tiny analysis) < 4.00" in quick
    assert "Opt-in: `fes-gym reproduce` runs it only when named" in long and "have no results yet" in long
    assert "(opt-in) |" in report
    assert main(argv + ["--only", "long"]) == 0
    assert len(CALLS) == 2 and "have no results yet" not in (out / "REPRODUCTION.md").read_text()
    assert main(argv) == 0 and len(CALLS) == 2  # both stored now: reused, the opt-in one shown from its file


def test_a_config_without_sweeps_needs_analyses_for_its_rows(tmp_path):
    path = tmp_path / "empty.yaml"
    path.write_text("name: empty\npaper: {title: t, source: s, kind: simulation, "
                    "rows: [{quantity: q, analysis: a, metric: value, note: n}]}\n")
    with pytest.raises(ConfigError, match="analysis must name an analysis of the section"):
        load_reproduction(path)
    path.write_text("name: empty\npaper: {title: t, source: s, kind: simulation, "
                    "rows: [{quantity: q, sweeps: s, policy: p, metric: rmse_deg, note: n}]}\n")
    with pytest.raises(ConfigError, match="sweeps must be one or more sweep names of"):
        load_reproduction(path)
    with pytest.raises(ConfigError, match="sweeps must be a non-empty list"):  # plain experiment configs still need them
        config_from_mapping({"name": "x", "sweeps": []})


# --- the acceptance claims, from actual runs ---------------------------------------------------------
def run_sweeps(part, config, sweeps, labels, out):
    cfg = load_reproduction(CONFIGS / part / f"{config}.yaml")
    chosen = tuple(dataclasses.replace(sw, policies=tuple(p for p in sw.policies if p.label in labels))
                   for sw in cfg.sweeps if sw.name in sweeps)
    res = run_experiment(dataclasses.replace(cfg, sweeps=chosen), out, progress=False, plots=False, log=quiet)
    assert not res.failed
    return cfg, res.records


@pytest.mark.slow
def test_the_switching_ilc_walks_100_s_switches_and_lowers_its_output_rms(tmp_path):
    cfg, records = run_sweeps("molazadeh2020", "walker_ch2_ch3_switching", ["ilc"], ["switching ILC-VC"], tmp_path)
    (rec,) = records
    m = rec["metrics"]
    assert not m["terminated"] and m["episode_time_s"] >= 99.99
    assert len(m["switch_times_s"]) >= 2  # to the motor as fatigue falls, back to FES as it recovers
    assert m["output_rms_per_step_rad"][-1] < m["output_rms_per_step_rad"][0]


@pytest.mark.slow
def test_rnnilsc_improves_knee_and_hip_rmse_by_half_on_s1_over_four_iterations(tmp_path):
    cfg = load_reproduction(CONFIGS / "molazadeh2020" / "sts_ch4_rnnilsc.yaml")
    (sw,) = cfg.sweeps
    one = dataclasses.replace(cfg, sweeps=(dataclasses.replace(sw, subjects=("molazadeh2020/S1",)),))
    res = run_experiment(one, tmp_path, progress=False, plots=False, log=quiet)
    (rec,) = res.records
    assert len(rec["metrics"]["knee_rmse_per_trial_deg"]) == 4
    assert rec["metrics"]["knee_improvement_pct"] >= 50 and rec["metrics"]["hip_improvement_pct"] >= 50


@pytest.mark.slow
def test_the_zero_dynamics_analysis_finds_the_stable_fixed_point_and_returns_to_it(tmp_path):
    cfg = load_reproduction(CONFIGS / "molazadeh2020" / "walker_ch2_ch3_switching.yaml")
    (a,) = cfg.paper.analyses
    record, _ = run_analysis(a, tmp_path)
    v = record["metrics"]
    assert v["fixed_point_mps"] == pytest.approx(1.037, abs=1e-3) and abs(v["eigenvalue"]) < 1.0
    assert abs(v["return_mps"] - v["fixed_point_mps"]) < abs(1.1 - v["fixed_point_mps"])
    assert v["defined_from_mps"] < v["fixed_point_mps"] < v["defined_to_mps"]


@pytest.mark.slow
def test_the_three_step_gait_optimization_saves_energy_with_hybrid_actuation(tmp_path):
    cfg = load_reproduction(CONFIGS / "kirsch2016_gait" / "gait_ch7_table71.yaml")
    values = {a.name: run_analysis(a, tmp_path)[0]["metrics"] for a in cfg.paper.analyses if a.name != "fes"}
    assert values["motor"]["converged_steps"] == 3
    assert values["hybrid"]["mean_energy_J"] < values["motor"]["mean_energy_J"]
    assert math.isfinite(values["hybrid"]["first_energy_J"]) and values["hybrid"]["converged_steps"] >= 2
