# Allocation front (issue 10): motor energy against final fatigue reserve on the ch. 6 step, at the
# fixed tracking bounds |e| <= 1 and 2 deg after the 5 s rise, traced by the ORACLE
# optimal_allocation (it knows the plant: an upper bound no real controller reaches) over reserve
# targets (and its motor-only optimum, the front's mu = 1 end); constant FES shares, DCA, switching
# STSMC and the shipped PPO/SAC agents placed on it.
# summary.md's "Allocation front" section gives each policy's excess motor energy over the front at
# its own reserve and tracking; plots/front__*.png draw it (fes_gym/evaluation/allocation_front.py).
# Run: fes-gym benchmark --config configs/allocation_front.yaml --out results/allocation_front
# This default runs 2 of the 8 held-out SCI subjects (wall time in LEARNED.md, FRONT section);
# configs/allocation_front_full.yaml runs all 8. Set FES_GYM_CACHE_DIR to keep the oracle's solves
# on disk across runs and configs (the full config then reuses this one's).
# Every model is the plant's own subject (model_subjects same): the oracle requires it, and the
# front is the limit for a controller that knows the person.
name: allocation_front
description: >
  Allocation front on the ch. 6 step (KneeHybrid-v0, 60 s, rested muscle) for held-out SCI-like
  subjects: the least motor energy that keeps |e| <= 1 or 2 deg after the 5 s rise and ends with a
  given fatigue reserve, from the perfect-knowledge full-horizon optimum (ORACLE, optimal_allocation),
  against constant FES shares, DCA, switching STSMC and the shipped learned allocations.
  Simulation only.
seeds: [0]
metrics: [rmse_deg, ss_rmse_deg, ss_max_abs_error_deg, max_abs_error_deg, motor_energy_J, final_fatigue,
          min_fatigue, fes_torque_share, stim_rms, episode_time_s, terminated]
summary_metrics: [ss_max_abs_error_deg, motor_energy_J, final_fatigue, fes_torque_share]
sweeps:
  - name: front
    envs: fes_gym/KneeHybrid-v0
    subjects: &subjects [heldout/SCI-01, heldout/SCI-02]
    tasks: ch6_step
    model_subjects: [same]
    policies: &oracle
      - {name: optimal_allocation, config: {bound_deg: 1.0}, label: "ORACLE 1 deg, free"}
      - {name: optimal_allocation, config: {bound_deg: 1.0, reserve: 0.5}, label: "ORACLE 1 deg, mu>=0.5"}
      - {name: optimal_allocation, config: {bound_deg: 1.0, reserve: 0.8}, label: "ORACLE 1 deg, mu>=0.8"}
      - {name: optimal_allocation, config: {bound_deg: 1.0, reserve: 0.9}, label: "ORACLE 1 deg, mu>=0.9"}
      - {name: optimal_allocation, config: {bound_deg: 1.0, reserve: 0.95}, label: "ORACLE 1 deg, mu>=0.95"}
      - {name: optimal_allocation, config: {bound_deg: 1.0, max_stimulation: 0.0}, label: "ORACLE 1 deg, motor only"}
      - {name: optimal_allocation, config: {bound_deg: 2.0}, label: "ORACLE 2 deg, free"}
      - {name: optimal_allocation, config: {bound_deg: 2.0, reserve: 0.5}, label: "ORACLE 2 deg, mu>=0.5"}
      - {name: optimal_allocation, config: {bound_deg: 2.0, reserve: 0.8}, label: "ORACLE 2 deg, mu>=0.8"}
      - {name: optimal_allocation, config: {bound_deg: 2.0, reserve: 0.9}, label: "ORACLE 2 deg, mu>=0.9"}
      - {name: optimal_allocation, config: {bound_deg: 2.0, reserve: 0.95}, label: "ORACLE 2 deg, mu>=0.95"}
      - {name: optimal_allocation, config: {bound_deg: 2.0, max_stimulation: 0.0}, label: "ORACLE 2 deg, motor only"}

  - name: placed
    envs: fes_gym/KneeHybrid-v0
    subjects: *subjects
    tasks: ch6_step
    model_subjects: [same]
    policies: &placed
      - {name: "share:0.0", label: "share 0 (motor only)"}
      - {name: "share:0.2", label: "share 0.2"}
      - {name: "share:0.4", label: "share 0.4"}
      - {name: dca, label: DCA}
      - {name: switching_stsmc, label: switching STSMC}
      - {name: "ppo:models/ppo_knee_hybrid_allocation", label: ppo_allocation}
      - {name: "sac:models/sac_knee_hybrid_allocation", label: sac_allocation}
