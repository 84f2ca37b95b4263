"""The gait plant's parts (seed 000 ch. 7; shared/spec/gait.md): subject data and schema, the six
muscle groups, passive moments, fatigue, the ground contact law, motors and electrical power."""

from __future__ import annotations

import math
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
import yaml

from fes_gym.physiology import fatigue_after
from fes_gym.physiology.backend import CASADI, MATH
from fes_gym.plants.gait_actuators import fes_power_W, motor_power_W
from fes_gym.plants.gait_contact import ground_force
from fes_gym.plants.gait_muscles import (
    J_THETA,
    GaitMuscles,
    anatomical_angles,
    fatigue_rates,
    fes_moments,
    hinge_forces,
    muscle_gains,
    passive_moment,
)
from fes_gym.plants.gait_spread import GAIT_SPREAD
from fes_gym.plants.gait_subject import GROUPS, PARAMETERS, UNITS, stance_leg, step_angle, validate_gait_subject

DATA = Path(__file__).resolve().parents[1] / "fes_gym" / "subjects" / "data" / "kirsch2016"
FILES = ("gait.yaml", "gait-APknee.yaml")


def _file(name: str) -> dict:
    return yaml.safe_load((DATA / name).read_text())


def _values(name: str = "gait.yaml") -> dict[str, float]:
    data = _file(name)
    return validate_gait_subject({k: v["value"] for k, v in data["parameters"].items()}, data["muscle_form"], name)


@pytest.mark.parametrize("name", FILES)
def test_every_value_has_its_unit_and_a_source_and_the_placeholders_say_assumed(name):
    params = _file(name)["parameters"]
    assert list(params) == list(PARAMETERS)
    for key, entry in params.items():
        assert entry["unit"] == UNITS[key], key
        assert entry["source"].strip(), key
    # the rows the spec calls placeholders (sec. 7, 8.2) are marked assumed
    for g in ("hf", "he", "kf", "af", "ae"):
        assert all(params[f"c{k}_{g}"]["source"].startswith("assumed") for k in range(3)), g
    for j in ("h", "a"):
        assert all(params[f"{k}_{j}"]["source"].startswith("assumed")
                   for k in ("phi0", "d1", "d2", "d3", "d4", "d5", "d6")), j
    assert all(params[f"c4_{g}"]["source"].startswith("assumed") for g in GROUPS)
    assert params["c0_ke"]["source"].startswith("[K16 Table 6.1")


def test_derived_values_match_the_spec_tables():
    p = _values()
    st = stance_leg(p)
    assert st.mass_kg == pytest.approx(13.332, abs=1e-3)  # spec sec. 3
    assert st.length_m == pytest.approx(0.8838, abs=1e-4)
    assert st.com_m == pytest.approx(0.5526, abs=1e-4)
    assert st.inertia_kgm2 == pytest.approx(0.8240, abs=1e-4)
    assert st.inertia_kgm2 + st.mass_kg * st.com_m**2 == pytest.approx(4.895, abs=1e-3)  # about the ankle
    assert step_angle(p) == pytest.approx(0.47259, abs=1e-5)  # spec sec. 2
    total = p["m_hat"] + st.mass_kg + p["m_thigh"] + p["m_shank"] + p["m_foot"]
    assert total == pytest.approx(89.68, abs=0.01)
    assert p["k_ground"] == pytest.approx(89.3e3, rel=1e-3)


@pytest.mark.parametrize("change, field", [
    ({"m_thigh": -1.0}, "m_thigh"), ({"com_foot": 0.5}, "com_foot"), ({"step_length": 2.0}, "step_length"),
    ({"I_s": 50.0}, "I_s"), ({"c4_ke": 0.5}, "c4_ke"), ({"d6_k": 3.0}, "d6_k"), ({"T_f_hf": 0.0}, "T_f_hf"),
    ({"mu_ground": float("nan")}, "mu_ground"), ({"R_s": "1k"}, "R_s"),
])
def test_schema_names_the_bad_field(change, field):
    values = {**_values(), **change}
    with pytest.raises(ValueError, match=field):
        validate_gait_subject(values, "quadratic_capped", "subject 'x'")


