"""The Cousin (2019) part of ``fes-gym reproduce``: the cycling reproduce configs, the report's second
part, and (slow) the acceptance claims from actual runs.

The fast tests validate and plan every config in ``configs/reproduce/cousin2019`` and render a
synthetic two-part report; the ``slow`` tests run each config and check every acceptance claim of
its ``paper`` section on the results.
"""

from pathlib import Path

import numpy as np
import pytest

from fes_gym.errors import ConfigError
from fes_gym.evaluation import config_from_mapping, load_config, plan, policies, run_experiment
from fes_gym.evaluation.metrics import env_metric_kind
from fes_gym.evaluation.reproduce import (
    PARTS,
    ExperimentReport,
    check_acceptance,
    load_reproduction,
    render_reproduction,
    reproduction_configs,
    subject_means,
)
from fes_gym.subjects import load_subject
from fes_gym.tasks import list_cycle_tasks

REPO = Path(__file__).resolve().parents[1]
CONFIGS = REPO / "configs" / "reproduce"
COUSIN = CONFIGS / "cousin2019"
EXPECTED = {"cycle_ch3_cadence_power", "cycle_ch4_admittance_damping", "cycle_ch5_split_adaptive",
            "cycle_ch6_neuroadaptive"}


def quiet(msg):
    """Log sink."""


@pytest.fixture(autouse=True)
def no_prefix_providers(monkeypatch):
    """The reproduce configs use registered controllers only; keep the agents package out."""
    monkeypatch.setattr(policies, "PREFIX_PROVIDERS", [])


# --- the configs --------------------------------------------------------------------------------------
def test_the_cousin_configs_are_the_second_part_and_names_are_unique_across_parts():
    parts = reproduction_configs(CONFIGS)
    cousin = {name for name, (part, _) in parts.items() if part == "cousin2019"}
    assert cousin == EXPECTED
    assert {f.stem for f in CONFIGS.glob("*.yaml")} == {n for n, (p, _) in parts.items() if p == "kirsch2016"}
    assert [p.key for p in PARTS][:2] == ["kirsch2016", "cousin2019"]  # the MuJoCo plants' parts follow


def test_every_cousin_config_validates_and_plans_cycle_runs_with_known_controllers():
    for name in sorted(EXPECTED):
        cfg = load_reproduction(COUSIN / f"{name}.yaml")
        assert cfg.name == name and cfg.paper is not None and cfg.paper.kind == "experiment"
        for sw in cfg.sweeps:
            assert all(env_metric_kind(e) in ("cycle", "split_cycle") for e in sw.envs), (name, sw.name)
            assert all(load_subject(s).plant == "cycle" for s in sw.subjects), (name, sw.name)
            assert all(isinstance(t, dict) or t in list_cycle_tasks() for t in sw.tasks), (name, sw.name)
        the_plan = plan(cfg, log=quiet)
        the_plan.envs.close()
        assert the_plan.runs and not the_plan.skipped, (name, the_plan.skipped)  # every controller is in
        assert all(r.metric_kind in ("cycle", "split_cycle") for r in the_plan.runs)
        for row in cfg.paper.rows:
            assert row.note and (row.ratio is not None or row.sweeps)
        assert any(row.acceptance is not None for row in cfg.paper.rows), name


def test_the_cycle_benchmark_config_is_valid_and_its_quick_form_shortens_every_sweep(monkeypatch):
    monkeypatch.setattr(policies, "PREFIX_PROVIDERS", ["agents.policy:register_with_harness"])  # ships a PPO agent
    cfg = load_config(REPO / "configs" / "benchmark_cycle.yaml")
    the_plan = plan(cfg, log=quiet)
    the_plan.envs.close()
    assert the_plan.runs and not the_plan.skipped
    quick = cfg.quick()
    assert all(sw.env_kwargs.get("duration", 1e9) <= 60 for sw in quick.sweeps)


def test_the_committed_report_has_the_cousin_part_with_a_section_for_every_config():
    text = (REPO / "REPRODUCTION.md").read_text()
    knee, sep, cousin = text.partition("\n# Cousin (2019), ch. 3-6, on the fes-gym FES cycle\n")
    assert sep, "REPRODUCTION.md has no Cousin part: run `fes-gym reproduce --only cycle_...`"
    assert knee.startswith("# Reproduction of Kirsch (2016)")
    cousin = cousin.partition("\n# Molazadeh (2020)")[0]  # the parts after it have their own tests
    for name in EXPECTED:
        title = load_reproduction(COUSIN / f"{name}.yaml").paper.title
        assert f"## {title}" in cousin and f"## {title}" not in knee, name
        assert "planned run(s) have no results yet" not in cousin


# --- the generator: a second part ----------------------------------------------------------------------
CYCLE = "fes_gym/Cycle-v0"


