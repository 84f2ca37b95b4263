"""The walker plant: subject schema, twin agreement, the impact map, joint torques, Bezier outputs."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from fes_gym.errors import ConfigError
from fes_gym.physiology import make_torque_functions
from fes_gym.plants.planar.agreement import twin_errors
from fes_gym.plants.walker import WalkerLayout, walker_model, walker_tree
from fes_gym.plants.walker_actuation import EXTENSOR, FLEXOR, group_gain, joint_torque
from fes_gym.plants.walker_constraints import VirtualConstraint, bezier, bezier_dw
from fes_gym.plants.walker_subject import validate_walker_subject, walker_parameters
from fes_gym.subjects import load_subject

SUBJECTS = ["grizzle2001/walker3", "winter2009/walker3"]


def subject(name: str):
    return load_subject("chevallereau2003/walker5" if name == "rabbit" else name)


def pre_impact_states(model, rng: np.random.Generator, n: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """Walking-like states on the guard: legs symmetric about vertical (swing foot on the ground
    ahead), the stance leg turning forward, the swing leg forward and down."""
    states = []
    for _ in range(n):
        a = rng.uniform(0.2, 0.45)            # half the angle between the legs
        torso = rng.uniform(-0.3, 0.3)        # torso's absolute angle
        if model.layout.n_links == 3:
            q = np.array([-a, torso + a, a - torso])   # stance leg at -a, swing leg at +a
            qd = np.array([rng.uniform(-1.5, -0.6), rng.uniform(-1, 1), rng.uniform(0.5, 2.5)])
        else:
            q = np.array([-a, 0.0, torso + a, a - torso, 0.0])
            qd = np.array([rng.uniform(-1.5, -0.6), 0.0, rng.uniform(-1, 1), rng.uniform(0.5, 2.5), 0.0])
        states.append((q, qd))
    return states


# --- subjects -----------------------------------------------------------------------------------
def _values(name: str) -> dict:
    return dict(subject(name).values)


@pytest.mark.parametrize("name", SUBJECTS + ["rabbit"])
def test_shipped_subjects_validate_with_a_source_for_every_value(name):
    s = subject(name)
    assert s.plant == ("biped5" if s["n_links"] == 5 else "biped") and list(s.values) == list(walker_parameters(int(s["n_links"])))
    assert all(s.sources.get(k) for k in s.values), [k for k in s.values if not s.sources.get(k)]


def test_schema_names_the_field_and_its_range():
    good = _values("grizzle2001/walker3")
    for bad, field in ((dict(good, n_links=4), "n_links"), (dict(good, leg_com_m=1.5), "leg_com_m"),
                       (dict(good, hip_flexor_c2=-0.1), "hip_flexor_c2"), (dict(good, mu_min=1.0), "mu_min"),
                       (dict(good, thigh_mass_kg=1.0), "unknown parameter"),
                       ({k: v for k, v in good.items() if k != "T_f"}, "missing parameter")):
        with pytest.raises(ConfigError, match=field):
            validate_walker_subject(bad, "gaussian", "test")
    with pytest.raises(ValueError, match="muscle_form"):
        validate_walker_subject(good, "quadratic", "test")
    with pytest.raises(ValueError, match="neither mass nor inertia"):
        validate_walker_subject(dict(good, leg_mass_kg=0.0), "gaussian", "test")


# --- rigid bodies ---------------------------------------------------------------------------------
@pytest.mark.parametrize("name", SUBJECTS + ["rabbit"])
@pytest.mark.parametrize("base", ["pinned", "floating"])
def test_mujoco_and_casadi_twins_agree(name, base):
    errors = twin_errors(walker_tree(subject(name), base), np.random.default_rng(1), 12)
    assert max(errors.values()) < 1e-8, errors


def test_the_grizzle_tree_has_the_published_masses():
    tree = walker_tree(load_subject("grizzle2001/walker3"))
    assert tree.total_mass_kg == pytest.approx(5 + 5 + 15 + 10)
    assert tree.joint_names == WalkerLayout(3).joint_names
    # standing straight at q = 0: hip at r = 1 m above the stance foot, torso mass 0.5 m above it
    sym = walker_model(load_subject("grizzle2001/walker3")).symbolic
    assert np.allclose(np.asarray(sym.site_position("hip")(np.zeros(3))).ravel(), [0.0, 1.0])
    assert np.allclose(np.asarray(sym.com(np.zeros(3))).ravel(), [0.0, (5 * 0.5 + 15 + 10 * 1.5 + 5 * 0.5) / 35])


# --- impact map -----------------------------------------------------------------------------------
@pytest.mark.parametrize("name", SUBJECTS + ["rabbit"])
def test_impact_conserves_angular_momentum_about_the_impact_point(name):
    model = walker_model(subject(name))
    for q, qd in pre_impact_states(model, np.random.default_rng(2), 8):
        foot = model.swing_foot(q)
        assert abs(foot[1]) < 1e-12 and foot[0] > 0.0  # on the guard, ahead of the stance foot
        pre = model.angular_momentum(np.r_[0.0, 0.0, q], np.r_[0.0, 0.0, qd], foot)
        imp = model.impact(q, qd)
        post = model.angular_momentum(np.r_[0.0, 0.0, imp.q], np.r_[0.0, 0.0, imp.qd], np.zeros(2))
        assert post == pytest.approx(pre, rel=1e-10, abs=1e-10)
        assert post != pytest.approx(model.angular_momentum(np.r_[0.0, 0.0, q], np.r_[0.0, 0.0, qd], np.zeros(2)))


@pytest.mark.parametrize("name", SUBJECTS + ["rabbit"])
def test_impact_puts_the_state_on_the_other_side_of_the_guard(name):
    model = walker_model(subject(name))
    sym = model.symbolic
    for q, qd in pre_impact_states(model, np.random.default_rng(3), 8):
        step = model.swing_foot(q)[0]
        imp = model.impact(q, qd)
        foot = model.swing_foot(imp.q)
        # the new swing foot is the old stance foot: on the ground, one step behind
        assert foot == pytest.approx([-step, 0.0], abs=1e-12)
        assert imp.admissible and imp.impulse_Ns[1] > 0.0 and imp.liftoff_mps[1] > 0.0  # it lifts off
        # the new stance foot does not move; the new swing foot leaves the ground (upward)
        vel = np.asarray(sym.site_velocity("swing_foot")(imp.q, imp.qd)).ravel()
        assert vel[1] == pytest.approx(imp.liftoff_mps[1], rel=1e-9)
        assert float(sym.kinetic_energy(imp.q, imp.qd)) < float(sym.kinetic_energy(q, qd))  # a plastic impact


def test_relabelling_twice_is_the_identity_and_an_upward_foot_is_inadmissible():
    model = walker_model(load_subject("grizzle2001/walker3"))
    q, qd = pre_impact_states(model, np.random.default_rng(4), 1)[0]
    q2, qd2 = model.relabel(*model.relabel(q, qd))
    assert np.allclose(q2, q) and np.allclose(qd2, qd)
    imp = model.impact(q, -qd)  # the swing foot leaving the ground: the ground would have to pull
    assert imp.impulse_Ns[1] < 0.0 and not imp.admissible


# --- joint torques ----------------------------------------------------------------------------------
def test_joint_torque_is_flexor_minus_extensor_plus_motor():
    c_f, c_e = (0.0, 60.0, 0.3, 0.82, 0.587, 1.105), (0.0, 50.0, 0.8, 0.82, 0.587, 1.105)
    th, thd = 0.2, 0.7
    f = make_torque_functions("gaussian")
    assert group_gain(th, thd, c_f, FLEXOR) == pytest.approx(f.length(th, c_f) * f.velocity(-thd, c_f))
    assert group_gain(th, thd, c_e, EXTENSOR) == pytest.approx(f.length(th, c_e) * f.velocity(thd, c_e))
    # a shortening muscle is weaker than a lengthening one (eq. 2.7 rises with lengthening rate)
    assert group_gain(th, 1.0, c_f, FLEXOR) < group_gain(th, -1.0, c_f, FLEXOR)
    T = joint_torque(th, thd, 0.5, 0.25, 0.8, 0.6, 3.0, c_f, c_e)
    expected = (group_gain(th, thd, c_f, FLEXOR) * 0.8 * 0.5 - group_gain(th, thd, c_e, EXTENSOR) * 0.6 * 0.25 + 3.0)
    assert T == pytest.approx(expected)
    assert joint_torque(th, thd, 0.0, 0.0, 1.0, 1.0, 0.0, c_f, c_e) == 0.0
    x = ca.SX.sym("x", 2)  # the same source on casadi symbols
    Tsym = ca.Function("T", [x], [joint_torque(x[0], x[1], 0.5, 0.25, 0.8, 0.6, 3.0, c_f, c_e,
                                               ops=__import__("fes_gym").physiology.CASADI)])
    assert float(Tsym([th, thd])) == pytest.approx(T, rel=1e-12)


# --- Bezier virtual constraints ----------------------------------------------------------------------
def test_bezier_outputs_agree_between_numpy_and_casadi():
    alpha = np.array([[0.1, 0.3, -0.2, 0.5, 0.4], [1.0, 2.0, 3.0, 2.0, 1.0]])
    vc = VirtualConstraint(alpha, np.array([[0, 1.0, 0], [0, 0, 1.0]]), np.array([-1.0, 0, 0]), -0.3, 0.3)
    assert bezier(alpha, 0, 0.0) == pytest.approx(0.1) and bezier(alpha, 1, 1.0) == pytest.approx(1.0)
    assert bezier_dw(alpha, 0, 0.0) == pytest.approx(4 * (0.3 - 0.1))  # endpoint slopes M (a1 - a0)
    q, qd = np.array([0.1, 0.2, 0.3]), np.array([0.5, -1.0, 2.0])
    Q, QD = ca.SX.sym("q", 3), ca.SX.sym("qd", 3)
    y = ca.vertcat(*vc.output(Q))
    J = ca.jacobian(y, Q)
    ydd = ca.jacobian(J @ QD, Q) @ QD
    f = ca.Function("f", [Q, QD], [y, J, J @ QD, ydd])
    y_c, J_c, yd_c, ydd_c = (np.asarray(v).ravel() for v in f(q, qd))
    assert np.allclose(y_c, vc.output(q), atol=1e-14)
    assert np.allclose(J_c, vc.jacobian(q).ravel(), atol=1e-14)
    assert np.allclose(yd_c, vc.output_rate(q, qd), atol=1e-14)
    assert np.allclose(ydd_c, vc.drift(q, qd), atol=1e-13)
