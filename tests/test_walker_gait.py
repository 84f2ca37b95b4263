"""The designed walker gaits: the stored design, its hybrid zero dynamics and Poincare map, and the
closed loop in the env.

The slow checks re-run the design NLP (about a minute per subject) and the closed-loop Poincare
analysis: ``python -m pytest tests/test_walker_gait.py -m slow``.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from fes_gym.plants.walker import walker_model
from fes_gym.plants.walker_gait import designed_gait, gait_record, start_state, virtual_constraint
from fes_gym.plants.walker_zero_dynamics import ZeroDynamics
from fes_gym.subjects import load_subject

SUBJECTS = ["grizzle2001/walker3", "winter2009/walker3"]
SEED_002_FIXED_POINT_MPS = 1.037  # seed 002 sec. 2.4
SEED_002_DEFINED_MPS = (0.918, 1.36)


@pytest.fixture(scope="module", params=SUBJECTS)
def zd(request) -> ZeroDynamics:
    subject = load_subject(request.param)
    return ZeroDynamics(walker_model(subject), designed_gait(subject))


def test_the_zero_dynamics_fixed_point_is_stable_at_the_design_speed(zd):
    v_star = zd.hip_speed(zd.fixed_point())
    assert v_star == pytest.approx(SEED_002_FIXED_POINT_MPS, abs=1e-3)
    assert 0.0 < zd.eigenvalue() < 0.9
    assert zd.eigenvalue() == pytest.approx(gait_record(zd.model.subject)["report"]["eigenvalue"], rel=1e-6)
    # the map is exactly affine in zeta-: its slope is the eigenvalue
    z = zd.fixed_point()
    v_next = zd.step_from(zd.hip_speed(1.3 * z))["next"]
    assert zd.zeta_of_speed(v_next) - z == pytest.approx(zd.eigenvalue() * 0.3 * z, rel=1e-6)


def test_the_return_map_covers_seed_002s_range_and_returns_from_1_1(zd):
    lo, hi = SEED_002_DEFINED_MPS
    assert np.all(np.isfinite(zd.return_map(np.linspace(lo, hi, 12))))
    assert zd.step_from(0.5)["next"] is None and "energy" in zd.step_from(0.5)["reason"]
    v, errors = 1.1, []
    v_star = zd.hip_speed(zd.fixed_point())
    for _ in range(30):
        v = zd.step_from(v)["next"]
        errors.append(abs(v - v_star))
    assert all(b < a for a, b in zip(errors, errors[1:])) and errors[-1] < 0.02 * errors[0]


@pytest.mark.parametrize("subject_id", SUBJECTS)
def test_the_episode_starts_on_the_orbit_after_its_impact(subject_id):
    subject = load_subject(subject_id)
    model = walker_model(subject)
    zd = ZeroDynamics(model, designed_gait(subject))
    vc = virtual_constraint(subject)
    x = start_state(subject)
    assert np.allclose(vc.output(x[:3]), 0.0, atol=1e-12) and np.allclose(vc.output_rate(x[:3], x[3:]), 0.0, atol=1e-12)
    assert vc.w(x[:3]) == pytest.approx(0.0, abs=1e-12)
    # the start is the impact of the orbit's pre-impact state (swing foot on the ground ahead)
    theta_dot = np.sqrt(2.0 * zd.fixed_point())
    q_minus, qd_minus = zd.q_minus, zd.dphi_end * theta_dot
    assert model.swing_foot(q_minus)[1] == pytest.approx(0.0, abs=1e-9) and model.swing_foot(q_minus)[0] > 0.3
    imp = model.impact(q_minus, qd_minus)
    assert imp.admissible and np.allclose(imp.q, x[:3], atol=1e-12) and np.allclose(imp.qd, x[3:], rtol=1e-6)


def test_switching_stsmc_vc_walks_on_the_designed_gait():
    from baselines import make_policy

    env = gym.make("fes_gym/Walker-v0", duration=8.0)
    policy = make_policy("switching_stsmc_vc")
    obs, info = env.reset(seed=0)
    policy.reset(env.unwrapped.description)
    speeds = []
    while True:
        obs, _, terminated, truncated, info = env.step(policy.act(obs, info))
        if info["impact"]:
            speeds.append(info["last_impact_pre_hip_speed_mps"])
        if terminated or truncated:
            break
    assert truncated and not terminated and info["steps"] >= 12
    assert np.all(np.abs(np.array(speeds) - SEED_002_FIXED_POINT_MPS) < 0.015)
    assert 4.0 < info["hip_x_m"] < 5.0  # about 1 m/s: the orbit's 0.35 m steps in 0.6 s


@pytest.mark.slow
@pytest.mark.parametrize("subject_id", SUBJECTS)
def test_the_design_reproduces_the_stored_gait(subject_id):
    from fes_gym.plants.walker_design import DesignSettings, design_gait

    subject = load_subject(subject_id)
    gait, report = design_gait(subject, DesignSettings(**gait_record(subject)["settings"]))
    stored = designed_gait(subject)
    assert report["status"] == "Solve_Succeeded"
    assert np.allclose(gait.alpha, stored.alpha, atol=1e-6) and gait.theta_end == pytest.approx(stored.theta_end)


@pytest.mark.slow
def test_the_closed_loop_orbit_is_stable():
    """Env (MuJoCo) + switching_stsmc_vc at 100 Hz: the Poincare map's Jacobian at its fixed point."""
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "scripts" / "walker_poincare.py"
    spec = importlib.util.spec_from_file_location("walker_poincare", path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    subject = load_subject("grizzle2001/walker3")
    zd = ZeroDynamics(walker_model(subject), designed_gait(subject))
    loop = mod.ClosedLoop("grizzle2001/walker3")
    x = mod.on_guard(zd, zd.hip_speed(zd.fixed_point()))
    for _ in range(6):  # Newton on x = P(x), as the script does
        x = x + np.linalg.lstsq(np.eye(6) - mod.jacobian(loop, x), loop.map(x) - x, rcond=None)[0]
    assert np.max(np.abs(loop.map(x) - x)) < 1e-5
    assert np.max(np.abs(np.linalg.eigvals(mod.jacobian(loop, x)))) < 0.9
    speeds = [s["v"] for s in loop.walk(mod.on_guard(zd, 1.1), 25)]
    assert len(speeds) == 25 and abs(speeds[-1] - zd.hip_speed(zd.fixed_point())) < 0.01
