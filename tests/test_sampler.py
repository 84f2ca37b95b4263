"""Virtual subject sampler: reproducibility, plausibility, spread, held-out set."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fes_gym.plants import KneePlant
from fes_gym.plants.knee_spread import DEFAULT_SPREAD, SPREAD_NAMES
from fes_gym.subjects import Subject, SubjectSampler, held_out_subjects, load_subject

DEG40 = math.radians(40.0)
HELD_OUT_IDS = [
    "sampled/P3-b9da9f36", "sampled/P3-3d2a937d", "sampled/P3-442b0bf7", "sampled/P2-dff34145",
    "sampled/P2-9c7959d0", "sampled/P3-307fa0d4", "sampled/P1-66469f5f", "sampled/P1-faf7f672",
]


def _same(a: Subject, b: Subject) -> bool:
    return (a.id == b.id and a.muscle_form == b.muscle_form and list(a.values) == list(b.values)
            and all(a.values[k] == b.values[k] for k in a.values) and a.sources == b.sources)


def test_same_seed_same_subject_bit_for_bit_and_call_equals_sample():
    sampler = SubjectSampler()
    a = sampler.sample(np.random.default_rng(123))
    b = sampler(np.random.default_rng(123))
    c = SubjectSampler()(np.random.default_rng(123))
    assert _same(a, b) and _same(a, c) and a == b
    # a sequence from one generator is reproducible too
    r1, r2 = np.random.default_rng(9), np.random.default_rng(9)
    for _ in range(5):
        assert _same(sampler(r1), sampler(r2))


def test_different_seeds_differ():
    sampler = SubjectSampler()
    subjects = [sampler(np.random.default_rng(s)) for s in range(10)]
    assert len({s.id for s in subjects}) == 10
    for name in ("alpha", "d1", "T_f", "I_t"):
        assert len({s[name] for s in subjects}) == 10
    # successive draws from one generator differ as well
    rng = np.random.default_rng(0)
    assert sampler(rng).values != sampler(rng).values


def test_fifty_samples_are_plausible_and_named_after_their_base():
    sampler = SubjectSampler()
    rng = np.random.default_rng(2016)
    bases = {b: load_subject(b) for b in ("kirsch2016/P1", "kirsch2016/P2", "kirsch2016/P3")}
    seen = set()
    for _ in range(50):
        s = sampler(rng)
        assert s.id.startswith("sampled/P") and len(s.id.split("-")[-1]) == 8
        int(s.id.split("-")[-1], 16)
        base = bases[f"kirsch2016/{s.id.split('/')[1].split('-')[0]}"]
        seen.add(base.id)
        assert s.muscle_form == base.muscle_form and list(s.values) == list(base.values)
        assert all(src.startswith(f"sampled around {base.id} (spread ") for src in s.sources.values())
        assert set(s.sources) == set(s.values)
        # plausibility: rested muscle alone holds 40 deg with u <= 0.9, a passive equilibrium exists
        plant = KneePlant(s)
        u, i = plant.equilibrium_input(DEG40)
        assert 0.0 < u <= 0.9 and i == 0.0
        plant.equilibrium_angle()
        v = s.values
        assert v["I_s"] > v["I_t"] + 5.0
        assert 0.0 <= v["mu_min"] <= 0.6
        assert abs(v["theta_eq"] - base["theta_eq"]) < 6 * 0.03
        for name in v:  # relative spreads keep the sign (c2 < 0, d6 < 0 ...)
            if DEFAULT_SPREAD[name][0] == "rel":
                assert np.sign(v[name]) == np.sign(base[name])
        assert s.assumptions[: len(base.assumptions)] == base.assumptions
    assert seen == set(bases)  # the base is picked uniformly


def test_spread_statistics_follow_the_table():
    sampler = SubjectSampler(bases=("kirsch2016/P1",))
    rng = np.random.default_rng(1)
    draws = [sampler(rng) for _ in range(200)]
    base = load_subject("kirsch2016/P1")
    for name in ("alpha", "d1", "d3", "T_f", "c2"):
        logs = np.log(np.array([s[name] for s in draws]) / base[name])
        sigma = DEFAULT_SPREAD[name][1]
        assert abs(np.mean(logs)) < 4 * sigma / math.sqrt(200)
        assert np.std(logs) == pytest.approx(sigma, rel=0.2)
    th = np.array([s["theta_eq"] for s in draws]) - base["theta_eq"]
    assert np.std(th) == pytest.approx(0.03, rel=0.2)


def test_spread_overrides_and_zero_spread_copies_the_base():
    frozen = SubjectSampler(bases=("kirsch2016/SCI",), spread={k: 0.0 for k in SPREAD_NAMES})
    s = frozen(np.random.default_rng(0))
    base = load_subject("kirsch2016/SCI")
    assert s.values == base.values and s.id.startswith("sampled/SCI-")
    only_tf = SubjectSampler(bases=("kirsch2016/SCI",), spread={**{k: 0.0 for k in SPREAD_NAMES}, "T_f": 0.5})
    s = only_tf(np.random.default_rng(1))
    assert s["T_f"] != base["T_f"] and all(s[k] == base[k] for k in s.values if k != "T_f")
    # a partial mapping keeps the other defaults; (kind, sigma) switches the kind
    partial = SubjectSampler(spread={"T_r": ("abs", 1.0)})
    assert partial.spread["T_r"] == ("abs", 1.0) and partial.spread["T_f"] == DEFAULT_SPREAD["T_f"]


def test_sci_and_gaussian_bases():
    sampler = SubjectSampler(bases=("kirsch2016/SCI", "kirsch2016/SCI-ch5"))
    rng = np.random.default_rng(5)
    forms = {sampler(rng).muscle_form for _ in range(12)}
    assert forms == {"quadratic", "gaussian"}


@pytest.mark.parametrize("key", ["alpah", "K_m", "c6"])
def test_unknown_spread_key_raises_naming_it_and_the_allowed_names(key):
    with pytest.raises(ValueError, match=key) as info:
        SubjectSampler(spread={key: 0.1})
    assert all(name in str(info.value) for name in SPREAD_NAMES)


@pytest.mark.parametrize("value", [-0.1, "wide", float("inf"), ("log", 0.1), ("abs",)])
def test_bad_spread_value_raises_naming_the_key(value):
    with pytest.raises(ValueError, match="'alpha'"):
        SubjectSampler(spread={"alpha": value})


def test_bad_bases_and_rng():
    with pytest.raises(ValueError, match="kirsch2016/P7"):
        SubjectSampler(bases=("kirsch2016/P7",))
    with pytest.raises(ValueError, match="at least one"):
        SubjectSampler(bases=())
    with pytest.raises(TypeError, match="Generator"):
        SubjectSampler().sample(3)


def test_implausible_population_gives_up():
    # a muscle far too weak to hold 40 deg: every draw is rejected
    weak = load_subject("kirsch2016/P3").with_values(id="weak/P3", c0=5.0, c1=2.0, c2=-2.0)
    sampler = SubjectSampler(bases=(weak,), spread={"c0": 0.01, "c1": 0.01, "c2": 0.01}, max_tries=5)
    assert "stimulation" in sampler.implausibility(weak)
    with pytest.raises(RuntimeError, match="no plausible subject in 5 draws"):
        sampler(np.random.default_rng(0))
    assert sampler.implausibility(load_subject("kirsch2016/P1")) is None


def test_held_out_subjects_are_stable():
    a = held_out_subjects()
    b = held_out_subjects()
    assert len(a) == 8 and all(_same(x, y) for x, y in zip(a, b))
    # pinned: a change to the draw order or the default spread silently changes the held-out set
    assert [s.id for s in a] == HELD_OUT_IDS
    assert len({s.id for s in a}) == 8
    assert [s.id for s in held_out_subjects(3)] == [s.id for s in a[:3]]
    assert held_out_subjects(8, seed=1)[0].id != a[0].id
    sci = held_out_subjects(2, sampler=SubjectSampler(bases=("kirsch2016/SCI",)))
    assert all(s.id.startswith("sampled/SCI-") for s in sci)
