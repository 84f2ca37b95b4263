"""Knee plant acceptance criteria (project spec): equilibria, fatigue time constants, invariance,
casadi/numpy agreement, Jacobians, holding inputs, and the numba/math/numpy kernels."""

from __future__ import annotations

import math
import zlib

import casadi as ca
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from fes_gym.physiology import fatigue_rate, steady_fatigue
from fes_gym.plants import InfeasibleTargetError, KneePlant
from fes_gym.plants.knee import N_PARAMS, knee_parameter_vector, knee_step_kernel
from fes_gym.subjects import list_subjects, load_subject

P1, SCI = "kirsch2016/P1", "kirsch2016/SCI"
DEG40 = math.radians(40.0)
ALL = list_subjects(plant="knee")


def _simulate(plant, x0, u, t_end, dt=0.01, substeps=1):
    x = np.asarray(x0, float)
    for _ in range(int(round(t_end / dt))):
        x = plant.step(x, u, dt, substeps)
    return x


def _random_states(plant, rng, n):
    """States across the anatomical range (knee angle 0-120 deg), rates, activations, fatigue."""
    th_eq, mu_min = plant.subject["theta_eq"], plant.subject["mu_min"]
    phi = rng.uniform(0.0, math.radians(120.0), n)
    return np.column_stack([
        math.pi / 2 - th_eq - phi, rng.uniform(-4.0, 4.0, n), rng.uniform(0.0, 1.0, n),
        rng.uniform(mu_min, 1.0, n)])


def _random_inputs(rng, n):
    return np.column_stack([rng.uniform(0.0, 1.0, n), rng.uniform(-5.0, 5.0, n)]), rng.uniform(-10, 10, n)


# --- the equations of spec section 2, written out by hand ----------------------------------------
@pytest.mark.parametrize("subject", ALL)
def test_rhs_is_the_spec_model(subject):
    plant = KneePlant(subject)
    v = plant.subject.values
    rng = np.random.default_rng(11)
    for x, u, tau_d in zip(_random_states(plant, rng, 10), *_random_inputs(rng, 10)):
        th, thd, a, mu = x
        phi, phid = math.pi / 2 - th - v["theta_eq"], -thd
        tau_p = (v["d1"] * (phi - v["phi0"]) + v["d2"] * phid + v["d3"] * math.exp(v["d4"] * phi)
                 - v["d5"] * math.exp(v["d6"] * phi))
        if plant.form == "quadratic":
            gain = max((v["c2"] * phi**2 + v["c1"] * phi + v["c0"]) * max(1 + v["c3"] * phid, 0.0), 0.0)
        else:
            gain = (v["c1"] * math.exp(-(phi - v["c2"]) ** 2 / (2 * v["c3"]))
                    * v["c4"] * (1 + math.tanh(v["c5"] * phid + 1 / v["c4"])))
        J, mgl = 1 / v["alpha"], v["beta"] / v["alpha"]
        thdd = (-mgl * math.sin(th + v["theta_eq"]) + tau_p + gain * a * mu + plant.K_m * u[1] + tau_d) / J
        a_dot = (u[0] - a) / v["T_a"]
        mu_dot = (v["mu_min"] - mu) * a / v["T_f"] + (1 - mu) * (1 - a) / v["T_r"]  # driven by a, not u
        np.testing.assert_allclose(plant.rhs(x, u, tau_d), [thd, thdd, a_dot, mu_dot], rtol=1e-12, atol=1e-9)
    # fatigue follows activation, not stimulation: a resting muscle recovers even as u switches on
    assert plant.rhs([0.5, 0.0, 0.0, 0.5], [1.0, 0.0])[3] == pytest.approx(0.5 / v["T_r"])


# --- (1) passive equilibrium ---------------------------------------------------------------------
@pytest.mark.parametrize("subject", [P1, SCI])
@pytest.mark.parametrize("offset_deg", [20.0, -20.0])
def test_unstimulated_leg_settles_at_the_passive_equilibrium(subject, offset_deg):
    plant = KneePlant(subject)
    th_eq = plant.equilibrium_angle()
    # it is a static equilibrium of the dynamics
    assert abs(plant.rhs([th_eq, 0.0, 0.0, 1.0], [0.0, 0.0])[1]) < 1e-9
    x = _simulate(plant, [th_eq + math.radians(offset_deg), 0.0, 0.0, 1.0], (0.0, 0.0), t_end=25.0)
    assert abs(math.degrees(x[0] - th_eq)) < 0.05
    assert abs(x[1]) < 1e-3
    assert x[2] == 0.0 and x[3] == 1.0  # no stimulation: no activation, nothing to recover


