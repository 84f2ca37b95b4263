"""The harness asks every (env, policy) pair whether the policy runs there while planning, before any
episode: through a declared ``plants`` tuple and a ``check_applicable(description)`` classmethod."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import baselines
from baselines.base import Policy
from fes_gym.cli import main
from fes_gym.errors import ConfigError
from fes_gym.evaluation import config_from_mapping, load_trajectory, plan, run_experiment
from fes_gym.evaluation.metrics import trajectory_kind

KNEE, HYBRID, CYCLE = "fes_gym/KneeFES-v0", "fes_gym/KneeHybrid-v0", "fes_gym/Cycle-v0"


class KneeOnly(Policy):
    """Declares the knee plant; acting anywhere else would be a bug of the harness."""

    name = "knee_only"
    plants = ("knee",)

    def act(self, obs: np.ndarray, info: Any) -> np.ndarray:
        assert "reference" in info, "ran on an env it does not declare"
        return -np.ones(len(self.description.actuators), dtype=np.float32)


class NeedsMotor(KneeOnly):
    """Asks the description itself (a knee rig with a motor)."""

    name = "needs_motor"

    @classmethod
    def check_applicable(cls, description: Any) -> None:
        if not any(a.kind == "motor" for a in description.actuators):
            raise ConfigError(f"policy 'needs_motor' needs a motor; {description.env_id} has none")


@pytest.fixture(autouse=True)
def registered(monkeypatch):
    monkeypatch.setitem(baselines.POLICIES, "knee_only", f"{__name__}:KneeOnly")
    monkeypatch.setitem(baselines.POLICIES, "needs_motor", f"{__name__}:NeedsMotor")


def experiment(envs, policies):
    return config_from_mapping({"name": "applicability", "sweeps": [
        {"name": "s", "envs": envs, "policies": policies, "env_kwargs": {"duration": 0.05}}]})


def quiet(msg):
    """Log sink."""


def test_a_policy_on_no_env_it_declares_is_refused_while_planning(tmp_path):
    with pytest.raises(ConfigError, match=r"'knee_only' applies to none of \['fes_gym/Cycle-v0'\]: .*\['knee'\]"):
        run_experiment(experiment([CYCLE], ["knee_only"]), tmp_path, progress=False, plots=False, log=quiet)
    assert not (tmp_path / "runs").exists()  # nothing ran
    with pytest.raises(ConfigError, match="needs a motor; fes_gym/KneeFES-v0 has none"):
        plan(experiment([KNEE], ["needs_motor"]), log=quiet)


def test_in_a_mixed_sweep_the_pairs_that_do_not_apply_are_skipped_with_the_reason(tmp_path):
    res = run_experiment(experiment([KNEE, HYBRID, CYCLE], ["knee_only", "needs_motor"]), tmp_path,
                         progress=False, plots=False, log=quiet)
    ran = sorted((r["spec"]["env"], r["spec"]["policy"]["label"]) for r in res.records)
    assert ran == [(KNEE, "knee_only"), (HYBRID, "knee_only"), (HYBRID, "needs_motor")] and not res.failed
    skipped = {(s["policy"], s["env"]): s["reason"] for s in res.skipped}
    assert set(skipped) == {("knee_only", CYCLE), ("needs_motor", KNEE), ("needs_motor", CYCLE)}
    assert "not on 'cycle'" in skipped[("knee_only", CYCLE)] and "needs a motor" in skipped[("needs_motor", KNEE)]
    assert all(r["plant"] == "knee" and r["metric_kind"] == "knee" for r in res.records)
    stored = load_trajectory(tmp_path / "runs" / res.records[0]["run_id"])  # a reloaded run names its kinds
    assert str(stored["plant"]) == "knee" and trajectory_kind(stored) == "knee"


def test_the_cli_refuses_the_pair_before_any_run(tmp_path, capsys):
    out = tmp_path / "ev"
    assert main(["evaluate", "--env", CYCLE, "--policy", "knee_only", "--out", str(out), "--no-progress"]) == 2
    assert "applies to none of ['fes_gym/Cycle-v0']" in capsys.readouterr().err
    assert not (out / "runs").exists()
