name: cycle_ch6_neuroadaptive
description: >
  Seed 001 ch. 6.3: neuroadaptive admittance control (6-16)-(6-21) of the coupled crank, with (Protocol A)
  and without (Protocol B: Gamma_1 = Gamma_2 = Gamma_3 = 0) the adaptive and NN feedforward; 180 s, a
  30 s motor-only ramp with the admittance controller on, B_d = 2, M_d = 2, K_d = 0, tau_d = 0.2 N m
  (window 30-180 s).
seeds: [0]
sweeps:
  - name: ab
    envs: fes_gym/Cycle-v0
    subjects: cousin2019/AB
    tasks:
      - {name: ch6_neuroadaptive, duration: 180.0, cadence_rpm: 50.0, ramp_time: 30.0, fes_start: 30.0,
         interaction_torque: 0.2, admittance: {M_d: 2.0, B_d: 2.0, K_d: 0.0}, ss_window: [30.0, 180.0],
         notes: "Ch. 6.3.2: 180 s, 30 s smooth motor-only ramp (smoothstep assumed), K_d = 0, B_d = 2, M_d = 2, tau_d = 0.2 N m (P1)."}
    policies:
      - {name: neuroadaptive_admittance, config: {adaptation: true}, label: A (adaptive)}
      - {name: neuroadaptive_admittance, config: {adaptation: false}, label: B (feedforward off)}
  - name: sci
    envs: fes_gym/Cycle-v0
    subjects: cousin2019/SCI
    tasks:
      - {name: ch6_neuroadaptive, duration: 180.0, cadence_rpm: 50.0, ramp_time: 30.0, fes_start: 30.0,
         interaction_torque: 0.2, admittance: {M_d: 2.0, B_d: 2.0, K_d: 0.0}, ss_window: [30.0, 180.0],
         notes: "Ch. 6.3.2: 180 s, 30 s smooth motor-only ramp (smoothstep assumed), K_d = 0, B_d = 2, M_d = 2, tau_d = 0.2 N m (P1)."}
    policies:
      - {name: neuroadaptive_admittance, config: {adaptation: true, pw_max: 500.0}, label: A (adaptive)}
      - {name: neuroadaptive_admittance, config: {adaptation: false, pw_max: 500.0}, label: B (feedforward off)}
