"""Native cycling vector envs across the cycle's terminations, and the cycle's subject checks there.

Sub-environment ``k`` reset with seed ``s`` must follow the single env reset with ``s + k``, bit
for bit on numba and to rounding on numpy, also across the ``NEXT_STEP`` autoresets after the
cadence leaves its safe band, with per-episode riders, random starts and disturbance noise; the
comparison is :func:`test_envs_generic.run_side_by_side`, which checks every registered id across
truncations in ``tests/test_envs_generic.py``; with and without the motor-assisted spin-up.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from test_envs_generic import run_side_by_side

import fes_gym  # noqa: F401  (registers the ids)
from fes_gym.errors import ConfigError
from fes_gym.subjects import load_subject

CYCLE, SPLIT = "fes_gym/Cycle-v0", "fes_gym/SplitCrankCycle-v0"
N_ACT = {CYCLE: 7, SPLIT: 8}


def sampler(rng: np.random.Generator):
    base = load_subject(("cousin2019/AB", "cousin2019/SCI")[int(rng.integers(2))])
    f = float(rng.uniform(0.7, 1.3))
    return base.with_values(id=f"{base.id}x{f:.3f}", tau_max_G=f * base["tau_max_G"])


# Random riders, starts and noise so every reset and step draws from the rngs; narrow safe
# cadences and a forward motor bias so that episodes terminate at different steps.
KWARGS = dict(subject=sampler, initial_angle_noise=math.pi, disturbance_noise=0.2, duration=0.3,
              safe_cadence_rpm=(-3.0, 4.0), task={"name": "t", "duration": 0.3, "ramp_time": 0.1, "fes_start": 0.05})


def actions(n: int, n_act: int, seed: int = 0):
    rng = np.random.default_rng(seed)
    bias = np.linspace(-0.3, 0.6, n)[:, None]
    return lambda t: np.clip(rng.uniform(-1.0, 1.0, (n, n_act)) * 0.5 + bias, -1.0, 1.0)


@pytest.mark.parametrize("env_id", [CYCLE, SPLIT])
@pytest.mark.parametrize("backend, atol", [("numba", 0.0), ("numpy", 1e-8)])
@pytest.mark.parametrize("spin_up", [False, True])
def test_sub_envs_match_single_envs_across_terminations_and_truncations(env_id, backend, atol, spin_up):
    n = 4
    # each split crank swings with its leg's unbalanced gravity: wider safe cadences there
    kwargs = {**KWARGS, "safe_cadence_rpm": (-40.0, 40.0)} if env_id == SPLIT else dict(KWARGS)
    if spin_up:  # the spin-up assists the motors until fes_start, through autoresets; a slower ramp
        kwargs["task"] = {**KWARGS["task"], "ramp_time": 0.3, "fes_start": 0.15, "spin_up": True,
                          "split": env_id == SPLIT}
        kwargs["safe_cadence_rpm"] = (-40.0, 40.0) if env_id == SPLIT else (-10.0, 20.0)
    n_term, n_trunc, reasons = run_side_by_side(env_id, n, 400, 11, kwargs, actions(n, N_ACT[env_id]),
                                                backend=backend, atol=atol)
    assert n_term >= 2 and n_trunc >= 1  # both kinds of episode end happened, with resets after them
    assert all("safe" in r or "backwards" in r for r in reasons)


def test_reset_at_refuses_a_subject_the_delay_line_cannot_hold():
    venv = gym.make_vec(CYCLE, num_envs=2, vectorization_mode="vector_entry_point")
    slow = load_subject("cousin2019/AB").with_values(id="slow-emd", t_emd=0.2)
    venv.reset(seed=0)
    with pytest.raises(ConfigError, match="electromechanical delay"):
        venv.reset_at([1], options={"subject": slow})
