"""Per-step optimal control of the gait (baselines/gait_dynamic_optimization.py, seed 000 eqs.
7.6-7.8): fatigue recovers in stance as eq. 7.5 at u = 0 says; the contact schedule; bad input.

The solves are slow. With K16's 200 N m walker they do not converge on the kick-free contact schedule (GAIT.md,
Kirsch ch. 7): they are strict xfails that check a converged solution against its constraints (the
terminal pose, the bounds, the collocated dynamics with the ground forces it uses, the schedule) and
turn into failures the day a solve converges, so that the marks get removed; with an 800 N m walker the
motor-only step converges and is checked the same way.
``pytest -m slow tests/test_gait_optimization.py``."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from baselines.gait_dynamic_optimization import (
    STEP_TIME_S,
    StepOptimizer,
    contact_kinematics,
    contact_rhs,
    contact_schedule,
    optimize_walk,
    stance_recovery,
)
from fes_gym.errors import ConfigError
from fes_gym.physiology import fatigue_rate
from fes_gym.plants.gait_actuators import GaitDevice
from fes_gym.plants.gait_subject import GROUPS
from fes_gym.subjects import load_subject

APKNEE = "kirsch2016/gait-APknee"


def _check_solution(opt: StepOptimizer, sol, case: str) -> None:
    model = opt.model
    assert sol.success, sol.status
    np.testing.assert_allclose(sol.x[0, :4], model.theta0, atol=1e-9)
    np.testing.assert_allclose(sol.x[0, 4:8], 0.0, atol=1e-9)
    np.testing.assert_allclose(sol.x[-1, :4], model.thetaf, atol=1e-6)
    d = model.device
    assert np.all(np.abs(sol.u[:, 0]) <= d.walker_max + 1e-6)
    assert np.all(np.abs(sol.u[:, 1:4]) <= (0.0 if case == "fes" else d.i_max) + 1e-6)
    assert np.all(sol.u[:, 4:] >= -1e-6) and np.all(sol.u[:, 4:] <= (0.0 if case == "motor" else 1.0) + 1e-6)
    # trapezoidal defects of the model's own dynamics with the solution's ground forces
    f = np.array(contact_rhs(model).map(len(sol.t))(sol.x.T, sol.u.T, sol.ground_N.T)).T
    h = sol.t[1] - sol.t[0]
    np.testing.assert_allclose(sol.x[1:], sol.x[:-1] + 0.5 * h * (f[1:] + f[:-1]), atol=1e-6)
    kin = np.array(contact_kinematics(model).map(len(sol.t))(sol.x.T)).T  # z_heel, z_toe, vx_heel, vx_toe
    planted = sol.planted
    assert np.all(kin[:, :2][~planted] >= -1e-6)  # free points above the ground
    np.testing.assert_allclose(kin[:, :2][planted], 0.0, atol=1e-6)  # planted ones on it, not sliding
    np.testing.assert_allclose(kin[:, 2:][planted], 0.0, atol=1e-6)
    fz = sol.ground_N[:, 1::2]
    loaded = planted & np.vstack([planted[1:], np.zeros((1, 2), bool)])
    assert np.all(fz[~loaded] == 0.0) and np.all(fz >= -1e-6)
    assert np.all(np.abs(sol.ground_N[:, 0::2]) <= model.subject.values["mu_ground"] * fz + 1e-6)
    e = sol.energy_J
    assert e["fes_threshold_floor"] >= e["fes_zero_at_rest"] >= 0.0 and e["motor"] >= 0.0
    if case == "motor":
        assert e["fes_zero_at_rest"] == 0.0 and e["motor"] > 1.0
    if case == "fes":
        assert e["motor"] == 0.0 and e["fes_zero_at_rest"] > 0.0


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="no converged step on the kick-free schedule (GAIT.md)")
def test_motor_only_step_converges_on_a_coarse_grid():
    opt = StepOptimizer(load_subject(APKNEE), "motor", n_intervals=25)
    sol = opt.solve(np.ones(len(GROUPS)))
    _check_solution(opt, sol, "motor")
    np.testing.assert_allclose(sol.mu_end, 1.0, atol=1e-9)  # no stimulation, no fatigue
    again = opt.solve(np.ones(len(GROUPS)), sol)  # warm start from the solution: few iterations
    assert again.success and again.iterations <= 5
    np.testing.assert_allclose(again.cost, sol.cost, rtol=1e-6)


def test_stance_recovery_is_eq_7_5_at_rest():
    opt = StepOptimizer(load_subject(APKNEE), "motor", n_intervals=5)
    p = opt.model.subject.values
    mu = np.linspace(0.2, 0.9, len(GROUPS))
    ode = solve_ivp(lambda t, m: [fatigue_rate(m[g], 0.0, p[f"T_f_{n}"], p[f"T_r_{n}"], p[f"mu_min_{n}"])
                                  for g, n in enumerate(GROUPS)], (0.0, STEP_TIME_S), mu, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(stance_recovery(mu, opt.model), ode.y[:, -1], rtol=1e-8)


def test_contact_schedule_and_bad_input():
    planted = contact_schedule(75, 0.1)
    assert planted.shape == (76, 2) and not planted[:, 0].any() and planted[0, 1]
    assert planted[:, 1].sum() == 11  # t = 0, 0.01, ..., 0.10 s
    with pytest.raises(ConfigError, match="case"):
        StepOptimizer(load_subject(APKNEE), "walker", n_intervals=5)
    with pytest.raises(ConfigError, match="push_off_s"):
        StepOptimizer(load_subject(APKNEE), "motor", n_intervals=5, push_off_s=1.0)


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="no converged step on the kick-free schedule (GAIT.md)")
@pytest.mark.parametrize("case", ["fes", "hybrid"])
def test_stimulated_cases_converge_and_fatigue(case):
    subject = load_subject(APKNEE)
    motor = StepOptimizer(subject, "motor").solve(np.ones(len(GROUPS)))
    opt = StepOptimizer(subject, case)
    sols = optimize_walk(opt, 3)
    for sol in sols:
        _check_solution(opt, sol, case)
    # each swing starts from its leg's set: step 3 swings step 1's leg after its stance recovery
    np.testing.assert_allclose(sols[2].x[0, 8:], stance_recovery(sols[0].mu_end, opt.model), atol=1e-9)
    assert np.all(sols[0].mu_end <= 1.0) and np.any(sols[0].mu_end < 0.999)  # stimulation fatigues
    if case == "hybrid":
        assert sols[0].energy_J["motor"] < 0.8 * motor.energy_J["motor"]  # FES takes over part of the work


@pytest.mark.slow
def test_motor_only_step_converges_with_a_stronger_walker():
    # the kick-free step is infeasible at K16's 200 N m (GAIT.md); at 800 N m it is not
    opt = StepOptimizer(load_subject(APKNEE), "motor", device=GaitDevice(walker_max=800.0))
    sol = opt.solve(np.ones(len(GROUPS)))
    _check_solution(opt, sol, "motor")
    np.testing.assert_allclose(sol.mu_end, 1.0, atol=1e-9)
