"""Cycling metrics on synthetic trajectories with hand-computable values, kind selection, and one
short run through the harness (summary, CSV and plot of a cycle experiment)."""

import csv
import math

import numpy as np
import pytest

from fes_gym.errors import ConfigError
from fes_gym.evaluation import config_from_mapping, evaluate
from fes_gym.evaluation.cycle_metrics import CYCLE_HEADLINE_METRICS, CYCLE_METRICS, SPLIT_CYCLE_METRICS
from fes_gym.evaluation.knee_metrics import KNEE_METRICS as METRICS
from fes_gym.evaluation.metrics import (
    MetricParams,
    compute_metrics,
    env_metric_kind,
    headline_metrics,
    list_metrics,
    metric_table,
    trajectory_kind,
)

DT = 0.01
N = 1000  # 10 s
RPM = 2 * math.pi / 60
W = 50 * RPM  # nominal cadence (rad/s)
AMPLITUDE_MA = np.array([90.0, 80.0, 70.0, 90.0, 80.0, 70.0])


def cycle_trajectory(split=False, **signals):
    """A synthetic coupled (or split) cycle trajectory of N steps; index 0 is the reset sample.

    Defaults: cadence at the 50 RPM reference, everything else zero, fresh muscles, FES from 5 s.
    """
    t = np.arange(N + 1) * DT
    traj = {
        "time": t, "cadence": np.full(N + 1, W), "cadence_reference": np.full(N + 1, W),
        "rider_torque": np.zeros(N + 1), "motor_current": np.zeros(N + 1), "motor_power_W": np.zeros(N + 1),
        "fes_power_W": np.zeros(N + 1), "pulse_width": np.zeros((N + 1, 6)),
        "stimulation_region": np.zeros((N + 1, 6), dtype=bool), "fes_enabled": t >= 5.0 - 1e-9,
        "fatigue": np.ones((N + 1, 6)), "action": np.zeros((N, 7)), "reward": np.zeros(N),
        "act_ms": np.full(N, 0.1), "dt": DT, "terminated": False, "metric_kind": "split_cycle" if split else "cycle",
    }
    if split:
        del traj["rider_torque"], traj["motor_current"]
        traj.update(cadence_R=np.full(N + 1, W), cadence_L=np.full(N + 1, W), rider_torque_R=np.zeros(N + 1),
                    rider_torque_L=np.zeros(N + 1), motor_current_R=np.zeros(N + 1),
                    motor_current_L=np.zeros(N + 1), phase_difference=np.full(N + 1, math.pi))
    for name, value in signals.items():
        traj[name] = value(t) if callable(value) else value
    # the env's derived signals (fes_gym.envs.cycle.CycleBatch.info)
    if split:
        traj.setdefault("cadence", 0.5 * (traj["cadence_R"] + traj["cadence_L"]))
        traj["cadence"] = 0.5 * (traj["cadence_R"] + traj["cadence_L"])
        traj.setdefault("rider_power_W", traj["rider_torque_R"] * traj["cadence_R"]
                        + traj["rider_torque_L"] * traj["cadence_L"])
    else:
        traj.setdefault("rider_power_W", traj["rider_torque"] * traj["cadence"])
    traj["cadence_rpm"] = traj["cadence"] / RPM
    traj["cadence_error_rpm"] = (traj["cadence_reference"] - traj["cadence"]) / RPM
    return traj


def metrics(traj, window=(0.0, math.inf), names=None):
    return compute_metrics(traj, MetricParams(ss_window=window), names)


# --- cadence ----------------------------------------------------------------------------------------
def test_constant_cadence_error_gives_its_mean_zero_std_and_ignores_the_reset_sample():
    cadence = np.full(N + 1, 48 * RPM)
    cadence[0] = 0.0  # at rest when reset: not a controlled state
    m = metrics(cycle_trajectory(cadence=cadence))
    assert m["cadence_error_mean_rpm"] == pytest.approx(2.0)
    assert m["cadence_error_std_rpm"] == pytest.approx(0.0, abs=1e-9)
    assert m["cadence_rmse_rpm"] == pytest.approx(2.0)
    assert m["cadence_mean_rpm"] == pytest.approx(48.0) and m["cadence_std_rpm"] == pytest.approx(0.0, abs=1e-9)


