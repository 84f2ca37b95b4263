name: cycle_ch4_admittance_damping
description: >
  Seed 001 ch. 4.3: admittance-controlled motor (4-6) and cadence-controlled muscles (4-11) with low,
  medium and high damping (Protocols A, B, C: B_d = 1, 2.5, 5 N m s/rad, M_d = 2, tau_d = 0.5 N m),
  two minutes with a 20 s motor-only ramp (task cycle_admittance, window 20-120 s).
seeds: [0]
sweeps:
  - name: ab
    envs: fes_gym/Cycle-v0
    subjects: cousin2019/AB
    tasks: cycle_admittance
    policies:
      - {name: admittance, config: {damping: low}, label: A (low)}
      - {name: admittance, config: {damping: medium}, label: B (medium)}
      - {name: admittance, config: {damping: high}, label: C (high)}
  - name: sci
    envs: fes_gym/Cycle-v0
    subjects: cousin2019/SCI
    tasks: cycle_admittance
    policies:
      - {name: admittance, config: {damping: low, pw_max: 500.0}, label: A (low)}
      - {name: admittance, config: {damping: medium, pw_max: 500.0}, label: B (medium)}
      - {name: admittance, config: {damping: high, pw_max: 500.0}, label: C (high)}
paper:
  title: "Cousin ch. 4: admittance damping and rider power (Tables 4-2, 4-3)"
  source: seed 001 ch. 4.3, Tables 4-2 and 4-3
  kind: experiment
  order: 102
  summary: >
    Experiments on three able-bodied participants (Table 4-2, passive and blind in Protocols A-C)
    and four with neurological conditions (Table 4-3). cousin2019/AB stands for the able-bodied
    mean rows, cousin2019/SCI for P5 (spinal cord injury T8-T9). Rider power is Cousin's estimate
    P = mean(q_dot) (mean(tau_int) - tau_p), tau_p the mean power-meter torque over the 4.8 s before
    the controllers start (rider_power_est_W). Protocol D (volition) has no counterpart: the
    simulated rider has no volition.
  notes:
    - >
      Our riders are the simulated riders of shared/spec/cycle.md. b_c = 0.37 N m s/rad and
      b_e = 0.93 N m/A were fitted to the (cadence, tau_int, u_e) rows of Tables 4-2/4-3 and the
      legs' viscosity to their tau_p [D], so cadence, current and passive torque are close by
      construction; the muscles' strength and recruitment are assumed [A].
    - >
      tau_d = 0.5 N m for both riders (the text used 0.5 N m for P1-P3 and 0 N m for P4-P7, so P5's
      target was lower than ours). The stimulation saturates at 110 us for the AB rider (the
      controller's default, the able-bodied P3's comfort limit of Fig. 4-2) and at 500 us for the SCI
      rider (P5, insensate, averaged 173-357 us per region); the text saturated each participant at a
      comfort limit found before the trial. Gains k1 = 6, k2 = k3 = k4 = 0.01, k5 = 3, k6 = k7 = k8 = 0.1,
      k9 = 0.5, alpha = 2, beta = 1 (ch. 4.3.3 ranges).
    - >
      The simulated legs' unbalanced inertia and gravity (spec sec. 14) give the measured cadence and
      interaction torque a larger per-revolution ripple than the real trike's; the stds below are
      therefore larger than Table 4-2's. One seed (deterministic simulation).
  rows:
    # --- cadence --------------------------------------------------------------------------------------
    - id: e_low
      quantity: Mean cadence error 50 - q_dot (RPM), low damping
      sweeps: [ab, sci]
      policy: A (low)
      metric: cadence_error_mean_rpm
      paper: {cousin2019/AB: 1.75, cousin2019/SCI: 5.58}
      ref: Tables 4-2 (mean A), 4-3 (P5 A), from q_dot
      note: >
        The text prints the mean cadence (48.25, 44.42 RPM); the error is 50 minus it. With low damping
        the cycle admits most, so the cadence lags when the rider gives less than tau_d.
    - quantity: Mean cadence error (RPM), medium damping
      sweeps: [ab, sci]
      policy: B (medium)
      metric: cadence_error_mean_rpm
      paper: {cousin2019/AB: 1.26, cousin2019/SCI: 2.14}
      ref: Tables 4-2, 4-3 (from q_dot = 48.74, 47.86)
      note: As for low damping.
    - id: e_high
      quantity: Mean cadence error (RPM), high damping
      sweeps: [ab, sci]
      policy: C (high)
      metric: cadence_error_mean_rpm
      paper: {cousin2019/AB: 0.93, cousin2019/SCI: 1.05}
      ref: Tables 4-2, 4-3 (from q_dot = 49.07, 48.95)
      note: As for low damping.
    - quantity: Cadence error high / low damping
      ratio: [e_high, e_low]
      paper: {cousin2019/AB: 0.53, cousin2019/SCI: 0.19}
      note: >
        The ratio of the rows above. Ch. 4.3.3's first finding (higher damping, better cadence tracking:
        the cycle admits less) is barely reproduced (ratio just below 1; not claimed): both simulated riders
        are stimulated up to nearly tau_d = 0.5 N m at every damping (interaction torque rows), so the
        torque deficit that the filter turns into a cadence lag is small, while the text's riders (P5 above
        all) fell well short of tau_d and lagged by up to 5.6 RPM at low damping.
    - quantity: Cadence std (RPM), medium damping
      sweeps: [ab, sci]
      policy: B (medium)
      metric: cadence_std_rpm
      paper: {cousin2019/AB: 1.78, cousin2019/SCI: 0.87}
      ref: Tables 4-2, 4-3
      note: The simulated legs' per-revolution ripple (notes).
    - quantity: Admitted trajectory rate q_a_dot (RPM), low damping
      sweeps: [ab, sci]
      policy: A (low)
      metric: admitted_velocity_mean_rpm
      paper: {cousin2019/AB: -1.80, cousin2019/SCI: -5.60}
      ref: Tables 4-2, 4-3
      note: The filter's steady state is (mean tau_int - tau_d) / B_d; it follows the interaction torque row.
    - quantity: Admitted trajectory rate q_a_dot (RPM), high damping
      sweeps: [ab, sci]
      policy: C (high)
      metric: admitted_velocity_mean_rpm
      paper: {cousin2019/AB: -0.99, cousin2019/SCI: -1.04}
      ref: Tables 4-2, 4-3
      note: As for low damping (5x the damping, a fifth of the admitted rate for the same torque deficit).
    - quantity: Admitted cadence error xi_dot mean (RPM), medium damping
      sweeps: [ab, sci]
      policy: B (medium)
      metric: admitted_cadence_error_mean_rpm
      paper: {cousin2019/AB: -0.05, cousin2019/SCI: -0.03}
      ref: Tables 4-2, 4-3
      acceptance: {op: abs<, value: 0.5}
      note: >
        Both small: the motor emulates the admittance filter (Table 4-2 column 5).
    - quantity: Admitted cadence error xi_dot std (RPM), medium damping
      sweeps: [ab, sci]
      policy: B (medium)
      metric: admitted_cadence_error_std_rpm
      paper: {cousin2019/AB: 1.52, cousin2019/SCI: 0.81}
      ref: Tables 4-2, 4-3
      note: The motor law (4-6) has no feedforward of the legs' ripple, which it meets as a disturbance.
    # --- torque and power ---------------------------------------------------------------------------------
    - quantity: Interaction torque tau_int (N m), low damping
      sweeps: [ab, sci]
      policy: A (low)
      metric: interaction_torque_mean_Nm
      paper: {cousin2019/AB: 0.20, cousin2019/SCI: -0.61}
      ref: Tables 4-2, 4-3
      note: >
        The power-meter torque: muscle torque minus the passive legs' (about -0.6 N m). Our SCI rider
        is stronger under 500 us than the text's P5, who gave none (P = -0.20 W).
    - quantity: Interaction torque tau_int (N m), high damping
      sweeps: [ab, sci]
      policy: C (high)
      metric: interaction_torque_mean_Nm
      paper: {cousin2019/AB: -0.05, cousin2019/SCI: -0.56}
      ref: Tables 4-2, 4-3
      note: As for low damping.
    - quantity: Passive torque tau_p (N m), medium damping
      sweeps: [ab, sci]
      policy: B (medium)
      metric: passive_torque_Nm
      paper: {cousin2019/SCI: -0.53}
      ref: Table 4-3 (P5 B); Table 4-2 -0.27 ... -0.74 per trial
      note: >
        Mean power-meter torque of the passive rider while the motor turns the crank (4.8 s before the
        controllers start); the legs' viscosity was calibrated to Cousin's tau_p [D], so it agrees.
    - id: p_low
      quantity: Rider power P (W), low damping, able-bodied
      sweeps: ab
      policy: A (low)
      metric: rider_power_est_W
      paper: 4.17
      ref: Table 4-2 (mean A)
      note: >
        Cousin's estimate (summary). The AB preset's strength was calibrated to reported power (spec
        sec. 7) [A].
    - quantity: Rider power P (W), medium damping, able-bodied
      sweeps: ab
      policy: B (medium)
      metric: rider_power_est_W
      paper: 3.60
      ref: Table 4-2 (mean B)
      note: As for low damping.
    - id: p_high
      quantity: Rider power P (W), high damping, able-bodied
      sweeps: ab
      policy: C (high)
      metric: rider_power_est_W
      paper: 2.78
      ref: Table 4-2 (mean C)
      note: As for low damping.
    - quantity: Rider power low / high damping, able-bodied
      ratio: [p_low, p_high]
      paper: 1.50
      acceptance: {op: ">", value: 1}
      note: >
        Ch. 4.3.3's second finding: lower damping, more accumulated position error, more stimulation and
        more power (4.17 / 2.78 W in the text).
    - quantity: Rider power P (W), low damping, SCI
      sweeps: sci
      policy: A (low)
      metric: rider_power_est_W
      paper: -0.20
      ref: Table 4-3 (P5 A)
      note: >
        P5 produced no power at any damping, so the text has no ordering for her. Our SCI preset, stimulated
        up to 500 us, produces several watts (spec sec. 14: 13.5 W at 300 us when fresh), more at low damping
        than at high, as the AB rider.
    - quantity: Rider power P (W), high damping, SCI
      sweeps: sci
      policy: C (high)
      metric: rider_power_est_W
      paper: -0.24
      ref: Table 4-3 (P5 C)
      note: As for low damping.
    # --- inputs ---------------------------------------------------------------------------------------------
    - quantity: Motor current u_e mean (A), medium damping
      sweeps: [ab, sci]
      policy: B (medium)
      metric: motor_current_mean_A
      paper: {cousin2019/AB: 2.20, cousin2019/SCI: 2.39}
      ref: Tables 4-2, 4-3
      note: >
        b_c and b_e were fitted to these rows [D], so the mean current agrees where the rider gives
        little; it falls as the simulated rider's power rises.
    - quantity: Motor current u_e std (A), medium damping
      sweeps: [ab, sci]
      policy: B (medium)
      metric: motor_current_std_A
      paper: {cousin2019/AB: 1.08, cousin2019/SCI: 0.55}
      ref: Tables 4-2, 4-3
      note: The motor rejects the simulated legs' ripple (notes).
    - id: u_low
      quantity: Stimulation u_m (us, per-region maxima), low damping
      sweeps: [ab, sci]
      policy: A (low)
      metric: pulse_width_region_max_mean_us
      paper: {cousin2019/AB: 109.59, cousin2019/SCI: 356.76}
      ref: Tables 4-2, 4-3 (note ☐)
      note: Mean of the largest pulse width per muscle and FES region, as the text's note.
    - id: u_high
      quantity: Stimulation u_m (us, per-region maxima), high damping
      sweeps: [ab, sci]
      policy: C (high)
      metric: pulse_width_region_max_mean_us
      paper: {cousin2019/AB: 81.34, cousin2019/SCI: 172.88}
      ref: Tables 4-2, 4-3
      note: As for low damping.
    - quantity: Stimulation high / low damping
      ratio: [u_high, u_low]
      paper: {cousin2019/AB: 0.74, cousin2019/SCI: 0.48}
      acceptance: {op: "<", value: 1}
      note: Less admitted, less accumulated position error, less stimulation (ch. 4.3.3).
