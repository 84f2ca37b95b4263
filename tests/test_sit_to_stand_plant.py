"""Sit-to-stand plant: subject data, the twin, the force laws, static equilibria (spec sit_to_stand.md)."""

from __future__ import annotations

import math

import casadi as ca
import gymnasium as gym
import numpy as np
import pytest

from fes_gym.errors import ConfigError
from fes_gym.physiology import CASADI, MATH, fatigue_after
from fes_gym.plants.planar import MujocoTree, SymbolicTree
from fes_gym.plants.planar.agreement import twin_errors
from fes_gym.plants.sit_to_stand import (
    ROW,
    SitToStandSim,
    body_tree,
    body_weight_N,
    force_kernels,
    hinge_from_anatomical,
    parameter_vector,
)
from fes_gym.plants.sit_to_stand_forces import DIAGNOSTICS, SIGN, I, make_laws
from fes_gym.plants.sit_to_stand_params import NAMES
from fes_gym.subjects import list_subjects, load_subject

SUBJECTS = list_subjects("sit_to_stand")
S1 = load_subject("molazadeh2020/S1")


def _random_inputs(rng: np.random.Generator, n: int) -> tuple[np.ndarray, ...]:
    """Hinge states around the rise, muscle states, commands, disturbances (columns)."""
    phi = np.stack([rng.uniform(-0.3, 0.4, n), rng.uniform(0.0, 1.8, n), rng.uniform(-0.2, 2.0, n)])
    Q = phi * np.array(SIGN)[:, None]
    QD = rng.uniform(-3.0, 3.0, (3, n))
    X = np.stack([rng.uniform(0, 1, n), rng.uniform(0, 1, n), rng.uniform(0.2, 1, n), rng.uniform(0.2, 1, n)])
    U = np.stack([rng.uniform(0, 1, n), rng.uniform(0, 1, n), rng.uniform(-60, 60, n), rng.uniform(-60, 60, n),
                  rng.uniform(-9, 9, n), rng.uniform(-9, 9, n)])
    D = rng.uniform(-5, 5, (3, n))
    return Q, QD, X, U, D


# --- subject data ---------------------------------------------------------------------------------
def test_shipped_subjects_have_a_source_per_parameter_and_table_5_fatigue():
    assert {"molazadeh2020/S1", "molazadeh2020/S2", "molazadeh2020/S3", "molazadeh2020/P4"} <= set(SUBJECTS)
    for sid in SUBJECTS:
        s = load_subject(sid)
        assert list(s.values) == list(NAMES) and s.muscle_form == "quadratic_capped"
        assert all(s.sources.get(n, "").strip() for n in NAMES), sid
    table5 = {"S1": (24.6, 38.6, 23.0, 47.0), "S2": (20.2, 50.8, 17.9, 42.0), "S3": (25.2, 43.3, 21.6, 49.1)}
    for name, values in table5.items():
        s = load_subject(f"molazadeh2020/{name}")
        assert (s["T_f_L"], s["T_r_L"], s["T_f_R"], s["T_r_R"]) == values
        assert "Table 5" in s.sources["T_f_L"]
    assert S1["m_hat"] == 50.85 and S1["hip_Km"] * S1["hip_i_max"] == pytest.approx(54.0)  # spec sec. 3, 6.1


@pytest.mark.parametrize("name, value, field", [("com_thigh", 0.5, "com_thigh"), ("I_s", 10.0, "I_s"),
                                                ("mu_min", 1.0, "mu_min"), ("bos_front", -0.1, "bos_front")])
def test_inconsistent_subjects_are_refused_naming_the_field(name, value, field):
    mapping = S1.to_mapping()
    mapping["parameters"][name] = {"value": value}
    with pytest.raises(ConfigError, match=field):
        gym.make("fes_gym/SitToStand-v0", subject=mapping)


# --- the twin -------------------------------------------------------------------------------------
@pytest.mark.parametrize("subject_id", SUBJECTS)
def test_mujoco_and_casadi_twins_agree_on_the_subjects_tree(subject_id):
    errors = twin_errors(body_tree(load_subject(subject_id).values), np.random.default_rng(0), n_states=20)
    assert max(errors.values()) < 1e-8, errors


