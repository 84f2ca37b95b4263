# A seconds-long smoke test with the controllers that need no optimizer: the passive leg (zero)
# and motor-only PD on the hybrid rig, plus a custom task given as a mapping.
name: hybrid_quick
seeds: [0, 1]
failure_bound_deg: 5
failure_hold_s: 1
sweeps:
  - name: hybrid
    envs: fes_gym/KneeHybrid-v0
    subjects: [kirsch2016/SCI]
    tasks:
      - ch6_step
      - name: slow_sine
        reference: {type: sinusoid, low_deg: 5, high_deg: 35, period: 5.0}
        duration: 10
        ss_window: [5, 10]
    policies: [zero, {name: motor_only, config: {kp: 80, kd: 8}, label: motor PD}]
    env_kwargs: {duration: 10}