def test_schema_refuses_a_missing_group_an_unknown_name_and_another_muscle_form():
    values = _values()
    missing = {k: v for k, v in values.items() if not k.endswith("_kf")}
    with pytest.raises(ValueError, match="missing parameter.*c0_kf"):
        validate_gait_subject(missing, "quadratic_capped", "s")
    with pytest.raises(ValueError, match="unknown key.*c0_xx"):
        validate_gait_subject({**values, "c0_xx": 1.0}, "quadratic_capped", "s")
    with pytest.raises(ValueError, match="muscle_form"):
        validate_gait_subject(values, "quadratic", "s")


def test_spread_covers_every_parameter_and_holds_the_ground_and_stimulator():
    assert set(GAIT_SPREAD.default) == set(PARAMETERS)
    for name in ("k_ground", "v_ground_max", "mu_ground", "heel_m", "I_t", "I_s", "R_s"):
        assert GAIT_SPREAD.default[name][1] == 0.0


def test_quadriceps_row_peaks_where_table_6_1_says():
    p = _values()
    m = GaitMuscles.of(p)
    phi = np.linspace(0.0, 2.5, 2501)
    gains = muscle_gains([phi, phi, phi], [0 * phi] * 3, m.muscle)
    ke = gains[GROUPS.index("ke")]
    assert phi[np.argmax(ke)] == pytest.approx(1.43, abs=1e-2)  # spec sec. 8.2: 245 N m at 1.43 rad
    assert ke.max() == pytest.approx(244.8, abs=0.5)
    assert np.all(np.array(gains) >= 0.0)
    # assumed rows peak where their construction put them
    for g, phi_pk, t_max in (("hf", 0.0, 40.0), ("he", 1.0, 60.0), ("kf", 0.5, 40.0)):
        assert gains[GROUPS.index(g)].max() == pytest.approx(t_max, rel=2e-3), g
        assert phi[np.argmax(gains[GROUPS.index(g)])] == pytest.approx(phi_pk, abs=2e-3), g


def test_torque_velocity_flexor_and_extensor_branches():
    p = _values()
    m = GaitMuscles.of(p)
    phi = [0.5, 0.5, 0.1]
    iso = muscle_gains(phi, [0.0] * 3, m.muscle, MATH)
    # flexing at 1 rad/s: the flexor shortens (1 - c3), the extensor lengthens (1 + c3)
    fast = muscle_gains(phi, [1.0] * 3, m.muscle, MATH)
    for g in range(6):
        factor = 0.7 if GROUPS[g][1] == "f" else 1.3
        assert fast[g] == pytest.approx(iso[g] * factor, rel=1e-12), GROUPS[g]
    # far past 1/c3: the shortening group gives nothing, the lengthening one is capped at c4
    faster = muscle_gains(phi, [-5.0] * 3, m.muscle, MATH)
    for g in range(6):
        expected = 0.0 if GROUPS[g][1] == "e" else 1.5 * iso[g]
        assert faster[g] == pytest.approx(expected, rel=1e-12, abs=1e-12), GROUPS[g]


def test_fes_moments_follow_eq_7_2_signs_and_fatigue_scales_them():
    gains = [10.0, 20.0, 30.0, 40.0, 50.0, 60.0]
    u = [1.0, 0.5, 0.0, 1.0, 0.2, 0.0]
    mu = [1.0, 0.5, 1.0, 0.25, 1.0, 1.0]
    T_h, T_k, T_a = fes_moments(gains, mu, u)
    assert T_h == pytest.approx(10.0 - 20.0 * 0.5 * 0.5)
    assert T_k == pytest.approx(-40.0 * 0.25)
    assert T_a == pytest.approx(50.0 * 0.2)


def test_passive_knee_warning_of_the_spec_and_its_resisting_sign():
    p = _values()
    d = GaitMuscles.of(p).passive[1]
    assert passive_moment(0.0, 0.0, d, MATH) == pytest.approx(-107.07, abs=0.01)  # spec sec. 7 warning
    assert passive_moment(0.1, 0.0, d, MATH) == pytest.approx(-12.46, abs=0.01)  # the spec rounds to -12.8
    assert passive_moment(0.5, 1.0, d, MATH) - passive_moment(0.5, 0.0, d, MATH) == pytest.approx(0.6)
    ap = GaitMuscles.of(_values("gait-APknee.yaml")).passive[1]
    assert abs(passive_moment(0.0, 0.0, ap, MATH)) < 0.1  # the soft knee


