"""Sweeps in local worker processes and on a real local Ray cluster (2 CPUs, started once here):
the same per-run results as the serial path, resume after the driver dies, retry after a worker dies.

The kill tests and the training sweeps are ``slow``: ``pytest -m slow tests/test_sweeps.py``.
"""

from __future__ import annotations

import csv
import json
import logging
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from fes_gym.cli import main
from fes_gym.errors import ConfigError
from fes_gym.evaluation import run_experiment, single_sweep_config
from fes_gym.evaluation.executors import ProcessExecutor, RayExecutor, make_executor

ROOT = Path(__file__).resolve().parents[1]
KNEE, HYBRID = "fes_gym/KneeFES-v0", "fes_gym/KneeHybrid-v0"
# Timings differ between any two executions, serial ones too; everything else must be identical.
TIMING_METRICS = ("act_ms_median", "act_ms_p95", "solve_ms_median", "solve_ms_p95")
TIMING_TRACES = ("act_ms", "solve_ms")


@pytest.fixture(scope="module")
def cluster():
    """A local Ray cluster with 2 CPUs; yields its address (for drivers in subprocesses)."""
    ray = pytest.importorskip("ray", reason="the distributed extra: pip install 'fes-gym[distributed]'")
    ray.init(num_cpus=2, include_dashboard=False, logging_level=logging.WARNING)
    yield ray.get_runtime_context().gcs_address
    ray.shutdown()


@pytest.fixture(scope="module")
def workers():
    """Two local worker processes, shared by the tests (each compiles the env kernels once)."""
    with ProcessExecutor(2) as executor:
        yield executor


@pytest.fixture(scope="module")
def on_ray(cluster):
    with RayExecutor() as executor:
        yield executor


def sweep(n_seeds: int = 32, duration_s: float = 1.0, policies=("pd", "pid")):
    return single_sweep_config(KNEE, list(policies), seeds=list(range(n_seeds)),
                               env_kwargs={"duration": duration_s}, ss_window=(0.0, duration_s), name="sweep")


def per_run(out: Path) -> dict[str, tuple[dict, dict[str, np.ndarray]]]:
    """run id -> (metrics.json, trajectory) without the timings."""
    runs = {}
    for run in sorted((out / "runs").iterdir()):
        record = json.loads((run / "metrics.json").read_text())
        record.pop("wall_s")
        for key in TIMING_METRICS:
            record["metrics"].pop(key, None)
        with np.load(run / "trajectory.npz") as data:
            traj = {k: data[k] for k in data.files if k not in TIMING_TRACES}
        runs[run.name] = (record, traj)
    return runs


def assert_same_runs(a: Path, b: Path) -> None:
    ra, rb = per_run(a), per_run(b)
    assert list(ra) == list(rb)
    for run_id, (rec, traj) in ra.items():
        assert rb[run_id][0] == rec, run_id
        assert list(rb[run_id][1]) == list(traj)
        for key, value in traj.items():
            assert np.array_equal(rb[run_id][1][key], value, equal_nan=value.dtype.kind == "f"), (run_id, key)
    order = [[r["run_id"] for r in json.loads((d / "results.json").read_text())["runs"]] for d in (a, b)]
    assert order[0] == order[1]  # results.json lists the runs in plan order on every executor
    rows = [[{k: v for k, v in row.items() if k not in TIMING_METRICS} for row in csv.DictReader((d / "results.csv").open())]
            for d in (a, b)]
    assert rows[0] == rows[1]


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    """The 64-run sweep on the serial path (the reference)."""
    out = tmp_path_factory.mktemp("serial")
    res = run_experiment(sweep(), out, progress=False, plots=False)
    assert len(res.ran) == 64
    return out


def test_workers_2_give_the_serial_results(serial, tmp_path, workers):
    res = run_experiment(sweep(), tmp_path, progress=False, plots=False, executor=workers)
    assert len(res.ran) == 64 and not res.reused and not res.failed
    assert_same_runs(serial, tmp_path)


def test_ray_gives_the_serial_results_and_resumes(serial, tmp_path, on_ray):
    res = run_experiment(sweep(), tmp_path, progress=False, plots=False, executor=on_ray)
    assert len(res.ran) == 64 and not res.failed
    assert_same_runs(serial, tmp_path)
    # A run missing and one half-written (only its trajectory, and a stray temp file) run again.
    runs = sorted((tmp_path / "runs").iterdir())
    for f in runs[3].iterdir():
        f.unlink()
    runs[3].rmdir()
    (runs[40] / "metrics.json").rename(runs[40] / ".metrics.json.x.tmp")
    res = run_experiment(sweep(), tmp_path, progress=False, plots=False, executor=on_ray)
    assert res.ran == [runs[3].name, runs[40].name] and len(res.reused) == 62
    (runs[40] / ".metrics.json.x.tmp").unlink()
    assert_same_runs(serial, tmp_path)


