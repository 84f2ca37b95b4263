"""The walker metric set (seed 002 ch. 2-3) on short harness walks: steps, step lengths and times,
output RMS per step, FES/motor switch instants and energy by actuator, each checked against the
env's own impact info, energy totals and the controllers' statistics."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from baselines import make_policy
from fes_gym.evaluation.metrics import compute_metrics, with_kind
from fes_gym.evaluation.runner import run_episode
from fes_gym.plants.walker_gait import virtual_constraint
from fes_gym.subjects import load_subject

ENV = "fes_gym/Walker-v0"


def harness_walk(policy_name: str, duration: float, subject: str = "grizzle2001/walker3", **config) -> tuple:
    env = gym.make(ENV, subject=subject, duration=duration)
    policy = make_policy(policy_name, **config)
    traj, _ = run_episode(env, policy, seed=0)
    return with_kind(traj, ENV), policy


@pytest.fixture(scope="module")
def ilc_walk() -> tuple:
    return harness_walk("switching_ilc_vc", 4.0)


def test_steps_lengths_and_times_match_the_impact_info(ilc_walk):
    traj, _ = ilc_walk
    m = compute_metrics(traj)
    impact = traj["impact"][1:].astype(bool)
    assert m["steps"] == traj["steps"][-1] == impact.sum() >= 5
    assert m["step_lengths_m"] == pytest.approx(traj["last_impact_step_length_m"][1:][impact].tolist(), rel=0, abs=0)
    assert m["step_lengths_m"] == pytest.approx([0.349] * int(m["steps"]), abs=0.01)  # the designed step
    impact_times = traj["time"][1:][impact]
    assert m["step_times_s"] == pytest.approx(np.diff(np.concatenate([[0.0], impact_times])).tolist(), abs=1e-9)
    assert m["step_time_s"] == pytest.approx(np.mean(m["step_times_s"][1:]), rel=1e-12)
    assert m["step_times_s"][1:] == pytest.approx([0.602] * (len(m["step_times_s"]) - 1), abs=0.03)
    assert m["speed_mps"] == pytest.approx(m["step_length_m"] / m["step_time_s"], rel=0.1)


def test_the_output_is_the_designed_gaits_and_its_rms_per_step_is_the_ilcs(ilc_walk):
    traj, policy = ilc_walk
    vc = virtual_constraint(load_subject("grizzle2001/walker3"))
    assert np.allclose(traj["output_rad"], [vc.output(q) for q in traj["q"]], rtol=0, atol=1e-12)
    m = compute_metrics(traj)
    per_step = m["output_rms_per_step_rad"]
    assert len(per_step) == m["steps"]
    # the ILC also counts the reset sample in its first iteration; every later one is the same samples
    assert per_step[1:] == pytest.approx(policy.stats["rms_per_iteration"][1:], rel=1e-9)
    assert 0.0 < m["output_rms_rad"] < 0.01


def test_energy_by_actuator_sums_to_the_envs_totals(ilc_walk):
    traj, _ = ilc_walk
    m = compute_metrics(traj)
    assert len(m["fes_energy_by_group_J"]) == 4 and len(m["motor_energy_by_joint_J"]) == 2
    assert sum(m["fes_energy_by_group_J"]) == pytest.approx(m["fes_energy_J"], rel=1e-9)
    assert sum(m["motor_energy_by_joint_J"]) == pytest.approx(m["motor_energy_J"], rel=1e-9)
    fes = m["fes_energy_by_group_J"]  # stance flexor, stance extensor, swing flexor, swing extensor
    assert max(fes) == fes[1] > 0.0  # the gait holds the torso up with the stance hip's extensors
    assert m["switch_times_s"] == []  # fresh muscles stay on FES


def test_switch_instants_are_the_controllers():
    # a high threshold on the paraplegic subject's fast fatigue switches hips to the motor within seconds
    traj, policy = harness_walk("switching_stsmc_vc", 3.0, "grizzle2001/walker3-SCI", mu_off=0.97, mu_on=0.99)
    m = compute_metrics(traj)
    switches = policy.stats["switches"]
    assert switches and not traj["terminated"]
    assert m["switch_times_s"] == pytest.approx([t for t, _, _ in switches], abs=1e-9)
    assert m["motor_energy_J"] > 0.0
