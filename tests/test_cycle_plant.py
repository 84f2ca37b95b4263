"""FES-cycle plant (seed 001 ch. 2, shared/spec/cycle.md): closed-chain kinematics, transfer ratios,
rigid-body terms and Properties 2.1/2.7, energy, passive rider, regions, power meter, split crank,
muscles, delay line, and agreement of the math/numpy/casadi/numba backends."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from fes_gym.envs.cycle_kernels import cycle_env_kernels
from fes_gym.physiology import NUMPY, fatigue_rate
from fes_gym.physiology.recruitment import ding_recruitment
from fes_gym.plants.cycle import (
    A0,
    MU0,
    MUSCLES,
    N_PARAMS,
    N_U,
    N_U_SPLIT,
    N_X,
    N_X_SPLIT,
    PARAM_NAMES,
    CyclePlant,
    DelayLine,
    cycle_model,
    cycle_step_kernel,
)
from fes_gym.subjects import load_subject

AB, SCI = "cousin2019/AB", "cousin2019/SCI"
RPM50 = 50.0 * 2.0 * math.pi / 60.0
Q = np.linspace(0.0, 2.0 * math.pi, 3600, endpoint=False)


@pytest.fixture(scope="module")
def ab():
    return CyclePlant(AB)


@pytest.fixture(scope="module")
def ab_split():
    return CyclePlant(AB, split=True)


def _fd(f, q, h=1e-6):
    return (f(q + h) - f(q - h)) / (2.0 * h)


def _random_state(plant, rng):
    x = plant.initial_state(rng.uniform(-7.0, 7.0), rng.uniform(-8.0, 8.0))
    if plant.split:
        x[2], x[3] = rng.uniform(-7.0, 7.0), rng.uniform(-8.0, 8.0)
    x[plant.a0:plant.mu0] = rng.uniform(0.0, 1.0, 6)
    x[plant.mu0:] = rng.uniform(0.2, 1.0, 6)
    u = np.r_[rng.uniform(0.0, 500.0, 6), rng.uniform(-8.0, 8.0, plant.n_u - 6)]
    tau_d = rng.uniform(-3.0, 3.0, 2) if plant.split else float(rng.uniform(-3.0, 3.0))
    return x, u, tau_d


# --- layout -----------------------------------------------------------------------------------------
def test_layouts(ab, ab_split):
    assert ab.n_x == N_X == 14 and ab.n_u == N_U == 7 and ab_split.n_x == N_X_SPLIT == 16
    assert ab_split.n_u == N_U_SPLIT == 8 and len(PARAM_NAMES) == N_PARAMS == ab.p.size
    assert ab.state_names[:2] == ("q", "q_dot") and ab.state_names[A0] == "activation_RQ"
    assert ab.state_names[MU0] == "fatigue_RQ" and ab.input_names[-1] == "motor_current"
    assert ab_split.state_names[:4] == ("q_R", "q_dot_R", "q_L", "q_dot_L")
    assert ab_split.input_names[-2:] == ("motor_current_R", "motor_current_L")
    assert MUSCLES == ("RQ", "RH", "RG", "LQ", "LH", "LG")
    x = ab_split.initial_state(0.5, 2.0)
    assert x[2] == pytest.approx(0.5 + math.pi) and x[3] == 2.0 and np.all(x[10:] == 1.0)
    with pytest.raises(ValueError, match="not 'cycle'"):
        CyclePlant("kirsch2016/P1")
    with pytest.raises(ValueError, match="region_fraction"):
        CyclePlant(AB, region_fraction=0.0)
    with pytest.raises(ValueError, match="pw_max"):
        CyclePlant(AB, pw_max=600.0)


# --- spec sec. 3: closed chain ----------------------------------------------------------------------
@pytest.mark.parametrize("subject", [AB, load_subject(AB).with_values(x_c=0.70, y_c=-0.05, l_c=0.15)])
def test_chain_closes_for_every_crank_angle(subject):
    plant = CyclePlant(subject)
    v = plant.subject.values
    theta = np.linspace(-4 * math.pi, 4 * math.pi, 20001)  # unwrapped, both directions
    k = plant.leg_kinematics(theta)
    phi_t = k["hip_flexion"] - v["psi"]
    knee = v["l_t"] * np.stack([np.cos(phi_t), np.sin(phi_t)])
    pedal = np.stack([v["x_c"] + v["l_c"] * np.sin(theta), v["y_c"] + v["l_c"] * np.cos(theta)])
    assert np.max(np.abs(np.hypot(*(pedal - knee)) - v["l_s"])) < 1e-12
    # the shank direction is the thigh's turned by the knee flexion (full position closure)
    phi_s = phi_t - k["knee_flexion"]
    rebuilt = knee + v["l_s"] * np.stack([np.cos(phi_s), np.sin(phi_s)])
    assert np.max(np.abs(rebuilt - pedal)) < 1e-12
    # the knee is above the hip-pedal line (the cycling branch, spec sec. 3)
    assert np.all(pedal[0] * knee[1] - pedal[1] * knee[0] > 0)
    # periodic and continuous: no wrap of the hip angle
    assert np.max(np.abs(np.diff(k["hip_flexion"]))) < 1e-2


def test_default_joint_ranges_match_spec(ab):
    k = ab.leg_kinematics(Q)
    knee, hip = np.degrees(k["knee_flexion"]), np.degrees(k["hip_flexion"])
    assert (knee.min(), knee.max()) == pytest.approx((21.1, 104.1), abs=0.06)
    assert (hip.min(), hip.max()) == pytest.approx((66.4, 119.2), abs=0.06)
    qd = np.degrees(Q)
    assert qd[knee.argmin()] == pytest.approx(83.8, abs=0.15)  # far dead centre atan2(x_c, y_c)
    assert qd[knee.argmax()] == pytest.approx(263.8, abs=0.15)
    assert qd[hip.argmin()] == pytest.approx(97.0, abs=0.5)
    assert qd[hip.argmax()] == pytest.approx(299.0, abs=0.5)
    # coarse table of spec sec. 4 (rounded to 1 deg / 0.01)
    table = {0: (66, 104, .64, .42, -.22), 90: (22, 67, -.17, .09, .26), 180: (74, 83, -.61, -.31, .30),
             270: (104, 116, .07, -.25, -.32), 330: (84, 115, .54, .26, -.28)}
    for deg, (tk, th, tq, tg, thh) in table.items():
        kk = ab.leg_kinematics(math.radians(deg))
        T = ab.transfer_ratios(math.radians(deg))
        assert math.degrees(kk["knee_flexion"]) == pytest.approx(tk, abs=0.6)
        assert math.degrees(kk["hip_flexion"]) == pytest.approx(th, abs=0.6)
        assert (T[0], T[2], T[1]) == pytest.approx((tq, tg, thh), abs=0.006)


# --- spec sec. 4: transfer ratios are joint-angle derivatives ----------------------------------------
def test_transfer_ratios_match_finite_differences(ab):
    q = Q[::7]
    knee = lambda t: ab.leg_kinematics(t)["knee_flexion"]
    hip = lambda t: ab.leg_kinematics(t)["hip_flexion"]
    dk, dh = _fd(knee, q), _fd(hip, q)
    k = ab.leg_kinematics(q)
    np.testing.assert_allclose(k["dknee_dq"], dk, atol=1e-8)
    np.testing.assert_allclose(k["dhip_dq"], dh, atol=1e-8)
    T = ab.transfer_ratios(q)
    kappa = ab.subject["kappa_H"]
    np.testing.assert_allclose(T[0], -dk, atol=1e-8)
    np.testing.assert_allclose(T[1], dk - kappa * dh, atol=1e-8)
    np.testing.assert_allclose(T[2], -dh, atol=1e-8)
    # left leg is the right leg half a revolution later
    np.testing.assert_allclose(T[3:], ab.transfer_ratios(q + math.pi)[:3], atol=1e-14)
    # maxima of spec sec. 4
    T = ab.transfer_ratios(Q)
    for m, (tmax, at) in zip(range(3), [(0.663, 21.0), (0.449, 127.0), (0.503, 37.0)]):
        assert T[m].max() == pytest.approx(tmax, abs=1e-3)
        assert math.degrees(Q[T[m].argmax()]) == pytest.approx(at, abs=1.0)


# --- spec sec. 5: inertia, gravity, Properties 2.1 and 2.7 -------------------------------------------
def test_inertia_derivative_and_gravity_are_exact_derivatives(ab):
    q = Q[::11]
    M = lambda t: ab.crank_terms(t)["M"]
    t = ab.crank_terms(q)
    np.testing.assert_allclose(t["dM"], _fd(M, q), atol=2e-9)
    np.testing.assert_allclose(t["G"], _fd(ab.potential_energy, q), atol=1e-8)
    leg = ab.leg_kinematics(q)
    np.testing.assert_allclose(leg["gravity"], _fd(lambda s: ab.leg_kinematics(s)["potential"], q), atol=1e-8)
    # M_leg is the kinetic energy of the segments: compare with finite-difference COM velocities
    v = ab.subject.values
    def coms(s):
        k = ab.leg_kinematics(s)
        phi_t = k["hip_flexion"] - v["psi"]
        phi_s = phi_t - k["knee_flexion"]
        knee = v["l_t"] * np.stack([np.cos(phi_t), np.sin(phi_t)])
        return (v["r_t"] * np.stack([np.cos(phi_t), np.sin(phi_t)]),
                knee + v["r_s"] * np.stack([np.cos(phi_s), np.sin(phi_s)]), phi_t, phi_s)
    (tp, sp, ftp, fsp), (tm, sm, ftm, fsm) = coms(q + 1e-6), coms(q - 1e-6)
    vt, vs = (tp - tm) / 2e-6, (sp - sm) / 2e-6
    wt, ws = (ftp - ftm) / 2e-6, (fsp - fsm) / 2e-6
    M_leg = v["m_t"] * (vt**2).sum(0) + v["I_t"] * wt**2 + v["m_s"] * (vs**2).sum(0) + v["I_s"] * ws**2
    np.testing.assert_allclose(leg["inertia"], M_leg, rtol=1e-8)


def test_inertia_bounds_and_sanity_numbers(ab):
    t = ab.crank_terms(Q, RPM50)
    b = ab.property_bounds()
    assert b["c_m"] == pytest.approx(0.512, abs=1e-3) and b["c_M"] == pytest.approx(0.866, abs=1e-3)
    assert np.all(t["M"] >= b["c_m"]) and np.all(t["M"] <= b["c_M"]) and b["c_m"] > ab.subject["J_c"]
    assert (t["dM"].min(), t["dM"].max()) == pytest.approx((-0.56, 0.27), abs=0.005)
    assert b["c_V"] == pytest.approx(0.28, abs=0.005)
    assert (t["G"].min(), t["G"].max()) == pytest.approx((-4.2, 3.4), abs=0.05)
    assert b["c_G"] == pytest.approx(4.23, abs=0.01)
    g1 = ab.leg_kinematics(Q)["gravity"]
    assert (g1.min(), g1.max()) == pytest.approx((-12.9, 8.8), abs=0.05)
    Vq = t["V"] * RPM50
    assert (Vq.min(), Vq.max()) == pytest.approx((-7.7, 3.7), abs=0.05)
    # Property 2.2: |V| <= c_V |q_dot|; Property 2.4: |P| <= c_P1 + c_P2 |q_dot|
    assert np.all(np.abs(t["V"]) <= b["c_V"] * RPM50 + 1e-12)
    assert np.all(np.abs(t["P"]) <= b["c_P1"] + b["c_P2"] * RPM50 + 1e-12)
    assert (b["c_P1"], b["c_P2"]) == pytest.approx((1.75, 0.16), abs=0.01)


def test_skew_symmetry_along_a_trajectory(ab):
    """Property 2.7: M_dot - 2 V = 0, with M_dot by finite differences of M(q(t))."""
    x = ab.initial_state(0.3, 4.0)
    u = np.r_[np.zeros(6), 3.0]  # smooth inputs, so the finite difference is O(dt^2) accurate
    dt = 1e-3
    xs = [x]
    for _ in range(1500):
        xs.append(ab.step(xs[-1], u, dt))
    xs = np.array(xs)
    M = ab.crank_terms(xs[:, 0])["M"]
    M_dot = (M[:-4] - 8 * M[1:-3] + 8 * M[3:-1] - M[4:]) / (12 * dt)  # fourth-order central
    V = ab.crank_terms(xs[2:-2, 0], xs[2:-2, 1])["V"]
    assert np.max(np.abs(M_dot - 2 * V)) < 1e-6 * np.max(np.abs(M_dot))
    assert np.max(np.abs(M_dot)) > 0.5  # the check is not vacuous


def test_frictionless_coast_conserves_energy(ab):
    """No friction, damping, muscles or motor: kinetic + gravity (+ elastic) energy is constant."""
    for k_P in (0.0, 1.0):
        plant = CyclePlant(ab.subject.with_values(b_c=0.0, b_h=0.0, b_k=0.0, k_P=k_P))
        # elastic potential: the mean-removed elastic torque integrates to a periodic function
        grid = np.linspace(0.0, 2 * math.pi, 2049)
        U_el = CubicSpline(grid, plant.crank_terms(grid)["P"], bc_type="periodic").antiderivative()

        def energy(x):
            U = plant.potential_energy(x[0]) + U_el(x[0] % (2 * math.pi))
            return 0.5 * plant.crank_terms(x[0])["M"] * x[1] ** 2 + U

        x = plant.initial_state(0.2, 6.0)
        E0 = energy(x)
        drift = 0.0
        for i in range(50):
            x = plant.step(x, np.zeros(7), 0.1, substeps=100)  # RK4 at 1 ms for 5 s
            drift = max(drift, abs(energy(x) - E0))
        assert x[0] > 25.0  # several revolutions
        assert drift < 1e-6 * abs(E0), (k_P, drift, E0)
        if k_P == 1.0:  # the elastic part does no net work per revolution (spec sec. 6.2)
            assert abs(U_el(2 * math.pi) - U_el(0.0)) < 1e-9


# --- spec sec. 6, 9, 14: passive rider, motor, power meter -------------------------------------------
def test_passive_rider_at_50_rpm(ab):
    X = np.zeros((N_X, Q.size))
    X[0], X[1], X[MU0:] = Q, RPM50, 1.0
    t = ab.crank_terms(Q, RPM50)
    P = t["P"]
    assert P.mean() == pytest.approx(0.56, abs=0.01)                 # spec sec. 6.3 / 14
    assert (P.min(), P.max()) == pytest.approx((-0.37, 2.12), abs=0.01)
    legs = t["V"] * RPM50 + t["G"] + P
    assert legs.mean() == pytest.approx(0.56, abs=0.01) and legs.std() == pytest.approx(4.8, abs=0.05)
    drive = ab.inverse_dynamics(X)                                  # motor torque for q_ddot = 0
    # spec sec. 14 prints 2.55 N m / 2.74 A; its own rows sum to 0.56 + 1.94 = 2.50 N m
    assert drive.mean() == pytest.approx(0.56 + 0.37 * RPM50, abs=0.01)
    assert drive.mean() == pytest.approx(2.55, abs=0.07)
    assert drive.mean() / ab.subject["b_e"] == pytest.approx(2.7, abs=0.05)
    assert (drive.min(), drive.max()) == pytest.approx((-6.8, 8.2), abs=0.1)
    # with that current the crank does not accelerate, and the power meter reads -P on average
    for j in range(0, Q.size, 97):
        u = np.r_[np.zeros(6), drive[j] / ab.subject["b_e"]]
        assert abs(ab.rhs(X[:, j], u)[1]) < 1e-12
    pm = np.array([ab.power_meter(X[:, j], np.r_[np.zeros(6), drive[j] / ab.subject["b_e"]])
                   for j in range(0, Q.size, 10)])
    assert pm.mean() == pytest.approx(-0.56, abs=0.01)             # Cousin's tau_p: -0.13 ... -0.74


def test_power_meter_balances_the_crank_side(ab, ab_split):
    rng = np.random.default_rng(3)
    v = ab.subject.values
    for _ in range(10):
        x, u, tau_d = _random_state(ab, rng)
        qdd = ab.rhs(x, u, tau_d)[1]
        # legs -> spider torque equals what accelerates the cycle side: J_c q_ddot + b_c q_dot - motor
        assert ab.power_meter(x, u, tau_d) == pytest.approx(
            v["J_c"] * qdd + v["b_c"] * x[1] - v["b_e"] * u[6] - tau_d, abs=1e-10)
        assert ab.rider_power(x, u, tau_d) == pytest.approx(ab.power_meter(x, u, tau_d) * x[1])
        xs, us, ts = _random_state(ab_split, rng)
        f = ab_split.rhs(xs, us, ts)
        expect = [0.5 * v["J_c"] * f[1] + 0.5 * v["b_c"] * xs[1] - v["b_e"] * us[6] - ts[0],
                  0.5 * v["J_c"] * f[3] + 0.5 * v["b_c"] * xs[3] - v["b_e"] * us[7] - ts[1]]
        np.testing.assert_allclose(ab_split.power_meter(xs, us, ts), expect, atol=1e-10)


def test_motor_and_disturbance_enter_as_torques(ab):
    x = ab.initial_state(1.0, 3.0)
    base = ab.rhs(x, np.zeros(7))[1]
    M = ab.crank_terms(1.0)["M"]
    assert ab.rhs(x, np.r_[np.zeros(6), 2.0])[1] - base == pytest.approx(2.0 * ab.subject["b_e"] / M)
    assert ab.rhs(x, np.zeros(7), 1.5)[1] - base == pytest.approx(1.5 / M)
    A, B = ab.linearize(x, np.zeros(7))
    assert B[1, 6] == pytest.approx(ab.subject["b_e"] / M) and A[0, 1] == 1.0


# --- spec sec. 7, 12: muscles ------------------------------------------------------------------------
def test_ding_recruitment():
    pw = np.array([0.0, 40.0, 131.4, 200.0, 500.0])
    r = ding_recruitment(pw, 131.4, 194.1, ops=NUMPY)
    assert r[0] == r[1] == r[2] == 0.0
    assert r[3] == pytest.approx(1 - math.exp(-(200 - 131.4) / 194.1))
    assert ding_recruitment(500.0, 131.4, 194.1) == pytest.approx(r[4]) and 0.8 < r[4] < 1.0
    assert np.all(np.diff(r[2:]) > 0)


def test_activation_is_asymmetric_and_fatigue_follows_activation(ab):
    x = ab.initial_state(0.0, 0.0)
    x[A0] = 0.3
    v = ab.subject.values
    u = np.zeros(7)
    u[0] = 300.0
    r = 1 - math.exp(-(300.0 - v["pd0"]) / v["pdt"])
    f = ab.rhs(x, u)
    assert f[A0] == pytest.approx((r - 0.3) / v["T_act"])
    assert f[A0 + 1] == 0.0  # RH at rest, not stimulated
    x[A0 + 3] = 0.8  # LQ relaxing with no stimulation
    assert ab.rhs(x, u)[A0 + 3] == pytest.approx(-0.8 / v["T_deact"])
    x[MU0:] = 0.7
    f = ab.rhs(x, u)
    for m in range(6):
        assert f[MU0 + m] == pytest.approx(fatigue_rate(0.7, x[A0 + m], v["T_f"], v["T_r"], v["mu_min"]))
    assert np.all(CyclePlant(AB, fatigue=False).rhs(x, u)[MU0:] == 0.0)
    # exact first-order responses: rise with T_act, fall with T_deact
    y = ab.initial_state(0.0, 0.0)
    uu = np.zeros(7)
    uu[0] = 500.0
    r = 1 - math.exp(-(500.0 - v["pd0"]) / v["pdt"])
    y1 = ab.step(y, uu, 0.3, substeps=300)
    assert y1[A0] == pytest.approx(r * (1 - math.exp(-0.3 / v["T_act"])), rel=1e-9)
    y2 = ab.step(y1, np.zeros(7), 0.3, substeps=300)
    assert y2[A0] == pytest.approx(y1[A0] * math.exp(-0.3 / v["T_deact"]), rel=1e-9)


def test_muscle_torque_is_the_spec_formula(ab):
    rng = np.random.default_rng(8)
    v = ab.subject.values
    for _ in range(5):
        x, u, _ = _random_state(ab, rng)
        got = ab.muscle_torques(x)
        T = ab.transfer_ratios(x[0])
        for m in range(6):
            k = ab.leg_kinematics(x[0] + (math.pi if m >= 3 else 0.0))
            g = "QHG"[m % 3]
            angle = k["hip_flexion"] if g == "G" else k["knee_flexion"]
            fl = math.exp(-((angle - v[f"theta_opt_{g}"]) / v[f"width_{g}"]) ** 2)
            w = T[m] * x[1]
            fv = max(0.0, 1 - v["c_v"] * w) if w >= 0 else min(v["f_v_max"], 1 - 0.5 * v["c_v"] * w)
            tau = x[MU0 + m] * x[A0 + m] * v[f"tau_max_{g}"] * fl * fv
            assert got[m] == pytest.approx(T[m] * tau, rel=1e-12, abs=1e-14)


def test_stimulating_in_the_region_drives_the_crank_forward(ab):
    for m in range(6):
        on, off = ab.regions()[MUSCLES[m]][0]
        mid = math.radians((on + ((off - on) % 360.0) / 2.0) % 360.0)
        x = ab.initial_state(mid, 0.0)
        x[A0 + m] = 1.0
        assert ab.muscle_torques(x)[m] > 0.0
        x0 = ab.initial_state(mid, 0.0)
        assert ab.rhs(x, np.zeros(7))[1] > ab.rhs(x0, np.zeros(7))[1]


def test_stronger_left_side_scales_only_left_torques():
    weak = CyclePlant(load_subject(AB).with_values(strength_L=0.5))
    x = weak.initial_state(1.0, 2.0)
    x[A0:MU0] = 0.6
    expected = CyclePlant(AB).muscle_torques(x) * [1, 1, 1, 0.5, 0.5, 0.5]
    np.testing.assert_allclose(weak.muscle_torques(x), expected)


def test_ab_and_sci_power_at_50_rpm():
    """Spec sec. 14: rider power above passive with the motor holding 50 RPM (500 Hz control,
    gating with 0.1 s lead, 0.1 s EMD); power as Cousin computes it, mean(q_dot)(mean(tau_pm) - tau_p)."""
    def run(subject, pw, T=4.0, dt=2e-3):
        plant = CyclePlant(subject, fatigue=False)
        line = DelayLine.from_time(plant.emd, dt)
        x = plant.initial_state(0.0, RPM50)
        tau, qd = [], []
        for _ in range(int(T / dt)):
            stim = line.push(plant.gate(x, np.full(6, pw)))
            i = (plant.inverse_dynamics(x) + 2.0 * (RPM50 - x[1])) / plant.subject["b_e"]
            u = np.r_[stim, i]
            tau.append(plant.power_meter(x, u))
            qd.append(x[1])
            x = plant.step(x, u, dt, substeps=2)
        n = int(round(2 * math.pi / RPM50 / dt)) * 2  # last two revolutions
        return np.mean(tau[-n:]), np.array(qd[-n:])

    tau_p, _ = run(AB, 0.0, T=1.2)
    assert tau_p == pytest.approx(-0.56, abs=0.05)
    for subject, pw, watts in [(AB, 100.0, 9.2), (SCI, 500.0, 19.9)]:
        tau, qd = run(subject, pw)
        assert np.all(np.abs(qd - RPM50) < 0.1 * RPM50)
        assert qd.mean() * (tau - tau_p) == pytest.approx(watts, rel=0.1), (subject, pw)
    tau, _ = run(SCI, 100.0, T=1.2)  # below Ding's 131.4 us threshold: nothing above passive
    assert tau == pytest.approx(tau_p, abs=1e-9)


# --- spec sec. 8: stimulation regions ----------------------------------------------------------------
def test_regions_at_default_geometry(ab):
    assert ab.thresholds[:3] == pytest.approx([0.398, 0.269, 0.302], abs=1e-3)
    np.testing.assert_array_equal(ab.thresholds[:3], ab.thresholds[3:])
    spec = {"RQ": (306, 68), "RG": (336, 76), "RH": (90, 185), "LQ": (126, 248), "LG": (156, 256),
            "LH": (270, 5)}
    regions = ab.regions()
    for m, (on, off) in spec.items():
        assert len(regions[m]) == 1
        got_on, got_off = regions[m][0]
        assert abs((got_on - on + 180) % 360 - 180) < 1.0 and abs((got_off - off + 180) % 360 - 180) < 1.0, m
    # kinematic dead zones 76-90 and 256-270 deg: no muscle on
    mask = ab.stimulation_mask(np.radians([80.0, 85.0, 260.0, 265.0]))
    assert np.all(mask == 0.0)
    assert np.all(ab.stimulation_mask(np.radians([10.0, 140.0, 200.0, 330.0])).sum(axis=0) >= 1)


def test_regions_follow_the_lead_and_the_geometry(ab):
    q, qd = np.radians(np.arange(0.0, 360.0, 0.5)), 5.0
    np.testing.assert_array_equal(ab.stimulation_mask(q, qd), ab.stimulation_mask(q + 0.1 * qd, 0.0))
    no_lead = CyclePlant(AB, t_lead=0.0)
    np.testing.assert_array_equal(no_lead.stimulation_mask(q, qd), ab.stimulation_mask(q, 0.0))
    pw = np.array([100.0, 700.0, -5.0, 100.0, 100.0, 100.0])
    x = ab.initial_state(math.radians(10.0), 0.0)
    gated = ab.gate(x, pw)
    np.testing.assert_allclose(gated, ab.stimulation_mask(x[0]) * np.clip(pw, 0, 500))
    assert gated[0] == 100.0 and gated[3] == 0.0
    moved = CyclePlant(load_subject(AB).with_values(x_c=0.70, y_c=-0.10))
    assert moved.regions()["RQ"] != ab.regions()["RQ"]
    assert not np.array_equal(moved.thresholds, ab.thresholds)


# --- spec sec. 11: split crank ------------------------------------------------------------------------
def test_split_crank_is_two_one_dof_systems(ab, ab_split):
    qR = Q[::5]
    q = np.stack([qR, qR + math.pi])
    s = ab_split.crank_terms(q, RPM50)
    c = ab.crank_terms(qR, RPM50)
    for name in ("M", "dM", "G", "P"):
        np.testing.assert_allclose(s[name].sum(axis=0), c[name], atol=1e-12)
    np.testing.assert_allclose(ab_split.transfer_ratios(q), ab.transfer_ratios(qR), atol=1e-14)
    # unbalanced legs: large ripple per side at constant 50 RPM (spec sec. 11, without friction)
    side = s["V"][0] * RPM50 + s["G"][0] + s["P"][0]
    assert side.mean() == pytest.approx(0.28, abs=0.01) and side.std() == pytest.approx(9.3, abs=0.1)
    assert (side.min(), side.max()) == pytest.approx((-17.0, 12.0), abs=0.5)
    # sides are independent: the left motor does not move the right crank
    x = ab_split.initial_state(0.4, 3.0, q_L=2.0, q_dot_L=-1.0)
    f0 = ab_split.rhs(x, np.zeros(8))
    f1 = ab_split.rhs(x, np.r_[np.zeros(7), 4.0])
    assert f1[1] == f0[1] and f1[3] > f0[3]
    # the split mask uses each side's own angle
    m = ab_split.stimulation_mask(x[0], x[1], x[2], x[3])
    np.testing.assert_array_equal(m[:3], ab.stimulation_mask(x[0], x[1])[:3])
    np.testing.assert_array_equal(m[3:], ab.stimulation_mask(x[2] - math.pi, x[3])[3:])


# --- backends -----------------------------------------------------------------------------------------
@pytest.mark.parametrize("split", [False, True])
def test_math_numpy_casadi_numba_agree(split):
    plant = CyclePlant(SCI, split=split)
    rng = np.random.default_rng(21 + split)
    cases = [_random_state(plant, rng) for _ in range(16)]
    f_ca = plant.casadi_function()
    X = np.array([c[0] for c in cases]).T
    U = np.array([c[1] for c in cases]).T
    TAU = np.array([c[2] for c in cases]).T
    F_np = np.array(cycle_model("numpy", split).rhs(X, U, TAU, plant.p))
    for j, (x, u, tau_d) in enumerate(cases):
        f = plant.rhs(x, u, tau_d)
        scale = np.maximum(1.0, np.abs(f))
        assert np.all(np.abs(np.array(f_ca(x, u, tau_d, plant.p)).ravel() - f) <= 1e-10 * scale)
        assert np.all(np.abs(F_np[:, j] - f) <= 1e-10 * scale)
    # one RK4 step on every backend, and the env's compiled batch kernel
    h, n = 1e-3, 3
    step_np = cycle_step_kernel(split, "numpy")(X, U, TAU, plant.p, h, n)
    batch, _ = cycle_env_kernels(split, "numba")[0](X, U, np.ascontiguousarray(TAU), np.tile(plant.p, (X.shape[1], 1)),
                                                    h, n)
    step_ca = plant.casadi_step(h * n, n)
    for j, (x, u, tau_d) in enumerate(cases):
        xm = plant.step(x, u, h * n, substeps=n, tau_d=tau_d)
        np.testing.assert_allclose(step_np[:, j], xm, rtol=1e-12, atol=1e-12)
        np.testing.assert_array_equal(batch[:, j], xm)  # numba repeats the math arithmetic exactly
        np.testing.assert_allclose(np.array(step_ca(x, u, tau_d, plant.p)).ravel(), xm, rtol=1e-10, atol=1e-10)


def test_linearize_matches_finite_differences(ab_split):
    rng = np.random.default_rng(4)
    for plant in (CyclePlant(AB), ab_split):
        x, u, tau_d = _random_state(plant, rng)
        A, B = plant.linearize(x, u, tau_d)
        for j in range(plant.n_x):
            e = np.zeros(plant.n_x)
            e[j] = 1e-6
            fd = (plant.rhs(x + e, u, tau_d) - plant.rhs(x - e, u, tau_d)) / 2e-6
            np.testing.assert_allclose(A[:, j], fd, rtol=1e-5, atol=1e-5)
        for j in range(plant.n_u):
            e = np.zeros(plant.n_u)
            e[j] = 1e-4
            fd = (plant.rhs(x, u + e, tau_d) - plant.rhs(x, u - e, tau_d)) / 2e-4
            np.testing.assert_allclose(B[:, j], fd, rtol=1e-5, atol=1e-6)


def test_casadi_crank_terms_match_numpy(ab, ab_split):
    f = ab.casadi_crank_terms()
    out = f(0.7, 4.0, ab.p)
    t = ab.crank_terms(0.7, 4.0)
    for k, name in enumerate(("M", "dM", "G", "P")):
        assert float(out[k]) == pytest.approx(float(t[name]), abs=1e-12)
    np.testing.assert_allclose(np.array(out[4]).ravel(), ab.transfer_ratios(0.7), atol=1e-12)
    fs = ab_split.casadi_crank_terms()
    out = fs([0.7, 2.0], [4.0, 3.0], ab_split.p)
    t = ab_split.crank_terms(np.array([0.7, 2.0]), np.array([4.0, 3.0]))
    np.testing.assert_allclose(np.array(out[3]).ravel(), t["P"], atol=1e-12)


def test_env_batch_kernel_runs_finite(ab):
    """The env's compiled batch step (speed is measured in benchmarks/, not here)."""
    N = 64
    rng = np.random.default_rng(0)
    X = np.array([_random_state(ab, rng)[0] for _ in range(N)]).T
    U = np.vstack([rng.uniform(0, 500, (6, N)), rng.uniform(-3, 3, (1, N))])
    TAU, P = np.zeros(N), np.tile(ab.p, (N, 1))
    advance = cycle_env_kernels(False, "numba")[0]
    for _ in range(20):
        X, _ = advance(X, U, TAU, P, 1e-3, 2)
    assert np.all(np.isfinite(X))


