# Reproduction of seed 000 ch. 3.5, 30 s trials: NN fatigue-compensation (FC) controller vs PD.
# Run with `fes-gym reproduce --only ch3_sinusoid_30s`; schema: fes_gym/evaluation/config.py and
# fes_gym/evaluation/reproduce.py (the `paper` section). One sweep per subject because the text tunes
# the gains per leg (Table 3.1); the subject files carry the right-leg fatigue constants, so each
# subject runs with its right-leg gains and is compared with its right-leg row.
name: ch3_sinusoid_30s
description: >
  Ch. 3.5: 0-45 deg sinusoid with a 2 s period for 30 s, FES only, on P1-P3 with the Table 3.1
  right-leg gains; the controllers' observers and current ranges use the subject's own parameters
  (exact model knowledge).
seeds: [0]
sweeps:
  - name: P1
    envs: fes_gym/KneeFES-v0
    subjects: kirsch2016/P1
    tasks: ch3_sinusoid_30s
    policies:
      - {name: fatigue_compensation_nn, config: {k_s: 0.1, alpha: 10, k: 6.25}, label: FC}   # Table 3.1 S1-RL
      - {name: pd, config: {kp: 1.9, kd: 0.5}, label: PD}
  - name: P2
    envs: fes_gym/KneeFES-v0
    subjects: kirsch2016/P2
    tasks: ch3_sinusoid_30s
    policies:
      - {name: fatigue_compensation_nn, config: {k_s: 0.07, alpha: 4, k: 3.33}, label: FC}   # Table 3.1 S2-RL
      - {name: pd, config: {kp: 1.8, kd: 0.4}, label: PD}
  - name: P3
    envs: fes_gym/KneeFES-v0
    subjects: kirsch2016/P3
    tasks: ch3_sinusoid_30s
    policies:
      - {name: fatigue_compensation_nn, config: {k_s: 0.1, alpha: 6, k: 4.17}, label: FC}    # Table 3.1 S3-RL
      - {name: pd, config: {kp: 1.6, kd: 0.2}, label: PD}

paper:
  title: "Ch. 3.5: FC vs PD, 30 s sinusoid (Tables 3.2, 3.3)"
  source: seed 000 ch. 3.5, Tables 3.2-3.3, Fig. 3.5
  kind: experiment
  order: 1
  summary: >
    Five 30 s trials per leg on three able-bodied subjects (experiments). Mean rows are the printed
    means over six legs; per-subject values are the right-leg rows, which match our subjects'
    fatigue constants and gains. Subject k of Table 3.1 is paired with participant Pk of Table 2.1
    (an assumption of the subject files: the text does not say they are the same people).
  notes:
    - >
      Exact-model simulation against experiments on people (spec section 6): our plant has no sensor
      noise, spasticity, voluntary activity, tremor or model error, so where the task is feasible
      (P3) both controllers track better than on the rig.
    - >
      The task is infeasible for the P1 and P2 plants: their torque-velocity factor 1 + c3 phi_dot
      (eq. 2.5, Table 2.1 c3 = 1.28 and 0.99 s) falls to zero when the knee extends at 1/c3 = 0.78 and
      1.01 rad/s, while the sinusoid (22.5 deg amplitude, 2 s period) rises at up to 1.23 rad/s. The
      muscle cannot produce torque fast enough on the rising half-period, so every controller lags it
      by several degrees (a perfect-model periodic optimum leaves about 4.7 deg RMS on P1, see
      baselines/fatigue_compensation_nn.py). The people of ch. 3 did follow it, so the ch. 2 c3 fits
      and the ch. 3 trials are not consistent if they are the same people. Only P3 (c3 = 0.04 s)
      compares like with like.
  rows:
    - id: fc_rms
      quantity: RMS error 0-30 s (deg)
      sweeps: [P1, P2, P3]
      policy: FC
      metric: rmse_deg
      paper: {mean: 3.93, kirsch2016/P1: 3.72, kirsch2016/P2: 4.33, kirsch2016/P3: 5.00}
      ref: Table 3.2
      note: >
        P1/P2: the velocity limit above, not the controller, sets the error. P3: far below the
        experiment because the NN only has to learn the modelled leg and its activation and fatigue
        observers run on the plant's own parameters.
    - id: pd_rms
      quantity: RMS error 0-30 s (deg)
      sweeps: [P1, P2, P3]
      policy: PD
      metric: rmse_deg
      paper: {mean: 6.73, kirsch2016/P1: 5.40, kirsch2016/P2: 8.30, kirsch2016/P3: 8.85}
      ref: Table 3.2
      note: >
        P1/P2: the velocity limit. P3: PD's error comes mostly from the lag of a proportional loop
        behind a moving reference, which the simulation reproduces, so it is the closest match of the
        table. The printed PD means (6.73 for RMS and SSRMS) do not follow from the rows (their means
        are 6.47 and 6.44 deg).
    - quantity: SSRMS error 4-30 s (deg)
      sweeps: [P1, P2, P3]
      policy: FC
      metric: ss_rmse_deg
      paper: {mean: 3.82, kirsch2016/P1: 3.43, kirsch2016/P2: 4.29, kirsch2016/P3: 4.96}
      ref: Table 3.2
      note: As for the RMS error; after the first two periods the NN has adapted, so on P3 the gap widens.
    - quantity: SSRMS error 4-30 s (deg)
      sweeps: [P1, P2, P3]
      policy: PD
      metric: ss_rmse_deg
      paper: {mean: 6.73, kirsch2016/P1: 5.25, kirsch2016/P2: 8.49, kirsch2016/P3: 8.92}
      ref: Table 3.2
      note: As for the PD RMS error.
    - quantity: PD / FC RMS error
      ratio: [pd_rms, fc_rms]
      paper: {kirsch2016/P1: 1.45, kirsch2016/P2: 1.92, kirsch2016/P3: 1.77}
      ref: ratios of the Table 3.2 right-leg rows
      acceptance: {op: ">", value: 1, subjects: [kirsch2016/P3]}
      note: >
        FC beats PD wherever it is measured. On P3 the advantage is larger than on the rig: learning
        an exact model removes nearly all of the NN's error but not PD's lag. On P1/P2 both fail the
        infeasible task, so the ratio says little (the acceptance claim is checked on P3 only).
    - quantity: RMS stimulation current (mA)
      sweeps: [P1, P2, P3]
      policy: FC
      metric: stim_rms_mA
      paper: {mean: 41.4, kirsch2016/P1: 46.2, kirsch2016/P2: 34.7, kirsch2016/P3: 34.8}
      ref: Table 3.3
      note: >
        Our currents use Table 2.1's threshold and saturation (the plant's recruitment; P3's
        threshold is 39 mA, Table 3.1 lists 23 mA for S3-RL); on P1/P2 the controller also drives
        the stimulation towards saturation chasing the infeasible reference.
    - quantity: RMS stimulation current (mA)
      sweeps: [P1, P2, P3]
      policy: PD
      metric: stim_rms_mA
      paper: {mean: 38.0, kirsch2016/P1: 33.6, kirsch2016/P2: 36.6, kirsch2016/P3: 36.2}
      ref: Table 3.3
      note: As for FC; PD's feedback is added to the threshold (baselines/pid.py), which raises its current floor.
