# Parameter mismatch: the model-based controllers plan with another subject's parameters
# (model_subjects) while the plant is P1. `same` (or null) is the plant's own subject.
name: mismatch
seeds: [0, 1]
sweeps:
  - name: ch4_step_mismatch
    envs: fes_gym/KneeFES-v0
    subjects: kirsch2016/P1
    tasks: ch4_step
    model_subjects: [same, kirsch2016/P2, kirsch2016/P3]
    policies:
      - pd
      - {name: nmpc, label: NMPC}
    env_kwargs: {initial_angle_noise: 0.02}
