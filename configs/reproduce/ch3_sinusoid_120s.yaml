# Reproduction of seed 000 ch. 3.5, two-minute trials: NN fatigue-compensation (FC) controller vs PD.
# Same controllers and per-subject Table 3.1 right-leg gains as ch3_sinusoid_30s.yaml.
name: ch3_sinusoid_120s
description: >
  Ch. 3.5: 0-45 deg sinusoid with a 2 s period for 120 s, FES only, on P1-P3 with the Table 3.1
  right-leg gains (exact model knowledge).
seeds: [0]
sweeps:
  - name: P1
    envs: fes_gym/KneeFES-v0
    subjects: kirsch2016/P1
    tasks: ch3_sinusoid_120s
    policies:
      - {name: fatigue_compensation_nn, config: {k_s: 0.1, alpha: 10, k: 6.25}, label: FC}   # Table 3.1 S1-RL
      - {name: pd, config: {kp: 1.9, kd: 0.5}, label: PD}
  - name: P2
    envs: fes_gym/KneeFES-v0
    subjects: kirsch2016/P2
    tasks: ch3_sinusoid_120s
    policies:
      - {name: fatigue_compensation_nn, config: {k_s: 0.07, alpha: 4, k: 3.33}, label: FC}   # Table 3.1 S2-RL
      - {name: pd, config: {kp: 1.8, kd: 0.4}, label: PD}
  - name: P3
    envs: fes_gym/KneeFES-v0
    subjects: kirsch2016/P3
    tasks: ch3_sinusoid_120s
    policies:
      - {name: fatigue_compensation_nn, config: {k_s: 0.1, alpha: 6, k: 4.17}, label: FC}    # Table 3.1 S3-RL
      - {name: pd, config: {kp: 1.6, kd: 0.2}, label: PD}

paper:
  title: "Ch. 3.5: FC vs PD, two-minute sinusoid (Tables 3.4, 3.5)"
  source: seed 000 ch. 3.5, Tables 3.4-3.5, Figs. 3.6-3.7
  kind: experiment
  order: 2
  summary: >
    One two-minute trial per leg (experiments). Mean rows are the printed means over six legs;
    per-subject values are the right-leg rows (our subjects carry the right-leg fatigue constants
    and gains). Subject k of Table 3.1 is paired with participant Pk of Table 2.1 (an assumption).
  notes:
    - >
      Exact-model simulation against experiments on people (spec section 6): where the task is
      feasible (P3) the simulated errors are far smaller than the measured ones.
    - >
      The task is infeasible for the P1 and P2 plants: their torque-velocity factor 1 + c3 phi_dot
      (eq. 2.5, c3 = 1.28 and 0.99 s) reaches zero at a knee extension rate of 1/c3 = 0.78 and
      1.01 rad/s, below the sinusoid's 1.23 rad/s peak, so both controllers lag every rising
      half-period and push the stimulation towards saturation. Only P3 (c3 = 0.04 s) compares like
      with like.
  rows:
    - id: fc_rms
      quantity: RMS error 0-120 s (deg)
      sweeps: [P1, P2, P3]
      policy: FC
      metric: rmse_deg
      paper: {mean: 3.78, kirsch2016/P1: 3.26, kirsch2016/P2: 4.11, kirsch2016/P3: 4.08}
      ref: Table 3.4
      note: >
        P1/P2: set by the velocity limit. P3: the NN learns the modelled leg and compensates the
        fatigue its observer predicts exactly, so the error stays near a degree for two minutes.
    - id: pd_rms
      quantity: RMS error 0-120 s (deg)
      sweeps: [P1, P2, P3]
      policy: PD
      metric: rmse_deg
      paper: {mean: 9.0, kirsch2016/P1: 7.66, kirsch2016/P2: 7.28, kirsch2016/P3: 12.8}
      ref: Table 3.4
      note: >
        P1/P2: the velocity limit. P3: below the experiment; on the rig PD's error grew from 8.9 deg
        (30 s) to 12.8 deg (two minutes) for S3-RL, while in simulation fatigue on P3 is slow
        (Table 3.1 S3-RL T_f = 102 s) and PD loses little over the trial.
    - quantity: PD / FC RMS error
      ratio: [pd_rms, fc_rms]
      paper: {kirsch2016/P1: 2.35, kirsch2016/P2: 1.77, kirsch2016/P3: 3.14}
      ref: ratios of the Table 3.4 right-leg rows
      acceptance: {op: ">", value: 1, subjects: [kirsch2016/P3]}
      note: >
        NN beats PD on the two-minute task (the claim of ch. 3.5). It is checked on P3, the only plant
        on which the task is feasible; on P1/P2 both controllers fail the task and the ratio only
        compares how they fail.
    - quantity: RMS stimulation current (mA)
      sweeps: [P1, P2, P3]
      policy: FC
      metric: stim_rms_mA
      paper: {mean: 39.9, kirsch2016/P1: 51.6, kirsch2016/P2: 35.4, kirsch2016/P3: 37.9}
      ref: Table 3.4 (column printed as "SSRMS current")
      note: >
        Our currents use the Table 2.1 threshold and saturation (P3's threshold is 39 mA against 23 mA
        in Table 3.1 for S3-RL) and, on P1/P2, include the saturated stimulation of the infeasible
        rising phases.
    - quantity: RMS stimulation current (mA)
      sweeps: [P1, P2, P3]
      policy: PD
      metric: stim_rms_mA
      paper: {mean: 38.6, kirsch2016/P1: 37.2, kirsch2016/P2: 37.9, kirsch2016/P3: 36.4}
      ref: Table 3.4 (column printed as "SSRMS current")
      note: As for FC.
    - quantity: fatigue mu at 120 s
      sweeps: [P1, P2, P3]
      policy: FC
      metric: final_fatigue
      paper: {mean: 0.635, kirsch2016/P1: 0.617, kirsch2016/P2: 0.549, kirsch2016/P3: 0.919}
      ref: Table 3.5
      note: >
        Table 3.5 gives the controllers' observer estimate (eq. 3.27 with the Table 3.1 constants), ours
        the plant's state, which the observer matches under exact model knowledge. Our plants fatigue
        more: on P1/P2 the stimulation saturates chasing the infeasible reference; P3's Table 2.1 muscle
        is the weakest of the three (46 N m per unit activation at 40 deg, P1: 99 N m), so following the
        sinusoid takes a high mean activation, under which the Table 3.1 S3-RL constants predict more
        fatigue than the rig's estimate shows.
    - quantity: fatigue mu at 120 s
      sweeps: [P1, P2, P3]
      policy: PD
      metric: final_fatigue
      paper: {mean: 0.605, kirsch2016/P1: 0.719, kirsch2016/P2: 0.579, kirsch2016/P3: 0.860}
      ref: Table 3.5
      note: >
        As for FC. The printed PD mean (0.605) does not follow from its rows (their mean is 0.646), and
        the printed S3-LL difference 0.646 should be 0.009. Unlike the text (no significant difference
        between the controllers), our FC ends more fatigued than PD on every subject: it stimulates
        more (rows 4 and 5), the price of following the reference closely in simulation.
