# The FES-cycling controllers of seed 001 (Cousin 2019) on the cycling tasks.
#   fes-gym benchmark --config configs/benchmark_cycle.yaml [--quick]
# Full episodes: 2-3 min of simulated riding each (about 20-60 s of wall time per run on one core);
# --quick shortens every episode to 40 s (windows cut to the episode). The dissertation's own numbers
# are compared in REPRODUCTION.md (fes-gym reproduce, configs/reproduce/cousin2019/).
name: benchmark_cycle
description: >
  Seed 001 (Cousin 2019) cycling controllers on fes_gym/Cycle-v0 and SplitCrankCycle-v0, riders
  cousin2019/AB and cousin2019/SCI: ch. 3 cadence and power tracking (Controllers A, B, C), ch. 4
  admittance with low / medium / high damping, ch. 5 split-crank adaptive admittance with and
  without adaptation, ch. 6 neuroadaptive admittance with and without feedforward; the shipped PPO
  allocation agent (models/ppo_cycle_allocation) beside Controllers A-C. A zero policy
  (passive rider, no motor) is the floor of each coupled-crank task.
seeds: [0]
sweeps:
  - name: ch3_cadence_power
    envs: fes_gym/Cycle-v0
    subjects: [cousin2019/AB, cousin2019/SCI]
    tasks: cycle_power
    policies:
      - {name: cadence_power_a, label: A}
      - {name: cadence_power_b, label: B}
      - {name: cadence_power_c, label: C}
      - {name: "ppo:models/ppo_cycle_allocation", label: PPO allocation}
      - zero
    quick: {env_kwargs: {duration: 40.0}}
  - name: ch4_admittance
    envs: fes_gym/Cycle-v0
    subjects: [cousin2019/AB, cousin2019/SCI]
    tasks: cycle_admittance
    policies:
      - {name: admittance, config: {damping: low}, label: admittance low}
      - {name: admittance, config: {damping: medium}, label: admittance medium}
      - {name: admittance, config: {damping: high}, label: admittance high}
      - zero
    quick: {env_kwargs: {duration: 40.0}}
  - name: ch5_split_crank
    envs: fes_gym/SplitCrankCycle-v0
    subjects: [cousin2019/AB, cousin2019/SCI]
    tasks: split_admittance
    env_kwargs: {i_max: 20.0}
    policies:
      - {name: adaptive_admittance, label: adaptive}
      - {name: adaptive_admittance, config: {adaptation: false}, label: Gamma = 0}
    quick: {env_kwargs: {i_max: 20.0, duration: 40.0}}
  - name: ch6_neuroadaptive
    envs: fes_gym/Cycle-v0
    subjects: [cousin2019/AB, cousin2019/SCI]
    tasks:
      - {name: ch6_neuroadaptive, duration: 180.0, ramp_time: 30.0, fes_start: 30.0, interaction_torque: 0.2,
         admittance: {M_d: 2.0, B_d: 2.0, K_d: 0.0}, ss_window: [30.0, 180.0]}
    policies:
      - {name: neuroadaptive_admittance, label: neuroadaptive}
      - {name: neuroadaptive_admittance, config: {adaptation: false}, label: feedforward off}
    quick: {env_kwargs: {duration: 40.0}}