paper:
  title: "Cousin ch. 6: neuroadaptive admittance, with and without feedforward (Table 6-1)"
  source: seed 001 ch. 6.3, Table 6-1 and its text
  kind: experiment
  order: 104
  summary: >
    Experiments on five participants (P1 able-bodied with tau_d = 0.2 N m; P2 spina bifida; P3 complete
    SCI T8-T9, stimulated up to 500 us; P4, P5 Parkinson's disease and parkinsonism). cousin2019/AB stands
    for P1, cousin2019/SCI for P3 (also stimulated up to 500 us here; the AB rider keeps the controller's
    110 us comfort limit). Table 6-1 headers its second column q_dot_alpha, but its values (-1.24, -2.52
    RPM) are the admitted trajectory rate q_a_dot; they are compared with admitted_velocity_mean_rpm.
  notes:
    - >
      Our riders are the simulated riders of shared/spec/cycle.md; the text's tau_d for P3 is only given
      as in [0, 0.2] N m (0.2 N m used for both). No volition, spasticity or tremor in the simulation.
    - >
      The regressor Y and the NN input are the choices documented in baselines/neuroadaptive_admittance.py
      (the text gives neither in full); gains from ch. 6.3.2 (k1 = 4, k5 = 4, alpha = 2, beta = 0.1,
      gamma = 1, Gamma_1..3 as printed). One seed (deterministic simulation).
    - >
      The simulated legs' per-revolution ripple (spec sec. 14) is a disturbance the feedforward can learn
      (its regressor has the second harmonics of inertia and gravity), which the real trike shows much
      less of: adaptation therefore lowers the admitted cadence error far more here than in Table 6-1.
  rows:
    - quantity: Mean cadence error 50 - q_dot (RPM), adaptive
      sweeps: [ab, sci]
      policy: A (adaptive)
      metric: cadence_error_mean_rpm
      paper: {cousin2019/AB: 1.16, cousin2019/SCI: 2.44}
      ref: Table 6-1 (from q_dot = 48.84, 47.56)
      note: >
        Ours is negative: once stimulated, both simulated riders give more than tau_d = 0.2 N m (rider power
        rows), so the admitted trajectory runs ahead of 50 RPM and the cycle resists as needed. The text's
        riders gave less and lagged (P3 "relied exclusively on the electric motor").
    - quantity: Mean cadence error (RPM), feedforward off
      sweeps: [ab, sci]
      policy: B (feedforward off)
      metric: cadence_error_mean_rpm
      paper: {cousin2019/AB: 0.96, cousin2019/SCI: 2.52}
      ref: Table 6-1 (from 49.04, 47.48)
      note: As for the adaptive row.
    - quantity: Cadence std (RPM), adaptive
      sweeps: [ab, sci]
      policy: A (adaptive)
      metric: cadence_std_rpm
      paper: {cousin2019/AB: 1.87, cousin2019/SCI: 0.95}
      ref: Table 6-1
      note: The simulated legs' ripple (notes).
    - quantity: Admitted trajectory rate q_a_dot (RPM), adaptive
      sweeps: [ab, sci]
      policy: A (adaptive)
      metric: admitted_velocity_mean_rpm
      paper: {cousin2019/AB: -1.24, cousin2019/SCI: -2.52}
      ref: Table 6-1 (column q_dot_alpha, see summary)
      note: >
        (mean tau - tau_d) / B_d at steady state: positive here because the simulated riders exceed tau_d
        (row 1), negative in the text.
    - quantity: Admitted cadence error xi_dot mean (RPM), adaptive
      sweeps: [ab, sci]
      policy: A (adaptive)
      metric: admitted_cadence_error_mean_rpm
      paper: {cousin2019/AB: -0.08, cousin2019/SCI: -0.08}
      ref: Table 6-1
      acceptance: {op: abs<, value: 0.5}
      note: >
        Both small: the motor tracks the admitted trajectory.
    - id: xi_a
      quantity: Admitted cadence error xi_dot std (RPM), adaptive
      sweeps: [ab, sci]
      policy: A (adaptive)
      metric: admitted_cadence_error_std_rpm
      paper: {cousin2019/AB: 1.30, cousin2019/SCI: 0.95}
      ref: Table 6-1
      note: >
        As the notes: the feedforward learns the simulated ripple.
    - id: xi_b
      quantity: Admitted cadence error xi_dot std (RPM), feedforward off
      sweeps: [ab, sci]
      policy: B (feedforward off)
      metric: admitted_cadence_error_std_rpm
      paper: {cousin2019/AB: 1.53, cousin2019/SCI: 0.97}
      ref: Table 6-1
      note: Without feedforward the robust motor law alone meets the ripple as a disturbance.
    - quantity: Admitted cadence error std, adaptive / feedforward off
      ratio: [xi_a, xi_b]
      paper: {cousin2019/AB: 0.85, cousin2019/SCI: 0.98}
      ref: 'Table 6-1 (P1: "reduction ... of the standard deviation ... by 15 %")'
      acceptance: {op: "<", value: 1}
      note: >
        The text's claim (P1 -15 %, P2 -5 %, P3 -2 %): the feedforward lowers the std of the admitted
        cadence error. It holds more strongly here (notes).
    - quantity: Rider power P_hat (W), adaptive
      sweeps: [ab, sci]
      policy: A (adaptive)
      metric: rider_power_est_W
      paper: {cousin2019/AB: 3.31, cousin2019/SCI: -0.14}
      ref: Table 6-1
      note: >
        Cousin's estimate mean(q_dot) (mean(tau) - tau_p). The text's P3 gave no power despite 500 us
        (atrophy); our SCI preset produces some torque at 500 us (spec sec. 14: 19.9 W at 500 us fresh).
    - quantity: Rider power P_hat (W), feedforward off
      sweeps: [ab, sci]
      policy: B (feedforward off)
      metric: rider_power_est_W
      paper: {cousin2019/AB: 3.22, cousin2019/SCI: -0.15}
      ref: Table 6-1
      note: As for the adaptive row.
