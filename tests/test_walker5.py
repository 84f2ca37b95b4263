"""The five-link walker RABBIT (``fes_gym/Walker5-v0``, plant ``biped5``): its designed periodic gait
through the impact map, and walks under the virtual-constraint controllers.

The slow checks (10 steps under ``switching_ilc_vc`` through the harness, and the redesign of the
stored gait, about 3 minutes): ``python -m pytest tests/test_walker5.py -m slow``.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from fes_gym.plants.walker import walker_model
from fes_gym.plants.walker_gait import designed_gait, gait_record, start_state, virtual_constraint
from fes_gym.plants.walker_zero_dynamics import ZeroDynamics
from fes_gym.subjects import load_subject

SUBJECTS = ["chevallereau2003/walker5"]  # westervelt2003/walker5 has no gait of its own (WALKER.md)
ENV = "fes_gym/Walker5-v0"


@pytest.fixture(scope="module", params=SUBJECTS)
def zd(request) -> ZeroDynamics:
    subject = load_subject(request.param)
    return ZeroDynamics(walker_model(subject), designed_gait(subject))


def test_the_gait_is_periodic_through_the_impact_map(zd):
    """From the stored start (the orbit just after an impact), one step of the zero dynamics ends
    on the guard at the fixed point, and the impact there gives the start back."""
    model, subject = zd.model, zd.model.subject
    x = start_state(subject)
    vc = virtual_constraint(subject)
    assert np.allclose(vc.output(x[:5]), 0.0, atol=1e-12) and np.allclose(vc.output_rate(x[:5], x[5:]), 0.0, atol=1e-12)
    zeta = zd.fixed_point()
    end = zd.step_from(zd.hip_speed(zeta))
    assert end["next"] == pytest.approx(zd.hip_speed(zeta), rel=1e-9)
    q_minus, qd_minus = zd.q_minus, zd.dphi_end * np.sqrt(2.0 * zeta)
    foot = model.swing_foot(q_minus)
    assert foot[1] == pytest.approx(0.0, abs=1e-9) and foot[0] >= 0.4 - 1e-6  # the design's 0.4 m floor
    imp = model.impact(q_minus, qd_minus)
    assert imp.admissible and imp.liftoff_mps[1] > 0.0
    assert np.allclose(imp.q, x[:5], atol=1e-12) and np.allclose(imp.qd, x[5:], rtol=1e-6, atol=1e-9)
    assert 0.0 < zd.eigenvalue() < 1.0
    assert zd.eigenvalue() == pytest.approx(gait_record(subject)["report"]["eigenvalue"], rel=1e-6)


def test_the_gait_bends_the_knees_the_human_way_and_clears_the_ground(zd):
    lay = zd.model.layout
    knees = [i for i, j in enumerate(lay.actuated) if j.endswith("_knee")]
    gait = zd.gait
    thetas = np.linspace(gait.theta_start, gait.theta_end, 41)
    qs = np.array([gait.configuration(zd.model, th) for th in thetas])
    flexion = qs[:, 1:][:, knees] * lay.anatomical_sign[knees]
    assert np.all(flexion > 0.05) and np.all(flexion < 1.25)
    assert flexion[20, knees.index(lay.actuated.index("swing_knee"))] > 0.5  # the swing knee folds at mid-step
    heights = np.array([zd.model.swing_foot(q)[1] for q in qs])
    assert np.all(heights[1:-1] > 0.0) and heights[20] >= 0.03 - 1e-6
    # RABBIT-like: a 0.4 m step at the design's 0.7 m/s average, torso near upright
    rec = gait_record(zd.model.subject)["report"]
    assert rec["step_length_m"] / rec["step_time_s"] == pytest.approx(0.7, rel=1e-6)
    torso = [float(np.asarray(zd.model.symbolic.absolute_angles(q)).ravel()[
        [s.name for s in zd.model.tree.segments].index("torso")]) for q in qs]
    assert max(abs(t) for t in torso) < 0.3


def test_the_five_link_env_has_hip_and_knee_groups_and_motors():
    env = gym.make(ENV)
    obs, info = env.reset(seed=0)
    assert env.action_space.shape == (12,) and obs.shape == (10,)
    desc = env.unwrapped.description
    assert [a.name for a in desc.actuators if a.kind == "motor"] == [
        "stance_knee_motor", "stance_hip_motor", "swing_hip_motor", "swing_knee_motor"]
    assert np.allclose(info["output_rad"], 0.0, atol=1e-12)
    with pytest.raises(ValueError, match="needs plant .biped."):
        gym.make("fes_gym/Walker-v0", subject="chevallereau2003/walker5")


@pytest.mark.slow
def test_switching_ilc_vc_walks_ten_steps_without_a_fall():
    """Seed 002 ch. 4.4: 10 steps of the five-link walker (through the harness, walker metrics)."""
    from baselines import make_policy
    from fes_gym.evaluation.metrics import compute_metrics, with_kind
    from fes_gym.evaluation.runner import run_episode

    traj, extras = run_episode(gym.make(ENV, duration=6.5), make_policy("switching_ilc_vc"), seed=0)
    m = compute_metrics(with_kind(traj, ENV))
    assert traj["truncated"] and not traj["terminated"] and m["steps"] >= 10
    assert m["step_length_m"] == pytest.approx(0.40, abs=0.02)
    assert m["speed_mps"] == pytest.approx(0.67, abs=0.05)
    rms = m["output_rms_per_step_rad"]
    assert max(rms[3:]) < 0.03 and rms[-1] < rms[1]


@pytest.mark.slow
@pytest.mark.parametrize("subject_id", SUBJECTS)
def test_the_design_reproduces_the_stored_gait(subject_id):
    from fes_gym.plants.walker_design import DesignSettings, design_gait

    subject = load_subject(subject_id)
    settings = dict(gait_record(subject)["settings"])
    settings["knee_flexion_rad"] = tuple(settings["knee_flexion_rad"])
    gait, report = design_gait(subject, DesignSettings(**settings))
    stored = designed_gait(subject)
    assert report["status"] == "Solve_Succeeded"
    assert np.allclose(gait.alpha, stored.alpha, atol=1e-6) and gait.theta_end == pytest.approx(stored.theta_end)