BROKEN = {"name": "pd", "config": {"kp": -1.0}, "label": "broken"}  # refused when the run builds it


@pytest.mark.parametrize("kind", ["workers", "ray"])
def test_a_run_that_raises_is_recorded_or_raised_as_on_the_serial_path(kind, tmp_path, request):
    cfg = sweep(n_seeds=2, policies=("pd", BROKEN))
    ref = run_experiment(cfg, tmp_path / "serial", progress=False, plots=False, keep_going=True)
    with pytest.raises(Exception, match="kp must be a number") as serial_error:
        run_experiment(cfg, tmp_path / "serial-stop", progress=False, plots=False)
    executor = request.getfixturevalue("workers" if kind == "workers" else "on_ray")
    res = run_experiment(cfg, tmp_path / kind, progress=False, plots=False, keep_going=True, executor=executor)
    assert len(ref.failed) == 2 and res.ran == ref.ran
    assert [(f["run_id"], f["error"]) for f in res.failed] == [(f["run_id"], f["error"]) for f in ref.failed]
    with pytest.raises(type(serial_error.value), match="kp must be a number"):
        run_experiment(cfg, tmp_path / f"{kind}-stop", progress=False, plots=False, executor=executor)


def test_executor_options_are_checked(tmp_path, capsys):
    assert make_executor("local", 1) is None
    assert isinstance(make_executor("local", 3), ProcessExecutor)
    with pytest.raises(ConfigError, match=r"executor must be one of \['local', 'ray'\]"):
        make_executor("dask")
    with pytest.raises(ConfigError, match=r"workers must be an integer in \[1, inf\)"):
        make_executor("local", 0)
    with pytest.raises(ConfigError, match="--address names a Ray cluster"):
        make_executor("local", 2, "auto")
    with pytest.raises(ConfigError, match="--workers is for --executor local"):
        make_executor("ray", 2)
    argv = ["evaluate", "--env", KNEE, "--policy", "pd", "--out", str(tmp_path), "--no-progress", "--no-plots"]
    assert main([*argv, "--workers", "0"]) == 2
    assert "workers must be an integer" in capsys.readouterr().err
    assert main([*argv, "--executor", "ray", "--address", "127.0.0.1:9"]) == 2
    assert "--address: no Ray cluster at '127.0.0.1:9'" in capsys.readouterr().err


# --- interruptions -----------------------------------------------------------------------------
def _env() -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}


def _wait_for(condition, proc: subprocess.Popen | None = None, tries: int = 6000, step_s: float = 0.05) -> None:
    """Poll ``condition`` (files appearing), at most ``tries`` times; fail if ``proc`` ends first."""
    for _ in range(tries):
        if condition():
            return
        if proc is not None and proc.poll() is not None:
            pytest.fail(f"the driver ended (status {proc.returncode}) before the condition held:\n"
                        f"{proc.stderr.read() if proc.stderr else ''}")
        time.sleep(step_s)
    pytest.fail("condition never held")


def _finished(out: Path) -> list[str]:
    return sorted(p.parent.name for p in (out / "runs").glob("*/metrics.json"))