# --- (2) isometric fatigue and recovery time constants -------------------------------------------
def _isometric(plant, x0, u, t_end, dt):
    """Integrate a and mu with theta held at 40 deg (theta, theta_dot re-imposed every step)."""
    x = np.array(x0, float)
    ts, traj = [0.0], [x.copy()]
    for k in range(int(round(t_end / dt))):
        x = plant.step(x, (u, 0.0), dt)
        x[0], x[1] = DEG40, 0.0
        ts.append((k + 1) * dt)
        traj.append(x.copy())
    return np.array(ts), np.array(traj)


@pytest.mark.parametrize("subject", [P1, SCI])
def test_isometric_full_stimulation_fatigues_with_T_f_and_recovers_with_T_r(subject):
    plant = KneePlant(subject)
    T_a, T_f, T_r, mu_min = (plant.subject[k] for k in ("T_a", "T_f", "T_r", "mu_min"))
    dt = 0.01
    # fatigue: start activated (a = 1) and rested, stimulate fully for 1.5 T_f
    ts, traj = _isometric(plant, [DEG40, 0.0, 1.0, 1.0], 1.0, 1.5 * T_f, dt)
    a, mu = traj[:, 2], traj[:, 3]
    assert np.all(np.abs(a - 1.0) < 1e-12)
    k = int(round(T_f / dt))
    assert (mu[k] - mu_min) == pytest.approx((1.0 - mu_min) / math.e, rel=0.05)
    fit = np.polyfit(ts[1:], np.log(mu[1:] - mu_min), 1)
    assert -1.0 / fit[0] == pytest.approx(T_f, rel=0.05)
    # the muscle's torque falls with mu at fixed angle and activation
    torque = np.array([plant.fes_torque(x) for x in traj[:: k // 4]])
    np.testing.assert_allclose(torque / torque[0], mu[:: k // 4], rtol=1e-12)

    # recovery: stop stimulating; activation decays with T_a, then mu recovers with T_r
    mu_stop = mu[-1]
    ts, traj = _isometric(plant, traj[-1], 0.0, 10 * T_a + 2.0 * T_r, dt)
    a, mu = traj[:, 2], traj[:, 3]
    j = int(round(T_a / dt))
    assert a[j] == pytest.approx(math.exp(-1.0), rel=5e-3)  # activation time constant T_a
    assert mu[j] < mu_stop + 0.01  # barely recovered while still activated
    assert np.all(np.diff(mu[3 * j:]) > 0)  # recovery once activation has decayed
    # during the activation decay mu follows (3.6) driven by a(t) = exp(-t / T_a), not by u = 0
    ref = solve_ivp(lambda t, m: fatigue_rate(m, math.exp(-t / T_a), T_f, T_r, mu_min), (0.0, ts[10 * j]),
                    [mu_stop], t_eval=ts[: 10 * j + 1], rtol=1e-11, atol=1e-13).y[0]
    np.testing.assert_allclose(mu[: 10 * j + 1], ref, rtol=0, atol=2e-5)
    i0 = int(round(10 * T_a / dt))  # a < 5e-5 from here on
    t_rel, gap = ts[i0:] - ts[i0], 1.0 - mu[i0:]
    i1 = int(round(T_r / dt))
    assert gap[i1] == pytest.approx(gap[0] / math.e, rel=0.05)
    fit = np.polyfit(t_rel, np.log(gap), 1)
    assert -1.0 / fit[0] == pytest.approx(T_r, rel=0.05)


def test_fatigue_off_holds_mu():
    plant = KneePlant(P1, fatigue=False)
    ts, traj = _isometric(plant, [DEG40, 0.0, 1.0, 0.7], 1.0, 10.0, 0.05)
    assert np.all(traj[:, 3] == 0.7)


# --- (3) invariance of the fatigue set -----------------------------------------------------------
@pytest.mark.parametrize("subject", ALL)
def test_fatigue_stays_in_its_range_under_random_inputs(subject):
    plant = KneePlant(subject)
    mu_min = plant.subject["mu_min"]
    rng = np.random.default_rng(zlib.crc32(subject.encode()))
    x = np.array([plant.equilibrium_angle(), 0.0, 0.0, 1.0])
    dt, t, t_end = 0.01, 0.0, 150.0
    lo_mu, hi_mu, lo_a, hi_a = 1.0, 0.0, 1.0, 0.0
    while t < t_end:
        # piecewise-constant stimulation with long saturated stretches (reach both ends of the set)
        u = float(rng.choice([0.0, 1.0, rng.uniform()], p=[0.3, 0.3, 0.4]))
        i = float(rng.uniform(-2.0, 2.0))
        for _ in range(int(rng.integers(5, 1500))):
            x = plant.step(x, (u, i), dt)
            lo_mu, hi_mu = min(lo_mu, x[3]), max(hi_mu, x[3])
            lo_a, hi_a = min(lo_a, x[2]), max(hi_a, x[2])
            t += dt
    assert np.all(np.isfinite(x))
    assert mu_min - 1e-12 <= lo_mu and hi_mu <= 1.0 + 1e-12
    assert -1e-12 <= lo_a and hi_a <= 1.0 + 1e-12
    assert lo_mu < 0.9  # the sequence did fatigue the muscle


# --- (4) casadi vs numpy right-hand side ---------------------------------------------------------
@pytest.mark.parametrize("subject", ALL)
def test_casadi_rhs_matches_numpy_rhs(subject):
    plant = KneePlant(subject)
    rng = np.random.default_rng(4)
    X = _random_states(plant, rng, 40)
    U, TAU = _random_inputs(rng, 40)
    f = plant.casadi_function()
    xs, us = ca.SX.sym("x", 4), ca.SX.sym("u", 2)
    g = ca.Function("g", [xs, us], [plant.casadi_rhs(xs, us)])
    for x, u, tau in zip(X, U, TAU):
        ref = plant.rhs(x, u, tau)
        np.testing.assert_allclose(np.array(f(x, u, tau, plant.p)).ravel(), ref, rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(np.array(g(x, u)).ravel(), plant.rhs(x, u), rtol=1e-10, atol=1e-10)


def test_both_muscle_forms_are_shipped():
    assert {load_subject(s).muscle_form for s in ALL} == {"quadratic", "gaussian"}


# --- (5) Jacobians vs finite differences ---------------------------------------------------------
def _fd_jacobians(plant, x, u):
    A, B = np.zeros((4, 4)), np.zeros((4, 2))
    for j in range(4):
        h = 1e-6 * max(1.0, abs(x[j]))
        e = np.zeros(4)
        e[j] = h
        A[:, j] = (plant.rhs(x + e, u) - plant.rhs(x - e, u)) / (2 * h)
    for j in range(2):
        h = 1e-6 * max(1.0, abs(u[j]))
        e = np.zeros(2)
        e[j] = h
        B[:, j] = (plant.rhs(x, u + e) - plant.rhs(x, u - e)) / (2 * h)
    return A, B


@pytest.mark.parametrize("subject", ALL)
def test_linearize_matches_central_finite_differences(subject):
    plant = KneePlant(subject)
    rng = np.random.default_rng(5)
    th_eq = plant.subject["theta_eq"]
    points = [(np.array([DEG40, 0.0, plant.equilibrium_input(DEG40)[0], 1.0]),
               np.array([plant.equilibrium_input(DEG40)[0], 0.0]))]
    for _ in range(6):  # away from the kinks of the quadratic family (psi_v and the product floors)
        phi = rng.uniform(0.3, 1.3)
        points.append((np.array([math.pi / 2 - th_eq - phi, rng.uniform(-0.3, 0.3), rng.uniform(0.05, 1.0),
                                 rng.uniform(0.2, 1.0)]), np.array([rng.uniform(0, 1), rng.uniform(-3, 3)])))
    for x, u in points:
        A, B = plant.linearize(x, u)
        A_fd, B_fd = _fd_jacobians(plant, x, u)
        scale_A = np.max(np.abs(A), axis=0, keepdims=True)
        np.testing.assert_allclose(A, A_fd, rtol=1e-6, atol=1e-6 * scale_A.max())
        np.testing.assert_allclose(B, B_fd, rtol=1e-6, atol=1e-6 * np.abs(B).max())
    # structure: theta_dot integrates, a follows u with 1/T_a, the motor acts through alpha K_m
    A, B = plant.linearize(*points[0])
    assert A[0, 1] == 1.0 and A[2, 2] == pytest.approx(-1 / plant.subject["T_a"])
    assert B[2, 0] == pytest.approx(1 / plant.subject["T_a"])
    assert B[1, 1] == pytest.approx(plant.subject["alpha"] * plant.K_m)
    assert A[1, 2] > 0  # more activation extends the knee (spec section 6: printed A23 < 0 is wrong)


# --- (6) holding inputs --------------------------------------------------------------------------
@pytest.mark.parametrize("subject", [P1, SCI])
@pytest.mark.parametrize("fes_share", [1.0, 0.5])
def test_equilibrium_input_holds_40_degrees(subject, fes_share):
    plant = KneePlant(subject, fatigue=False)
    u, i = plant.equilibrium_input(DEG40, fes_share=fes_share)
    assert 0.0 < u < 1.0
    assert (i == 0.0) if fes_share == 1.0 else (i > 0.0)
    # the torque split is as asked
    tau = plant.holding_torque(DEG40)
    assert plant.fes_gain(DEG40) * u == pytest.approx(fes_share * tau)
    assert plant.K_m * i == pytest.approx((1 - fes_share) * tau)
    assert abs(plant.rhs([DEG40, 0.0, u, 1.0], [u, i])[1]) < 1e-9
    x = _simulate(plant, [plant.equilibrium_angle(), 0.0, 0.0, 1.0], (u, i), t_end=30.0)
    assert abs(math.degrees(x[0]) - 40.0) < 0.1
    assert abs(x[1]) < 1e-3 and x[3] == 1.0
    assert plant.equilibrium_angle(u, i) == pytest.approx(DEG40, abs=1e-9)


def test_equilibrium_input_motor_only_and_infeasible_targets():
    plant = KneePlant(P1)
    u, i = plant.equilibrium_input(DEG40, fes_share=0.0)
    assert u == 0.0 and i == pytest.approx(plant.holding_torque(DEG40) / plant.K_m)
    u1, _ = plant.equilibrium_input(DEG40)
    assert plant.equilibrium_input(DEG40, mu=0.5)[0] == pytest.approx(2 * u1)
    with pytest.raises(InfeasibleTargetError, match="stimulation .* above the maximum"):
        plant.equilibrium_input(DEG40, u_max=0.5 * u1)
    with pytest.raises(InfeasibleTargetError, match="motor current"):
        plant.equilibrium_input(DEG40, fes_share=0.0, i_max=1.0)
    with pytest.raises(InfeasibleTargetError, match="can only extend"):
        plant.equilibrium_input(math.radians(-60.0))  # below rest: needs a flexor
    with pytest.raises(InfeasibleTargetError, match="fatigue steady state"):
        plant.equilibrium_input(DEG40, mu="steady")  # P1 cannot hold 40 deg forever on FES alone
    with pytest.raises(ValueError, match="fes_share"):
        plant.equilibrium_input(DEG40, fes_share=1.5)
    assert issubclass(InfeasibleTargetError, ValueError)
    # the long-run hold exists for a lower target and is self-consistent
    sci = KneePlant(SCI)
    a = sci.equilibrium_input(math.radians(10.0), mu="steady")[0]
    T_f, T_r, mu_min = (sci.subject[k] for k in ("T_f", "T_r", "mu_min"))
    assert a * steady_fatigue(a, T_f, T_r, mu_min) * sci.fes_gain(math.radians(10.0)) == pytest.approx(
        sci.holding_torque(math.radians(10.0)), rel=1e-9)


def test_plant_rejects_bad_motor_constant():
    with pytest.raises(ValueError, match="K_m"):
        KneePlant(P1, K_m=0.0)


# --- (7) kernels: numba, math, numpy batch ------------------------------------------------------
@pytest.mark.parametrize("subject", [P1, "kirsch2016/SCI-ch5"])
def test_numba_math_and_numpy_kernels_agree(subject):
    plant = KneePlant(subject)
    form = plant.form
    k_math = knee_step_kernel(form, "math")
    k_numba = knee_step_kernel(form, "numba")
    k_numpy = knee_step_kernel(form, "numpy")
    rng = np.random.default_rng(7)
    n = 32
    X = _random_states(plant, rng, n)
    X[:, 1] *= 0.25
    U, TAU = _random_inputs(rng, n)
    h, steps = 0.002, 5
    ref = np.array([k_math(*map(float, x), float(u[0]), float(u[1]), float(t), plant._p_tuple, h, steps)
                    for x, u, t in zip(X, U, TAU)])
    nb = np.array([k_numba(*map(float, x), float(u[0]), float(u[1]), float(t), plant.p, h, steps)
                   for x, u, t in zip(X, U, TAU)])
    assert np.array_equal(nb, ref)  # bit for bit
    # the batched kernel: one column of parameters per environment, mixing two subjects
    other = knee_parameter_vector(plant.subject.with_values(alpha=1.1 * plant.subject["alpha"], T_f=5.0),
                                  K_m=4.0, fatigue=False)
    P = np.tile(plant.p[:, None], (1, n))
    P[:, ::2] = other[:, None]
    batch = np.array(k_numpy(*X.T, U[:, 0], U[:, 1], TAU, P, h, steps)).T
    ref2 = np.array([k_math(*map(float, x), float(u[0]), float(u[1]), float(t), tuple(P[:, j]), h, steps)
                     for j, (x, u, t) in enumerate(zip(X, U, TAU))])
    np.testing.assert_allclose(batch, ref2, rtol=1e-12, atol=1e-12)
    assert P.shape == (N_PARAMS, n)
    # KneePlant.step is the math kernel over substeps
    x1 = plant.step(X[0], U[0], h * steps, substeps=steps, tau_d=TAU[0])
    np.testing.assert_array_equal(x1, ref[0])