def test_closed_form_kinematics_match_the_cores_sites_and_com():
    tree = body_tree(S1.values)
    sim, sym = MujocoTree(tree, timestep_s=1e-3), SymbolicTree(tree)
    kin = make_laws(MATH).kinematics
    p = parameter_vector(S1.values)
    rng = np.random.default_rng(1)
    for _ in range(20):
        q, qd = rng.uniform(-2, 2, 3), rng.uniform(-3, 3, 3)
        sim.set_state(q, qd)
        hip, sh, jh, js, com = kin(q, qd, p)
        for site, got, jac in (("hip", hip, jh), ("shoulder", sh, js)):
            np.testing.assert_allclose(got[:2], sim.site_xz(site), atol=1e-12)
            np.testing.assert_allclose(got[2:], sim.site_velocity_xz(site), atol=1e-12)
            np.testing.assert_allclose(np.reshape(jac, (2, 3)), sim.site_jacobian_xz(site), atol=1e-12)
        np.testing.assert_allclose(com[:2], np.array(sym.com(q)).ravel(), atol=1e-12)


def test_forces_agree_across_numba_numpy_and_casadi_and_drive_the_casadi_twin():
    rng = np.random.default_rng(2)
    n = 16
    Q, QD, X, U, D = _random_inputs(rng, n)
    P = np.repeat(parameter_vector(S1.values)[:, None], n, axis=1)
    CAP = np.full(n, 0.3 * body_weight_N(S1.values))
    outs = {}
    for backend in ("numba", "numpy"):
        _, evaluate = force_kernels(backend, True)
        out = np.zeros((3 + len(DIAGNOSTICS), n))
        evaluate(Q, QD, X, U, D, P, CAP, out)
        outs[backend] = out
    np.testing.assert_allclose(outs["numpy"], outs["numba"], rtol=1e-12, atol=1e-9)
    # casadi: the same laws on symbols, then the twin's forward dynamics against MuJoCo's
    q, qd, x, u, d = (ca.SX.sym(s, k) for s, k in (("q", 3), ("qd", 3), ("x", 4), ("u", 6), ("d", 3)))
    laws = make_laws(CASADI)
    Qc = ca.vertcat(*laws.forces(q, qd, x, u, d, list(P[:, 0]), CAP[0])[:3])
    tree = body_tree(S1.values)
    sym, sim = SymbolicTree(tree), MujocoTree(tree, timestep_s=1e-3)
    f = ca.Function("f", [q, qd, x, u, d], [Qc, sym.forward_dynamics(q, qd, Qc)])
    for j in range(n):
        gen, qdd = (np.array(v).ravel() for v in f(Q[:, j], QD[:, j], X[:, j], U[:, j], D[:, j]))
        np.testing.assert_allclose(gen, outs["numba"][:3, j], rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(sim.accelerations(Q[:, j], QD[:, j], gen), qdd, rtol=1e-8, atol=1e-8)


# --- the laws -------------------------------------------------------------------------------------
def test_seat_pushes_only_below_its_surface_with_damping_and_friction():
    laws = make_laws(MATH)
    p = parameter_vector(S1.values)
    seat_z = S1["h_seat"] - S1["h_ankle"]
    X, U, D = (0.0, 0.0, 1.0, 1.0), (0.0,) * 6, (0.0,) * 3
    out = laws.forces
    # F_n = k depth (1 - z'/v): still, pressing in at v (doubled), leaving at v (zero), above the seat
    for depth, zd, expect in ((0.01, 0.0, S1["k_seat"] * 0.01), (0.01, -0.03, 2 * S1["k_seat"] * 0.01),
                              (0.01, 0.03, 0.0), (-0.01, 0.0, 0.0)):
        z = seat_z - depth
        # the knee angle that puts the hip at height z with a vertical shank, the thigh behind the knee
        knee = math.pi / 2 + math.asin((S1["L_shank"] - z) / S1["L_thigh"])
        q = np.array([0.0, knee, 0.0])
        J = np.reshape(laws.kinematics(q, (0.0, 0.0, 0.0), p)[2], (2, 3))
        qd = np.linalg.lstsq(J, np.array([0.0, zd]), rcond=None)[0]
        r = out(q, qd, X, U, D, p, 0.0)
        assert r[ROW["seat_Fz"]] == pytest.approx(expect, rel=1e-6, abs=1e-9)
        assert r[ROW["seat_Fx"]] == pytest.approx(0.0, abs=1e-6 * max(expect, 1.0))  # no sliding
    # sliding forward: friction mu F_n backwards, saturated by tanh beyond v_slip
    knee = math.pi / 2 + math.asin((S1["L_shank"] - (seat_z - 0.01)) / S1["L_thigh"])
    q = np.array([0.0, knee, 0.0])
    J = np.reshape(laws.kinematics(q, (0.0, 0.0, 0.0), p)[2], (2, 3))
    qd = np.linalg.lstsq(J, np.array([0.2, 0.0]), rcond=None)[0]
    r = out(q, qd, X, U, D, p, 0.0)
    assert r[ROW["seat_Fx"]] == pytest.approx(-S1["mu_seat"] * r[ROW["seat_Fz"]] * math.tanh(0.2 / S1["v_slip"]))


def test_handle_pushes_only_inside_the_arm_length_and_within_its_bound():
    laws = make_laws(MATH)
    p = parameter_vector(S1.values)
    X, U, D = (0.0, 0.0, 1.0, 1.0), (0.0,) * 6, (0.0,) * 3
    leaning = hinge_from_anatomical((0.0, 1.5, 2.0))  # seated, trunk leaning over the handles
    _, sh, _, _, _ = laws.kinematics(leaning, (0.0, 0.0, 0.0), p)
    dist = math.hypot(sh[0] - S1["handle_x"], sh[1] - S1["handle_z"])
    assert dist < S1["arm_length"]  # the arms are loaded
    for cap in (0.0, 50.0, 1e4):
        r = laws.forces(leaning, (0.0, 0.0, 0.0), X, U, D, p, cap)
        F = np.array([r[ROW["handle_Fx"]], r[ROW["handle_Fz"]]])
        expect = min(S1["k_arm"] * (S1["arm_length"] - dist), cap)
        assert np.hypot(*F) == pytest.approx(expect, rel=1e-12, abs=1e-12)
        if expect > 0:  # along handle -> shoulder: a push, and an upward one with the hands below the shoulders
            direction = np.array([sh[0] - S1["handle_x"], sh[1] - S1["handle_z"]]) / dist
            np.testing.assert_allclose(F / np.hypot(*F), direction, atol=1e-12)
            assert F[1] > 0.0
    standing = hinge_from_anatomical((0.0, 0.09, 0.05))
    r = laws.forces(standing, (0.0, 0.0, 0.0), X, U, D, p, 1e4)
    assert r[ROW["handle_Fx"]] == r[ROW["handle_Fz"]] == 0.0  # standing: out of reach, never a pull


def test_motors_quadriceps_and_passive_moments_enter_the_right_joints():
    laws = make_laws(MATH)
    p = parameter_vector(S1.values)
    q = hinge_from_anatomical((0.1, 0.8, 0.9))
    base = laws.forces(q, (0.0,) * 3, (0.0, 0.0, 1.0, 1.0), (0.0,) * 6, (0.0,) * 3, p, 0.0)
    # +20 N m knee motor on the left leg: +20 on the knee-flexion hinge (SIGN[1] = +1), nowhere else
    r = laws.forces(q, (0.0,) * 3, (0.0, 0.0, 1.0, 1.0), (0.0, 0.0, 20.0, 0.0, 0.0, 0.0), (0.0,) * 3, p, 0.0)
    np.testing.assert_allclose(np.subtract(r[:3], base[:3]), [0.0, 20.0, 0.0], atol=1e-12)
    # +2 A on the right hip: K_m i of hip flexion = -K_m i on the hinge
    r = laws.forces(q, (0.0,) * 3, (0.0, 0.0, 1.0, 1.0), (0.0, 0.0, 0.0, 0.0, 0.0, 2.0), (0.0,) * 3, p, 0.0)
    np.testing.assert_allclose(np.subtract(r[:3], base[:3]), [0.0, 0.0, -S1["hip_Km"] * 2.0], atol=1e-12)
    # ... and none beyond 30 rpm in the direction of motion, the full moment against it
    fast = np.array([0.0, 0.0, -1.1 * S1["hip_omega_max"]])  # hip flexing at 1.1 omega_max
    u = (0.0, 0.0, 0.0, 0.0, 0.0, 2.0)
    r = laws.forces(q, fast, (0.0, 0.0, 1.0, 1.0), u, (0.0,) * 3, p, 0.0)
    assert r[ROW["hip_motor_torque_R"]] == 0.0
    r = laws.forces(q, -fast, (0.0, 0.0, 1.0, 1.0), u, (0.0,) * 3, p, 0.0)
    assert r[ROW["hip_motor_torque_R"]] == pytest.approx(2.0 * S1["hip_Km"])
    # the left quadriceps at full activation, fresh: psi(phi_k) * mu, an extension moment
    r = laws.forces(q, (0.0,) * 3, (1.0, 0.0, 0.5, 1.0), (0.0,) * 6, (0.0,) * 3, p, 0.0)
    psi = S1["c0"] + S1["c1"] * 0.8 + S1["c2"] * 0.8 ** 2
    assert r[ROW["fes_torque_L"]] == pytest.approx(0.5 * psi) and r[ROW["fes_torque_R"]] == 0.0
    assert r[1] - base[1] == pytest.approx(-0.5 * psi)
    # passive knee, both legs: 2 x the d-form of eq. 4.2, resisting flexion
    d = [S1[f"knee_{k}"] for k in ("phi0", "d1", "d2", "d3", "d4", "d5", "d6")]
    pas = d[1] * (0.8 - d[0]) + d[3] * math.exp(d[4] * 0.8) - d[5] * math.exp(d[6] * 0.8)
    assert base[ROW["passive_knee"]] == pytest.approx(2 * pas)


def test_muscle_step_is_exact_for_activation_and_follows_each_legs_fatigue():
    laws = make_laws(MATH)
    p = parameter_vector(S1.values)
    x = (0.2, 0.2, 1.0, 1.0)
    a_l, a_r, mu_l, mu_r = laws.muscle_step(x, (1.0, 1.0), 0.1, p, True)
    assert a_l == pytest.approx(1.0 - 0.8 * math.exp(-0.1 / S1["T_a"]), rel=1e-14) and a_l == a_r
    assert mu_l < 1.0 and mu_r < mu_l  # the right leg (T_f 23.0 s) fatigues faster than the left (24.6 s)
    # constant activation: the fatigue step is the exact solution of eq. 5.25
    mu = laws.muscle_step((1.0, 1.0, 0.7, 0.7), (1.0, 1.0), 2.0, p, True)[2]
    assert mu == pytest.approx(fatigue_after(2.0, 0.7, 1.0, S1["T_f_L"], S1["T_r_L"], S1["mu_min"]), rel=1e-12)
    assert laws.muscle_step(x, (1.0, 1.0), 0.1, p, False)[2:] == (1.0, 1.0)


# --- equilibria and the env -----------------------------------------------------------------------
def _hold(env_id="fes_gym/SitToStandMotor-v0", steps=200, **kw):
    env = gym.make(env_id, **kw)
    obs, info = env.reset(seed=0)
    infos = [info]
    for _ in range(steps):
        obs, _, term, trunc, info = env.step(np.zeros(env.action_space.shape))
        infos.append(info)
        assert not (term or trunc)
    return infos


def test_seated_at_rest_stays_at_rest():
    infos = _hold(steps=200)  # 2 s, no input at all (motor-only, zero torque)
    start, end = infos[0], infos[-1]
    np.testing.assert_allclose(end["angle"], start["angle"], atol=1e-6)
    assert np.max(np.abs(end["angular_velocity"])) < 1e-5
    assert start["seated"] and end["seated"] and end["seat_off_time"] < 0
    # the body's weight is carried by the seat and the feet: F_seat + F_ankle = m g, the handles free
    weight = body_weight_N(S1.values)
    assert end["seat_force_N"][1] + end["ankle_reaction_N"][1] == pytest.approx(weight, rel=1e-4)
    assert end["handle_force_N"] == 0.0 and end["seat_force_N"][1] > 0.5 * weight
    np.testing.assert_allclose(start["angle"], [0.0, math.pi / 2, math.pi / 2], atol=0.05)


def test_rest_between_trials_reseats_and_recovers_fatigue():
    env = gym.make("fes_gym/SitToStandFES-v0", task={"trial_s": 1.0, "iterations": 2, "rest_s": 60.0, "rise_s": 0.5,
                                                     "ss_window": (0.5, 1.0)})
    env.reset(seed=0, options={"fatigue": 0.9})
    a = np.array([1.0, 1.0, 0.0, 0.0])  # full stimulation, hip motors off
    for _ in range(99):
        _, _, term, trunc, info = env.step(a)
    mu_end = np.array(info["fatigue"])
    assert np.all(mu_end < 0.9) and mu_end[1] < mu_end[0]  # right leg fatigues faster (Table 5)
    _, _, term, trunc, info = env.step(a)  # the step that ends trial 0
    assert info["trial"] == 1 and info["trial_time"] == 0.0 and info["seated"]
    subject = env.unwrapped.subject
    # fatigue during the last step, then 60 s of rest at zero activation (exact)
    assert np.all(np.array(info["fatigue"]) > mu_end)
    for leg, side in enumerate("LR"):
        before = 1.0 - (1.0 - info["fatigue"][leg]) / math.exp(-60.0 / subject[f"T_r_{side}"])
        assert before < mu_end[leg]  # the recovery is exactly 1 - (1 - mu) exp(-60 / T_r)
    assert np.all(np.array(info["activation"]) == 0.0)
    np.testing.assert_allclose(info["angle"], env.unwrapped._core.rest_q[:, 0] * np.array(SIGN), atol=0)


def test_handle_force_respects_its_bound_and_the_bound_is_checked():
    env = gym.make("fes_gym/SitToStandMotor-v0", handle_force_max_N=40.0, duration=3.0)
    env.reset(seed=0)
    peak = 0.0
    for _ in range(300):  # the hip motors lean the trunk over the handles
        _, _, term, trunc, info = env.step(np.array([0.0, 0.0, 0.4, 0.4]))
        peak = max(peak, info["handle_force_N"])
        if term or trunc:
            break
    assert 0.0 < peak <= 40.0 + 1e-9
    for bad in (-1.0, float("nan"), "a"):
        with pytest.raises(ConfigError, match="handle_force_max_N"):
            gym.make("fes_gym/SitToStand-v0", handle_force_max_N=bad)


@pytest.mark.parametrize("state, joint", [([0.9, 1.5, 1.5] + [0.0] * 3 + [0, 0, 1, 1], "ankle"),
                                          ([0.0, 2.5, 1.5] + [0.0] * 3 + [0, 0, 1, 1], "knee"),
                                          ([0.0, 1.5, -0.6] + [0.0] * 3 + [0, 0, 1, 1], "hip")])
def test_a_pose_outside_the_joint_ranges_is_refused(state, joint):
    env = gym.make("fes_gym/SitToStand-v0")
    with pytest.raises(ConfigError, match=rf"{joint} angle must be in \[.*\] rad"):
        env.reset(seed=0, options={"state": state})


def test_fatigue_option_per_leg_and_actuation_names():
    env = gym.make("fes_gym/SitToStand-v0")
    _, info = env.reset(seed=0, options={"fatigue": [0.6, 0.8]})
    assert list(info["fatigue"]) == [0.6, 0.8]
    with pytest.raises(ConfigError, match="fatigue"):
        env.reset(seed=0, options={"fatigue": [0.6, 0.8, 0.9]})
    assert [a.name for a in gym.make("fes_gym/SitToStandFES-v0").unwrapped.actuators] == [
        "stimulation_L", "stimulation_R", "hip_motor_L", "hip_motor_R"]
    with pytest.raises(ConfigError, match="actuation"):
        gym.make("fes_gym/SitToStand-v0", actuation="jetpack")


def test_sim_reports_the_ankle_reaction_from_the_momentum_change():
    sim = SitToStandSim(1, 0.01, 4, "numba", True)
    v = S1.values
    q = hinge_from_anatomical((0.0, 0.09, 0.05))
    sim.load(0, v, 0.0, q, np.zeros(3), np.array([0.0, 0.0, 1.0, 1.0]))
    U, D = np.zeros((6, 1)), np.zeros((3, 1))
    v0 = sim.out[ROW["com_vx"]:ROW["com_vz"] + 1, 0].copy()
    sim.step(U, D, np.ones(1, dtype=bool))
    dv = sim.out[ROW["com_vx"]:ROW["com_vz"] + 1, 0] - v0
    m = body_weight_N(v) / 9.81
    np.testing.assert_allclose(sim.ankle[:, 0], m * (dv / 0.01 + [0.0, 9.81]) - sim.mean_ext[:, 0], rtol=1e-12)
    assert sim.ankle[1, 0] > 0.0 and abs(sim.out[ROW["seat_Fz"], 0]) == 0.0  # standing: off the seat
    assert I["h_seat"] == NAMES.index("h_seat")


def test_a_substep_beyond_the_seats_damping_limit_is_refused():
    with pytest.raises(ConfigError, match=r"substep of 0.01 s, beyond the seat's explicit damping limit.*substeps >= 2"):
        gym.make("fes_gym/SitToStand-v0", substeps=1)
    gym.make("fes_gym/SitToStand-v0", substeps=2)  # 5 ms: inside 2 v_seat / g = 6.1 ms
    sticky = S1.to_mapping()
    sticky["id"], sticky["parameters"]["v_slip"] = "sticky", {"value": 0.01}  # the spec's friction regularization
    with pytest.raises(ConfigError, match=r"'sticky': use substeps >= 5"):
        gym.make("fes_gym/SitToStand-v0", subject=sticky)


@pytest.mark.parametrize("subject_id", ["molazadeh2020/S1", "molazadeh2020/S3"])
def test_compiled_and_mujoco_physics_agree_through_seat_off(subject_id):
    """The default compiled step (planar core's numba dynamics, RK4) against MuJoCo's RK4 on the
    same held forces: a lunge on knee and hip motors that leaves the seat and throws the trunk
    back until the hip leaves its range (both physics end on the same step); states within 1e-9
    rad, 1e-8 rad/s, forces within 1e-6 N."""
    actions = np.tile(np.float32([0.0, 0.0, -0.6, -0.6, -0.2, -0.2]), (200, 1))
    runs = {}
    for physics in ("compiled", "mujoco"):
        env = gym.make("fes_gym/SitToStand-v0", subject=subject_id, physics=physics)
        env.reset(seed=0)
        rows = []
        for a in actions:
            _, _, terminated, truncated, info = env.step(a)
            rows.append(np.concatenate([info["angle"], info["angular_velocity"], info["fatigue"], info["seat_force_N"],
                                        [info["handle_force_N"]], [float(info["seated"])]]))
            if terminated or truncated:
                break
        runs[physics] = np.array(rows)
    got, ref = runs["compiled"], runs["mujoco"]
    assert got.shape == ref.shape and 50 < len(ref) < len(actions)  # the same terminating step
    assert ref[0, -1] == 1.0 and ref[-1, -1] == 0.0 and ref[:, 9].max() > 0.0  # seated, then off; handle used
    np.testing.assert_allclose(got[:, :3], ref[:, :3], rtol=0, atol=1e-9)
    np.testing.assert_allclose(got[:, 3:6], ref[:, 3:6], rtol=0, atol=1e-8)
    np.testing.assert_allclose(got[:, 6:8], ref[:, 6:8], rtol=0, atol=1e-12)
    np.testing.assert_allclose(got[:, 8:], ref[:, 8:], rtol=0, atol=1e-6)


def test_physics_is_checked_and_the_render_model_follows_the_compiled_state():
    with pytest.raises(ConfigError, match="physics"):
        gym.make("fes_gym/SitToStand-v0", physics="euler")
    with pytest.raises(ConfigError, match="physics='compiled' needs backend='numba'"):
        gym.make("fes_gym/SitToStand-v0", physics="compiled", backend="numpy")
    assert gym.make("fes_gym/SitToStand-v0", backend="numpy").unwrapped.config.physics == "mujoco"
    env = gym.make("fes_gym/SitToStand-v0").unwrapped
    env.reset(seed=0)
    for _ in range(30):
        env.step(np.float32([0.6, 0.6, 0.7, 0.7, -0.3, -0.3]))
    sim = env._core.sim
    laws = make_laws(MATH)
    hip, shoulder = laws.kinematics(sim.Q[:, 0], sim.QD[:, 0], sim.P[:, 0])[:2]
    np.testing.assert_allclose(sim.sim(0).site_xz("hip"), hip[:2], atol=1e-12)
    np.testing.assert_allclose(sim.sim(0).site_xz("shoulder"), shoulder[:2], atol=1e-12)
