"""The held-out SCI-like test subjects (fes_gym/subjects/data/heldout) are an exact, registered draw."""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

from fes_gym.plants.knee import KneePlant
from fes_gym.subjects import list_subjects, load_subject

ROOT = Path(__file__).resolve().parents[1]
IDS = [f"heldout/SCI-{i:02d}" for i in range(1, 9)]


def _script():
    spec = importlib.util.spec_from_file_location("make_heldout_subjects", ROOT / "scripts" / "make_heldout_subjects.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def script():
    return _script()


@pytest.fixture(scope="module")
def fresh(script):
    return script.draw()


def test_registered_ids():
    registered = [s for s in list_subjects() if s.startswith("heldout/")]
    assert registered == IDS


def test_files_equal_a_fresh_draw_bit_for_bit(fresh):
    assert len(fresh) == len(IDS)
    for subject_id, drawn in zip(IDS, fresh):
        stored = load_subject(subject_id)
        assert stored.id == subject_id
        assert stored.muscle_form == drawn.muscle_form and stored.plant == drawn.plant
        assert list(stored.values) == list(drawn.values)
        for name, value in drawn.values.items():
            # exact equality of the binary floats, not approximate
            assert stored.values[name].hex() == float(value).hex(), (subject_id, name)
        assert drawn.id in stored.description  # the draw's own id is kept for traceability


def test_script_check_mode_finds_files_current(script):
    assert script.main(["--check"]) == 0


def test_script_check_mode_detects_an_edit(script, tmp_path, monkeypatch):
    monkeypatch.setattr(script, "FOLDER", tmp_path)
    (tmp_path / "SCI-01.yaml").write_text("id: heldout/SCI-01\n")
    assert script.main(["--check"]) == 1


def test_test_set_differs_from_training_and_validation_draws(fresh):
    """The seed separates the test set from the validation subjects and a training sub-env's stream."""
    from fes_gym.subjects import SubjectSampler, held_out_subjects

    sampler = SubjectSampler(bases=("kirsch2016/SCI",))
    validation = held_out_subjects(4, 20161, sampler)
    training_first = [sampler(np.random.default_rng(j)) for j in range(8)]  # sub-env j's first episode
    test_values = {tuple(s.values.values()) for s in fresh}
    for other in validation + training_first:
        assert tuple(other.values.values()) not in test_values


def test_subjects_are_distinct_plausible_sci_like_legs(fresh):
    base = load_subject("kirsch2016/SCI").values
    alphas = set()
    for subject_id in IDS:
        s = load_subject(subject_id)
        alphas.add(s.values["alpha"])
        plant = KneePlant(s)
        # the rested muscle holds the 40 deg target of ch. 6 with stimulation <= 0.9 (sampler's rule)
        u, _ = plant.equilibrium_input(math.radians(40.0), u_max=0.9)
        assert 0.0 < u <= 0.9
        # a neighbourhood of the SCI participant, not an arbitrary leg
        assert abs(s.values["theta_eq"] - base["theta_eq"]) < 0.2
        assert 0.5 < s.values["T_f"] / base["T_f"] < 2.0
    assert len(alphas) == len(IDS)
