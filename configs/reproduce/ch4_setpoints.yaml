# Reproduction of seed 000 ch. 4.3, varying reference: NMPC regulating theta to 40, 20 and 60 deg.
# The three steady-state windows of Table 4.2 are per-row windows (the harness keeps one ss_window per
# sweep); a window ends at 14.995 s / 24.995 s so that it excludes the sample at the next step, where
# the reference has already jumped (the task's own ss_window (10, 15) includes t = 15 s: one sample of
# 20 deg error, a 0.89 deg floor on its ss_rmse_deg).
name: ch4_setpoints
description: >
  Ch. 4.3: 40 deg from 5 s, 20 deg from 15 s, 60 deg from 25 s to 35 s, FES only, NMPC on P1-P3,
  model = plant subject; without and with plant fatigue.
seeds: [0]
sweeps:
  - name: exact
    envs: fes_gym/KneeFES-v0
    subjects: [kirsch2016/P1, kirsch2016/P2, kirsch2016/P3]
    tasks: ch4_setpoints
    policies: [{name: nmpc, label: NMPC}]
    env_kwargs: {fatigue: false}
  - name: fatigue
    envs: fes_gym/KneeFES-v0
    subjects: [kirsch2016/P1, kirsch2016/P2, kirsch2016/P3]
    tasks: ch4_setpoints
    policies: [{name: nmpc, label: NMPC}]

paper:
  title: "Ch. 4.3: NMPC with setpoints 40, 20, 60 deg (Table 4.2)"
  source: seed 000 ch. 4.3, Table 4.2, Fig. 4.3
  kind: experiment
  order: 4
  summary: >
    Table 4.2 reports experiments (Fig. 4.3 overlays simulations without printing their numbers).
    The NMPC recomputes its target and terminal weight for every reference value (the text's P is
    computed for 40 deg only; spec section 5).
  notes:
    - >
      Exact-model simulation against experiments on people (spec section 6): the `exact` sweep has
      neither model error nor fatigue, so every steady-state error vanishes.
    - >
      The text keeps the 40 deg terminal weight for all three references; ours is recomputed at each
      reference (baselines/nmpc.py), which should help the 20 and 60 deg holds.
  rows:
    - quantity: transient RMS 5-10 s (deg), no plant fatigue
      sweeps: exact
      policy: NMPC
      metric: ss_rmse_deg
      window: [5, 10]
      paper: {kirsch2016/P1: 15.0, kirsch2016/P2: 13.0, kirsch2016/P3: 13.6}
      ref: Table 4.2
      note: The rise to 40 deg is bounded by the activation lag and u <= 1 in both the rig and the simulation.
    - quantity: SS-RMS 10-15 s at 40 deg (deg), no plant fatigue
      sweeps: exact
      policy: NMPC
      metric: ss_rmse_deg
      window: [10, 14.995]
      paper: {kirsch2016/P1: 1.15, kirsch2016/P2: 0.920, kirsch2016/P3: 1.00}
      ref: Table 4.2
      note: Exact model, no fatigue, no noise; as in ch4_step.
    - quantity: transient RMS 15-20 s (deg), no plant fatigue
      sweeps: exact
      policy: NMPC
      metric: ss_rmse_deg
      window: [15, 20]
      paper: {kirsch2016/P1: 10.8, kirsch2016/P2: 8.40, kirsch2016/P3: 6.72}
      ref: Table 4.2
      note: >
        The descent to 20 deg is passive (the quadriceps can only extend): the NMPC drops the
        stimulation to (nearly) zero and gravity and the passive joint torques lower the leg, in the
        simulation as on the rig.
    - quantity: SS-RMS 20-25 s at 20 deg (deg), no plant fatigue
      sweeps: exact
      policy: NMPC
      metric: ss_rmse_deg
      window: [20, 24.995]
      paper: {kirsch2016/P1: 2.34, kirsch2016/P2: 1.89, kirsch2016/P3: 2.70}
      ref: Table 4.2
      note: >
        Exact model: the error vanishes. The experiments' error is larger at 20 deg than at 40 deg; the
        text does not say why (fatigue accumulated since 5 s, see row 8, or model error at low
        activation are candidates).
    - quantity: transient RMS 25-30 s (deg), no plant fatigue
      sweeps: exact
      policy: NMPC
      metric: ss_rmse_deg
      window: [25, 30]
      paper: {kirsch2016/P1: 15.0, kirsch2016/P2: 12.7, kirsch2016/P3: 13.6}
      ref: Table 4.2
      note: Rise from 20 to 60 deg, bounded by activation and u <= 1 as for the first step.
    - quantity: SS-RMS 30-35 s at 60 deg (deg), no plant fatigue
      sweeps: exact
      policy: NMPC
      metric: ss_rmse_deg
      window: [30, 35]
      paper: {kirsch2016/P1: 3.44, kirsch2016/P2: 2.51, kirsch2016/P3: 1.38}
      ref: Table 4.2
      note: >
        Exact model: the error vanishes. In the experiments the 60 deg error is the largest for P1 and
        P2; the `fatigue` sweep (row 9) grows the same way, so accumulated fatigue is a likely cause.
    - quantity: SS-RMS 10-15 s at 40 deg (deg), plant fatigues
      sweeps: fatigue
      policy: NMPC
      metric: ss_rmse_deg
      window: [10, 14.995]
      paper: {kirsch2016/P1: 1.15, kirsch2016/P2: 0.920, kirsch2016/P3: 1.00}
      ref: Table 4.2
      note: The time-invariant ch. 4 model (mu = 1) under-stimulates a fatiguing muscle and the NMPC has no integral action (see ch4_step).
    - quantity: SS-RMS 20-25 s at 20 deg (deg), plant fatigues
      sweeps: fatigue
      policy: NMPC
      metric: ss_rmse_deg
      window: [20, 24.995]
      paper: {kirsch2016/P1: 2.34, kirsch2016/P2: 1.89, kirsch2016/P3: 2.70}
      ref: Table 4.2
      note: >
        Fatigue has accumulated longer than in the 40 deg window and the time-invariant model's sag grows
        with it; as in the experiments, the error at 20 deg exceeds the error at 40 deg.
    - quantity: SS-RMS 30-35 s at 60 deg (deg), plant fatigues
      sweeps: fatigue
      policy: NMPC
      metric: ss_rmse_deg
      window: [30, 35]
      paper: {kirsch2016/P1: 3.44, kirsch2016/P2: 2.51, kirsch2016/P3: 1.38}
      ref: Table 4.2
      note: >
        Fatigue has accumulated for 30 s and 60 deg needs the most torque, so the sag is largest here,
        as in the experiments on P1 and P2 (P3's measured error is smallest at 60 deg); P2 fatigues
        fastest (T_f = 19.7 s).
