name: cycle_ch5_split_adaptive
description: >
  Seed 001 ch. 5.3: adaptive admittance (5-11), (5-12) on the split crank, with (Protocol A) and without
  (Protocol B, Gamma = 0) the adaptive feedforward; 180 s with a 20 s motor-only ramp (task
  split_admittance: B_d = 1, M_d = 2, tau_d = 0.5 N m per side; window 20-180 s), the able-bodied rider
  stimulated on the quadriceps only, as P1.
seeds: [0]
sweeps:
  - name: p1
    envs: fes_gym/SplitCrankCycle-v0
    subjects: cousin2019/AB
    tasks: split_admittance
    env_kwargs: {i_max: 20.0}
    policies:
      - {name: adaptive_admittance, config: {adaptation: true, k_m: [1, 0, 0, 1, 0, 0]}, label: A (adaptive)}
      - {name: adaptive_admittance, config: {adaptation: false, k_m: [1, 0, 0, 1, 0, 0]}, label: B (Gamma = 0)}
paper:
  title: "Cousin ch. 5: split-crank adaptive admittance, with and without adaptation (Table 5-1)"
  source: seed 001 ch. 5.3, Table 5-1 and its text
  kind: experiment
  order: 103
  summary: >
    Experiments on four participants (P1 able-bodied, quadriceps only; P2-P4 with spina bifida, stroke,
    Parkinson's disease, all three muscle groups). cousin2019/AB stands for P1; none of P2-P4 has a
    counterpart among our riders. Per-side values: R right, L left. Table 5-1 prints the left motor's
    current with a negative sign (mirrored mounting); our model counts forward as positive on both
    sides (spec sec. 11), so the left current is compared by magnitude.
  notes:
    - >
      The motors are allowed 20 A (env i_max): one leg on its own crank needs up to 12.9 N m against
      gravity (spec sec. 11), more than 10 A x 0.93 N m/A, so with the default 10 A the cranks cannot
      leave the bottom from rest. The text's drive limit is not stated; its Table 5-1 shows currents of
      2.2 +- 5 A.
    - >
      On the split crank each simulated leg's gravity and inertia act on its own crank unbalanced: at
      50 RPM one side needs -17 ... +12 N m (spec sec. 11, std 9.3 N m). Table 5-1's per-side torque
      std of 1.5-3.7 N m is far smaller (the spec suspects a filtered power-meter signal); our
      interaction-torque and current stds are correspondingly larger.
    - >
      Gains from ch. 5.3.2's ranges: k1 = 4, k2 = k3 = k4 = 0.1, alpha = 2.5, k5 = 10, k6 = k7 = k8 =
      0.001, beta = 0.2, Gamma as printed; the regressor Y (not given in the text) is the 8-term
      expansion of baselines/adaptive_admittance.py. One seed (deterministic simulation).
  rows:
    - quantity: Mean cadence error 50 - q_dot (RPM), right, adaptive
      sweeps: p1
      policy: A (adaptive)
      metric: cadence_error_mean_rpm_R
      paper: 1.08
      ref: Table 5-1 (P1 A, from q_dot_R = 48.92)
      note: >
        The cadence follows the admitted trajectory, which lags 50 RPM while the rider gives less than
        tau_d per side.
    - quantity: Mean cadence error (RPM), left, adaptive
      sweeps: p1
      policy: A (adaptive)
      metric: cadence_error_mean_rpm_L
      paper: 0.97
      ref: Table 5-1 (from q_dot_L = 49.03)
      note: As for the right side.
    - quantity: Mean cadence error (RPM), right, Gamma = 0
      sweeps: p1
      policy: B (Gamma = 0)
      metric: cadence_error_mean_rpm_R
      paper: 2.37
      ref: Table 5-1 (P1 B, from 47.63)
      note: Without the feedforward the motor lets the one-leg gravity ripple through, and the mean lags more.
    - quantity: Cadence std (RPM), right, adaptive
      sweeps: p1
      policy: A (adaptive)
      metric: cadence_std_rpm_R
      paper: 1.16
      ref: Table 5-1
      note: The unbalanced one-leg ripple (notes), which the adaptive feedforward only partly learns.
    - quantity: Cadence std (RPM), right, Gamma = 0
      sweeps: p1
      policy: B (Gamma = 0)
      metric: cadence_std_rpm_R
      paper: 5.18
      ref: Table 5-1
      note: As for the adaptive row.
    - quantity: Admitted cadence q_dot_alpha (RPM), adaptive
      sweeps: p1
      policy: A (adaptive)
      metric: admitted_cadence_mean_rpm
      paper: 48.80
      ref: Table 5-1
      note: >
        q_dot_d + the mean of both sides' filter rates; the per-side power meter averages the one-leg
        gravity ripple to below tau_d at first, so the admitted cadence starts low and rises as the
        stimulation builds.
    - quantity: Admitted cadence error xi_dot std (RPM), right, adaptive
      sweeps: p1
      policy: A (adaptive)
      metric: admitted_cadence_error_std_rpm_R
      paper: 0.94
      ref: Table 5-1
      note: As for the cadence std.
    - quantity: Admitted cadence error xi_dot std (RPM), left, adaptive
      sweeps: p1
      policy: A (adaptive)
      metric: admitted_cadence_error_std_rpm_L
      paper: 1.64
      ref: Table 5-1
      note: As for the cadence std.
    - quantity: Admitted cadence error xi_dot std (RPM), right, Gamma = 0
      sweeps: p1
      policy: B (Gamma = 0)
      metric: admitted_cadence_error_std_rpm_R
      paper: 4.67
      ref: Table 5-1
      note: As for the cadence std.
    - quantity: Admitted cadence error xi_dot std (RPM), left, Gamma = 0
      sweeps: p1
      policy: B (Gamma = 0)
      metric: admitted_cadence_error_std_rpm_L
      paper: 5.33
      ref: Table 5-1
      note: As for the cadence std.
    - id: xi_a
      quantity: Admitted cadence error std, mean of both sides (RPM), adaptive
      sweeps: p1
      policy: A (adaptive)
      metric: admitted_cadence_error_std_rpm
      paper: 1.29
      ref: Table 5-1 (mean of 1.64 and 0.94)
      note: The mean of the two per-side rows.
    - id: xi_b
      quantity: Admitted cadence error std, mean of both sides (RPM), Gamma = 0
      sweeps: p1
      policy: B (Gamma = 0)
      metric: admitted_cadence_error_std_rpm
      paper: 5.00
      ref: Table 5-1 (mean of 5.33 and 4.67)
      note: The mean of the two per-side rows.
    - quantity: Admitted cadence error std, adaptive / Gamma = 0
      ratio: [xi_a, xi_b]
      paper: 0.25
      ref: ch. 5.3.3 text ("reduced by an average of 75 % for P1"; 19-75 % over P1-P4)
      acceptance: {op: "<", value: 0.81}
      note: >
        The chapter's claim: adaptation reduces the std of the admitted cadence error. The bound 0.81 is
        the text's smallest reduction (19 %, P2); our reduction is smaller than P1's 75 % because the
        one-leg ripple the feedforward must learn is several times larger in the simulation.
    - id: ue_a
      quantity: Motor current mean of both motors (A), adaptive
      sweeps: p1
      policy: A (adaptive)
      metric: motor_current_mean_A
      paper: 2.20
      ref: Table 5-1 (mean of |-2.42| and 1.98)
      note: >
        Positive forward on both sides in our model (the text's left motor is mirrored). Each simulated side
        has half the coupled trike's friction, b_c / 2 [A], about 1 A at 45 RPM; Table 5-1's 2.2 A per motor
        suggests each split side carries about the whole coupled resistance.
    - id: ue_b
      quantity: Motor current mean of both motors (A), Gamma = 0
      sweeps: p1
      policy: B (Gamma = 0)
      metric: motor_current_mean_A
      paper: 2.57
      ref: Table 5-1 (mean of |-2.59| and 2.55)
      note: As for the adaptive row.
    - quantity: Motor current, adaptive / Gamma = 0
      ratio: [ue_a, ue_b]
      paper: 0.85
      ref: ch. 5.3.3 text ("reduction in the average motor control effort by 15 % for P1")
      note: >
        The text's reduction of the mean motor effort; the simulated currents follow the rider power the
        two protocols draw out of the stimulation.
    - quantity: Motor current std (A), right motor, adaptive
      sweeps: p1
      policy: A (adaptive)
      metric: motor_current_std_A_R
      paper: 4.69
      ref: Table 5-1
      note: The motor carries the unbalanced one-leg ripple (notes).
    - quantity: Interaction torque tau (N m), right, adaptive
      sweeps: p1
      policy: A (adaptive)
      metric: interaction_torque_mean_Nm_R
      paper: 0.15
      ref: Table 5-1
      note: Each side's power-meter torque; its target tau_d is 0.5 N m.
    - quantity: Interaction torque std (N m), right, adaptive
      sweeps: p1
      policy: A (adaptive)
      metric: interaction_torque_std_Nm_R
      paper: 3.51
      ref: Table 5-1
      note: The one-leg ripple (notes); the spec suspects the text's power-meter torque was filtered.
    - quantity: Phase error from 180 deg (deg RMS), adaptive
      sweeps: p1
      policy: A (adaptive)
      metric: phase_error_rms_deg
      acceptance: {op: "<", value: 30}
      note: >
        No number in the text, which tracks the mean admitted trajectory Xi to keep the pedals half a turn
        apart (ch. 5.3.2); our claim is that the split cranks stay within 30 deg RMS of anti-phase.