def test_alternating_cadence_error_has_known_mean_std_and_rmse():
    e = 0.5 + np.tile([1.0, -1.0], N // 2 + 1)[: N + 1]  # RPM: mean 0.5, population std 1
    m = metrics(cycle_trajectory(cadence=W - e * RPM))
    assert m["cadence_error_mean_rpm"] == pytest.approx(0.5)
    assert m["cadence_error_std_rpm"] == pytest.approx(1.0)
    assert m["cadence_rmse_rpm"] == pytest.approx(math.sqrt(1.25))


def test_cadence_statistics_use_the_window_after_the_ramp():
    # 10 RPM behind during the first 5 s (the ramp), 1 RPM behind after.
    traj = cycle_trajectory(cadence=lambda t: W - np.where(t < 5.0, 10.0, 1.0) * RPM)
    assert metrics(traj, window=(5.0, 10.0))["cadence_error_mean_rpm"] == pytest.approx(1.0)
    # whole episode: 499 samples (t = 0.01..4.99) of 10 RPM and 501 of 1 RPM
    assert metrics(traj)["cadence_error_mean_rpm"] == pytest.approx((499 * 10 + 501) / 1000)
    assert metrics(traj, window=(20.0, 30.0))["cadence_error_mean_rpm"] is None


# --- power, torque, energy --------------------------------------------------------------------------
def test_constant_power_shortfall_and_none_without_a_target():
    traj = cycle_trajectory(rider_torque=np.full(N + 1, 8.0 / W), rider_power_reference_W=np.full(N + 1, 10.0))
    m = metrics(traj)
    assert m["rider_power_mean_W"] == pytest.approx(8.0)
    assert m["power_error_mean_W"] == pytest.approx(2.0) and m["power_error_rms_W"] == pytest.approx(2.0)
    assert m["power_error_std_W"] == pytest.approx(0.0, abs=1e-9)
    plain = metrics(cycle_trajectory(rider_torque=np.full(N + 1, 8.0 / W)))
    assert plain["power_error_mean_W"] is None and plain["power_error_std_filtered_W"] is None


def test_the_two_revolution_filter_removes_a_per_revolution_power_ripple():
    period = 2 * math.pi / W  # 1.2 s per revolution at 50 RPM
    power = lambda t: 10.0 + 3.0 * np.sin(2 * math.pi * t / period)
    traj = cycle_trajectory(rider_power_W=power, rider_power_reference_W=np.full(N + 1, 10.0))
    m = metrics(traj, window=(0.0, 9.6))  # eight whole periods
    assert m["power_error_std_W"] == pytest.approx(3.0 / math.sqrt(2), rel=1e-6)
    assert m["power_error_mean_W"] == pytest.approx(0.0, abs=1e-9)
    assert m["power_error_std_filtered_W"] < 1e-9  # a 2.4 s box spans the ripple's period twice
    # a slow drift survives the filter
    drift = cycle_trajectory(rider_power_W=lambda t: power(t) - 0.5 * t, rider_power_reference_W=np.full(N + 1, 10.0))
    assert metrics(drift, window=(0.0, 9.6))["power_error_std_filtered_W"] > 0.5


def test_passive_torque_and_cousins_rider_power_estimate():
    # -0.5 N m while the motor turns the passive rider (t < 5 s), +1 N m once stimulated
    traj = cycle_trajectory(cadence=np.full(N + 1, 5.0), cadence_reference=np.full(N + 1, 5.0),
                            rider_torque=lambda t: np.where(t < 5.0 - 1e-9, -0.5, 1.0))
    m = metrics(traj, window=(5.0, 10.0))
    assert m["passive_torque_Nm"] == pytest.approx(-0.5)
    assert m["rider_power_est_W"] == pytest.approx(5.0 * (1.0 - (-0.5)))  # mean(q_dot)(mean(tau) - tau_p)
    assert m["rider_power_mean_W"] == pytest.approx(5.0)
    always_on = metrics(cycle_trajectory(fes_enabled=np.ones(N + 1, dtype=bool)))
    assert always_on["passive_torque_Nm"] is None and always_on["rider_power_est_W"] is None


def test_interaction_torque_error_and_motor_current_statistics():
    torque = 1.5 + np.tile([1.0, -1.0], N // 2 + 1)[: N + 1]  # 2.5 / 0.5 N m against tau_d = 0.5
    current = np.tile([1.0, 3.0], N // 2 + 1)[: N + 1]
    m = metrics(cycle_trajectory(rider_torque=torque, interaction_torque_reference=np.full(N + 1, 0.5),
                                 motor_current=current))
    assert m["interaction_torque_error_rms_Nm"] == pytest.approx(math.sqrt((4.0 + 0.0) / 2))
    assert m["interaction_torque_mean_Nm"] == pytest.approx(1.5) and m["interaction_torque_std_Nm"] == pytest.approx(1.0)
    assert m["motor_current_mean_A"] == pytest.approx(2.0)
    assert m["motor_current_std_A"] == pytest.approx(1.0)
    assert m["motor_current_rms_A"] == pytest.approx(math.sqrt(5.0))
    assert metrics(cycle_trajectory())["interaction_torque_error_rms_Nm"] is None  # no tau_d: no admittance task


def test_constant_powers_integrate_to_energies_over_the_whole_episode():
    m = metrics(cycle_trajectory(motor_power_W=np.full(N + 1, 3.0), fes_power_W=np.full(N + 1, 0.5)),
                window=(5.0, 10.0))
    assert m["motor_energy_J"] == pytest.approx(30.0) and m["fes_energy_J"] == pytest.approx(5.0)
    regen = metrics(cycle_trajectory(motor_power_W=lambda t: np.where(t <= 5.0, 4.0, -4.0)))
    assert regen["motor_energy_J"] == pytest.approx(20.0)  # regenerated power is not credited


def test_the_env_reports_fes_power_as_the_documented_pulse_train_formula():
    """fes_energy_J's formula: sum_m (60 Hz * pw_m * I_m)^2 * 1 kohm, from the env's own info."""
    import gymnasium as gym

    task = {"name": "now", "duration": 1.0, "ramp_time": 0.0, "fes_start": 0.0}
    env = gym.make("fes_gym/Cycle-v0", task=task)
    env.reset(seed=0)
    action = np.full(7, -1.0)
    action[:6] = 0.2  # 300 us commanded; the regions gate what is emitted
    _, _, _, _, info = env.step(action)
    pw = info["pulse_width"]
    assert 0 < np.count_nonzero(pw) < 6  # the regions open at q = 0 (right quadriceps, ...)
    expected = np.sum((60.0 * pw * 1e-6 * AMPLITUDE_MA * 1e-3) ** 2 * 1000.0)
    assert info["fes_power_W"] == pytest.approx(expected, rel=1e-12)
    env.close()


# --- stimulation, fatigue, controller stats -------------------------------------------------------------
def test_region_maxima_of_the_stimulated_muscles_only():
    t = np.arange(N + 1) * DT
    region = np.zeros((N + 1, 6), dtype=bool)
    pw = np.zeros((N + 1, 6))
    # RQ: two regions (gate at samples k-1), 6.0-6.5 s peaking at 100 us and 8.0-8.5 s at 140 us
    for start, peak in ((6.0, 100.0), (8.0, 140.0)):
        gate = (t >= start - 1e-9) & (t < start + 0.5 - 1e-9)
        region[gate, 0] = True
        k = np.flatnonzero(gate) + 1  # the steps those gates applied to
        pw[k, 0] = np.linspace(peak / 2, peak, k.size)
    m = metrics(cycle_trajectory(stimulation_region=region, pulse_width=pw))
    assert m["pulse_width_region_max_mean_us"] == pytest.approx(120.0)
    assert m["pulse_width_region_max_std_us"] == pytest.approx(20.0)
    assert metrics(cycle_trajectory())["pulse_width_region_max_mean_us"] is None  # nothing stimulated


def test_final_fatigue_over_the_six_muscles():
    mu = np.ones((N + 1, 6))
    mu[-1] = [0.9, 0.8, 0.7, 0.6, 0.95, 0.85]
    m = metrics(cycle_trajectory(fatigue=mu))
    assert m["final_fatigue_min"] == pytest.approx(0.6)
    assert m["final_fatigue_mean"] == pytest.approx(np.mean(mu[-1]))


def test_admitted_cadence_metrics_come_from_the_controller_stats():
    t_act = np.arange(N) * DT  # one entry per act call, at samples 0..N-1
    xi = np.where(t_act >= 5.0, 0.2 + np.tile([0.5, -0.5], N // 2), 3.0)
    traj = cycle_trajectory(stats__time=t_act, stats__admitted_cadence_error_rpm=xi,
                            stats__admitted_cadence_rpm=np.full(N, 48.0))
    m = metrics(traj, window=(5.0, 10.0))
    assert m["admitted_cadence_error_mean_rpm"] == pytest.approx(0.2)
    assert m["admitted_cadence_error_std_rpm"] == pytest.approx(0.5)
    assert m["admitted_cadence_mean_rpm"] == pytest.approx(48.0)
    assert m["admitted_velocity_mean_rpm"] == pytest.approx(-2.0)  # q_a_dot = admitted - reference
    plain = metrics(cycle_trajectory())
    assert plain["admitted_cadence_error_std_rpm"] is None and plain["admitted_velocity_mean_rpm"] is None


# --- split crank -----------------------------------------------------------------------------------------
def test_split_crank_per_side_metrics_and_the_admitted_error_std_averages_the_sides():
    t_act = np.arange(N) * DT
    traj = cycle_trajectory(
        split=True, cadence_R=np.full(N + 1, 49 * RPM), cadence_L=np.full(N + 1, 47 * RPM),
        motor_current_R=np.full(N + 1, 2.0), motor_current_L=np.full(N + 1, 4.0),
        rider_torque_R=np.full(N + 1, 1.0), rider_torque_L=np.full(N + 1, -1.0),
        phase_difference=np.full(N + 1, math.pi + math.radians(5.0)), stats__time=t_act,
        stats__admitted_cadence_error_rpm_R=np.tile([1.0, -1.0], N // 2),
        stats__admitted_cadence_error_rpm_L=np.tile([3.0, -3.0], N // 2))
    assert trajectory_kind(traj) == "split_cycle"
    m = metrics(traj)
    assert set(m) == set(SPLIT_CYCLE_METRICS)
    assert m["cadence_error_mean_rpm_R"] == pytest.approx(1.0) and m["cadence_error_mean_rpm_L"] == pytest.approx(3.0)
    assert m["cadence_error_mean_rpm"] == pytest.approx(2.0)  # the mean cadence of both sides
    assert m["motor_current_mean_A_R"] == pytest.approx(2.0) and m["motor_current_mean_A"] == pytest.approx(3.0)
    assert m["motor_current_std_A"] == pytest.approx(1.0)  # both motors pooled
    assert m["interaction_torque_mean_Nm_L"] == pytest.approx(-1.0)
    assert m["admitted_cadence_error_std_rpm_R"] == pytest.approx(1.0)
    assert m["admitted_cadence_error_std_rpm"] == pytest.approx(2.0)  # mean of 1 and 3
    assert m["phase_error_rms_deg"] == pytest.approx(5.0)
    # one turn of drift is no phase error
    drift = metrics(cycle_trajectory(split=True, phase_difference=np.full(N + 1, 3 * math.pi)))
    assert drift["phase_error_rms_deg"] == pytest.approx(0.0, abs=1e-9)


# --- kinds and configs -------------------------------------------------------------------------------------
def test_metrics_are_selected_by_the_env_kind():
    assert [env_metric_kind(e) for e in ("fes_gym/KneeFES-v0", "fes_gym/KneeHybrid-v0", "fes_gym/Cycle-v0",
                                         "fes_gym/SplitCrankCycle-v0")] == ["knee", "knee", "cycle", "split_cycle"]
    assert list_metrics() == list(METRICS) and list_metrics("cycle") == list(CYCLE_METRICS)
    # the tables are the plant records' metric_sets and headline_metrics
    assert metric_table("split_cycle") == SPLIT_CYCLE_METRICS and headline_metrics("cycle") == CYCLE_HEADLINE_METRICS
    traj = cycle_trajectory()
    assert trajectory_kind(traj) == "cycle" and set(metrics(traj)) == set(CYCLE_METRICS)
    assert "fes_torque_share" not in CYCLE_METRICS  # the cycle envs report no muscle crank torque
    with pytest.raises(ConfigError, match=r"\['rmse_deg'\] do not apply to cycle trajectories"):
        compute_metrics(traj, names=["rmse_deg"])
    with pytest.raises(ConfigError, match="unknown metric kind 'bike'"):
        list_metrics("bike")


def sweep(**change):
    return {"name": "s", "envs": "fes_gym/Cycle-v0", "tasks": "cycle_power", "policies": ["zero"], **change}


def test_configs_default_to_the_metrics_of_their_envs_and_reject_foreign_ones():
    cfg = config_from_mapping({"sweeps": [sweep()]})
    assert cfg.metrics == tuple(CYCLE_METRICS) and cfg.summary_metrics == CYCLE_HEADLINE_METRICS
    mixed = config_from_mapping({"sweeps": [sweep(), {"name": "k", "envs": "fes_gym/KneeFES-v0", "policies": ["zero"]}]})
    assert set(mixed.metrics) == set(CYCLE_METRICS) | set(METRICS)
    with pytest.raises(ConfigError, match=r"\['rmse_deg'\] apply to none of the experiment's envs"):
        config_from_mapping({"sweeps": [sweep()], "metrics": ["rmse_deg"]})
    with pytest.raises(ConfigError, match="unknown task 'ch4_step'; built-in tasks: .*cycle_power"):
        config_from_mapping({"sweeps": [sweep(tasks="ch4_step")]})
    with pytest.raises(ConfigError, match="unknown task 'cycle_power'"):
        config_from_mapping({"sweeps": [sweep(envs="fes_gym/KneeFES-v0")]})
    custom = config_from_mapping({"sweeps": [sweep(tasks={"name": "short", "duration": 30.0, "ramp_time": 5.0,
                                                          "fes_start": 5.0})]})
    assert custom.sweeps[0].tasks[0]["name"] == "short"


def test_a_cycle_experiment_writes_cycle_columns_a_cycle_summary_and_a_plot(tmp_path):
    res = evaluate("fes_gym/Cycle-v0", "zero", tmp_path, tasks="cycle_cadence", env_kwargs={"duration": 2.0},
                   ss_window=[1.0, 2.0], progress=False, log=lambda msg: None)
    (rec,) = res.records
    m = rec["metrics"]
    assert list(m) == list(CYCLE_METRICS)
    # no motor, no stimulation: the crank barely moves while the reference ramps up
    t = np.arange(1.0, 2.0 + 1e-9, 0.002)
    ramp = 50 * (3 * (t / 10) ** 2 - 2 * (t / 10) ** 3)
    assert m["cadence_error_mean_rpm"] == pytest.approx(np.mean(ramp) - m["cadence_mean_rpm"], abs=1e-6)
    assert m["motor_energy_J"] == 0.0 and m["fes_energy_J"] == 0.0 and m["motor_current_mean_A"] == 0.0
    assert m["final_fatigue_min"] == 1.0
    rows = list(csv.DictReader((tmp_path / "results.csv").open()))
    assert "cadence_rmse_rpm" in rows[0] and "rmse_deg" not in rows[0]
    summary = (tmp_path / "summary.md").read_text()
    assert "| cadence_error_mean_rpm |" in summary and "rmse_deg" not in summary
    assert "cycle_window" in summary and "fes_energy" in summary
    assert (tmp_path / "plots" / "cycle_cadence__cousin2019-AB.png").stat().st_size > 10_000
