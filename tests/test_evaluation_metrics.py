"""Metrics on synthetic trajectories with hand-computable values."""

import math

import numpy as np
import pytest

from fes_gym.errors import ConfigError
from fes_gym.evaluation.knee_metrics import KNEE_METRICS as METRICS
from fes_gym.evaluation.metrics import MetricParams, compute_metrics, trajectory_kind

DT = 0.01
N = 1000  # 10 s
DEG = math.pi / 180


def trajectory(**signals):
    """A synthetic trajectory of N steps: info signals of length N + 1 (index 0 = reset sample)."""
    t = np.arange(N + 1) * DT
    traj = {name: np.zeros(N + 1) for name in (
        "error", "stimulation", "stimulation_mA", "motor_current", "motor_power_W", "fes_power_W",
        "fes_torque", "motor_torque")}
    traj.update(time=t, fatigue=np.ones(N + 1), reference=np.zeros(N + 1), angle=np.zeros(N + 1),
                action=np.zeros((N, 1)), reward=np.zeros(N), act_ms=np.full(N, 0.1), dt=DT, terminated=False,
                metric_kind="knee")
    for name, value in signals.items():
        traj[name] = value(t) if callable(value) else value
    return traj


def test_constant_error_gives_known_rmse_and_max_and_ignores_reset_sample():
    e = np.full(N + 1, 2.0 * DEG)
    e[0] = 90 * DEG  # the reset sample is not a controlled state
    m = compute_metrics(trajectory(error=e))
    assert m["rmse_deg"] == pytest.approx(2.0)
    assert m["max_abs_error_deg"] == pytest.approx(2.0)


def test_ss_rmse_uses_the_window_and_is_none_outside_the_episode():
    traj = trajectory(error=lambda t: np.where(t < 5.0, 10 * DEG, -1 * DEG))
    assert compute_metrics(traj, MetricParams(ss_window=(5.0, 10.0)))["ss_rmse_deg"] == pytest.approx(1.0)
    # Whole episode: 499 samples (t = 0.01..4.99) of 10 deg and 501 of 1 deg.
    whole = math.sqrt((499 * 100 + 501 * 1) / 1000)
    assert compute_metrics(traj)["rmse_deg"] == pytest.approx(whole)
    assert compute_metrics(traj, MetricParams(ss_window=(20.0, 30.0)))["ss_rmse_deg"] is None


def test_constant_motor_power_integrates_to_p_times_t_without_regeneration():
    assert compute_metrics(trajectory(motor_power_W=np.full(N + 1, 3.0)))["motor_energy_J"] == pytest.approx(30.0)
    # Regenerated power (P < 0) is not credited: half the time +4 W, half -4 W -> 4 W * 5 s.
    power = lambda t: np.where(t <= 5.0, 4.0, -4.0)
    assert compute_metrics(trajectory(motor_power_W=power))["motor_energy_J"] == pytest.approx(20.0)
    assert compute_metrics(trajectory(fes_power_W=np.full(N + 1, 0.5)))["fes_energy_J"] == pytest.approx(5.0)


def test_fes_torque_share_from_known_torques():
    m = compute_metrics(trajectory(fes_torque=np.full(N + 1, 3.0), motor_torque=np.full(N + 1, -1.0)))
    assert m["fes_torque_share"] == pytest.approx(0.75)
    assert compute_metrics(trajectory())["fes_torque_share"] is None