# --- delay line -----------------------------------------------------------------------------------------
def test_delay_line_delays_by_whole_steps_and_resets_per_env():
    line = DelayLine(3, (2, 4))
    outs = [line.push(np.full((2, 4), float(k))) for k in range(6)]
    assert all(np.all(o == 0.0) for o in outs[:3])
    assert [float(o[0, 0]) for o in outs[3:]] == [0.0, 1.0, 2.0]
    line.reset(index=[1])
    out = line.push(np.full((2, 4), 9.0))
    assert np.all(out[:, [0, 2, 3]] == 3.0) and np.all(out[:, 1] == 0.0)
    np.testing.assert_array_equal(DelayLine(0).push([1, 2, 3, 4, 5, 6]), [1, 2, 3, 4, 5, 6])
    assert DelayLine.from_time(0.1, 0.002).steps == 50
    with pytest.raises(ValueError, match="whole number"):
        DelayLine.from_time(0.1, 0.003)
    with pytest.raises(ValueError, match="steps"):
        DelayLine(-1)


@pytest.mark.slow
def test_sci_cycling_fatigue_calibration():
    """Spec sec. 12 (cycling-calibrated SCI): 500 us, motor holding 50 RPM; about -30 % power in
    about 4 min (Haapala 2008) and the tabulated quadriceps fatigue mu_Q(60 s) = 0.85."""
    plant = CyclePlant(SCI)
    step = cycle_step_kernel(False, "numba")
    dt = 2e-3
    line = DelayLine.from_time(plant.emd, dt)
    x = plant.initial_state(0.0, RPM50)
    n_rev = int(round(2 * math.pi / RPM50 / dt))
    tau_p = -plant.crank_terms(Q, RPM50)["P"].mean()
    tau, qd, seen = [], [], {}
    for k in range(int(240.0 / dt)):
        stim = line.push(plant.gate(x, np.full(6, 500.0)))
        i = (plant.inverse_dynamics(x) + 2.0 * (RPM50 - x[1])) / plant.subject["b_e"]
        u = np.r_[stim, i]
        tau.append(plant.power_meter(x, u))
        qd.append(x[1])
        x = step(x, u, 0.0, plant.p, dt / 2, 2)
        t = round((k + 1) * dt, 6)
        if t in (10.0, 60.0, 240.0):
            seen[t] = (np.mean(qd[-2 * n_rev:]) * (np.mean(tau[-2 * n_rev:]) - tau_p), x[MU0])
    assert seen[10.0][0] == pytest.approx(19.2, rel=0.1)
    assert seen[60.0][1] == pytest.approx(0.85, abs=0.03)
    assert 0.6 < seen[240.0][0] / seen[10.0][0] < 0.8
