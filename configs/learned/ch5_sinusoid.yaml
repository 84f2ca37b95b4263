# Learned FES/motor allocation (models/, LEARNED.md) vs the paper allocations on the ch. 5 hybrid
# sinusoid (seed 000 ch. 5.4: 10-50 deg, period 4 s, 90 s, KneeHybrid-v0). The agents were trained
# on the ch. 6 step only: this is a task they have not seen.
# Run: fes-gym evaluate --config configs/learned/ch5_sinusoid.yaml --out results/learned_ch5_sinusoid
#
# Models as in ch6_step.yaml: the plant's subject for the identified participants (kirsch2016/SCI,
# the ch. 6 parameters, and kirsch2016/SCI-ch5, the same person as parameterized in ch. 5); the
# nominal kirsch2016/SCI for the held-out subjects heldout/SCI-01..08 (the exact-model condition is
# in ch6_step.yaml only: with 90 s episodes and ~10-50 s per learned or DCA episode on the shared
# 2-core machine, doubling this sweep is not worth the ~30 min).
# Harness limitation (LEARNED.md): plan() applies model_subjects only to registered classes with
# model_based = True, so the prefixed ppo:/sac: specs run with the plant's own subject as model
# only; LEARNED.md gives their nominal-model rows from run_episode with the nominal model.
name: learned_ch5_sinusoid
description: >
  PPO and SAC allocation agents (trained on the ch. 6 step) vs dca, switching_stsmc and motor-only
  PD on the ch. 5 sinusoid, identified SCI participant (ch. 6 and ch. 5 parameters) and eight
  held-out SCI-like subjects. Simulation only; initial fatigue 1.
seeds: [0]
metrics: [rmse_deg, ss_rmse_deg, max_abs_error_deg, motor_energy_J, fes_energy_J, fes_torque_share,
          final_fatigue, min_fatigue, stim_rms, time_to_failure_s, act_ms_median, episode_time_s, terminated]
summary_metrics: [rmse_deg, ss_rmse_deg, motor_energy_J, final_fatigue, fes_torque_share]
sweeps:
  - name: identified_subjects
    envs: fes_gym/KneeHybrid-v0
    subjects: [kirsch2016/SCI, kirsch2016/SCI-ch5]
    tasks: ch5_sinusoid
    model_subjects: [same]
    policies: &policies
      - {name: "ppo:models/ppo_knee_hybrid_allocation", label: ppo_allocation}
      - {name: "sac:models/sac_knee_hybrid_allocation", label: sac_allocation}
      - dca
      - switching_stsmc
      - motor_only

  - name: heldout
    envs: fes_gym/KneeHybrid-v0
    subjects: [heldout/SCI-01, heldout/SCI-02, heldout/SCI-03, heldout/SCI-04,
               heldout/SCI-05, heldout/SCI-06, heldout/SCI-07, heldout/SCI-08]
    tasks: ch5_sinusoid
    model_subjects: [kirsch2016/SCI]
    policies: *policies
