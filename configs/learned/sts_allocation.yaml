# Learned knee FES/motor allocation of the sit-to-stand (models/ppo_sts_allocation, LEARNED.md) vs
# nnilc_mpc's fatigue-weighted MPC allocation (seed 002 ch. 5, eqs. 5.20-5.22) under the same top
# level, on the held-out subjects heldout/STS-01..04 (never trained or tuned on,
# scripts/make_heldout_subjects.py) and the training bases S1-S3, task sts_a (4 trials of 20 s,
# 60 s rest, rise 10 s), rested at the start.
# Run: fes-gym evaluate --config configs/learned/sts_allocation.yaml --out results/learned_sts_allocation
#
# Model condition: both use each plant's own subject (nnilc_mpc takes it from the env description;
# the agent's allocation config has model_subject: null). The sit-to-stand plant has no model
# factory, so model_subjects is left at its default.
name: learned_sts_allocation
description: >
  PPO allocation agent (nnilc_mpc's top level, learned FES share per leg) vs nnilc_mpc (the same top
  level, MPC allocation) on the sts_a protocol, four held-out virtual subjects and the three training
  bases. Simulation only; initial fatigue 1.
seeds: [0]
metrics: [knee_rmse_deg, hip_rmse_deg, knee_rmse_per_trial_deg, hip_rmse_per_trial_deg, motor_energy_J,
          fes_energy_J, mean_stimulation, knee_motor_mean_abs_Nm, final_fatigue_L, final_fatigue_R,
          handle_force_mean_N, seat_off_time_s, episode_time_s, terminated]
summary_metrics: [knee_rmse_deg, hip_rmse_deg, motor_energy_J, final_fatigue_L, final_fatigue_R, episode_time_s, terminated]
sweeps:
  - name: heldout
    envs: fes_gym/SitToStand-v0
    subjects: [heldout/STS-01, heldout/STS-02, heldout/STS-03, heldout/STS-04]
    tasks: sts_a
    policies: &policies
      - {name: "ppo:models/ppo_sts_allocation", label: ppo_allocation}
      - nnilc_mpc

  - name: training_bases
    envs: fes_gym/SitToStand-v0
    subjects: [molazadeh2020/S1, molazadeh2020/S2, molazadeh2020/S3]
    tasks: sts_a
    policies: *policies
