name: cycle_ch3_cadence_power
description: >
  Seed 001 (Cousin 2019) ch. 3.3: Controllers A, B and C track 50 RPM and 10 W of rider power for
  180 s (task cycle_power: 10 s motor-only ramp, then stimulation; window 20-180 s) on the able-bodied
  rider (A, B, C as Table 3-2) and on the rider with a spinal cord injury (A and C, as Table 3-4).
seeds: [0]
sweeps:
  - name: ab
    envs: fes_gym/Cycle-v0
    subjects: cousin2019/AB
    tasks: cycle_power
    policies: [{name: cadence_power_a, label: A}, {name: cadence_power_b, label: B}, {name: cadence_power_c, label: C}]
  - name: sci
    envs: fes_gym/Cycle-v0
    subjects: cousin2019/SCI
    tasks: cycle_power
    policies: [{name: cadence_power_a, label: A}, {name: cadence_power_c, label: C}]
paper:
  title: "Cousin ch. 3: cadence and power tracking, Controllers A, B, C (Tables 3-2, 3-4)"
  source: seed 001 ch. 3.3, Tables 3-2 and 3-4, Figs. 3-3 and 3-10
  kind: experiment
  order: 101
  summary: >
    Experiments: seven able-bodied participants, blind and passive, each controller once (Table
    3-2, printed as mean error +- STD); six participants with neurological conditions, A and C
    (Table 3-4). Our cousin2019/AB rider stands for the able-bodied mean row, cousin2019/SCI for
    participant 3 of Table 3-4 (complete SCI T8-9, no volitional contribution, 10 W). The text's
    "e +- STD" columns are split into a mean row and a std row here. Errors are target minus
    measurement for both.
  notes:
    - >
      Every rider here is the spec's simulated rider (shared/spec/cycle.md): rigid-body legs whose
      gravity and inertia are not balanced by the cycle put a ripple of about +-7 N m on the crank at
      50 RPM (spec sec. 14, std 4.8 N m), larger than what the real trike's power meter and
      encoder show; the motor fights it, hence cadence stds of 2-2.5 RPM where the text has 1 RPM
      and motor current stds of about 8 A.
    - >
      Controllers B and C follow papers [86], [87] that are not in the seeds; baselines/cadence_power.py
      builds them from Table 3-1's roles (B: motor tracks power in the FES regions, muscles track
      cadence; C: motor tracks cadence, muscles a once-per-revolution torque error). Controller A uses
      Controller C's published motor gains (k1 = 15, k2 = 1.5, k3 = 7.5, k4 = 42.5): with A's own
      (k1 in [5, 9]) the simulated rider's cadence std is 8-9 RPM.
    - >
      The power target steps to 10 W at fes_start = 10 s (the text ramps it exponentially after the
      cadence ramp) and the controllers track the power the legs deliver to the crank, the power-meter
      torque times cadence; Cousin's P is the estimated muscle torque times cadence. One seed: the
      simulation is deterministic (no disturbance noise).
  rows:
    - quantity: Mean cadence error (RPM), Controller A
      sweeps: [ab, sci]
      policy: A
      metric: cadence_error_mean_rpm
      paper: {cousin2019/AB: 0.01, cousin2019/SCI: 0.02}
      ref: Tables 3-2 (mean), 3-4 (participant 3)
      acceptance: {op: abs<, value: 0.1}
      note: >
        Matches: the motor holds the cadence reference on average in both (the position-like error
        system (3-1)-(3-2) integrates away any mean cadence error).
    - id: std_a
      quantity: Cadence error std (RPM), Controller A
      sweeps: [ab, sci]
      policy: A
      metric: cadence_error_std_rpm
      paper: {cousin2019/AB: 1.03, cousin2019/SCI: 2.35}
      ref: Tables 3-2, 3-4
      note: >
        About 2x the text's on the able-bodied rider: the simulated legs' crank-angle ripple (notes), which
        the motor rejects only partly even with C's stiffer gains. On the SCI rider ours is below the
        text's participant 3, the largest std of Table 3-4: the simulated SCI rider has the same passive
        legs as the AB rider, without the tone or spasms of a real SCI participant.
    - quantity: Mean cadence error (RPM), Controller B
      sweeps: ab
      policy: B
      metric: cadence_error_mean_rpm
      paper: -0.10
      ref: Table 3-2
      note: Both near zero; B was not run on the participants with neurological conditions.
    - id: std_b
      quantity: Cadence error std (RPM), Controller B
      sweeps: ab
      policy: B
      metric: cadence_error_std_rpm
      paper: 5.35
      ref: Table 3-2
      note: >
        B leaves the cadence to the muscles in the FES regions (Table 3-1), so the simulated ripple is
        rejected only in the kinematic dead zones: about 2x the text's std, as for A.
    - quantity: Mean cadence error (RPM), Controller C
      sweeps: [ab, sci]
      policy: C
      metric: cadence_error_mean_rpm
      paper: {cousin2019/AB: 0.01, cousin2019/SCI: 0.02}
      ref: Tables 3-2, 3-4
      acceptance: {op: abs<, value: 0.1}
      note: As for A.
    - id: std_c
      quantity: Cadence error std (RPM), Controller C
      sweeps: [ab, sci]
      policy: C
      metric: cadence_error_std_rpm
      paper: {cousin2019/AB: 0.96, cousin2019/SCI: 2.79}
      ref: Tables 3-2, 3-4
      note: As for A (the simulated ripple); C and A share the motor gains here.
    - quantity: Cadence error std, B / A
      ratio: [std_b, std_a]
      paper: 5.19
      acceptance: {op: ">", value: 2, subjects: [cousin2019/AB]}
      note: >
        The text's ratio of the printed means (5.35 / 1.03). The chapter's conclusion holds: the motor
        should track cadence everywhere (A, C), a muscle-held cadence (B) oscillates several times
        more.
    - quantity: Cadence error std, B / C
      ratio: [std_b, std_c]
      paper: 5.57
      acceptance: {op: ">", value: 2, subjects: [cousin2019/AB]}
      note: The text's ratio of the printed means (5.35 / 0.96); as for B / A.
    - quantity: Mean rider power error P_d - P (W), Controller A
      sweeps: [ab, sci]
      policy: A
      metric: power_error_mean_W
      paper: {cousin2019/AB: 0.00, cousin2019/SCI: -0.02}
      ref: Tables 3-2, 3-4
      acceptance: {op: abs<, value: 2}
      note: >
        A integrates the torque error tau_d - tau_pm (3-9); the power-meter torque and the cadence
        co-vary on the simulated rider (ripple), so the power tau_pm q_dot comes out 1-2 W above the
        10 W target (baselines/cadence_power.py); the real trike's cadence is steadier.
    - quantity: Rider power error std, two-revolution filter (W), Controller A
      sweeps: [ab, sci]
      policy: A
      metric: power_error_std_filtered_W
      paper: {cousin2019/AB: 0.94, cousin2019/SCI: 0.52}
      ref: Tables 3-2, 3-4 (note ‡)
      note: >
        Same filter as the text (a moving average over two crank revolutions, 2.4 s at 50 RPM). The
        simulation has no disturbance noise, chain links or changing volition, so what is left after
        the filter is the slow drift of fatigue compensation only; the unfiltered std (power_error_std_W)
        is about 39 W, the per-revolution ripple of tau_pm q_dot.
    - quantity: Mean rider power (W), Controller A
      sweeps: ab
      policy: A
      metric: rider_power_mean_W
      paper: 10.00
      ref: Fig. 3-3 caption (participant C)
      note: As the power error row (10 W target).
    - quantity: Mean rider power error (W), Controller B
      sweeps: ab
      policy: B
      metric: power_error_mean_W
      paper: -0.01
      ref: Table 3-2
      acceptance: {op: abs<, value: 2}
      note: B's motor tracks the power instantaneously in the FES regions and gets closest to 10 W.
    - quantity: Rider power error std, two-revolution filter (W), Controller B
      sweeps: ab
      policy: B
      metric: power_error_std_filtered_W
      paper: 1.72
      ref: Table 3-2
      note: As for A.
    - quantity: Mean rider power error (W), Controller C
      sweeps: [ab, sci]
      policy: C
      metric: power_error_mean_W
      paper: {cousin2019/AB: -0.06, cousin2019/SCI: -0.20}
      ref: Tables 3-2, 3-4
      acceptance: {op: abs<, value: 2}
      note: As for A (the same covariance of torque and cadence).
    - quantity: Rider power error std, two-revolution filter (W), Controller C
      sweeps: [ab, sci]
      policy: C
      metric: power_error_std_filtered_W
      paper: {cousin2019/AB: 1.70, cousin2019/SCI: 0.74}
      ref: Tables 3-2, 3-4
      note: >
        C updates its muscle input once per revolution; with no disturbances that update settles and
        the filtered error is nearly constant.
    - id: current_a
      quantity: Motor current RMS (A), Controller A
      sweeps: ab
      policy: A
      metric: motor_current_rms_A
      note: >
        The text gives no current in numbers for ch. 3, only relative means (next rows). The simulated
        mean current is near 0 A (the rider's 10 W drive the cycle); the RMS is the ripple rejection.
    - id: current_b
      quantity: Motor current RMS (A), Controller B
      sweeps: ab
      policy: B
      metric: motor_current_rms_A
      note: B's motor rejects the ripple only in the dead zones, hence a third of A's current.
    - id: current_c
      quantity: Motor current RMS (A), Controller C
      sweeps: ab
      policy: C
      metric: motor_current_rms_A
      note: As for A.
    - quantity: Motor current A / C
      ratio: [current_a, current_c]
      paper: 1.27
      approx: true
      ref: Fig. 3-10 text (participant C, mean current)
      note: >
        Cousin's "drew 27 % more current on average" compares mean currents of one participant; our
        mean currents are near zero, so the RMS is compared. A and C share the motor law here (C's gains).
    - quantity: Motor current B / C
      ratio: [current_b, current_c]
      paper: 1.58
      approx: true
      ref: Fig. 3-10 text (participant C, mean current)
      note: >
        Opposite to the text: our B's motor tracks power, not cadence, in the FES regions, so it does
        not fight the simulated ripple there and draws less current (at the price of 5x the cadence
        std); on the real trike B's power tracking drew more.
