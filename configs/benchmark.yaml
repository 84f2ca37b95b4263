# fes-gym benchmark: the paper controllers of seed 000 (Kirsch 2016, ch. 3-6) on the knee tasks.
# Run with `fes-gym benchmark` (full episodes) or `fes-gym benchmark --quick` (shortened episodes).
# Schema: fes_gym/evaluation/config.py. Controllers whose module is not importable are skipped
# with a message; everything here is simulation (exact plant model unless model_subjects differ).
name: benchmark
description: >
  Paper controllers of Kirsch (2016) on the knee-extension rig, in simulation: ch. 3 NN fatigue
  compensation vs PD on the 0-45 deg sinusoid; ch. 4 gradient-projection NMPC vs PD on the
  40 deg step; ch. 5 fatigue-switched super-twisting on the hybrid sinusoid; ch. 6 dynamic control
  allocation vs FES-only NMPC and motor-only PD on the hybrid 40 deg step (SCI subject).
  All numbers are simulation with each controller's model equal to the plant's subject; the
  dissertation's numbers are mostly experiments on people, so compare trends, not values.
seeds: [0]
failure_bound_deg: 5
failure_hold_s: 2
sweeps:
  - name: ch3_sinusoid
    envs: fes_gym/KneeFES-v0
    subjects: kirsch2016/P1
    tasks: ch3_sinusoid_30s
    policies: [fatigue_compensation_nn, pd]
    quick: {env_kwargs: {duration: 10}}

  - name: ch4_step
    envs: fes_gym/KneeFES-v0
    subjects: [kirsch2016/P1, kirsch2016/P2]
    tasks: ch4_step
    policies: [pd, nmpc]
    quick: {env_kwargs: {duration: 15}, ss_window: [10, 15]}

  - name: ch5_sinusoid
    envs: fes_gym/KneeHybrid-v0
    subjects: kirsch2016/SCI-ch5
    tasks: ch5_sinusoid
    policies: [switching_stsmc, motor_only]
    quick: {env_kwargs: {duration: 20}}

  - name: ch6_step_hybrid
    envs: fes_gym/KneeHybrid-v0
    subjects: kirsch2016/SCI
    tasks: ch6_step
    policies: [dca, motor_only]
    quick: {env_kwargs: {duration: 20}}

  # Learned allocation (LEARNED.md): the shipped PPO/SAC agents choose the FES share of an outer
  # PD + I torque demand. Paths are relative to the folder holding configs/ (the repository root, or
  # the installed package's shipped folder) and resolve from any working directory.
  - name: ch6_step_learned
    envs: fes_gym/KneeHybrid-v0
    subjects: kirsch2016/SCI
    tasks: ch6_step
    policies:
      - {name: "ppo:models/ppo_knee_hybrid_allocation", label: ppo_allocation}
      - {name: "sac:models/sac_knee_hybrid_allocation", label: sac_allocation}
      - dca
      - motor_only
    quick: {env_kwargs: {duration: 20}}

  - name: ch6_step_fes_only
    envs: fes_gym/KneeFES-v0
    subjects: kirsch2016/SCI
    tasks: ch6_step
    policies: [{name: nmpc, config: {fatigue_model: true}, label: NMPC FES-only}]
    quick: {env_kwargs: {duration: 20}}
