# Population benchmark (issue 11, POPULATION.md): the model-based knee controllers with the nominal
# model of a base participant on held-out plants they were never tuned on.
# Run: fes-gym evaluate --config configs/population.yaml --out results/population
#      (or fes-gym benchmark --config configs/population.yaml); summary.md's "Population" table gives
#      the median and range over each sweep's subjects.
# * NMPC, nominal kirsch2016/P1 model, ch. 4 step, over heldout/P-01..08 (P-like legs drawn around
#   P1-P3, scripts/make_heldout_subjects.py), with the env's defaults (the plant fatigues, ch. 4's
#   model does not) and without plant fatigue; the exact model (same) as the reference row;
# * DCA, nominal kirsch2016/SCI model, ch. 6 step, over heldout/SCI-01..08, and the exact model
#   (same) for the "within 1 deg of exact, no worse final fatigue" comparison; offset-free with and
#   without the muscle-gain estimate;
# * switching STSMC with a P1 model on the P2 plant, ch. 5 sinusoid; NMPC with a P3 model on the P1
#   plant, ch. 4 step, with the env's defaults (fatigue on) and, as in REPRODUCTION.md's mismatch
#   section, without fatigue.
# Simulation only; one seed; env defaults unless a sweep says otherwise.
name: population
description: >
  Model-based knee controllers of Kirsch (2016) with the nominal model of a base participant on
  held-out virtual subjects (heldout/P-01..08 around P1-P3, heldout/SCI-01..08 around the SCI
  participant) and on another shipped participant, against the exact model (model subject same).
  Simulation only.
seeds: [0]
metrics: [rmse_deg, ss_rmse_deg, max_abs_error_deg, stim_rms, motor_energy_J, final_fatigue, min_fatigue,
          time_to_failure_s, solve_ms_median, episode_time_s, terminated]
summary_metrics: [ss_rmse_deg, rmse_deg, final_fatigue, motor_energy_J]
sweeps:
  - name: nmpc_p_population
    envs: fes_gym/KneeFES-v0
    subjects: [heldout/P-01, heldout/P-02, heldout/P-03, heldout/P-04,
               heldout/P-05, heldout/P-06, heldout/P-07, heldout/P-08]
    tasks: ch4_step
    model_subjects: [kirsch2016/P1, same]
    policies: [{name: nmpc, label: NMPC}, {name: nmpc, config: {offset_free: true}, label: NMPC offset-free}]
    # heldout/P-04's flexion wall (fastest mode 1.57e3 1/s at 115 deg) needs an RK4 step <= 1.8 ms:
    # the env refuses the default 2 substeps of 10 ms for it; 6 for every subject of the sweep.
    env_kwargs: {substeps: 6}

  - name: nmpc_p_population_no_fatigue  # as REPRODUCTION.md's ch. 4 `exact` sweep: the plant does not fatigue
    envs: fes_gym/KneeFES-v0
    subjects: [heldout/P-01, heldout/P-02, heldout/P-03, heldout/P-04,
               heldout/P-05, heldout/P-06, heldout/P-07, heldout/P-08]
    tasks: ch4_step
    model_subjects: [kirsch2016/P1, same]
    policies: [{name: nmpc, label: NMPC}, {name: nmpc, config: {offset_free: true}, label: NMPC offset-free}]
    env_kwargs: {substeps: 6, fatigue: false}

  - name: dca_sci_population
    envs: fes_gym/KneeHybrid-v0
    subjects: [heldout/SCI-01, heldout/SCI-02, heldout/SCI-03, heldout/SCI-04,
               heldout/SCI-05, heldout/SCI-06, heldout/SCI-07, heldout/SCI-08]
    tasks: ch6_step
    model_subjects: [kirsch2016/SCI, same]
    # gain_estimate: the offset-free EKF also identifies the muscle-gain ratio (baselines/nmpc.py).
    policies: [{name: dca, label: DCA}, {name: dca, config: {offset_free: true}, label: DCA offset-free},
               {name: dca, config: {offset_free: true, gain_estimate: true}, label: DCA offset-free gain}]

  - name: switching_p1_model_on_p2
    envs: fes_gym/KneeHybrid-v0
    subjects: kirsch2016/P2
    tasks: ch5_sinusoid
    model_subjects: [kirsch2016/P1, same]
    policies: [{name: switching_stsmc, label: switching STSMC},
               {name: switching_stsmc, config: {offset_free: true}, label: switching STSMC offset-free}]

  - name: nmpc_p3_model_on_p1
    envs: fes_gym/KneeFES-v0
    subjects: kirsch2016/P1
    tasks: ch4_step
    model_subjects: [kirsch2016/P3, same]
    policies: [{name: nmpc, label: NMPC}, {name: nmpc, config: {offset_free: true}, label: NMPC offset-free}]

  - name: nmpc_p3_model_on_p1_no_fatigue
    envs: fes_gym/KneeFES-v0
    subjects: kirsch2016/P1
    tasks: ch4_step
    model_subjects: [kirsch2016/P3, same]
    policies: [{name: nmpc, label: NMPC}, {name: nmpc, config: {offset_free: true}, label: NMPC offset-free}]
    env_kwargs: {fatigue: false}