def test_fatigue_rates_integrate_to_the_exact_solution():
    f = GaitMuscles.of(_values()).fatigue
    u = [1.0, 0.0, 0.3, 0.0, 0.0, 0.7]
    mu = np.ones(6) * 0.8
    h = 1e-3
    for _ in range(750):  # RK4 of eq. 7.5 over one 0.75 s step
        k1 = np.array(fatigue_rates(mu, u, f))
        k2 = np.array(fatigue_rates(mu + h / 2 * k1, u, f))
        k3 = np.array(fatigue_rates(mu + h / 2 * k2, u, f))
        k4 = np.array(fatigue_rates(mu + h * k3, u, f))
        mu = mu + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    for g in range(6):
        assert mu[g] == pytest.approx(fatigue_after(0.75, 0.8, u[g], *f[g]), rel=1e-10)


def test_hinge_forces_are_J_theta_transpose_plus_walker_and_angles_follow_spec_sec_2():
    T = [3.0, -5.0, 7.0]
    np.testing.assert_allclose(hinge_forces(11.0, T), J_THETA.T @ T + [11.0, 0, 0, 0])
    alpha = 0.47259
    theta0 = [alpha, -2 * alpha, 0.0, alpha]  # spec sec. 2: q0 = [alpha, -alpha, -alpha, pi/2]
    phi, _ = anatomical_angles(theta0, [0.0] * 4)
    q = np.cumsum(theta0) + [0, 0, 0, math.pi / 2]
    np.testing.assert_allclose(phi, [q[1], q[1] - q[2], q[3] - q[2] - math.pi / 2])
    np.testing.assert_allclose(J_THETA @ np.array(theta0), phi)


def test_contact_law_of_spec_sec_6():
    k, v, mu = 89271.0, 0.03, 0.8
    fx, fy = ground_force(np.array([0.01, -0.002, -0.002, -0.002, -0.002]), np.array([0.0, 0.0, 0.5, -0.5, 0.0]),
                          np.array([0.0, 0.0, 0.0, -0.03, 0.04]), k, v, mu)
    np.testing.assert_allclose(fy, [0.0, k * 0.002, k * 0.002, k * 0.002 * 2.0, 0.0])
    np.testing.assert_allclose(fx, [0.0, 0.0, -mu * k * 0.002, mu * k * 0.004, 0.0])
    # math and casadi (exact law) agree with numpy; the smooth law stays near it
    y, xd, yd = ca.SX.sym("y"), ca.SX.sym("xd"), ca.SX.sym("yd")
    exact = ca.Function("f", [y, xd, yd], list(ground_force(y, xd, yd, k, v, mu, CASADI)))
    smooth = ca.Function("s", [y, xd, yd], list(ground_force(y, xd, yd, k, v, mu, CASADI, smooth_m_per_s=0.01)))
    for point in ((-0.002, 0.5, -0.01), (0.003, -0.2, 0.0), (-0.01, -1.0, 0.01)):
        ref = ground_force(*point, k, v, mu, MATH)
        assert [float(o) for o in exact(*point)] == pytest.approx(list(ref), rel=1e-14, abs=1e-12)
        sx, sy = (float(o) for o in smooth(*point))
        assert sy == pytest.approx(ref[1], rel=0.01, abs=k * 1e-4)
        assert sx == pytest.approx(ref[0], rel=0.01, abs=k * 1e-4)


def test_electrical_power_of_spec_sec_10_both_conventions_and_the_motor():
    p = _values()
    args = (p["I_t"], p["I_s"], p["R_s"], 24.0, 150.0)
    assert fes_power_W(0.0, *args, "threshold_floor") == pytest.approx(1.296e-4, rel=1e-3)  # 100 mA
    assert fes_power_W(1.0, *args, "threshold_floor") == pytest.approx(1.166e-3, rel=1e-3)  # 300 mA
    assert fes_power_W(0.0, *args, "zero_at_rest") == 0.0
    assert fes_power_W(0.5, *args, "zero_at_rest") == fes_power_W(0.5, *args, "threshold_floor")
    # six idle channels billed at I_t over a 0.75 s step: spec sec. 10's 5.83e-4 J
    assert 6 * 0.75 * fes_power_W(0.0, *args, "threshold_floor") == pytest.approx(5.83e-4, rel=1e-3)
    with pytest.raises(ValueError, match="convention"):
        fes_power_W(0.0, *args, "free")
    assert motor_power_W(6.0, 0.8, -9.0, 2.0) == pytest.approx(54.0 * 2.0 / 0.8)  # braking is billed too
