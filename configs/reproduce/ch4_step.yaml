# Reproduction of seed 000 ch. 4.3, first experiment: gradient-projection NMPC regulating theta to 40 deg.
# `exact`: the plant does not fatigue (env fatigue: false), so ch. 4's time-invariant model (mu = 1) is
# exact, which is the "ideal case (exact model knowledge)" the text simulates in Fig. 4.2. `fatigue`:
# the plant fatigues (Table 3.1 constants) while the controller keeps the time-invariant ch. 4 model.
name: ch4_step
description: >
  Ch. 4.3: step from 0 to 40 deg at t = 5 s, 30 s, FES only, NMPC with horizon 0.5 s at 100 Hz and
  the (4.18) weights on P1-P3, model = plant subject.
seeds: [0]
sweeps:
  - name: exact
    envs: fes_gym/KneeFES-v0
    subjects: [kirsch2016/P1, kirsch2016/P2, kirsch2016/P3]
    tasks: ch4_step
    policies: [{name: nmpc, label: NMPC}]
    env_kwargs: {fatigue: false}
  - name: fatigue
    envs: fes_gym/KneeFES-v0
    subjects: [kirsch2016/P1, kirsch2016/P2, kirsch2016/P3]
    tasks: ch4_step
    policies: [{name: nmpc, label: NMPC}]

paper:
  title: "Ch. 4.3: NMPC step to 40 deg (Table 4.1)"
  source: seed 000 ch. 4.3-4.4, Table 4.1, Fig. 4.2
  kind: experiment
  order: 3
  summary: >
    Table 4.1 reports experiments on the three participants; Fig. 4.2 overlays exact-model
    simulations but prints no numbers for them. Our `exact` sweep is that simulation; `fatigue`
    adds the muscle fatigue the time-invariant ch. 4 model ignores.
  notes:
    - >
      Exact-model simulation against experiments on people (spec section 6, last bullet): the text
      itself attributes the experiments' post-step oscillations to parameter errors and unmodelled
      dynamics, none of which exist in the `exact` sweep.
    - >
      The printed linearization (4.19) does not follow from Table 2.1 (with P1 at 40 deg A23 is about
      +128, printed -121; A33 = -6.25 implies T_a = 0.16 s against Table 2.1's 0.18 s). We compute the
      terminal weight from the tables (baselines/nmpc.py), so our P differs from (4.20); with the
      horizon and weights of (4.18) this changes the transient, not the steady state of an exact model.
  rows:
    - quantity: SS-RMS error 10-30 s (deg), no plant fatigue
      sweeps: exact
      policy: NMPC
      metric: ss_rmse_deg
      paper: {kirsch2016/P1: 0.841, kirsch2016/P2: 1.45, kirsch2016/P3: 1.71}
      ref: Table 4.1
      acceptance: {op: "<", value: 2}
      note: >
        With an exact time-invariant model the NMPC's target (x_des, u_des) is the plant's true
        equilibrium, so the error converges to zero; the experiments' 0.8-1.7 deg are model error,
        measurement noise and fatigue.
    - quantity: transient RMS error 5-10 s (deg), no plant fatigue
      sweeps: exact
      policy: NMPC
      metric: ss_rmse_deg
      window: [5, 10]
      paper: {kirsch2016/P1: 14.4, kirsch2016/P2: 13.5, kirsch2016/P3: 13.4}
      ref: Table 4.1
      note: >
        The rise is limited by the activation time constant and the stimulation bound u <= 1 in both
        cases, so the transient error is the part of the table the simulation comes closest to; the
        experiments add the oscillations after the step.
    - quantity: SS-RMS error 10-30 s (deg), plant fatigues
      sweeps: fatigue
      policy: NMPC
      metric: ss_rmse_deg
      paper: {kirsch2016/P1: 0.841, kirsch2016/P2: 1.45, kirsch2016/P3: 1.71}
      ref: Table 4.1
      note: >
        The ch. 4 model holds mu = 1 and the NMPC has no integral action, so as the plant's mu falls
        its u_des no longer holds 40 deg and the leg sags below the reference; the sag grows with the
        fatigue rate (P2: T_f = 19.7 s, fastest of the three). The experiments show no sag of this
        size within 30 s, so either the participants fatigued less at this stimulation level than the
        Table 3.1 constants predict or pairing Table 3.1 subjects with Table 2.1 participants (our
        assumption) is wrong.
    - quantity: transient RMS error 5-10 s (deg), plant fatigues
      sweeps: fatigue
      policy: NMPC
      metric: ss_rmse_deg
      window: [5, 10]
      paper: {kirsch2016/P1: 14.4, kirsch2016/P2: 13.5, kirsch2016/P3: 13.4}
      ref: Table 4.1
      note: As without fatigue; in the first five seconds after the step fatigue has barely set in.
    - quantity: fatigue mu at 30 s, plant fatigues
      sweeps: fatigue
      policy: NMPC
      metric: final_fatigue
      note: Not reported in ch. 4; shown to explain the SS-RMS of the `fatigue` sweep.
    - quantity: median solve time per 10 ms step (ms)
      sweeps: exact
      policy: NMPC
      metric: solve_ms_median
      paper: 2.0
      ref: ch. 4.4 text (average on the rig's real-time PC)
      note: >
        Different hardware and implementation (GRAMPC-style solver in Simulink on the rig against a
        casadi graph evaluated from Python here; median here, mean in the text). Both are well inside
        the 10 ms sampling period.
