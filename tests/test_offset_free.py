"""Offset-free variants of the model-based knee controllers (issue 11) and their estimator.

The augmented-state EKF (:class:`fes_gym.estimation.DisturbanceEKF`) on a plant with a known
constant torque offset (and a muscle-gain error); offset-free NMPC, DCA (with and without the
gain estimate) and switching STSMC against their plain forms with a mismatched model; option
validation. The population runs (POPULATION.md) and the 60 s DCA comparisons are ``slow``:

    python -m pytest tests/test_offset_free.py -m slow
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from test_nmpc import FES, HYBRID, P1, SCI, run_episode, ss_rmse_deg

from baselines import make_policy
from baselines.nmpc import knee_disturbance_ekf, prediction_dynamics
from fes_gym.errors import ConfigError
from fes_gym.estimation import DisturbanceEKF, MuscleObserver
from fes_gym.plants import KneePlant
from fes_gym.plants.knee import FATIGUE_ON, M0, MU_MIN, T_A, T_F, T_R
from fes_gym.subjects import load_subject

DT = 0.01


def offset_run(tau_d: float, seconds: float, fatigue_std: float = 0.0, T_f_factor: float = 1.0,
               stimulation=lambda t: 0.3 + 0.2 * math.sin(2.0 * t)) -> tuple[DisturbanceEKF, np.ndarray, list]:
    """The P1 plant pushed by a constant torque ``tau_d``, stimulated open loop; the hybrid-form EKF
    on the P1 model (its fatigue time constant scaled by ``T_f_factor``) watches angle and angular
    velocity. Returns the filter, the plant state and the estimates ``(t, d_hat, mu_hat, mu)`` per step."""
    plant = KneePlant(P1)
    ekf = knee_disturbance_ekf(prediction_dynamics(plant, "hybrid", disturbance=True), DT, 20.0, fatigue_std)
    p = plant.p.copy()
    p[FATIGUE_ON] = 1.0
    p[T_F] *= T_f_factor
    x = np.array([0.2, 0.0, 0.0, 1.0])
    ekf.reset([x[0], x[1], 0.0, 1.0])
    trace = []
    for k in range(round(seconds / DT)):
        u = stimulation(k * DT)
        x = plant.step(x, [u, 0.0], DT, substeps=2, tau_d=tau_d)
        ekf.update([0.0, u], x[:2], p)
        trace.append(((k + 1) * DT, ekf.d, float(ekf.z[3]), float(x[3])))
    return ekf, x, trace


@pytest.mark.parametrize("tau_d", [5.0, -12.0])
def test_estimator_converges_to_a_constant_torque_offset(tau_d):
    ekf, x, trace = offset_run(tau_d, seconds=1.0)
    # From 0 N m (initial std 10 N m), exact model: within 2 % after 0.1 s, within 0.01 N m after 1 s.
    assert trace[9][0] == pytest.approx(0.1) and trace[9][1] == pytest.approx(tau_d, rel=0.02)
    assert ekf.d == pytest.approx(tau_d, abs=0.01)
    assert ekf.x[:2] == pytest.approx(x[:2], abs=1e-3)


def test_estimator_integrates_activation_and_fatigue_open_loop_without_their_process_noise():
    model = KneePlant(P1)
    ekf, _, trace = offset_run(5.0, seconds=2.0)
    p = model.p
    observer = MuscleObserver(p[T_A], p[T_F], p[T_R], p[MU_MIN])
    a, mu = 0.0, 1.0
    for k in range(200):
        a, mu = observer.advance(a, mu, 0.3 + 0.2 * math.sin(2.0 * k * DT), DT, 2)
    assert ekf.z[2] == pytest.approx(a, abs=1e-12) and ekf.z[3] == pytest.approx(mu, abs=1e-12)


def test_fatigue_estimate_corrects_a_mismatched_fatigue_model():
    # A model that fatigues twice as fast as the plant: open loop the estimate drifts from the
    # plant's fatigue; with fatigue process noise the measured motion pulls it back, as far as the
    # torque estimate (which explains a slow torque deficit equally well) leaves it to the fatigue.
    def swing(t: float) -> float:
        return 0.5 + 0.5 * math.sin(2.0 * t)

    _, _, open_loop = offset_run(0.0, 20.0, T_f_factor=0.5, stimulation=swing)
    _, _, corrected = offset_run(0.0, 20.0, fatigue_std=0.2, T_f_factor=0.5, stimulation=swing)
    drift = abs(open_loop[-1][2] - open_loop[-1][3])
    assert drift > 0.1
    assert abs(corrected[-1][2] - corrected[-1][3]) < 0.5 * drift


def test_offset_free_nmpc_removes_the_offset_plain_nmpc_keeps():
    """P1 plant, P2 model (REPRODUCTION.md mismatch section: a 3.9 deg offset the other way round)."""
    kwargs = {"env_kwargs": {"fatigue": False, "duration": 15.0}, "model": KneePlant("kirsch2016/P2")}
    plain = run_episode(FES, P1, "ch4_step", "nmpc", **kwargs)
    offset_free = run_episode(FES, P1, "ch4_step", "nmpc", offset_free=True, **kwargs)
    assert ss_rmse_deg(plain, (10.0, 15.0)) > 1.0
    assert ss_rmse_deg(offset_free, (10.0, 15.0)) < 0.05
    d = offset_free["policy"].stats["disturbance_Nm"]
    assert len(d) == len(offset_free["t"]) and abs(d[-1]) > 1.0
    assert offset_free["stim"].min() >= 0.0 and offset_free["stim"].max() <= 1.0


def test_offset_free_nmpc_breaks_the_never_stimulating_fixed_point():
    """P3 model on the P1 plant: plain NMPC never stimulates and stays 58 deg off (mismatch section)."""
    kwargs = {"env_kwargs": {"fatigue": False, "duration": 15.0}, "model": KneePlant("kirsch2016/P3")}
    plain = run_episode(FES, P1, "ch4_step", "nmpc", **kwargs)
    offset_free = run_episode(FES, P1, "ch4_step", "nmpc", offset_free=True, **kwargs)
    assert plain["stim"].max() == 0.0
    assert ss_rmse_deg(offset_free, (10.0, 15.0)) < 0.1


def test_offset_free_casadi_nmpc_matches_the_gradient_projection():
    kwargs = {"env_kwargs": {"fatigue": False, "duration": 6.0}, "model": KneePlant("kirsch2016/P2"),
              "offset_free": True}
    gp = run_episode(FES, P1, "ch4_step", "nmpc", **kwargs)
    nlp = run_episode(FES, P1, "ch4_step", "nmpc_casadi", **kwargs)
    # Transients differ a little more than the plain loops' (0.1 deg): the estimate sees them.
    assert np.max(np.abs(np.degrees(gp["theta"] - nlp["theta"]))) < 0.2


def test_offset_free_dca_with_a_mismatched_model_tracks_like_the_exact_one():
    kwargs = {"env_kwargs": {"duration": 12.0}}
    exact = run_episode(HYBRID, "kirsch2016/P2", "ch6_step", "dca", **kwargs)
    plain = run_episode(HYBRID, "kirsch2016/P2", "ch6_step", "dca", model=KneePlant(P1), **kwargs)
    offset_free = run_episode(HYBRID, "kirsch2016/P2", "ch6_step", "dca", model=KneePlant(P1),
                              offset_free=True, **kwargs)
    e_exact, e_plain, e_free = (ss_rmse_deg(r, (5.0, 12.0)) for r in (exact, plain, offset_free))
    # Plain: the P1 model's holding torque shifts where the leg settles (2.0 against 0.58 deg);
    # offset-free, the target at the estimated torque and fatigue removes that and the plain
    # DCA's own rested-muscle offset (0.003 deg).
    assert e_plain > e_exact + 1.0
    assert e_free < 0.05
    assert np.abs(offset_free["current"]).max() <= offset_free["policy"]._i_max


def test_offset_free_dca_stops_its_iterations_at_the_plain_dca_s_precision():
    # Offset-free, the target's mu_des is the fatigue estimate: its cost is ~100x below the text's
    # and, relative to max(J, 1), the stopping test would ask for 3-10x the plain DCA's absolute
    # precision (2.7 against 1.7 iterations per step); the target's cost_offset keeps the text's scale.
    kwargs = {"env_kwargs": {"duration": 9.0}}
    plain = run_episode(HYBRID, "kirsch2016/SCI", "ch6_step", "dca", **kwargs)
    offset_free = run_episode(HYBRID, "kirsch2016/SCI", "ch6_step", "dca", offset_free=True, **kwargs)
    window = slice(600, None)  # 6-9 s: settled after the step at 2 s
    its_plain, its_free = (np.mean(r["policy"].stats["iterations"][window]) for r in (plain, offset_free))
    assert np.median(offset_free["policy"].stats["cost"][window]) < 0.1 < np.median(plain["policy"].stats["cost"][window])
    assert its_free <= its_plain + 0.1
    # ... and tracks as closely as with the stricter test (0.1475 against 0.1525 deg; plain ~2 deg).
    assert ss_rmse_deg(offset_free, (6.0, 9.0)) < 0.16
    assert ss_rmse_deg(plain, (6.0, 9.0)) > 1.0


def test_gain_estimate_identifies_the_muscle_gain_of_a_mismatched_pair():
    # The SCI model on the SCI-ch5 plant, whose muscle is 1.157 times as strong at 40 deg. The
    # torque-only EKF puts the whole mismatch into the torque estimate at the held angle, so its
    # muscle torque (the one the target splits with) stays the model's, 13 % short; the gain ratio,
    # identified over the rise, brings it within 4 % (rho 1.117 after 4 s).
    plant, model = KneePlant("kirsch2016/SCI-ch5"), KneePlant("kirsch2016/SCI")
    true_ratio = plant.fes_gain(math.radians(40.0)) / model.fes_gain(math.radians(40.0))
    errors = {}
    for gain_estimate in (False, True):
        run = run_episode(HYBRID, plant.subject.id, "ch6_step", "dca", model=model, env_kwargs={"duration": 4.0},
                          offset_free=True, gain_estimate=gain_estimate)
        pol = run["policy"]
        theta, a_hat, mu_hat = pol.last_state[0], pol.last_state[2], pol.last_state[3]
        rho = pol.stats["gain_ratio"][-1] if gain_estimate else 1.0
        muscle_Nm = plant.fes_gain(float(run["theta"][-2])) * run["a"][-2] * run["mu"][-2]
        errors[gain_estimate] = rho * model.fes_gain(theta) * a_hat * mu_hat / muscle_Nm - 1.0
        if gain_estimate:
            assert rho == pytest.approx(true_ratio, rel=0.05) and rho > 1.08
    assert errors[False] < -0.1
    assert abs(errors[True]) < 0.04


def test_estimator_identifies_a_gain_ratio_and_a_torque_offset_together():
    # P1 plant pushed by 4 N m; the same model with its muscle gain (c0..c2 of the quadratic form)
    # 0.8 times the plant's, so rho = 1.25; stimulated open loop from rest (fatigue known). With a
    # slowly walking torque (2 N m/sqrt(s)) the swinging activation tells the two apart in 3 s.
    plant = KneePlant(P1)
    p = plant.p.copy()
    p[FATIGUE_ON] = 1.0
    p_model = p.copy()
    p_model[M0:M0 + 3] *= 0.8
    ekf = knee_disturbance_ekf(prediction_dynamics(plant, "hybrid", disturbance=True, gain=True), DT, 2.0,
                               gain_std=0.0)
    x = np.array([0.2, 0.0, 0.0, 1.0])
    ekf.reset([x[0], x[1], 0.0, 1.0], [1.0, 0.0])
    for k in range(300):
        u = 0.3 + 0.2 * math.sin(2.0 * k * DT)
        x = plant.step(x, [u, 0.0], DT, substeps=2, tau_d=4.0)
        ekf.update([0.0, u], x[:2], p_model)
    rho, d = ekf.parameters
    assert rho == pytest.approx(1.25, abs=0.03) and d == pytest.approx(4.0, abs=0.5)
    with pytest.raises(ValueError, match="d0 needs 2"):
        ekf.reset([x[0], x[1], 0.0, 1.0], 0.0)


@pytest.mark.parametrize("T_a_factor", [0.8, 1.25])
def test_activation_estimate_removes_the_gain_bias_of_an_activation_time_constant_mismatch(T_a_factor):
    # The SCI plant with only its activation time constant scaled, pushed by 4 N m and stimulated
    # in steps from rest; the filter on the SCI model. The gain ratio alone (true 1) takes the
    # slower or faster torque rise for a weaker or stronger muscle (~10 % off); with the ratio of
    # the activation time constants estimated beside it, both come within a few percent.
    base = load_subject(SCI)
    plant = KneePlant(dataclasses.replace(base, id="scaled_T_a", values={**base.values,
                                                                         "T_a": base.values["T_a"] * T_a_factor}))
    model = KneePlant(base)
    p = model.p.copy()
    p[FATIGUE_ON] = 1.0
    estimates = {}
    for activation in (False, True):
        f = prediction_dynamics(model, "hybrid", disturbance=True, gain=True, activation=activation)
        ekf = knee_disturbance_ekf(f, DT, 20.0, 0.05, gain_std=0.0, activation_std=0.0 if activation else None)
        x = np.array([0.3, 0.0, 0.0, 1.0])
        ekf.reset([x[0], x[1], 0.0, 1.0], [1.0] * (1 + activation) + [0.0])
        for k in range(300):
            u = 0.0 if k < 50 else (0.2 if k < 150 else 0.35)
            x = plant.step(x, [u, 0.0], DT, substeps=2, tau_d=4.0)
            ekf.update([0.0, u], x[:2], p)
        estimates[activation] = ekf.parameters
    # Gain only: slower activation (factor > 1) looks weaker.
    assert (estimates[False][0] - 1.0) * (T_a_factor - 1.0) < 0 and abs(estimates[False][0] - 1.0) > 0.08
    kappa, rho, d = estimates[True]
    assert kappa == pytest.approx(T_a_factor, rel=0.04) and rho == pytest.approx(1.0, abs=0.015)
    assert d == pytest.approx(4.0, abs=0.5)


def test_offset_free_switching_stsmc_with_a_mismatched_model():
    """P1 model on the P2 plant, ch. 5 sinusoid (issue 11: at most 2 deg; plain 6.03 deg)."""
    from test_switching_stsmc import rmse
    from test_switching_stsmc import run_episode as stsmc_episode

    plain = stsmc_episode(plant="kirsch2016/P2", model=P1, duration=60.0)
    offset_free = stsmc_episode(plant="kirsch2016/P2", model=P1, duration=60.0, offset_free=True)
    window = plain["t"] >= 4.0
    assert rmse(plain["e_deg"][window]) > 2.0
    assert rmse(offset_free["e_deg"][window]) < 1.0
    # The fatigue estimate follows the plant: FES hands over before the muscle fails.
    assert offset_free["stats"]["modes"][:1] == ["motor"]
    assert np.abs(offset_free["observer_error"]).max() < 0.15


@pytest.mark.parametrize("env_id, policy, config", [
    (FES, "nmpc", {}), (FES, "nmpc", {"fatigue_model": True}), (FES, "nmpc_casadi", {}),
    (HYBRID, "dca", {}), (HYBRID, "dca", {"gain_estimate": True}),  # dca_casadi: the same, at 100 ms per step
    (HYBRID, "dca", {"gain_estimate": True, "activation_estimate": True}),
])
def test_offset_free_with_the_exact_model_estimates_no_torque_and_reads_no_hidden_state(env_id, policy, config):
    from test_nmpc import _MeasuredOnly

    subject = SCI if env_id == HYBRID or config else P1
    task = "ch6_step" if subject == SCI else "ch4_step"
    # The ch. 4 model holds mu = 1: it is exact only on a plant that does not fatigue.
    env_kwargs = {"duration": 2.5, "fatigue": subject == SCI}
    run = run_episode(env_id, subject, task, policy, info_filter=_MeasuredOnly, env_kwargs=env_kwargs,
                      offset_free=True, **config)
    pol = run["policy"]
    # The filter predicts with the plant's own scheme: no innovation, no torque, exact muscle states.
    assert np.max(np.abs(pol.stats["disturbance_Nm"])) < 1e-6
    if pol.gain_estimate:
        assert np.max(np.abs(np.array(pol.stats["gain_ratio"]) - 1.0)) < 1e-6
    if pol.activation_estimate:
        assert np.max(np.abs(np.array(pol.stats["activation_ratio"]) - 1.0)) < 1e-6
    assert pol.last_state[2] == pytest.approx(run["a"][-2], abs=1e-6)
    if pol.form != "fes":
        assert pol.last_state[3] == pytest.approx(run["mu"][-2], abs=1e-6)


@pytest.mark.parametrize("policy, config, field", [
    ("nmpc", {"offset_free": "yes"}, "offset_free"),
    ("nmpc", {"offset_free": 1}, "offset_free"),
    ("nmpc", {"offset_free": True, "disturbance_std": 0.0}, "disturbance_std"),
    ("nmpc", {"offset_free": True, "disturbance_std": math.inf}, "disturbance_std"),
    ("nmpc", {"offset_free": True, "fatigue_std": 0.05}, "fatigue_std"),  # ch. 4 model: no fatigue state
    ("nmpc_casadi", {"offset_free": None}, "offset_free"),
    ("dca", {"offset_free": True, "fatigue_std": -0.1}, "fatigue_std"),
    ("dca", {"gain_estimate": True}, "gain_estimate"),  # a state of the offset-free estimator only
    ("dca", {"offset_free": True, "gain_estimate": "yes"}, "gain_estimate"),
    ("dca_casadi", {"offset_free": True, "gain_estimate": True, "gain_std": -0.1}, "gain_std"),
    ("dca", {"activation_estimate": True}, "activation_estimate"),
    ("nmpc", {"offset_free": True, "activation_estimate": 1}, "activation_estimate"),
    ("dca_casadi", {"disturbance_std": "20"}, "disturbance_std"),
    ("switching_stsmc", {"offset_free": "true"}, "offset_free"),
    ("switching_stsmc", {"offset_free": True, "fatigue_std": math.nan}, "fatigue_std"),
    ("switching_stsmc", {"disturbance_std": -1.0}, "disturbance_std"),
])
def test_bad_offset_free_options_raise_config_error(policy, config, field):
    with pytest.raises(ConfigError, match=field):
        make_policy(policy, **config)


def test_estimator_rejects_inconsistent_noise_settings():
    f = prediction_dynamics(KneePlant(P1), "fes", disturbance=True)
    with pytest.raises(ValueError, match="process_std"):
        DisturbanceEKF(f, (0, 1), DT, (0.0, 0.1), 20.0, (1e-3, 1e-2), (1e-3, 1e-2, 0.0, 10.0))
    with pytest.raises(ValueError, match="measured"):
        DisturbanceEKF(f, (0, 3), DT, (0.0, 0.1, 0.0), 20.0, (1e-3, 1e-2), (1e-3, 1e-2, 0.0, 10.0))


# --- issue 11's acceptance runs (slow: about 8 min on the loaded 2-core machine) ----------------
@pytest.mark.slow
def test_offset_free_nmpc_on_the_p_population():
    """NMPC with the nominal P1 model on ch4_step over heldout/P-01..08 (plant fatigues): median
    SS-RMSE (10-30 s) <= 2 deg, worst <= 4 deg; P3 model on the P1 plant <= 3 deg."""
    errors = [ss_rmse_deg(run_episode(FES, f"heldout/P-{i:02d}", "ch4_step", "nmpc", model=KneePlant(P1),
                                      env_kwargs={"substeps": 6}, offset_free=True), (10.0, 30.0))
              for i in range(1, 9)]
    assert np.median(errors) <= 2.0 and max(errors) <= 4.0
    p3_on_p1 = run_episode(FES, P1, "ch4_step", "nmpc", model=KneePlant("kirsch2016/P3"), offset_free=True)
    assert ss_rmse_deg(p3_on_p1, (10.0, 30.0)) <= 3.0


@pytest.mark.slow
def test_offset_free_switching_stsmc_p1_model_on_p2_full_sinusoid():
    """Issue 11: switching STSMC with a P1 model on the P2 plant, ch5_sinusoid (4-90 s) <= 2 deg."""
    from test_switching_stsmc import rmse
    from test_switching_stsmc import run_episode as stsmc_episode

    run = stsmc_episode(plant="kirsch2016/P2", model=P1, offset_free=True)
    assert rmse(run["e_deg"][run["t"] >= 4.0]) <= 2.0


@pytest.mark.slow
def test_offset_free_dca_on_the_sci_population():
    """DCA with the nominal SCI model on ch6_step over heldout/SCI-01..08 within 1 deg of the
    offset-free DCA with the exact model on each subject, and below the plain exact-model DCA.
    (The final-fatigue half of issue 11's target is not met, with or without the gain estimate:
    POPULATION.md.)"""
    for i in range(1, 9):
        subject = f"heldout/SCI-{i:02d}"
        nominal, exact = (ss_rmse_deg(run_episode(HYBRID, subject, "ch6_step", "dca", model=model,
                                                  offset_free=True), (5.0, 60.0))
                          for model in (KneePlant("kirsch2016/SCI"), KneePlant(subject)))
        plain_exact = ss_rmse_deg(run_episode(HYBRID, subject, "ch6_step", "dca", model=KneePlant(subject)),
                                  (5.0, 60.0))
        assert abs(nominal - exact) <= 1.0 and nominal < plain_exact, subject


@pytest.mark.slow
def test_gain_estimate_closes_the_final_fatigue_gap_on_the_sci_pair():
    """Issue 11's DCA comparison on the shipped pair SCI / SCI-ch5 (same activation and fatigue
    time constants, muscle gains 1.157 apart at 40 deg), each plant with the other's model against
    its exact model, offset-free: within 1 deg, and the final-fatigue gap (0.022 and 0.019 with the
    torque estimate alone) below 0.005 with the gain estimate (POPULATION.md)."""
    for plant, model in (("kirsch2016/SCI", "kirsch2016/SCI-ch5"), ("kirsch2016/SCI-ch5", "kirsch2016/SCI")):
        runs = {key: run_episode(HYBRID, plant, "ch6_step", "dca", model=KneePlant(m), offset_free=True,
                                 gain_estimate=gain)
                for key, m, gain in (("exact", plant, True), ("torque", model, False), ("gain", model, True))}
        ss = {key: ss_rmse_deg(run, (5.0, 60.0)) for key, run in runs.items()}
        gap = {key: abs(run["mu"][-1] - runs["exact"]["mu"][-1]) for key, run in runs.items()}
        assert abs(ss["gain"] - ss["exact"]) <= 1.0, plant
        assert gap["torque"] > 0.015 and gap["gain"] < 0.005, plant