def _kill(proc: subprocess.Popen) -> None:
    os.killpg(proc.pid, signal.SIGKILL)  # the driver's session: it and the processes it started
    proc.wait()


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["workers", "ray"])
def test_a_sweep_resumes_after_its_driver_is_killed(kind, tmp_path, request):
    cfg = tmp_path / "sweep.yaml"
    cfg.write_text(yaml.safe_dump(sweep(n_seeds=12, duration_s=20.0).to_dict()))
    ref = run_experiment(cfg, tmp_path / "serial", progress=False, plots=False)
    if kind == "ray":
        where = ["--executor", "ray", "--address", request.getfixturevalue("cluster")]
    else:
        where = ["--workers", "2"]
    out = tmp_path / kind
    argv = [sys.executable, "-m", "fes_gym.cli", "evaluate", "--config", str(cfg), "--out", str(out),
            "--no-progress", "--no-plots", *where]
    proc = subprocess.Popen(argv, env=_env(), cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, start_new_session=True)
    _wait_for(lambda: (out / "runs").is_dir() and len(_finished(out)) >= 3, proc)
    _kill(proc)
    done = _finished(out)
    assert 3 <= len(done) < 24 and not (out / "results.json").exists()
    rerun = subprocess.run(argv, env=_env(), cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert rerun.returncode == 0, rerun.stderr
    assert f"{24 - len(done)} runs simulated, {len(done)} reused" in rerun.stdout
    runs = [r["run_id"] for r in json.loads((out / "results.json").read_text())["runs"]]
    assert runs == ref.ran and len(set(runs)) == 24
    assert not [p for p in out.rglob("*") if p.name.endswith(".tmp")]
    assert_same_runs(tmp_path / "serial", out)


def _descendants(root: int) -> set[int]:
    parent = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                stat = Path(f"/proc/{entry}/stat").read_text()
            except OSError:
                continue
            parent[int(entry)] = int(stat.rsplit(")", 1)[1].split()[1])
    found, frontier = set(), {root}
    while frontier:
        frontier = {pid for pid, ppid in parent.items() if ppid in frontier} - found
        found |= frontier
    return found


def _running_tasks(name: bytes) -> list[int]:
    """Pids of this cluster's workers whose title says they execute the task ``name``."""
    pids = []
    for pid in _descendants(os.getpid()):
        try:
            if Path(f"/proc/{pid}/cmdline").read_bytes().startswith(b"ray::" + name + b"\0"):
                pids.append(pid)
        except OSError:
            continue
    return pids


@pytest.mark.slow
def test_a_run_whose_ray_worker_is_killed_is_retried(tmp_path, cluster):
    cfg = sweep(n_seeds=4, duration_s=30.0)
    ref = run_experiment(cfg, tmp_path / "serial", progress=False, plots=False)
    outcome: dict = {}

    def drive() -> None:
        with RayExecutor() as executor:
            outcome["result"] = run_experiment(cfg, tmp_path / "ray", progress=False, plots=False, executor=executor)

    driver = threading.Thread(target=drive)
    driver.start()
    victims: list[int] = []

    def running() -> bool:
        victims[:] = _running_tasks(b"simulate_in_worker")
        return bool(victims)

    _wait_for(running)
    os.kill(victims[0], signal.SIGKILL)
    killed_before = len(_finished(tmp_path / "ray")) if (tmp_path / "ray" / "runs").is_dir() else 0
    driver.join(timeout=600)
    res = outcome["result"]
    assert killed_before < 8 and len(res.ran) == 8 and not res.failed
    assert victims[0] not in _descendants(os.getpid())
    assert_same_runs(tmp_path / "serial", tmp_path / "ray")
    assert res.ran == ref.ran


# --- training -----------------------------------------------------------------------------------
TINY = {"env_id": HYBRID, "algo": "ppo", "n_timesteps": 128, "n_envs": 2, "n_steps": 64, "batch_size": 64,
        "n_epochs": 1, "env_kwargs": {"duration": 1.0}, "policy_kwargs": {"net_arch": [16]}}


def _tiny_config(tmp_path: Path) -> Path:
    path = tmp_path / "tiny.yaml"
    path.write_text(yaml.safe_dump(TINY))
    return path


@pytest.mark.slow
def test_a_training_seed_sweep_on_ray_resumes_after_its_driver_is_killed(tmp_path, cluster):
    import torch

    from agents.policy import TrainedPolicy

    out = tmp_path / "sweep"
    argv = [sys.executable, "-m", "fes_gym.cli", "train-sweep", "--config", str(_tiny_config(tmp_path)),
            "--seeds", "0", "1", "2", "--out", str(out), "--executor", "ray", "--address", cluster]
    proc = subprocess.Popen(argv, env=_env(), cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, start_new_session=True)
    _wait_for(lambda: (out / "tiny-seed0").is_dir() or (out / "tiny-seed1").is_dir(), proc)
    _kill(proc)
    done = sorted(p.name for p in out.iterdir() if not p.name.endswith(".partial"))
    assert 1 <= len(done) < 3
    rerun = subprocess.run(argv, env=_env(), cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert rerun.returncode == 0, rerun.stderr
    assert f"{3 - len(done)} runs trained, {len(done)} finished before" in rerun.stdout
    assert sorted(p.name for p in out.iterdir()) == ["tiny-seed0", "tiny-seed1", "tiny-seed2"]
    seeds = [json.loads((out / f"tiny-seed{s}" / "train_info.json").read_text())["seed"] for s in range(3)]
    assert seeds == [0, 1, 2]
    # Each run trained from scratch at its seed: the same weights as a plain `fes-gym train`.
    from agents.cli import main as train_main

    assert train_main(["train", "--config", str(tmp_path / "tiny.yaml"), "--seed", "2", "--out",
                       str(tmp_path / "plain"), "--no-progress"]) == 0
    weights = [torch.cat([p.flatten() for p in TrainedPolicy(d).agent.policy.parameters()])
               for d in (out / "tiny-seed2", tmp_path / "plain")]
    assert torch.equal(*weights)


@pytest.mark.slow
def test_a_search_resumes_after_its_driver_is_killed(tmp_path, cluster):
    import optuna

    space = tmp_path / "space.yaml"
    space.write_text(yaml.safe_dump({"learning_rate": {"low": 1e-4, "high": 1e-2, "log": True},
                                     "n_epochs": {"low": 1, "high": 3}}))
    out = tmp_path / "search"
    argv = [sys.executable, "-m", "fes_gym.cli", "search", "--config", str(_tiny_config(tmp_path)), "--space",
            str(space), "--trials", "4", "--out", str(out), "--executor", "ray", "--address", cluster]
    proc = subprocess.Popen(argv, env=_env(), cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, start_new_session=True)
    _wait_for(lambda: any(p.name.startswith("trial_") and not p.name.endswith(".partial")
                          for p in out.glob("trial_*")), proc)
    _kill(proc)
    storage = optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(str(out / "study.journal")))
    before = optuna.load_study(study_name="search", storage=storage).get_trials()
    folders = {p.name for p in out.glob("trial_*") if not p.name.endswith(".partial")}
    assert 1 <= len(folders) < 4 and {t.state.name for t in before} <= {"COMPLETE", "RUNNING"}
    rerun = subprocess.run(argv, env=_env(), cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert rerun.returncode == 0, rerun.stderr
    after = optuna.load_study(study_name="search", storage=storage).get_trials()
    complete = [t for t in after if t.state.name == "COMPLETE"]
    assert len(complete) == 4
    for t in before:
        if f"trial_{t.number}" in folders:  # finished before the kill, recorded or not: kept, not rerun
            info = json.loads((out / f"trial_{t.number}" / "train_info.json").read_text())
            assert after[t.number].state.name == "COMPLETE"
            assert after[t.number].value == info["final_evaluation"]["mean_reward"]
        else:  # left running: failed as interrupted, and its parameters ran again in a later trial
            assert t.state.name == "RUNNING" and after[t.number].state.name == "FAIL"
            assert any(c.params == t.params for c in complete if c.number > t.number)
    assert sorted(p.name for p in out.glob("trial_*")) == sorted(f"trial_{t.number}" for t in complete)
    summary = json.loads((out / "search.json").read_text())
    assert summary["best"]["value"] == max(t.value for t in complete)


def test_sweep_and_search_inputs_are_checked(tmp_path):
    from agents.sweep import load_space, train_sweep

    assert load_space({"n_epochs": {"low": 1, "high": 3}, "gamma": {"choices": [0.9, 0.99]}}) == {
        "n_epochs": {"low": 1, "high": 3}, "gamma": {"choices": [0.9, 0.99]}}
    with pytest.raises(ConfigError, match=r"search space 'gamma': needs low < high"):
        load_space({"gamma": {"low": 0.99, "high": 0.9}})
    with pytest.raises(ConfigError, match=r"search space 'gamma': unknown key\(s\) \['min'\]; allowed: \['low', 'high', 'log', 'choices'\]"):
        load_space({"gamma": {"min": 0.9}})
    with pytest.raises(ConfigError, match="choices must be a non-empty list"):
        load_space({"n_steps": {"choices": []}})
    cfg = _tiny_config(tmp_path)
    (tmp_path / "other").mkdir()
    twin = tmp_path / "other" / "tiny.yaml"
    twin.write_text(cfg.read_text())
    with pytest.raises(ConfigError, match="file names must differ"):
        train_sweep([cfg, twin], [0], tmp_path / "out")
    # A finished folder of another config (here: another budget) is refused, not taken as done.
    done = tmp_path / "out" / "tiny-seed0"
    done.mkdir(parents=True)
    (done / "config.yaml").write_text(yaml.safe_dump({**TINY, "n_timesteps": 64, "seed": 0}))
    (done / "train_info.json").write_text("{}")
    with pytest.raises(ConfigError, match="holds a finished run of another config"):
        train_sweep([cfg], [0], tmp_path / "out")