def cycle_config(claim=None):
    row = {"quantity": "Cadence error std (RPM)", "sweeps": "s", "policy": "A", "metric": "cadence_error_std_rpm",
           "paper": {"cousin2019/AB": 1.03}, "ref": "Table 3-2", "note": "Ripple."}
    if claim:
        row["acceptance"] = claim
    mean_row = {"quantity": "Mean cadence error (RPM)", "sweeps": "s", "policy": "A",
                "metric": "cadence_error_mean_rpm", "paper": 0.01, "acceptance": {"op": "abs<", "value": 0.1},
                "note": "Near zero."}
    return config_from_mapping({
        "name": "cyc", "sweeps": [{"name": "s", "envs": CYCLE, "subjects": "cousin2019/AB", "tasks": "cycle_power",
                                   "policies": [{"name": "zero", "label": "A"}]}],
        "paper": {"title": "Cycle experiment", "source": "seed 001", "kind": "experiment",
                  "rows": [row, mean_row]}})


def knee_config():
    return config_from_mapping({
        "name": "knee", "sweeps": [{"name": "k", "envs": "fes_gym/KneeFES-v0", "subjects": "kirsch2016/P1",
                                    "policies": [{"name": "zero", "label": "Z"}]}],
        "paper": {"title": "Knee experiment", "source": "seed 000", "kind": "simulation",
                  "rows": [{"quantity": "RMSE", "sweeps": "k", "policy": "Z", "metric": "rmse_deg", "note": "n"}]}})


def cycle_record(std, mean, seed=0):
    return {"run_id": f"cyc-{seed}", "spec": {"sweep": "s", "env": CYCLE, "policy": {"label": "A"}, "seed": seed},
            "subject": "cousin2019/AB", "model_subject": None,
            "metrics": {"cadence_error_std_rpm": std, "cadence_error_mean_rpm": mean},
            "metric_params": {"ss_window": [20.0, 180.0]}, "wall_s": 30.0}


def test_the_report_renders_the_cousin_part_after_an_unchanged_knee_part():
    knee = ExperimentReport(name="knee", config=knee_config(), records=[])
    cyc = ExperimentReport(name="cyc", config=cycle_config({"op": "<", "value": 3}),
                           records=[cycle_record(2.4, -0.002), cycle_record(2.6, 0.004, seed=1)], part="cousin2019")
    alone = render_reproduction([knee])
    both = render_reproduction([knee, cyc])
    assert both.startswith(alone)  # the knee part does not change when the second part is added
    second = both[len(alone):]
    assert second.startswith("\n# Cousin (2019), ch. 3-6, on the fes-gym FES cycle")
    assert "from `configs/reproduce/cousin2019/*.yaml`" in second
    assert "Acceptance claims: 2 of 2 pass." in second and "Acceptance claims: 0 of 0 pass." in alone
    lines = second.splitlines()
    assert "| 1 | Cadence error std (RPM) | A | cousin2019/AB | 1.03 | experiment, Table 3-2 | 2.50 ± 0.141 | +1.47 |" in lines
    assert "- PASS: Mean cadence error (RPM) (A) |value| < 0.100 on cousin2019/AB: cousin2019/AB 0.00100" in second
    # a cycle-only report has no knee part
    assert render_reproduction([cyc]).startswith("# Cousin (2019)")


def test_abs_acceptance_fails_on_a_large_mean_of_either_sign():
    cfg = cycle_config()
    row = cfg.paper.rows[1]
    for mean, ok in ((0.05, True), (-0.05, True), (-0.3, False), (0.3, False)):
        means = subject_means(row, {}, [cycle_record(1.0, mean)], {})
        assert check_acceptance(row, means)[0] is ok, mean


def test_rows_with_a_metric_of_another_plant_are_rejected():
    with pytest.raises(ConfigError, match="metric 'rmse_deg' does not apply to env 'fes_gym/Cycle-v0'"):
        config_from_mapping({
            "name": "x", "sweeps": [{"name": "s", "envs": CYCLE, "policies": ["zero"]}],
            "paper": {"title": "t", "source": "s", "kind": "experiment",
                      "rows": [{"quantity": "q", "sweeps": "s", "policy": "zero", "metric": "rmse_deg", "note": "n"}]}})


def test_duplicate_experiment_names_across_parts_are_rejected(tmp_path):
    (tmp_path / "cousin2019").mkdir()
    for path in (tmp_path / "a.yaml", tmp_path / "cousin2019" / "a.yaml"):
        path.write_text("name: a\n")
    with pytest.raises(ConfigError, match="experiment name 'a' is used by"):
        reproduction_configs(tmp_path)


# --- the acceptance claims, from actual runs ---------------------------------------------------------------
@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_every_acceptance_claim_of_the_config_holds(name, tmp_path):
    """Runs the whole config (1-4 min each on one core) and checks each claim of its paper section."""
    cfg = load_reproduction(COUSIN / f"{name}.yaml")
    res = run_experiment(cfg, tmp_path, progress=False, plots=False, log=quiet)
    assert not res.failed and not res.skipped
    report = ExperimentReport(name=name, config=cfg, records=res.records, part="cousin2019")
    checks = report.acceptance()
    assert checks
    failed = [(row.quantity, text) for row, ok, text in checks if ok is not True]
    assert not failed, failed
    for rec in res.records:  # the controllers never stall the crank or leave the safe cadence band
        assert not rec["metrics"]["terminated"] and rec["metrics"]["cadence_mean_rpm"] > 35.0, rec["run_id"]
        assert np.isfinite(rec["metrics"]["motor_energy_J"])
