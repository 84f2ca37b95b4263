# Learned FES/motor allocation (models/, LEARNED.md) vs the paper allocations on the ch. 6 SCI
# regulation (seed 000 ch. 6.3: step to theta = 40 deg at t = 2 s, 60 s, KneeHybrid-v0).
# Run: fes-gym evaluate --config configs/learned/ch6_step.yaml --out results/learned_ch6_step
#
# Every controller here is model-based and gets the same model instance per run:
# * training subject kirsch2016/SCI: the model is the plant's subject (exact model);
# * held-out subjects heldout/SCI-01..08 (never trained on, scripts/make_heldout_subjects.py):
#   the model is the nominal kirsch2016/SCI participant (the realistic case: the controller was
#   identified on the nominal leg, the plant is another SCI-like leg), and, as a second row, the
#   plant's own subject (exact model), to separate model mismatch from the allocation itself.
# The learned agents build their outer PD + I law, observers and FES/motor split from that model
# (agents.policy.TrainedPolicy); their training config is in models/*/config.yaml.
# Harness limitation (LEARNED.md): plan() applies model_subjects only to registered classes with
# model_based = True, so the prefixed ppo:/sac: specs run with the plant's own subject as model
# only; LEARNED.md gives their nominal-model rows from run_episode with the nominal model.
name: learned_ch6_step
description: >
  PPO and SAC allocation agents (outer PD + I law, learned FES share) vs dynamic control allocation
  (dca, ch. 6.2), the fatigue-switched super-twisting controller (switching_stsmc, ch. 5) and
  motor-only PD on the ch. 6 SCI regulation, training subject and eight held-out SCI-like subjects.
  Simulation only; initial fatigue 1 (rested muscle).
seeds: [0]
metrics: [rmse_deg, ss_rmse_deg, max_abs_error_deg, motor_energy_J, fes_energy_J, fes_torque_share,
          final_fatigue, min_fatigue, stim_rms, time_to_failure_s, act_ms_median, episode_time_s, terminated]
summary_metrics: [rmse_deg, ss_rmse_deg, motor_energy_J, final_fatigue, fes_torque_share]
sweeps:
  - name: training_subject
    envs: fes_gym/KneeHybrid-v0
    subjects: kirsch2016/SCI
    tasks: ch6_step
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
    tasks: ch6_step
    model_subjects: [kirsch2016/SCI, same]
    policies: *policies
