"""Installed fes-gym outside the repository: the wheel carries the shipped configs and models, the
commands find them from an empty folder, and their outputs go where ``--out`` says.

The wheel tests build the wheel from a copy of the sources (``pip wheel --no-build-isolation``, no
network) and install it with ``pip install --target``; the commands then run in an empty folder
with ``PYTHONPATH`` naming only that target (the venv's site-packages provide the dependencies),
so the repository is not importable. ``pytest -m slow tests/test_packaging.py`` adds the full
``fes-gym benchmark --quick`` from the wheel (about a minute).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from fes_gym.errors import ConfigError

REPO = Path(__file__).resolve().parents[1]
SOURCES = ("setup.py", "pyproject.toml", "README.md", "fes_gym", "agents", "baselines", "configs", "models")
CODE = ("fes_gym", "agents", "baselines")
TRAIN_CONFIG = "configs/agents/sac_knee_hybrid_direct.yaml"  # a few dozen steps are seconds (no PPO rollout)

TINY_REPRODUCE = """name: tiny
seeds: [0]
sweeps:
  - name: hold
    envs: fes_gym/KneeHybrid-v0
    subjects: kirsch2016/SCI
    tasks: ch6_step
    policies: [{name: motor_only, label: motor PD}]
    env_kwargs: {duration: 3.0, fatigue: false}
    ss_window: [2.5, 3.0]
paper:
  title: Tiny
  source: none
  kind: simulation
  rows:
    - quantity: SS error (deg)
      sweeps: hold
      policy: motor PD
      metric: ss_rmse_deg
      note: Motor PD holds the step.
"""


def _files(root: Path) -> set[str]:
    """Every file below ``root`` except caches (byte code, numba), relative and POSIX."""
    return {p.relative_to(root).as_posix() for p in root.rglob("*")
            if p.is_file() and "__pycache__" not in p.parts and p.suffix not in (".pyc", ".nbi", ".nbc")}


def _run(args: list[str], cwd: Path, pythonpath: Path, timeout: float = 300) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(pythonpath)
    proc = subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    assert proc.returncode == 0, f"{args} exited {proc.returncode}:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
    return proc


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The wheel, built from a copy of the sources (the build writes build/ and *.egg-info beside them)."""
    src = tmp_path_factory.mktemp("src")
    for name in SOURCES:
        if (REPO / name).is_dir():
            shutil.copytree(REPO / name, src / name, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
        else:
            shutil.copy2(REPO / name, src / name)
    dist = tmp_path_factory.mktemp("dist")
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "--no-index",
                    "--disable-pip-version-check", "-q", "-w", str(dist), str(src)],
                   check=True, capture_output=True, timeout=300)
    (built,) = dist.glob("fes_gym-*.whl")
    return built


