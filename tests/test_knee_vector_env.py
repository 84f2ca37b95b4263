"""Native knee vector envs across the knee's terminations, and the knee's variant kwargs there.

Sub-environment ``k`` reset with seed ``s`` must follow the single env reset with ``s + k``, bit
for bit on numba and to rounding on numpy, also across the ``NEXT_STEP`` autoresets after the
knee leaves its safe range; the comparison is :func:`test_envs_generic.run_side_by_side`, which
checks every registered id across truncations in ``tests/test_envs_generic.py``.
"""

from __future__ import annotations

import math

import gymnasium as gym
import pytest
from test_envs_generic import run_side_by_side, uniform_policy

import fes_gym  # noqa: F401  (registers the ids)
from fes_gym.errors import ConfigError
from fes_gym.subjects import SubjectSampler

FES, HYBRID = "fes_gym/KneeFES-v0", "fes_gym/KneeHybrid-v0"
BASES = {FES: ("kirsch2016/P1", "kirsch2016/P2", "kirsch2016/P3"), HYBRID: ("kirsch2016/SCI",)}
# A narrow safe range makes random stimulation end episodes at different steps.
SAFE = {FES: (math.radians(-5.0), math.radians(75.0)), HYBRID: (math.radians(20.0), math.radians(100.0))}


@pytest.mark.parametrize("env_id", [FES, HYBRID])
@pytest.mark.parametrize("backend, atol", [("numba", 0.0), ("numpy", 1e-9)])
def test_sub_envs_match_single_envs_across_terminations(env_id, backend, atol):
    n = 6
    kwargs = dict(subject=SubjectSampler(bases=BASES[env_id]), initial_angle_noise=0.05, safe_knee_angle=SAFE[env_id],
                  duration=5.0, observe="full")
    n_act = gym.make(env_id).action_space.shape[0]
    n_term, n_trunc, reasons = run_side_by_side(env_id, n, 250, 11, kwargs, uniform_policy(n, n_act, low=-0.2),
                                                backend=backend, atol=atol)
    assert n_term >= 3 and n_trunc == 0  # autoresets after termination were exercised
    assert all("safe range" in r for r in reasons)


def test_hybrid_only_kwargs_rejected_on_the_fes_vector_env():
    with pytest.raises(ConfigError, match="allowed") as exc:
        gym.make_vec(FES, num_envs=2, vectorization_mode="vector_entry_point", i_max=3.0)
    assert "'duration'" in str(exc.value) and "i_max" in str(exc.value)
