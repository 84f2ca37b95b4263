# Tracking without fatigue (mu held at 1) on a shortened step, to separate control quality from
# fatigue effects; summary limited to tracking and effort metrics.
name: fatigue_off
seeds: [0]
summary_metrics: [rmse_deg, ss_rmse_deg, max_abs_error_deg, stim_rms, solve_ms_median]
sweeps:
  - name: ch4_step_no_fatigue
    envs: fes_gym/KneeFES-v0
    subjects: [kirsch2016/P1, kirsch2016/P2, kirsch2016/P3]
    tasks: ch4_step
    policies: [pd, pid, nmpc]
    env_kwargs: {fatigue: false, duration: 20}
    ss_window: [10, 20]