@pytest.fixture(scope="module")
def target(wheel: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The wheel installed into a folder of its own."""
    folder = tmp_path_factory.mktemp("target")
    subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "--no-index", "--disable-pip-version-check",
                    "-q", "--target", str(folder), str(wheel)], check=True, capture_output=True, timeout=300)
    return folder


def test_the_wheel_holds_the_code_and_every_shipped_config_and_model(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    code = {f"{pkg}/{p}" for pkg in CODE for p in _files(REPO / pkg) if p.endswith((".py", ".yaml", "py.typed"))}
    assert code <= names, sorted(code - names)[:10]
    for folder in ("configs", "models"):
        shipped = {f"fes_gym/shipped/{folder}/{p}" for p in _files(REPO / folder)}
        assert shipped and shipped <= names, sorted(shipped - names)[:10]
    assert "fes_gym/shipped/models/ppo_knee_hybrid_allocation/model.zip" in names
    assert not any(n.startswith(("configs/", "models/", "tests/")) for n in names)  # nothing at the top level


def test_the_installed_package_resolves_shipped_configs_and_models_inside_itself(target, tmp_path):
    snippet = """
import json
import agents, baselines, fes_gym
from agents.cli import config_path
from pathlib import Path
from fes_gym.evaluation import load_config
from fes_gym.evaluation.config_paths import shipped_root
from fes_gym.evaluation.reproduce_configs import default_reproduce_dir
from fes_gym.evaluation.runner import default_benchmark_config
cfg = load_config(default_benchmark_config())
policies = [p.name for s in cfg.sweeps for p in s.policies if ":" in p.name]
print(json.dumps({"modules": [m.__file__ for m in (fes_gym, agents, baselines)], "root": str(shipped_root()),
                  "benchmark": str(default_benchmark_config().resolve()), "reproduce": str(default_reproduce_dir()),
                  "train": str(config_path(Path(TRAIN_CONFIG))),
                  "models": [str((Path.cwd() / p.partition(":")[2]).resolve()) for p in policies]}))
"""
    out = json.loads(_run([sys.executable, "-c", f"TRAIN_CONFIG = {TRAIN_CONFIG!r}\n{snippet}"], tmp_path, target).stdout)
    inside = target.resolve()
    assert all(Path(m).resolve().is_relative_to(inside) for m in out["modules"]), out["modules"]  # not the repository
    assert Path(out["root"]) == inside / "fes_gym" / "shipped"
    assert Path(out["benchmark"]) == inside / "fes_gym/shipped/configs/benchmark.yaml"
    assert Path(out["reproduce"]) == inside / "fes_gym/shipped/configs/reproduce"
    assert Path(out["train"]) == inside / "fes_gym/shipped" / TRAIN_CONFIG
    assert len(out["models"]) >= 2
    for model in out["models"]:
        assert Path(model).is_relative_to(inside / "fes_gym/shipped/models") and (Path(model) / "model.zip").is_file()


def test_installed_train_runs_a_shipped_config_from_an_empty_folder(target, tmp_path):
    before = _files(target)
    proc = _run([str(target / "bin" / "fes-gym"), "train", "--config", TRAIN_CONFIG, "--n-timesteps", "32",
                 "--out", "run", "--no-progress"], tmp_path, target)
    assert "-> run" in proc.stdout
    for name in ("model.zip", "vecnormalize.pkl", "config.yaml", "train_info.json"):
        assert (tmp_path / "run" / name).is_file(), name
    assert _files(target) == before  # nothing written into the installed package


def test_installed_reproduce_writes_its_report_under_out_only(target, tmp_path):
    configs = tmp_path / "mine"
    configs.mkdir()
    (configs / "tiny.yaml").write_text(TINY_REPRODUCE)
    work = tmp_path / "work"
    work.mkdir()
    before = _files(target)
    _run([str(target / "bin" / "fes-gym"), "reproduce", "--configs", str(configs), "--out", "report",
          "--no-progress", "--no-plots"], work, target)
    assert "## Tiny" in (work / "report" / "REPRODUCTION.md").read_text()
    assert _files(work) == {"report/REPRODUCTION.md", *{f"report/tiny/{p}" for p in _files(work / "report/tiny")}}
    assert _files(target) == before


@pytest.mark.slow
def test_installed_benchmark_quick_runs_from_an_empty_folder(target, tmp_path):
    _run([str(target / "bin" / "fes-gym"), "benchmark", "--quick", "--out", "bench", "--no-progress"], tmp_path,
         target, timeout=1800)
    summary = (tmp_path / "bench" / "summary.md").read_text()
    assert "ppo_allocation" in summary and "sac_allocation" in summary  # the shipped models ran
    assert " 0 failed" in summary  # (and the exit status 0 above says the same)


# --- a source checkout (editable install, PYTHONPATH) used from another folder ------------------
def test_a_source_checkout_serves_its_configs_and_models_to_another_folder(tmp_path, monkeypatch):
    from agents.cli import config_path
    from fes_gym.evaluation import load_config
    from fes_gym.evaluation.config_paths import shipped_path, shipped_root
    from fes_gym.evaluation.runner import default_benchmark_config

    monkeypatch.chdir(tmp_path)
    assert shipped_root() == REPO
    assert config_path(Path(TRAIN_CONFIG)) == REPO / TRAIN_CONFIG
    cfg = load_config(default_benchmark_config())
    models = [p.name.partition(":")[2] for s in cfg.sweeps for p in s.policies if ":" in p.name]
    assert models and all((tmp_path / m / "model.zip").resolve().is_file() for m in models)
    # a file of the working directory wins over the shipped one
    (tmp_path / "configs" / "agents").mkdir(parents=True)
    (tmp_path / TRAIN_CONFIG).write_text("mine")
    assert config_path(Path(TRAIN_CONFIG)) == Path(TRAIN_CONFIG)
    assert config_path(Path("configs/nope.yaml")) == Path("configs/nope.yaml")  # load_config says it is missing
    with pytest.raises(ConfigError, match=r"no configs/nope.yaml in .* or among the files shipped with fes-gym"):
        shipped_path("configs/nope.yaml", directory=False, flag="--config FILE")


def test_the_cli_finds_shipped_configs_from_another_folder(tmp_path, monkeypatch, capsys):
    from fes_gym.cli import main

    monkeypatch.chdir(tmp_path)
    assert main(["evaluate", "--config", "configs/examples/hybrid_quick.yaml", "--out", "out", "--no-progress",
                 "--no-plots"]) == 0
    assert "report: out/summary.md" in capsys.readouterr().out
    assert json.loads((tmp_path / "out" / "results.json").read_text())
    assert _files(tmp_path) == {f"out/{p}" for p in _files(tmp_path / "out")}
    assert main(["benchmark", "--config", "configs/nope.yaml"]) == 2
    assert "configs/nope.yaml does not exist" in capsys.readouterr().err


def test_reproduce_rewrites_the_checkout_report_only_from_the_checkout_root(tmp_path, monkeypatch):
    """Without --out, the report goes to results/reproduce of the working directory, and into the
    checkout's REPRODUCTION.md only when the working directory is that checkout."""
    from fes_gym.evaluation import reproduce

    checkout = tmp_path / "checkout"
    (checkout / "configs" / "reproduce").mkdir(parents=True)
    (checkout / ".git").write_text("gitdir: elsewhere\n")
    (checkout / "configs" / "reproduce" / "tiny.yaml").write_text(TINY_REPRODUCE)
    monkeypatch.setattr(reproduce, "default_reproduce_dir", lambda: checkout / "configs" / "reproduce")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    result = reproduce.run_reproduction(progress=False, plots=False)
    assert result.report_paths == [Path("results/reproduce/REPRODUCTION.md")]
    assert (elsewhere / "results/reproduce/REPRODUCTION.md").is_file()
    assert not (checkout / "REPRODUCTION.md").exists()
    monkeypatch.chdir(checkout)
    result = reproduce.run_reproduction(progress=False, plots=False)
    assert (checkout / "REPRODUCTION.md").read_text() == (checkout / "results/reproduce/REPRODUCTION.md").read_text()


def test_a_policy_spec_names_a_shipped_model_from_another_folder(tmp_path, monkeypatch):
    from agents.policy import TrainedPolicy

    monkeypatch.chdir(tmp_path)
    policy = TrainedPolicy("models/ppo_knee_hybrid_allocation")
    assert policy.path == REPO / "models" / "ppo_knee_hybrid_allocation" / "model.zip"
    with pytest.raises(ConfigError, match="no model file models/nope"):
        TrainedPolicy("models/nope")
