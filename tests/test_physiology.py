"""Muscle-level models: recruitment, activation, fatigue, torque families across backends."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

from fes_gym.physiology import (
    CASADI,
    MATH,
    NUMPY,
    TORQUE_FORMS,
    activation_rate,
    fatigue_after,
    fatigue_rate,
    make_torque_functions,
    ops_for,
    recruitment,
    steady_fatigue,
    stimulation_level,
    time_constant_from_calcium_frequency,
)
from fes_gym.subjects import load_subject

I_T, I_S = 23.2, 76.8  # kirsch2016/P1


# --- recruitment --------------------------------------------------------------------------------
def test_recruitment_is_linear_between_threshold_and_saturation_and_clipped_outside():
    assert recruitment(I_T, I_T, I_S) == 0.0
    assert recruitment(I_S, I_T, I_S) == 1.0
    assert recruitment(0.5 * (I_T + I_S), I_T, I_S) == pytest.approx(0.5, abs=1e-15)
    # rises with current (the printed (I_s - I)/(I_s - I_t) of eq. 2.7 would fall)
    assert recruitment(I_T + 10.0, I_T, I_S) == pytest.approx(10.0 / (I_S - I_T))
    assert recruitment(0.0, I_T, I_S) == 0.0
    assert recruitment(I_T - 1e-9, I_T, I_S) == 0.0
    assert recruitment(200.0, I_T, I_S) == 1.0
    levels = np.array([-5.0, 0.0, I_T, 40.0, I_S, 120.0])
    u = recruitment(levels, I_T, I_S, NUMPY)
    np.testing.assert_allclose(u, np.clip((levels - I_T) / (I_S - I_T), 0, 1), rtol=0, atol=0)


def test_recruitment_inverse_round_trip():
    u = np.linspace(0.0, 1.0, 101)
    level = stimulation_level(u, I_T, I_S)
    assert level[0] == I_T and level[-1] == pytest.approx(I_S)
    np.testing.assert_allclose(recruitment(level, I_T, I_S, NUMPY), u, rtol=0, atol=1e-14)
    for ui in (0.0, 0.123, 0.5, 0.999, 1.0):
        assert recruitment(stimulation_level(ui, I_T, I_S), I_T, I_S) == pytest.approx(ui, abs=1e-14)
    # level -> u -> level inside the linear range
    for level in (I_T, 30.0, 55.5, I_S):
        assert stimulation_level(recruitment(level, I_T, I_S), I_T, I_S) == pytest.approx(level, abs=1e-12)


def test_recruitment_casadi_matches_math():
    x = ca.SX.sym("I")
    f = ca.Function("r", [x], [recruitment(x, I_T, I_S, CASADI)])
    for level in (-3.0, I_T, 31.0, 70.0, I_S, 99.0):
        assert float(f(level)) == pytest.approx(recruitment(level, I_T, I_S), abs=1e-15)


# --- activation ---------------------------------------------------------------------------------
def test_activation_rate_and_calcium_time_constant():
    assert activation_rate(0.2, 1.0, 0.2) == pytest.approx(4.0)
    assert activation_rate(0.7, 0.7, 0.2) == 0.0
    assert time_constant_from_calcium_frequency(12.5) == pytest.approx(0.16)
    for w in (0.0, -1.0):
        with pytest.raises(ValueError, match="w"):
            time_constant_from_calcium_frequency(w)


# --- fatigue ------------------------------------------------------------------------------------
FATIGUE_CASES = [  # (T_f, T_r, mu_min): P1 RL, SCI (mu_min = 0), P3 RL (mu_min ~ 0), P1 LL
    (43.3, 72.0, 0.188), (2.9, 30.0, 0.0), (101.7, 119.0, 4.17e-10), (26.6, 110.0, 0.383),
]


def _rk4_fatigue(mu0, a, T_f, T_r, mu_min, t_end, h):
    mu = mu0
    f = lambda m: fatigue_rate(m, a, T_f, T_r, mu_min)
    for _ in range(int(round(t_end / h))):
        k1 = f(mu)
        k2 = f(mu + 0.5 * h * k1)
        k3 = f(mu + 0.5 * h * k2)
        k4 = f(mu + h * k3)
        mu += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    return mu


@pytest.mark.parametrize("T_f,T_r,mu_min", FATIGUE_CASES)
@pytest.mark.parametrize("a", [0.0, 0.3, 1.0])
@pytest.mark.parametrize("mu0", [1.0, 0.45])
def test_fatigue_closed_form_matches_numerical_integration(T_f, T_r, mu_min, a, mu0):
    mu0 = max(mu0, mu_min)
    for t in (1.0, 7.5, 40.0):
        numeric = _rk4_fatigue(mu0, a, T_f, T_r, mu_min, t, h=0.01)
        assert fatigue_after(t, mu0, a, T_f, T_r, mu_min) == pytest.approx(numeric, rel=1e-8, abs=1e-13)


def test_fatigue_closed_form_limits():
    T_f, T_r, mu_min = 43.3, 72.0, 0.188
    # full activation: decays to mu_min with time constant T_f
    assert fatigue_after(T_f, 1.0, 1.0, T_f, T_r, mu_min) - mu_min == pytest.approx((1 - mu_min) / math.e)
    # no activation: recovers to 1 with time constant T_r
    assert 1.0 - fatigue_after(T_r, 0.5, 0.0, T_f, T_r, mu_min) == pytest.approx(0.5 / math.e)
    assert fatigue_after(0.0, 0.7, 0.4, T_f, T_r, mu_min) == pytest.approx(0.7)
    assert fatigue_after(1e5, 0.7, 0.4, T_f, T_r, mu_min) == pytest.approx(steady_fatigue(0.4, T_f, T_r, mu_min))


@pytest.mark.parametrize("T_f,T_r,mu_min", FATIGUE_CASES)
def test_steady_fatigue_is_a_fixed_point_inside_the_invariant_set(T_f, T_r, mu_min):
    a = np.linspace(0.0, 1.0, 41)
    mu_inf = steady_fatigue(a, T_f, T_r, mu_min)
    np.testing.assert_allclose(fatigue_rate(mu_inf, a, T_f, T_r, mu_min), 0.0, atol=1e-15)
    assert mu_inf[0] == pytest.approx(1.0) and mu_inf[-1] == pytest.approx(mu_min)
    assert np.all(np.diff(mu_inf) < 0)  # more activation, more fatigue
    assert np.all((mu_inf >= mu_min - 1e-15) & (mu_inf <= 1 + 1e-15))
    # the fixed point attracts: the rate points towards it from either side
    for ai, mi in zip(a[1:-1], mu_inf[1:-1]):
        assert fatigue_rate(mi + 0.01, ai, T_f, T_r, mu_min) < 0 < fatigue_rate(mi - 0.01, ai, T_f, T_r, mu_min)


def test_fatigue_rate_on_the_boundary_points_inwards():
    T_f, T_r, mu_min = 2.9, 30.0, 0.1
    for a in (0.0, 0.5, 1.0):
        assert fatigue_rate(1.0, a, T_f, T_r, mu_min) <= 0.0
        assert fatigue_rate(mu_min, a, T_f, T_r, mu_min) >= 0.0


# --- torque families across backends -------------------------------------------------------------
def _coefficients(form):
    if form == "quadratic_capped":  # the gait's quadriceps row (shared/spec/gait.md sec. 8.2)
        return [43.2, 282.0, -98.6, 0.3, 1.5]
    subject = load_subject("kirsch2016/P1" if form == "quadratic" else "kirsch2016/SCI-ch5")
    return [subject.values.get(f"c{j}", 0.0) for j in range(6)]


def _grid():
    rng = np.random.default_rng(7)
    # includes far flexion, where the P1 parabola is negative, and fast flexion (psi_v floored)
    phi = np.concatenate([np.linspace(-0.3, 2.5, 29), rng.uniform(0.0, 2.1, 30)])
    phid = np.concatenate([np.linspace(-3.0, 3.0, 29), rng.uniform(-2.0, 2.0, 30)])
    return phi, phid


@pytest.mark.parametrize("form", TORQUE_FORMS)
def test_torque_functions_agree_across_math_numpy_casadi(form):
    c = _coefficients(form)
    phi, phid = _grid()
    tm = make_torque_functions(form, MATH)
    tn = make_torque_functions(form, NUMPY)
    tc = make_torque_functions(form, CASADI)
    ps, pds = ca.SX.sym("phi"), ca.SX.sym("phid")
    fc = ca.Function("f", [ps, pds], [tc.length(ps, c), tc.velocity(pds, c), tc.gain(ps, pds, c)])

    l_math = np.array([tm.length(float(x), c) for x in phi])
    v_math = np.array([tm.velocity(float(x), c) for x in phid])
    g_math = np.array([tm.gain(float(x), float(y), c) for x, y in zip(phi, phid)])
    np.testing.assert_allclose(tn.length(phi, np.array(c)), l_math, rtol=1e-14, atol=1e-12)
    np.testing.assert_allclose(tn.velocity(phid, np.array(c)), v_math, rtol=1e-14, atol=1e-12)
    np.testing.assert_allclose(tn.gain(phi, phid, np.array(c)), g_math, rtol=1e-14, atol=1e-12)
    for x, y, l, v, g in zip(phi, phid, l_math, v_math, g_math):
        lc, vc, gc = (float(o) for o in fc(x, y))
        assert lc == pytest.approx(l, rel=1e-13, abs=1e-12)
        assert vc == pytest.approx(v, rel=1e-13, abs=1e-12)
        assert gc == pytest.approx(g, rel=1e-13, abs=1e-12)
    assert np.all(g_math >= 0.0)


def test_quadratic_family_values_and_floors():
    c = _coefficients("quadratic")
    t = make_torque_functions("quadratic")
    phi = 0.4
    assert t.length(phi, c) == pytest.approx(c[0] + c[1] * phi + c[2] * phi**2)
    assert t.velocity(0.2, c) == pytest.approx(1 + c[3] * 0.2)
    assert t.velocity(-1.0 / c[3] - 0.1, c) == 0.0  # fast flexion: lower branch of (2.5)
    assert t.length(2.5, c) < 0.0 and t.gain(2.5, 0.0, c) == 0.0  # a muscle only pulls
    assert t.gain(phi, 0.2, c) == pytest.approx(t.length(phi, c) * t.velocity(0.2, c))


def test_capped_quadratic_family_caps_eccentric_and_floors_concentric():
    c = _coefficients("quadratic_capped")
    t = make_torque_functions("quadratic_capped")
    assert t.velocity(0.0, c) == 1.0
    assert t.velocity(0.5, c) == pytest.approx(1.0 + 0.3 * 0.5)
    assert t.velocity(10.0, c) == 1.5  # eccentric cap c4
    assert t.velocity(-1.0 / 0.3 - 0.1, c) == 0.0  # faster shortening than 1/c3: no torque
    assert t.length(1.43, c) == pytest.approx(43.2 + 282 * 1.43 - 98.6 * 1.43**2)
    assert t.length(4.0, c) == 0.0 and t.gain(4.0, 0.0, c) == 0.0  # the parabola floored: a muscle only pulls


def test_gaussian_family_values():
    c = _coefficients("gaussian")
    t = make_torque_functions("gaussian")
    assert t.length(c[2], c) == pytest.approx(c[1])  # peak at c2
    assert t.length(c[2] + 0.3, c) == pytest.approx(t.length(c[2] - 0.3, c))
    assert t.velocity(0.0, c) == pytest.approx(c[4] * (1 + math.tanh(1 / c[4])))
    assert t.velocity(-2.0, c) > 0.0  # strictly positive (feedback linearization needs it)
    with pytest.raises(ValueError, match="muscle form"):
        make_torque_functions("cubic")


def test_ops_for_picks_backend():
    assert ops_for(1.0) is MATH
    assert ops_for(np.zeros(2)) is NUMPY
    assert ops_for(ca.SX.sym("x")) is CASADI
    assert ops_for(ca.DM(1.0)) is CASADI


def test_ding_inverse_inverts_the_ding_recruitment_and_gives_no_pulse_for_none():
    from fes_gym.physiology import NUMPY, ding_inverse, ding_recruitment

    r = np.array([0.0, 0.1, 0.5, 0.9])
    pw = ding_inverse(r, 131.4, 194.1)
    assert pw[0] == 0.0 and np.all(np.diff(pw[1:]) > 0) and pw[1] > 131.4
    np.testing.assert_allclose(ding_recruitment(pw[1:], 131.4, 194.1, NUMPY), r[1:], rtol=1e-12)
