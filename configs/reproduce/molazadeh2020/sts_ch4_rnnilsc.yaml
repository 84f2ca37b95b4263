# Reproduction of seed 002 (Molazadeh 2020) ch. 4.4, Tables 1-2 and Fig. 20: RNNILSC with the fixed
# allocation iota / varsigma = 0.1 / 0.9 over 4 iterations of the sit-to-stand protocol STS-A (20 s
# trials, rise in 10 s, 60 s rest between trials).
name: sts_ch4_rnnilsc
description: >
  Seed 002 ch. 4.4: rnnilsc (default robust update, docs/sit_to_stand.md) at iota = 0.1 on
  fes_gym/SitToStand-v0, task sts_a, subjects S1-S3 and P4.
seeds: [0]
sweeps:
  - name: rnnilsc
    envs: fes_gym/SitToStand-v0
    subjects: [molazadeh2020/S1, molazadeh2020/S2, molazadeh2020/S3, molazadeh2020/P4]
    tasks: sts_a
    policies: [{name: rnnilsc, config: {iota: 0.1}, label: "RNNILSC 0.1/0.9"}]

paper:
  title: "Molazadeh ch. 4: RNNILSC sit-to-stand over 4 iterations (Tables 1-2)"
  source: seed 002 ch. 4.4, Tables 1-2, Fig. 20
  kind: experiment
  order: 2
  summary: >
    Seed 002 ran 4 trials of 20 s per participant (rise in about 10 s, then standing; 60 s rest
    between trials) with iota = 0.1 and prints the RMSE per joint, leg and iteration. Ours is the
    task sts_a (the same timing) on the lumped-leg chain; subject molazadeh2020/S1-S3 stand in for
    participants 1-3 (Table 5's fatigue constants on a standard body, not the people's segments)
    and P4 for participant 4 (SCI). Per-leg printed values are compared as the mean of the two legs.
  notes:
    - >
      Our rnnilsc uses the robust iteration update (forgetting 0.05, a 2 Hz Q-filter; the default
      since docs/sit_to_stand.md's study) that ch. 4's law lacks; with eq. 4.34 as written the
      4-iteration improvements are a few points higher (docs/sit_to_stand.md).
    - >
      The participants' printed first-iteration errors (7-15 deg) are model mismatch on people; ours
      are a simulation whose controller starts without a learned model on the subject's own plant,
      so our first iteration is the learning transient of the nominal feedback alone.
  rows:
    - quantity: knee RMSE improvement, iteration 1 -> 4 (%)
      sweeps: rnnilsc
      policy: "RNNILSC 0.1/0.9"
      metric: knee_improvement_pct
      paper: {mean: 51.18, molazadeh2020/S1: 56.17, molazadeh2020/S2: 45.2, molazadeh2020/S3: 43.375,
              molazadeh2020/P4: 53.87}
      ref: Tables 1-2 (per participant, RK/LK mean), Fig. 20 and ch. 4 text (mean)
      acceptance: {op: ">=", value: 50, subjects: [molazadeh2020/S1, molazadeh2020/S2, molazadeh2020/S3, molazadeh2020/P4]}
      note: >
        The printed mean is the text's 51.18 %; the per-participant values are our means of the
        right and left knee columns. The issue asks for at least 50 % on the simulated subjects.
        Ours starts from a smaller first error than the people's (4-5 deg against 7-16 deg: the
        feedback gain lambda1 = 30 that keeps the standing knee stable, docs/sit_to_stand.md), so
        the percentages compare learning from a different start.
    - quantity: hip RMSE improvement, iteration 1 -> 4 (%)
      sweeps: rnnilsc
      policy: "RNNILSC 0.1/0.9"
      metric: hip_improvement_pct
      paper: {mean: 57.31, molazadeh2020/S1: 61.065, molazadeh2020/S2: 61.02, molazadeh2020/S3: 51.9,
              molazadeh2020/P4: 52.785}
      ref: Tables 1-2 (per participant, RH/LH mean), Fig. 20 and ch. 4 text (mean)
      acceptance: {op: ">=", value: 50, subjects: [molazadeh2020/S1, molazadeh2020/S2, molazadeh2020/S3, molazadeh2020/P4]}
      note: >
        As for the knee. Our hip is motor-only (the hip has no FES group), so its error falls faster
        than the knee's, as in the tables for three of the four participants.
    - quantity: knee RMSE, iteration 1 (deg)
      sweeps: rnnilsc
      policy: "RNNILSC 0.1/0.9"
      metric: knee_rmse_per_trial_deg
      index: 0
      paper: {molazadeh2020/S1: 12.22, molazadeh2020/S2: 7.765, molazadeh2020/S3: 11.095, molazadeh2020/P4: 7.635}
      ref: Tables 1-2 (RK/LK mean)
      note: >
        Ours is smaller: the feedback gain lambda1 = 30, which the lumped chain's standing knee needs
        to be stable (docs/sit_to_stand.md), tracks much of the rise before anything is learned.
    - quantity: knee RMSE, iteration 4 (deg)
      sweeps: rnnilsc
      policy: "RNNILSC 0.1/0.9"
      metric: knee_rmse_per_trial_deg
      index: -1
      paper: {molazadeh2020/S1: 5.295, molazadeh2020/S2: 4.24, molazadeh2020/S3: 6.245, molazadeh2020/P4: 3.12}
      ref: Tables 1-2 (RK/LK mean)
      note: As above; the learning removes a larger share of a smaller first error.
    - quantity: hip RMSE, iteration 1 (deg)
      sweeps: rnnilsc
      policy: "RNNILSC 0.1/0.9"
      metric: hip_rmse_per_trial_deg
      index: 0
      paper: {molazadeh2020/S1: 13.94, molazadeh2020/S2: 11.68, molazadeh2020/S3: 15.415, molazadeh2020/P4: 2.415}
      ref: Tables 1-2 (RH/LH mean)
      note: >
        Ours is smaller for the able-bodied stand-ins: our hip motors track the trunk without the
        person's own (volitional, unmodelled) trunk motion.
    - quantity: hip RMSE, iteration 4 (deg)
      sweeps: rnnilsc
      policy: "RNNILSC 0.1/0.9"
      metric: hip_rmse_per_trial_deg
      index: -1
      paper: {molazadeh2020/S1: 5.415, molazadeh2020/S2: 4.555, molazadeh2020/S3: 7.41, molazadeh2020/P4: 1.165}
      ref: Tables 1-2 (RH/LH mean)
      note: As above.
    - quantity: knee RMSE per iteration (deg)
      sweeps: rnnilsc
      policy: "RNNILSC 0.1/0.9"
      metric: knee_rmse_per_trial_deg
      note: All four iterations (Fig. 20's curve is their mean improvement over participants).
    - quantity: hip RMSE per iteration (deg)
      sweeps: rnnilsc
      policy: "RNNILSC 0.1/0.9"
      metric: hip_rmse_per_trial_deg
      note: As above.
    - quantity: completed the 4 trials (s)
      sweeps: rnnilsc
      policy: "RNNILSC 0.1/0.9"
      metric: episode_time_s
      paper: 80
      ref: ch. 4.4 text (4 trials of 20 s)
      note: >
        80 s is the protocol (the rests are not simulated time); less means the episode ended on a
        fall or a joint limit.
    - quantity: mean handle force (N)
      sweeps: rnnilsc
      policy: "RNNILSC 0.1/0.9"
      metric: handle_force_mean_N
      note: Not printed in ch. 4; our virtual arm's push over the protocol.
