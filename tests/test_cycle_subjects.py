"""Cycle rider presets (cousin2019/AB, cousin2019/SCI): provenance, spec values, validation of the
parameters and of the rider geometry (closed chain, 15 deg knee rule), round trips."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest
import yaml

from fes_gym.subjects import Subject, list_subjects, load_subject
from fes_gym.subjects.schema import CYCLE_PARAMETERS, MIN_KNEE_FLEXION_DEG, cycle_geometry_limits

PRESETS = ("cousin2019/AB", "cousin2019/SCI")
TAGS = ("[S]", "[D]", "[A]", "[S/D]", "[A/D]")


def _mapping(subject_id="cousin2019/AB"):
    return copy.deepcopy(load_subject(subject_id).to_mapping())


def _with(subject_id="cousin2019/AB", **changes):
    data = _mapping(subject_id)
    for k, v in changes.items():
        if v is None:
            del data["parameters"][k]
        else:
            data["parameters"][k]["value"] = v
    return data


@pytest.mark.parametrize("subject_id", PRESETS)
def test_presets_load_with_a_tagged_source_per_parameter(subject_id):
    assert subject_id in list_subjects()
    s = load_subject(subject_id)
    assert isinstance(s, Subject) and s.plant == "cycle" and s.muscle_form == "gaussian_linear"
    assert list(s.values) == list(CYCLE_PARAMETERS)
    assert all(isinstance(v, float) for v in s.values.values())
    for name in s.values:
        assert s.sources[name].startswith(TAGS), (name, s.sources[name])
    assert s.description and s.assumptions


def test_preset_values_are_the_spec_defaults():
    ab, sci = load_subject("cousin2019/AB"), load_subject("cousin2019/SCI")
    for s in (ab, sci):  # spec sec. 13: shared anthropometry, seat and cycle
        assert (s["l_t"], s["l_s"], s["l_c"], s["x_c"], s["y_c"]) == (0.43, 0.50, 0.17, 0.74, 0.08)
        assert s["psi"] == pytest.approx(math.radians(50.0))
        segments = (s["m_t"], s["r_t"], s["I_t"], s["m_s"], s["r_s"], s["I_s"])
        assert segments == (7.5, 0.186, 0.144, 4.58, 0.261, 0.147)
        assert (s["J_c"], s["b_c"], s["b_e"], s["b_h"], s["b_k"]) == (0.4, 0.37, 0.93, 0.15, 0.15)
        assert (s["T_act"], s["T_deact"], s["t_emd"]) == (0.10, 0.20, 0.10)
    assert (ab["tau_max_Q"], ab["tau_max_H"], ab["tau_max_G"], ab["pd0"], ab["pdt"]) == (40, 20, 25, 40, 200)
    assert (sci["tau_max_Q"], sci["tau_max_H"], sci["tau_max_G"]) == (25, 12, 18)
    assert (sci["pd0"], sci["pdt"]) == (131.4, 194.1)  # Ding 2007 [S]
    assert (sci["mu_min"], sci["T_f"], sci["T_r"]) == (0.0, 120.0, 127.0)  # cycling-calibrated, sec. 12
    assert (ab["mu_min"], ab["T_f"], ab["T_r"]) == (0.0, 80.0, 127.0)
    assert sci.sources["pd0"].startswith("[S]") and ab.sources["x_c"].startswith("[A]")


@pytest.mark.parametrize("subject_id", PRESETS)
def test_round_trip_through_a_file(subject_id, tmp_path):
    s = load_subject(subject_id)
    assert load_subject(s.to_mapping()) == s
    path = tmp_path / "rider.yaml"
    path.write_text(yaml.safe_dump(s.to_mapping()))
    assert load_subject(path) == s


def test_default_geometry_limits():
    lo, hi = cycle_geometry_limits(0.43, 0.50, 0.17, 0.74, 0.08)
    assert math.degrees(lo) == pytest.approx(21.1, abs=0.05)
    assert math.degrees(hi) == pytest.approx(104.1, abs=0.05)


def test_seat_too_far_opens_the_chain():
    with pytest.raises(ValueError, match="'l_t', 'l_s', 'l_c', 'x_c', 'y_c'.*far pedal"):
        load_subject(_with(x_c=0.80))


def test_seat_too_close_folds_the_knee():
    with pytest.raises(ValueError, match="'x_c'.*folds"):
        load_subject(_with(x_c=0.0, y_c=0.20, l_s=0.30))


def test_fifteen_degree_knee_rule():
    # |C| + l_c = 0.925 m < l_t + l_s closes the chain but extends the knee to about 10 deg
    x_c = math.sqrt((0.925 - 0.17) ** 2 - 0.08**2)
    lo, _ = cycle_geometry_limits(0.43, 0.50, 0.17, x_c, 0.08)
    assert math.degrees(lo) < MIN_KNEE_FLEXION_DEG
    with pytest.raises(ValueError, match=r"'x_c', 'y_c'.*15 deg"):
        load_subject(_with(x_c=x_c))
    # just inside the rule loads
    x_ok = math.sqrt((0.918 - 0.17) ** 2 - 0.08**2)
    assert math.degrees(cycle_geometry_limits(0.43, 0.50, 0.17, x_ok, 0.08)[0]) > MIN_KNEE_FLEXION_DEG
    assert load_subject(_with(x_c=x_ok))["x_c"] == x_ok


@pytest.mark.parametrize("changes,field", [
    ({"m_t": 0.0}, "m_t"),
    ({"l_t": -0.4}, "l_t"),
    ({"r_t": 0.5}, "r_t"),                 # beyond the thigh
    ({"r_s": 0.0}, "r_s"),
    ({"J_c": 0.0}, "J_c"),
    ({"b_e": -0.93}, "b_e"),
    ({"b_h": -0.1}, "b_h"),
    ({"pdt": 0.0}, "pdt"),
    ({"T_deact": 0.0}, "T_deact"),
    ({"mu_min": 1.0}, "mu_min"),
    ({"f_v_max": 0.9}, "f_v_max"),
    ({"psi": 2.0}, "psi"),
    ({"width_G": 0.0}, "width_G"),
    ({"tau_max_Q": float("nan")}, "tau_max_Q"),
    ({"pd0": "forty"}, "pd0"),
    ({"k_P": None}, "k_P"),               # missing
])
def test_invalid_parameter_raises_naming_the_field(changes, field):
    with pytest.raises(ValueError, match=f"'{field}'"):
        load_subject(_with(**changes))


def test_schema_fields_for_the_cycle():
    data = _mapping()
    data["parameters"]["alpha"] = {"value": 1.0}  # a knee parameter is unknown here
    with pytest.raises(ValueError, match="alpha.*plant 'cycle'"):
        load_subject(data)
    data = _mapping()
    data["muscle_form"] = "quadratic"
    with pytest.raises(ValueError, match="muscle_form"):
        load_subject(data)
    data = _mapping()
    del data["muscle_form"]  # the loader's default (quadratic) is a knee form
    with pytest.raises(ValueError, match="muscle_form"):
        load_subject(data)
    data = _mapping()
    data["plant"] = "rowing"
    with pytest.raises(ValueError, match="'plant'.*'knee', 'cycle'"):
        load_subject(data)


def test_with_values_revalidates_the_geometry():
    s = load_subject("cousin2019/AB")
    assert s.with_values(x_c=0.72)["x_c"] == 0.72
    with pytest.raises(ValueError, match="15 deg"):
        s.with_values(x_c=0.751)


def test_sampler_draws_cycle_riders_through_the_plant_registry():
    import gymnasium as gym

    from fes_gym.plants.cycle_spread import DEFAULT_SPREAD
    from fes_gym.subjects import SubjectSampler

    sampler = SubjectSampler(bases=["cousin2019/AB"])
    base = load_subject("cousin2019/AB")
    a = sampler(np.random.default_rng(3))
    b = sampler(np.random.default_rng(3))
    assert a.plant == "cycle" and a.values == b.values  # same generator state, same rider
    assert a.values["l_t"] != base.values["l_t"]  # spread parameters move
    held = [k for k, (_, sigma) in DEFAULT_SPREAD.items() if sigma == 0.0]
    assert "t_emd" in held and all(a.values[k] == base.values[k] for k in held)
    env = gym.make("fes_gym/Cycle-v0", subject=sampler)
    _, info = env.reset(seed=0)
    assert info["subject"].startswith("sampled/AB-")
    with pytest.raises(ValueError, match="one plant"):
        SubjectSampler(bases=["cousin2019/AB", "kirsch2016/P1"])
    with pytest.raises(ValueError, match="unknown parameter 'c0'"):
        SubjectSampler(bases=["cousin2019/AB"], spread={"c0": 0.1})
