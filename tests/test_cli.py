"""The ``fes-gym`` command line: list, evaluate, benchmark, and clear errors."""

import csv
import json
import subprocess
import sys

import pytest

import baselines
from fes_gym.cli import main

HYBRID = "fes_gym/KneeHybrid-v0"


def test_list_prints_every_registry(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    for section in ("envs:", "subjects:", "tasks:", "policies:", "metrics:"):
        assert section in out
    for name in ("fes_gym/KneeFES-v0", HYBRID, "kirsch2016/P1", "kirsch2016/SCI-ch5", "ch4_step", "ch6_step",
                 "zero", "motor_only", "nmpc", "rmse_deg", "time_to_failure_s"):
        assert name in out


def test_list_one_section(capsys):
    assert main(["list", "tasks"]) == 0
    out = capsys.readouterr().out
    assert "ch5_sinusoid" in out and "(hybrid only)" in out and "rmse_deg" not in out
    assert main(["list", "taks"]) == 2
    assert "unknown section(s) ['taks']; allowed: ['envs'" in capsys.readouterr().err


def test_console_script_module_runs_in_a_subprocess():
    proc = subprocess.run([sys.executable, "-m", "fes_gym.cli", "list", "envs"], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 0 and "fes_gym/KneeHybrid-v0" in proc.stdout


def test_evaluate_from_flags_writes_the_report(tmp_path, capsys):
    out = tmp_path / "ev"
    argv = ["evaluate", "--env", HYBRID, "--policy", "zero", "{name: motor_only, config: {kp: 80}, label: mPD}",
            "--subject", "kirsch2016/SCI", "--task", "ch6_step", "--seeds", "0", "1",
            "--model-subject", "same", "kirsch2016/P2", "--env-kwarg", "duration=1.5", "fatigue=false",
            "--ss-window", "1", "1.5", "--failure-hold-s", "0.5", "--out", str(out), "--no-progress", "--no-plots"]
    assert main(argv) == 0
    printed = capsys.readouterr().out
    assert f"report: {out / 'summary.md'}" in printed and "| mPD | 2 |" in printed
    rows = list(csv.DictReader((out / "results.csv").open()))
    assert len(rows) == 2 + 4  # zero x 2 seeds, mPD x 2 model subjects x 2 seeds
    assert {r["model_subject"] for r in rows if r["policy"] == "mPD"} == {"", "kirsch2016/P2"}
    assert {r["failure_hold_s"] for r in rows} == {"0.5"} and {r["ss_window_start_s"] for r in rows} == {"1.0"}
    spec = json.loads((out / "results.json").read_text())["runs"][0]["spec"]
    assert spec["env_kwargs"] == {"duration": 1.5, "fatigue": False}
    # Rerun: everything is reused.
    assert main(argv) == 0
    assert "0 runs simulated, 6 reused" in capsys.readouterr().out


def test_evaluate_from_a_config_file(tmp_path, capsys):
    cfg = tmp_path / "exp.yaml"
    cfg.write_text(f"""
name: tiny
sweeps:
  - envs: {HYBRID}
    subjects: kirsch2016/SCI
    tasks: ch6_step
    policies: [motor_only]
    env_kwargs: {{duration: 1.0}}
    ss_window: [0.5, 1.0]
""")
    assert main(["evaluate", "--config", str(cfg), "--out", str(tmp_path / "o"), "--no-progress"]) == 0
    assert (tmp_path / "o" / "summary.md").is_file() and list((tmp_path / "o" / "plots").glob("*.png"))


@pytest.mark.parametrize("argv, message", [
    (["evaluate", "--env", HYBRID, "--policy", "nope"], "unknown policy 'nope'"),
    (["evaluate", "--env", "Knee-v0", "--policy", "zero"], "unknown env 'Knee-v0'; registered envs"),
    (["evaluate", "--env", HYBRID, "--policy", "zero", "--task", "ch9"], "unknown task 'ch9'"),
    (["evaluate", "--env", HYBRID, "--policy", "zero", "--metrics", "rms"], "unknown metric(s) ['rms']"),
    (["evaluate", "--env", HYBRID, "--policy", "zero", "--env-kwarg", "duration"], "expects KEY=VALUE"),
    (["evaluate", "--policy", "zero"], "at least --env and --policy"),
    (["evaluate", "--config", "x.yaml", "--env", HYBRID], "drop ['--env']"),
    (["evaluate", "--config", "missing.yaml"], "config file missing.yaml does not exist"),
])
def test_bad_arguments_exit_2_with_a_clear_message(argv, message, capsys, tmp_path):
    assert main(argv + ["--out", str(tmp_path), "--no-progress"]) == 2
    assert message in capsys.readouterr().err


def test_benchmark_prints_its_folder_and_skips_unwritten_controllers(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(baselines.POLICIES, "not_written", "baselines.not_written_yet:Controller")
    cfg = tmp_path / "bench.yaml"
    cfg.write_text(f"""
name: bench
sweeps:
  - name: hybrid
    envs: {HYBRID}
    subjects: kirsch2016/SCI
    tasks: ch6_step
    policies: [zero, motor_only, not_written]
    env_kwargs: {{duration: 3.0}}
    quick: {{env_kwargs: {{duration: 1.0}}, ss_window: [0.5, 1.0]}}
""")
    out = tmp_path / "b"
    assert main(["benchmark", "--config", str(cfg), "--out", str(out), "--quick", "--no-progress"]) == 0
    printed = capsys.readouterr()
    assert f"results in {out}" in printed.out and "skipped not_written" in printed.out
    assert "not importable" in printed.err
    rows = list(csv.DictReader((out / "results.csv").open()))
    assert {r["policy"] for r in rows} == {"zero", "motor_only"}
    assert {r["ss_window_end_s"] for r in rows} == {"1.0"}  # the quick overrides applied
    summary = (out / "summary.md").read_text()
    assert "skipped `not_written`" in summary and "![ch6_step__kirsch2016-SCI]" in summary