def test_rms_of_inputs_and_fatigue_extremes():
    u = np.tile([0.0, 1.0], N // 2 + 1)[: N + 1]
    mu = np.linspace(1.0, 0.4, N + 1)
    mu[-1] = 0.5  # partial recovery at the end
    m = compute_metrics(trajectory(stimulation=u, motor_current=np.full(N + 1, -2.0), fatigue=mu))
    assert m["stim_rms"] == pytest.approx(math.sqrt(0.5))
    assert m["motor_current_rms_A"] == pytest.approx(2.0)
    assert m["final_fatigue"] == pytest.approx(0.5)
    assert m["min_fatigue"] == pytest.approx(mu[-2])


def test_time_to_failure_on_crafted_error_signal():
    def error(t):
        e = np.zeros_like(t)
        e[(t >= 1.0) & (t < 2.0)] = 6 * DEG  # 1 s above 5 deg: shorter than the 2 s hold
        e[(t >= 4.0) & (t < 7.0)] = -6 * DEG  # 3 s beyond the bound: the failure
        return e

    params = MetricParams(failure_bound_deg=5.0, failure_hold_s=2.0)
    assert compute_metrics(trajectory(error=error), params)["time_to_failure_s"] == pytest.approx(4.0)
    # A 1 s hold already counts the first excursion; a 4 s hold counts neither.
    assert compute_metrics(trajectory(error=error), MetricParams(failure_hold_s=1.0))["time_to_failure_s"] == pytest.approx(1.0)
    assert compute_metrics(trajectory(error=error), MetricParams(failure_hold_s=4.0))["time_to_failure_s"] is None
    # A higher bound is never exceeded.
    assert compute_metrics(trajectory(error=error), MetricParams(failure_bound_deg=7.0))["time_to_failure_s"] is None


def test_time_to_failure_at_the_end_counts_only_for_terminated_episodes():
    late = lambda t: np.where(t >= 9.5, 8 * DEG, 0.0)  # 0.5 s off track when the episode ends
    assert compute_metrics(trajectory(error=late))["time_to_failure_s"] is None  # censored by the time limit
    m = compute_metrics(trajectory(error=late, terminated=True))
    assert m["time_to_failure_s"] == pytest.approx(9.5)
    assert m["terminated"] is True


def test_solve_time_percentiles_and_none_without_solve_times():
    solve = np.arange(1.0, 101.0)  # 1..100 ms
    m = compute_metrics(trajectory(solve_ms=solve, act_ms=np.arange(1.0, 1001.0) / 10))
    assert m["solve_ms_median"] == pytest.approx(50.5)
    assert m["solve_ms_p95"] == pytest.approx(95.05)  # linear interpolation: 95 + 0.05 * (96 - 95)
    assert m["act_ms_median"] == pytest.approx(50.05)
    plain = compute_metrics(trajectory())
    assert plain["solve_ms_median"] is None and plain["solve_ms_p95"] is None
    assert plain["act_ms_median"] == pytest.approx(0.1)


def test_episode_time_and_return():
    m = compute_metrics(trajectory(reward=np.full(N, -0.5)))
    assert m["episode_time_s"] == pytest.approx(10.0)
    assert m["episode_return"] == pytest.approx(-500.0)


def test_metric_selection_and_bad_names():
    assert list(compute_metrics(trajectory(), names=["rmse_deg", "stim_rms"])) == ["rmse_deg", "stim_rms"]
    with pytest.raises(ConfigError, match=r"unknown metric\(s\) \['rms'\]; allowed: .*rmse_deg"):
        compute_metrics(trajectory(), names=["rms"])
    assert set(compute_metrics(trajectory())) == set(METRICS)


@pytest.mark.parametrize("kwargs, field", [
    ({"ss_window": (5.0, 2.0)}, "ss_window"), ({"ss_window": (-1.0, 2.0)}, "ss_window"),
    ({"failure_bound_deg": 0.0}, "failure_bound_deg"), ({"failure_hold_s": -1.0}, "failure_hold_s"),
])
def test_bad_metric_params_name_the_field(kwargs, field):
    with pytest.raises(ConfigError, match=field):
        MetricParams(**kwargs)


def test_the_metric_kind_is_read_from_the_trajectory_never_guessed_from_its_keys():
    traj = trajectory(cadence=np.ones(N + 1), cadence_R=np.ones(N + 1))  # cycle-like keys, stored kind "knee"
    assert trajectory_kind(traj) == "knee" and set(compute_metrics(traj)) == set(METRICS)
    del traj["metric_kind"]
    with pytest.raises(ConfigError, match="trajectory has no 'metric_kind'"):
        compute_metrics(traj)
    assert set(compute_metrics(traj, kind="knee")) == set(METRICS)
