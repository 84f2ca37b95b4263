"""summary.md's population table and figure (median and range over the subjects a sweep ran a policy on);
the population benchmark config."""

from __future__ import annotations

from pathlib import Path

import pytest

from fes_gym.evaluation import evaluate
from fes_gym.evaluation.report import population_aggregate, population_table


def record(subject, value, *, seed=0, model="", sweep="s", label="pd", task="ch4_step", done=False):
    return {"spec": {"sweep": sweep, "env": "fes_gym/KneeFES-v0", "policy": {"label": label}, "seed": seed},
            "task": task, "subject": subject, "model_subject": model,
            "metrics": {"ss_rmse_deg": value, "terminated": done}}


def test_aggregate_is_the_median_and_range_of_the_subject_means():
    # subject means 2, 4, 9: median 4, min 2, max 9 (seed means first, then the population)
    assert population_aggregate([[1.0, 3.0], [4.0], [9.0]]) == "4.00 [2.00, 9.00]"
    assert population_aggregate([[1.0], [2.0], [3.0], [10.0]]) == "2.50 [1.00, 10.00]"  # even count
    assert population_aggregate([[1.0], [None], [3.0]]) == "2.00 [1.00, 3.00] (2/3)"
    assert population_aggregate([[None], [float("nan")]]) == "-"
    assert population_aggregate([[True], [False, True]]) == "2/3"


def test_table_has_one_row_per_policy_and_model_over_the_subjects():
    recs = [record(f"heldout/P-0{i}", float(i), model="kirsch2016/P1") for i in range(1, 6)]
    recs += [record(f"heldout/P-0{i}", 0.1 * i) for i in range(1, 6)]
    recs += [record("kirsch2016/P2", 7.0, sweep="single")]  # one subject: no population row
    lines = population_table(recs, ["ss_rmse_deg", "terminated"])
    assert lines[0] == "### ch4_step"
    assert "| sweep | env | model subject | policy | subjects | ss_rmse_deg | terminated |" in lines
    assert "| s | KneeFES-v0 | kirsch2016/P1 | pd | 5 | 3.00 [1.00, 5.00] | 0/5 |" in lines
    assert "| s | KneeFES-v0 | same | pd | 5 | 0.300 [0.100, 0.500] | 0/5 |" in lines
    assert not any("| single |" in line for line in lines)


def test_no_table_without_a_population():
    assert population_table([record("kirsch2016/P1", 1.0), record("kirsch2016/P1", 2.0, seed=1)],
                            ["ss_rmse_deg"]) == []


@pytest.mark.parametrize("subjects, present", [(["kirsch2016/P1", "kirsch2016/P2"], True), (["kirsch2016/P1"], False)])
def test_summary_has_a_population_section_when_a_sweep_has_several_subjects(tmp_path, subjects, present):
    evaluate("fes_gym/KneeFES-v0", ["zero"], tmp_path, subjects=subjects, tasks="ch4_step",
             env_kwargs={"duration": 0.5}, ss_window=[0.2, 0.5], progress=False, log=lambda msg: None)
    summary = (tmp_path / "summary.md").read_text()
    assert ("## Population" in summary) is present
    figure = tmp_path / "plots" / "population__ch4_step.png"
    assert figure.is_file() is present
    if present:
        assert "| zero | 2 |" in summary
        assert "plots/population__ch4_step.png" in summary and figure.stat().st_size > 5_000


def test_population_config_plans_every_controller_on_its_population():
    import gymnasium as gym

    from fes_gym.evaluation import load_config, plan

    cfg = load_config(Path(__file__).resolve().parents[1] / "configs" / "population.yaml")
    p = plan(cfg, log=lambda msg: None)
    assert not p.skipped
    runs = {(r.sweep, r.policy.name, r.subject_id, r.model_subject_id) for r in p.runs}
    p_like = [f"heldout/P-{i:02d}" for i in range(1, 9)]
    sci_like = [f"heldout/SCI-{i:02d}" for i in range(1, 9)]
    for subject in p_like:
        assert ("nmpc_p_population", "nmpc", subject, "kirsch2016/P1") in runs
    for subject in sci_like:
        assert ("dca_sci_population", "dca", subject, "kirsch2016/SCI") in runs
        assert ("dca_sci_population", "dca", subject, None) in runs  # the exact model (same) beside it
    assert ("switching_p1_model_on_p2", "switching_stsmc", "kirsch2016/P2", "kirsch2016/P1") in runs
    assert ("nmpc_p3_model_on_p1", "nmpc", "kirsch2016/P1", "kirsch2016/P3") in runs
    # Each controller also as its offset-free variant (issue 11), on the same runs.
    plain = [r for r in p.runs if not r.policy.config.get("offset_free")]
    offset_free = [r for r in p.runs if r.policy.config.get("offset_free") is True
                   and not r.policy.config.get("gain_estimate")]
    assert len(plain) == len(offset_free) == 54
    def key(r):
        return r.sweep, r.policy.name, r.subject_id, str(r.model_subject_id)

    assert sorted(map(key, plain)) == sorted(map(key, offset_free))
    # ... and the DCA also offset-free with the muscle-gain estimate, on the same runs.
    gain = [r for r in p.runs if r.policy.config.get("gain_estimate") is True]
    assert all(r.policy.config.get("offset_free") is True for r in gain)
    assert sorted(map(key, gain)) == sorted(key(r) for r in plain if r.sweep == "dca_sci_population")
    assert len(gain) == 16
    assert len(p.runs) == 124
    for r in p.runs:  # every planned plant integrates (the env refuses an RK4 step beyond its stability limit)
        if r.sweep.startswith("nmpc_p_population"):
            gym.make(r.env_id, subject=r.subject, task=r.task, **r.env_kwargs).close()
