# Reproduction of seed 002 (Molazadeh 2020) ch. 5.5, Table 6, Figs. 33 and 36: NNILC with the
# fatigue-weighted MPC allocation of the knee (eqs. 5.20-5.22) over 4 iterations of the sit-to-stand
# protocol: STS-A's 10 s rise (on which it completes) and ch. 5's STS-B (rise in 5-6 s, on which it
# does not).
name: sts_ch5_nnilc_mpc
description: >
  Seed 002 ch. 5.5: nnilc_mpc on fes_gym/SitToStand-v0, tasks sts_a and sts_b, subjects S1-S3 and P4.
seeds: [0]
sweeps:
  - name: nnilc_mpc
    envs: fes_gym/SitToStand-v0
    subjects: [molazadeh2020/S1, molazadeh2020/S2, molazadeh2020/S3, molazadeh2020/P4]
    tasks: sts_a
    policies: [{name: nnilc_mpc, label: NNILC-MPC}]
  - name: ch5_timing
    envs: fes_gym/SitToStand-v0
    subjects: [molazadeh2020/S1, molazadeh2020/S2, molazadeh2020/S3, molazadeh2020/P4]
    tasks: sts_b
    policies: [{name: nnilc_mpc, label: NNILC-MPC}]

paper:
  title: "Molazadeh ch. 5: NNILC with MPC allocation, sit-to-stand over 4 iterations (Table 6, Fig. 36)"
  source: seed 002 ch. 5.5, Table 6, Figs. 33 and 36 and their text
  kind: experiment
  order: 3
  summary: >
    Seed 002 ran 4 trials per participant of a rise in 5-6 s held to 15 s, the knee torque split
    between FES and motor by the MPC allocator, and prints the RMSE per joint and leg in the 1st and
    4th iteration (Table 6) and participant 4's mean handle force (Fig. 36). Ours is nnilc_mpc
    (ch. 5's learning law, no forgetting or Q-filter) on the lumped-leg chain with the task sts_a
    (rise in 10 s, 4 trials of 20 s); ch. 5's own timing (sts_b, rise in 5.5 s) also completes its
    4 trials on every subject (last row), the per-iteration rows are on the slower rise.
  notes:
    - >
      ch. 5's participant 4 did not respond to stimulation (the text) although Table 7 lists FES
      effort for him; our P4 keeps seed 000's SCI quadriceps as a what-if, so the MPC still gives it
      an FES share.
  rows:
    - quantity: knee RMSE improvement, iteration 1 -> 4 (%)
      sweeps: nnilc_mpc
      policy: NNILC-MPC
      metric: knee_improvement_pct
      paper: {mean: 71.96, molazadeh2020/S1: 69.19, molazadeh2020/S2: 80.96, molazadeh2020/S3: 66.335,
              molazadeh2020/P4: 76.2}
      approx: true
      ref: Fig. 33 (mean, as issue 14 quotes it), Table 6 (per participant, right/left mean)
      acceptance: {op: ">=", value: 50}
      note: >
        The mean 71.96 % is read off Fig. 33 (the text prints no mean; the mean of Table 6's eight
        knee improvements is 73.17 %); the per-participant values are our means of the right and
        left knee of Table 6. Ours learns over the same 4 iterations from a first error that is
        smaller than the people's for the able-bodied stand-ins and about theirs for P4 (the next
        rows): the feedback gain lambda1 = 30 (docs/sit_to_stand.md) tracks much of the rise before
        anything is learned.
    - quantity: hip RMSE improvement, iteration 1 -> 4 (%)
      sweeps: nnilc_mpc
      policy: NNILC-MPC
      metric: hip_improvement_pct
      paper: {mean: 74.57, molazadeh2020/S1: 70.24, molazadeh2020/S2: 81.885, molazadeh2020/S3: 75.8,
              molazadeh2020/P4: 69.12}
      approx: true
      ref: Fig. 33 (mean, as issue 14 quotes it), Table 6 (per participant, right/left mean)
      acceptance: {op: ">=", value: 50}
      note: >
        As for the knee (Table 6's eight hip improvements average 74.26 %). Our hip is motor-only.
    - quantity: knee RMSE, iteration 1 (deg)
      sweeps: nnilc_mpc
      policy: NNILC-MPC
      metric: knee_rmse_per_trial_deg
      index: 0
      paper: {molazadeh2020/S1: 13.215, molazadeh2020/S2: 6.395, molazadeh2020/S3: 13.32, molazadeh2020/P4: 4.545}
      ref: Table 6 (right/left mean)
      note: >
        Table 6's right and left knees differ by up to a factor of 7 (23.11 vs 3.32 deg for
        participant 1), which a lumped chain cannot show; compare the means. Ours is smaller for S1-S3 and close to
        Table 6's for P4: the controller starts with untrained NNs and no feed-forward, but its
        feedback gain lambda1 = 30 (which the lumped chain's standing knee needs) tracks much of the
        rise; the people's gains were tuned on them and they helped with trunk and arms.
    - quantity: knee RMSE, iteration 4 (deg)
      sweeps: nnilc_mpc
      policy: NNILC-MPC
      metric: knee_rmse_per_trial_deg
      index: -1
      paper: {molazadeh2020/S1: 2.915, molazadeh2020/S2: 1.25, molazadeh2020/S3: 3.005, molazadeh2020/P4: 0.955}
      ref: Table 6 (right/left mean)
      note: >
        As above: the learning removes a similar share (the improvement rows) of a different first
        error.
    - quantity: hip RMSE, iteration 1 (deg)
      sweeps: nnilc_mpc
      policy: NNILC-MPC
      metric: hip_rmse_per_trial_deg
      index: 0
      paper: {molazadeh2020/S1: 2.94, molazadeh2020/S2: 2.3, molazadeh2020/S3: 3.42, molazadeh2020/P4: 2.155}
      ref: Table 6 (right/left mean)
      note: As for the knee.
    - quantity: hip RMSE, iteration 4 (deg)
      sweeps: nnilc_mpc
      policy: NNILC-MPC
      metric: hip_rmse_per_trial_deg
      index: -1
      paper: {molazadeh2020/S1: 0.725, molazadeh2020/S2: 0.41, molazadeh2020/S3: 0.79, molazadeh2020/P4: 0.5}
      ref: Table 6 (right/left mean)
      note: As for the knee.
    - quantity: mean handle force, iteration 1 (N)
      id: handle_first
      sweeps: nnilc_mpc
      policy: NNILC-MPC
      metric: handle_force_per_trial_N
      index: 0
      paper: {molazadeh2020/P4: 134.18}
      ref: Fig. 36 text
      note: >
        Participant 4's summed vertical force on the handles' back-end sensors, averaged over the
        trial; ours is the virtual arm's push (spec sit_to_stand.md sec. 5.3), a strut that carries
        what the legs and trunk do not, averaged over the trial, rise and standing. Ours is about a
        third of it: the strut pushes while seated and through the early rise (about 180-210 N) and
        is idle from about 5 s of the 20 s trial on, where a person with a complete SCI keeps
        leaning on the walker while standing.
    - quantity: mean handle force, iteration 4 (N)
      id: handle_last
      sweeps: nnilc_mpc
      policy: NNILC-MPC
      metric: handle_force_per_trial_N
      index: -1
      paper: {molazadeh2020/P4: 113.92}
      ref: Fig. 36 text
      note: As above.
    - quantity: handle force, iteration 4 / 1
      ratio: [handle_last, handle_first]
      paper: {molazadeh2020/P4: 0.849}
      ref: Fig. 36 text (15 % lower)
      note: >
        The text's trend (113.92 / 134.18 = 0.849): with learning, less of the body weight goes
        through the arms. Ours barely changes (the ratio of our virtual arm's mean push): the strut
        pushes only in the first seconds of each trial, seated and at seat-off, where the pose is
        the reference's more than the learning's; S3's last trial is partial (it ends early).
    - quantity: median allocation solve time (ms)
      sweeps: nnilc_mpc
      policy: NNILC-MPC
      metric: solve_ms_median
      acceptance: {op: "<", value: 1.0}
      note: Not printed; issue 14 asks for under 1 ms per control step (gradient projection).
    - quantity: completed the 4 trials, 10 s rise (s)
      sweeps: nnilc_mpc
      policy: NNILC-MPC
      metric: episode_time_s
      paper: 80
      ref: ch. 5.5 text (4 trials of 20 s)
      note: 80 s is the protocol (the rests are not simulated time); less means the episode ended early.
    - quantity: completed the 4 trials, ch. 5's 5.5 s rise (s)
      sweeps: ch5_timing
      policy: NNILC-MPC
      metric: episode_time_s
      paper: 80
      ref: ch. 5.5 text (rise in 5-6 s, 4 trials)
      note: >
        With the feedback gain lambda1 = 30 (docs/sit_to_stand.md) every subject completes the
        faster rise; at the earlier lambda1 = 10 each first trial ended about 6.5 s in with the hip
        leaving the env's safe range.
