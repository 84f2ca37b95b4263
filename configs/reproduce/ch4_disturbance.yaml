# Reproduction of seed 000 ch. 4.3, disturbance rejection: NMPC holding 40 deg while the machine arm is tapped.
# The task's taps are 10 N m extension pulses of 0.1 s at 15 s and 25 s (length and direction assumed).
name: ch4_disturbance
description: >
  Ch. 4.3: step to 40 deg at 5 s with ~10 N m impulses at 15 s and 25 s, 30 s, FES only, NMPC on
  P1-P3, model = plant subject (the model knows nothing of the taps); without and with plant fatigue.
seeds: [0]
sweeps:
  - name: exact
    envs: fes_gym/KneeFES-v0
    subjects: [kirsch2016/P1, kirsch2016/P2, kirsch2016/P3]
    tasks: ch4_disturbance
    policies: [{name: nmpc, label: NMPC}]
    env_kwargs: {fatigue: false}
  - name: fatigue
    envs: fes_gym/KneeFES-v0
    subjects: [kirsch2016/P1, kirsch2016/P2, kirsch2016/P3]
    tasks: ch4_disturbance
    policies: [{name: nmpc, label: NMPC}]

paper:
  title: "Ch. 4.3: NMPC with impulse disturbances (Table 4.3)"
  source: seed 000 ch. 4.3, Table 4.3, Fig. 4.4
  kind: experiment
  order: 5
  summary: >
    Table 4.3 reports experiments in which the experimenter tapped the machine arm at about 15 s and
    25 s (about 10 N m, measured by the load cell). Our taps are rectangular 10 N m pulses of 0.1 s
    towards extension; the text gives neither their length nor their direction.
  notes:
    - >
      Exact-model simulation against experiments on people (spec section 6): apart from the two taps
      the `exact` sweep is the ch4_step simulation, whose steady-state error vanishes.
    - >
      The assumed pulse (10 N m for 0.1 s, an impulse of 1 N m s) sets how far the leg is knocked
      off; a hand tap is shorter and sharper and its impulse is not reported, so only the order of
      magnitude of the disturbance's share of the SS-RMS is comparable.
  rows:
    - quantity: SS-RMS error 10-30 s (deg), no plant fatigue
      sweeps: exact
      policy: NMPC
      metric: ss_rmse_deg
      paper: {kirsch2016/P1: 1.12, kirsch2016/P2: 1.03, kirsch2016/P3: 2.05}
      ref: Table 4.3
      note: >
        Only the two recoveries from the taps contribute; the experiments add the 0.8-1.7 deg
        undisturbed error of Table 4.1 (model error, noise, fatigue).
    - quantity: transient RMS error 5-10 s (deg), no plant fatigue
      sweeps: exact
      policy: NMPC
      metric: ss_rmse_deg
      window: [5, 10]
      paper: {kirsch2016/P1: 17.07, kirsch2016/P2: 13.2, kirsch2016/P3: 13.9}
      ref: Table 4.3
      note: The same rise as in ch4_step (the taps come later).
    - quantity: SS-RMS error 10-30 s (deg), plant fatigues
      sweeps: fatigue
      policy: NMPC
      metric: ss_rmse_deg
      paper: {kirsch2016/P1: 1.12, kirsch2016/P2: 1.03, kirsch2016/P3: 2.05}
      ref: Table 4.3
      note: Dominated by the fatigue sag of the time-invariant model (see ch4_step), not by the taps.
