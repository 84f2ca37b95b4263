"""Subjects as data: shipped sets, loading by id/path/mapping, validation messages, round trips."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import pytest
import yaml

from fes_gym.subjects import (
    Subject,
    list_subjects,
    load_subject,
    load_subject_file,
    required_knee_parameters,
    subject_from_mapping,
)

SHIPPED = ("kirsch2016/P1", "kirsch2016/P2", "kirsch2016/P3", "kirsch2016/SCI", "kirsch2016/SCI-ch5")


def test_shipped_ids_are_listed():
    assert set(SHIPPED) <= set(list_subjects())
    knee = list_subjects(plant="knee")
    assert set(SHIPPED) <= set(knee) and all(load_subject(s).plant == "knee" for s in knee)
    assert not set(knee) & set(list_subjects(plant="cycle"))


@pytest.mark.parametrize("subject_id", list_subjects(plant="knee"))
def test_every_shipped_subject_loads_with_a_source_per_parameter(subject_id):
    s = load_subject(subject_id)
    assert isinstance(s, Subject) and s.id == subject_id and s.plant == "knee"
    assert list(s.values) == list(required_knee_parameters(s.muscle_form))
    assert all(isinstance(v, float) for v in s.values.values())
    for name in s.values:
        source = s.sources.get(name, "")
        assert isinstance(source, str) and source.strip(), f"{subject_id}: {name} has no source"
        assert ("seed 000" in source or source.startswith(("assumed:", "derived from", "sampled around"))), (
            subject_id, name, source)
    assert s.description


def test_table_values_spot_check():
    p1, sci = load_subject("kirsch2016/P1"), load_subject("kirsch2016/SCI")
    assert (p1["alpha"], p1["beta"], p1["theta_eq"], p1["c2"], p1["T_a"]) == (1.29, 40.3, 0.416, -125.0, 0.18)
    assert (p1["T_f"], p1["T_r"], p1["mu_min"]) == (43.3, 72.0, 0.188)
    assert (sci["alpha"], sci["beta"], sci["c1"], sci["T_f"], sci["T_r"], sci["mu_min"]) == (
        3.64, 64.1, 282.0, 2.9, 30.0, 0.0)
    assert load_subject("kirsch2016/SCI-ch5").muscle_form == "gaussian"


def _mapping(subject_id="kirsch2016/P1"):
    return copy.deepcopy(load_subject(subject_id).to_mapping())


def test_load_by_path_yaml_and_json(tmp_path):
    data = _mapping()
    data["id"] = "custom/leg"
    data["parameters"]["T_f"] = {"value": 30.0, "unit": "s", "source": "my lab"}
    data["parameters"]["d1"] = 2.0  # plain number without provenance is allowed
    path = tmp_path / "leg.yaml"
    path.write_text(yaml.safe_dump(data))
    s = load_subject(path)
    assert s.id == "custom/leg" and s["T_f"] == 30.0 and s["d1"] == 2.0
    assert s.sources["T_f"] == "my lab"
    assert load_subject(str(path)) == s
    assert load_subject_file(path) == s
    jpath = tmp_path / "leg.json"
    jpath.write_text(json.dumps(data))
    assert load_subject(jpath).values == s.values


def test_load_by_mapping_defaults_plant_and_form():
    values = dict(load_subject("kirsch2016/P2").values)
    s = load_subject({"id": "m", "parameters": values})
    assert s.plant == "knee" and s.muscle_form == "quadratic" and s.values == values
    assert subject_from_mapping({"parameters": values}).values == values
    assert load_subject(s) is s


@pytest.mark.parametrize("subject_id", SHIPPED)
def test_to_mapping_round_trips(subject_id, tmp_path):
    s = load_subject(subject_id)
    assert load_subject(s.to_mapping()) == s
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(s.to_mapping()))
    assert load_subject(path) == s


def test_with_values_revalidates_and_marks_provenance():
    s = load_subject("kirsch2016/P1").with_values(T_f=10.0)
    assert s["T_f"] == 10.0 and s.id == "kirsch2016/P1*"
    assert "modified from kirsch2016/P1" in s.sources["T_f"]
    with pytest.raises(ValueError, match="'T_f'"):
        load_subject("kirsch2016/P1").with_values(T_f=-1.0)


# --- errors: each names the offending field ------------------------------------------------------
def _params(**changes):
    data = _mapping()
    for k, v in changes.items():
        if v is _DROP:
            del data["parameters"][k]
        else:
            data["parameters"][k]["value"] = v
    return data


_DROP = object()


@pytest.mark.parametrize("changes,field", [
    ({"d1": _DROP}, "d1"),                      # missing parameter
    ({"beta": "forty"}, "beta"),                # wrong type
    ({"c0": "1e-10"}, "c0"),                    # a string is not a number
    ({"alpha": True}, "alpha"),                 # bool is not a number
    ({"T_f": -1.0}, "T_f"),                     # negative time constant
    ({"T_r": 0.0}, "T_r"),
    ({"T_a": -0.02}, "T_a"),
    ({"mu_min": 1.0}, "mu_min"),
    ({"mu_min": -0.1}, "mu_min"),
    ({"I_s": 23.2}, "I_s"),                     # I_s <= I_t
    ({"I_s": 10.0}, "I_s"),
    ({"alpha": float("nan")}, "alpha"),
    ({"theta_eq": 2.0}, "theta_eq"),
])
def test_invalid_parameter_raises_naming_the_field(changes, field):
    with pytest.raises(ValueError, match=f"'{field}'"):
        load_subject(_params(**changes))


def test_unknown_parameter_and_unknown_field():
    data = _mapping()
    data["parameters"]["d7"] = {"value": 1.0}
    with pytest.raises(ValueError, match="d7"):
        load_subject(data)
    data = _mapping()
    data["colour"] = "blue"
    with pytest.raises(ValueError, match="colour"):
        load_subject(data)
    data = _mapping()
    data["parameters"]["d1"]["sauce"] = "x"
    with pytest.raises(ValueError, match="sauce"):
        load_subject(data)
    data = _mapping()
    del data["parameters"]["d1"]["value"]
    with pytest.raises(ValueError, match="d1.*'value'"):
        load_subject(data)
    data = _mapping()
    del data["parameters"]
    with pytest.raises(ValueError, match="parameters"):
        load_subject(data)
    data = _mapping()
    data["muscle_form"] = "cubic"
    with pytest.raises(ValueError, match="muscle_form"):
        load_subject(data)
    data = _mapping()
    data["plant"] = "hip"
    with pytest.raises(ValueError, match="plant"):
        load_subject(data)
    data = _mapping()
    data["assumptions"] = "one string"
    with pytest.raises(ValueError, match="assumptions"):
        load_subject(data)
    data = _mapping("kirsch2016/SCI-ch5")  # gaussian form has no c0
    data["parameters"]["c0"] = 1.0
    with pytest.raises(ValueError, match="c0"):
        load_subject(data)


def test_malformed_yaml_names_the_file(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("id: x\nparameters: {alpha: [1, 2\n")
    with pytest.raises(ValueError, match="bad.yaml.*YAML"):
        load_subject(path)
    path2 = tmp_path / "list.yaml"
    path2.write_text("- 1\n- 2\n")
    with pytest.raises(ValueError, match="list.yaml.*mapping"):
        load_subject(path2)


def test_nonexistent_path_and_unknown_id():
    with pytest.raises(ValueError, match="nowhere.yaml"):
        load_subject("/definitely/nowhere.yaml")
    with pytest.raises(ValueError, match="kirsch2016/P9"):
        load_subject("kirsch2016/P9")
    with pytest.raises(ValueError, match="Subject"):
        load_subject(42)


def test_yaml_exponent_without_dot_reads_as_float(tmp_path):
    # PyYAML's YAML 1.1 resolver would read 1e-10 as a string; subject files follow YAML 1.2.
    text = (Path(__file__).parents[1] / "fes_gym/subjects/data/kirsch2016/P1.yaml").read_text()
    path = tmp_path / "p1.yaml"
    path.write_text(text.replace("value: 1.0e-10", "value: 1e-10"))
    assert load_subject(str(path))["d3"] == 1e-10


def test_missing_subject_file_is_a_value_error(tmp_path):
    with pytest.raises(ValueError, match="does not exist"):
        load_subject_file(tmp_path / "nope.yaml")
