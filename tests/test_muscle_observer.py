"""The shared muscle observer (fes_gym.estimation): RK4, activation/fatigue, delay line."""

import math

import numpy as np
import pytest

from fes_gym.estimation import DelayLine, MuscleObserver, rk4
from fes_gym.physiology import MATH, fatigue_after, steady_fatigue

T_A, T_F, T_R, MU_MIN = 0.18, 30.0, 60.0, 0.2


def test_rk4_is_fourth_order_on_exponential_decay():
    exact = math.exp(-1.0)
    errors = [abs(rk4(lambda x: (-x,), (1.0,), 1.0 / n, n)[0] - exact) for n in (10, 20)]
    assert errors[0] / errors[1] == pytest.approx(16.0, rel=0.05)


def test_held_activation_leaves_the_exact_fatigue_solution():
    obs = MuscleObserver(T_A, T_F, T_R, MU_MIN)
    a, mu = 0.6, 1.0
    for _ in range(100):  # 10 s at 100 Hz; a = u stays put exactly
        a, mu = obs.advance(a, mu, 0.6, 0.1, 4)
    assert a == 0.6
    assert mu == pytest.approx(fatigue_after(10.0, 1.0, 0.6, T_F, T_R, MU_MIN), abs=1e-10)
    assert steady_fatigue(0.6, T_F, T_R, MU_MIN) < mu < 1.0


def test_activation_decay_is_the_factor_of_advance_without_stimulation():
    obs = MuscleObserver(T_A, T_F, T_R, MU_MIN, fatigue_on=0.0)
    a, mu = obs.advance(0.8, 0.7, 0.0, 0.01, 3)
    assert a == pytest.approx(0.8 * obs.activation_decay(0.01, 3), rel=1e-14)
    assert obs.activation_decay(0.01, 3) == pytest.approx(math.exp(-0.01 / T_A), rel=1e-9)
    assert mu == 0.7  # fatigue held when fatigue_on = 0


def test_asymmetric_activation_rises_with_T_act_and_falls_with_T_deact():
    obs = MuscleObserver(0.1, T_F, T_R, MU_MIN, T_deact=0.4)
    up, _ = obs.rates(np.array([0.2]), np.array([1.0]), np.array([0.6]))
    down, _ = obs.rates(np.array([0.6]), np.array([1.0]), np.array([0.2]))
    assert up[0] == pytest.approx(0.4 / 0.1) and down[0] == pytest.approx(-0.4 / 0.4)


def test_a_batch_is_its_rows_bit_for_bit():
    T_act = np.array([0.1, 0.2, 0.15])
    obs = MuscleObserver(T_act, np.full(3, T_F), np.full(3, T_R), np.full(3, MU_MIN), T_deact=T_act * 2)
    a0, mu0, u = np.array([0.0, 0.5, 0.9]), np.array([1.0, 0.8, 0.6]), np.array([0.7, 0.1, 0.9])
    a, mu = obs.advance(a0, mu0, u, 0.02, 2)
    for j in range(3):
        row = MuscleObserver(float(T_act[j]), T_F, T_R, MU_MIN, T_deact=float(2 * T_act[j]), ops=MATH)
        aj, muj = row.advance(float(a0[j]), float(mu0[j]), float(u[j]), 0.02, 2)
        assert (aj, muj) == (a[j], mu[j])


def test_delay_line_delivers_after_its_steps_and_clears_per_env():
    line = DelayLine(2, (1, 2))
    arrived = []
    for k in range(4):
        applied = np.full((1, 2), float(k + 1))
        arrived.append(line.arriving(applied)[0].tolist())
        line.push(applied)
    assert arrived == [[0.0, 0.0], [0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]
    line.clear([1])
    assert line.arriving(None)[0].tolist() == [3.0, 0.0]
    assert DelayLine(0, (1, 2)).arriving("now") == "now"
