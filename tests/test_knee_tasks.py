"""The knee's task forms: callables evaluated per time with a default duration, and mappings that
name their fields and forms."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

from fes_gym.errors import ConfigError
from fes_gym.tasks import make_task
from fes_gym.tasks.knee import DEFAULT_DURATION_S


@pytest.mark.parametrize("fn, expected", [
    (lambda t: 0.5, lambda t: np.full_like(t, 0.5)),
    (lambda t: 0.3 * math.sin(t), lambda t: 0.3 * np.sin(t)),
    (lambda t: (0.2 * t, 0.2, 0.0), lambda t: 0.2 * t),
])
def test_callables_are_evaluated_per_time(fn, expected):
    env = gym.make("fes_gym/KneeFES-v0", task=fn).unwrapped
    assert env.config.task_obj.duration == DEFAULT_DURATION_S
    t = env._times
    np.testing.assert_allclose(env._ref[0], expected(t), rtol=1e-12)
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.array([0.0]))
    assert info["reference"] == pytest.approx(float(expected(np.array([env.config.dt]))[0]))


def test_an_explicit_duration_applies_to_a_callable():
    assert make_task(lambda t: 0.5, duration=5.0).duration == 5.0


@pytest.mark.parametrize("task, match", [
    ({"reference": "step"}, r"task 'reference' must be a Reference, a function .*\{'type': one of \['repeated_holds', 'samples', 'setpoints', 'sinusoid'\]"),
    ({"reference": {"type": "sinusoid", "low_deg": "a"}}, r"'sinusoid' reference takes numbers in the fields \['low', 'high'"),
    ({"reference": {"type": "step"}}, r"field 'type' must be one of"),
    ({"reference": lambda t: 0.1, "duration": "x"}, r"task 'duration' must be a number"),
    ({"reference": lambda t: 0.1, "ss_window": 3}, r"task 'ss_window' must be \(start, end\)"),
    ({"reference": lambda t: 0.1, "impulses": [{"time": "a", "torque": 1.0}]}, r"task 'impulses'\[0\].time"),
    ({"reference": lambda t: 0.1, "added_load": {"kg": 1}}, r"task 'added_load' must be \{mass"),
    (lambda t: "a", r"the reference must map a time"),
    (lambda t: float("nan"), r"the reference must be finite"),
])
def test_bad_task_forms_name_the_field_and_form(task, match):
    with pytest.raises(ConfigError, match=match):
        gym.make("fes_gym/KneeFES-v0", task=task)
