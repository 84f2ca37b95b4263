# Reproduction of seed 002 (Molazadeh 2020) ch. 2.4 and 3.4: the fatigue-switched walks of the three-link
# walker (switching_stsmc_vc 90 s, switching_ilc_vc 100 s), each with the exact model and with the
# controller's masses and inertias 20 % high, and the Poincare map of the designed gait (sec. 2.4).
# WALKER.md (hand-written) has the design and the closed-loop Poincare map of scripts/walker_poincare.py.
name: walker_ch2_ch3_switching
description: >
  Seed 002 ch. 2.4 / 3.4 on fes_gym/Walker-v0 (grizzle2001/walker3-SCI): FES -> motor below an
  estimated fatigue of 0.5, back above 0.9, per hip; walk_stsmc 90 s, walk_ilc 100 s.
seeds: [0]
sweeps:
  - name: stsmc
    envs: fes_gym/Walker-v0
    subjects: grizzle2001/walker3-SCI
    tasks: walk_stsmc
    policies:
      - {name: switching_stsmc_vc, label: switching STSMC-VC}
      - {name: switching_stsmc_vc, config: {model_mass_scale: 1.2}, label: "switching STSMC-VC, model +20 %"}
  - name: ilc
    envs: fes_gym/Walker-v0
    subjects: grizzle2001/walker3-SCI
    tasks: walk_ilc
    policies:
      - {name: switching_ilc_vc, label: switching ILC-VC}
      - {name: switching_ilc_vc, config: {model_mass_scale: 1.2}, label: "switching ILC-VC, model +20 %"}

paper:
  title: "Molazadeh ch. 2-3: fatigue-switched walking of the three-link walker (Figs. 3-11)"
  source: seed 002 ch. 2.4 and 3.4, Figs. 3-11 and their text
  kind: simulation
  order: 1
  summary: >
    Seed 002 simulates a three-link walker (Grizzle-Abba-Plestan) with hip FES groups and motors,
    virtual constraints designed by GA-PSO + SQP, and switching between FES and motor on fatigue;
    it prints the walk durations (90 s, 100 s), the Poincare fixed point and its domain, and shows
    the rest as figures without numbers. Ours: fes_gym/Walker-v0 (MuJoCo swing phase, impact map in
    extended coordinates), the gait designed by one IPOPT solve at the text's fixed-point speed
    (fes_gym/plants/walker_design.py), subject grizzle2001/walker3-SCI (seed 000 Table 5.1's
    paraplegic fatigue, T_f 2.9 s, T_r 28.5 s: with seed 002's able-bodied Table 5 fatigue no group
    falls below 0.5 within 90 s and nothing switches). The Poincare rows are the hybrid zero
    dynamics (ideal output control) of the stored gait; WALKER.md has the closed loop in MuJoCo.
  notes:
    - >
      Switching is per hip, on the controller's open-loop fatigue observer (never the plant's state),
      FES -> motor below 0.5 and back above 0.9 (seed 000 ch. 5's hysteresis, as the issue asks).
      The switch instants are read from the recorded inputs (walker metric switch_times_s: a hip is
      in FES mode while any of its groups is stimulated); WALKER.md shows they equal the
      controllers' own switch logs.
    - >
      Seed 002 prints no controller gains; ours are chosen for 100 Hz sampling
      (baselines/switching_stsmc_vc.py, baselines/switching_ilc_vc.py).
  analyses:
    - name: zero_dynamics
      entry: fes_gym.evaluation.reproduce_walker:zero_dynamics_poincare
      args: {subject: grizzle2001/walker3, start_mps: 1.1, steps: 25}
      label: zero dynamics of the designed gait
  rows:
    - quantity: walk without a fall (s)
      sweeps: stsmc
      policy: switching STSMC-VC
      metric: episode_time_s
      paper: 90
      ref: ch. 2.4 text
      acceptance: {op: ">=", value: 89.99}
      note: >
        Both walk the whole task. The text's walk is a continuous-time simulation; ours samples the
        controller at 100 Hz.
    - quantity: walk without a fall (s)
      sweeps: stsmc
      policy: "switching STSMC-VC, model +20 %"
      metric: episode_time_s
      acceptance: {op: ">=", value: 89.99}
      note: "The issue's mismatch case (not in seed 002): every model mass and inertia 20 % high."
    - quantity: walk without a fall (s)
      sweeps: ilc
      policy: switching ILC-VC
      metric: episode_time_s
      paper: 100
      ref: ch. 3.4 text
      acceptance: {op: ">=", value: 99.99}
      note: As for the STSMC walk.
    - quantity: walk without a fall (s)
      sweeps: ilc
      policy: "switching ILC-VC, model +20 %"
      metric: episode_time_s
      acceptance: {op: ">=", value: 99.99}
      note: As above, with the 20 % mismatch.
    - quantity: mean speed (m/s)
      sweeps: stsmc
      policy: switching STSMC-VC
      metric: speed_mps
      note: >
        Not printed. Our hip travel over the walk's duration; below the pre-impact hip speed (1.037
        m/s) because the hip slows through mid-stance as it rises over the stance foot.
    - quantity: mean speed (m/s)
      sweeps: ilc
      policy: switching ILC-VC
      metric: speed_mps
      note: Not printed; as above.
    - quantity: mean step length (m)
      sweeps: stsmc
      policy: switching STSMC-VC
      metric: step_length_m
      note: >
        Not printed (the design's cost is effort per step length, eq. 2.28). Ours follows the stored
        gait's 0.349 m.
    - quantity: mean step time (s)
      sweeps: stsmc
      policy: switching STSMC-VC
      metric: step_time_s
      note: Not printed; the stored gait's step lasts 0.602 s at the fixed point.
    - quantity: mean step length (m)
      sweeps: ilc
      policy: switching ILC-VC
      metric: step_length_m
      note: Not printed; as for the STSMC walk.
    - quantity: mean step time (s)
      sweeps: ilc
      policy: switching ILC-VC
      metric: step_time_s
      note: Not printed; as for the STSMC walk.
    - quantity: switch instants (s)
      sweeps: stsmc
      policy: switching STSMC-VC
      metric: switch_times_s
      note: >
        Figs. 3-4 show the switching without times. Ours: each leg's hip stimulator switches to the
        motor as its extensor falls below 0.5 (one step apart); recovery from 0.5 to 0.9 takes
        T_r ln 5 = 45.9 s at T_r = 28.5 s, longer than what is left of the 90 s, so no switch back
        (run for 105 s they switch back at 99.80 and 100.42 s; WALKER.md).
    - quantity: switch instants (s)
      sweeps: stsmc
      policy: "switching STSMC-VC, model +20 %"
      metric: switch_times_s
      note: As above, with the mismatch.
    - quantity: switch instants (s)
      sweeps: ilc
      policy: switching ILC-VC
      metric: switch_times_s
      note: >
        Fig. 10 marks two switches per stimulator (S1-F, S1-S, S2-F, S2-S) without times. Ours: both
        legs' hip stimulators switch to the motor and back to FES within the 100 s.
    - quantity: switch instants (s)
      sweeps: ilc
      policy: "switching ILC-VC, model +20 %"
      metric: switch_times_s
      note: As above, with the mismatch.
    - quantity: output RMS, first step (rad)
      id: ilc_first
      sweeps: ilc
      policy: switching ILC-VC
      metric: output_rms_per_step_rad
      index: 0
      note: >
        Fig. 9 plots the output RMS per iteration (step) without numbers. The first step starts on
        the designed orbit, so its error comes from the unlearned model only.
    - quantity: output RMS, last step (rad)
      id: ilc_last
      sweeps: ilc
      policy: switching ILC-VC
      metric: output_rms_per_step_rad
      index: -1
      note: >
        The ILC's RMS falls to about a tenth within some 60 steps, then rises after the
        switches to the motors, whose torque the learned estimate was not learned with.
    - quantity: output RMS, last / first step
      ratio: [ilc_last, ilc_first]
      acceptance: {op: "<", value: 1.0}
      note: >
        Fig. 9: the RMS decreases over iterations. Ours falls over the first 60 steps (WALKER.md) and
        ends below the first step's even after the switches.
    - quantity: output RMS, first step (rad)
      id: stsmc_first
      sweeps: stsmc
      policy: switching STSMC-VC
      metric: output_rms_per_step_rad
      index: 0
      note: Not printed; the STSMC has no learning, so its RMS does not fall over the steps.
    - quantity: output RMS, last step (rad)
      id: stsmc_last
      sweeps: stsmc
      policy: switching STSMC-VC
      metric: output_rms_per_step_rad
      index: -1
      note: Not printed; as above.
    - quantity: fixed point, pre-impact hip speed (m/s)
      analysis: zero_dynamics
      metric: fixed_point_mps
      paper: 1.037
      ref: ch. 2.4 text, Fig. 6
      note: >
        Imposed, not found: our design constrains the pre-impact hip speed to the text's fixed point
        (WALKER.md), so the match only checks that the stored gait's zero dynamics close the orbit
        there. The closed loop in MuJoCo (scripts/walker_poincare.py) has it at 1.029 m/s.
    - quantity: eigenvalue of the restricted Poincare map
      analysis: zero_dynamics
      metric: eigenvalue
      acceptance: {op: "abs<", value: 1.0}
      note: >
        Seed 002 shows stability (Fig. 6) without the eigenvalue. Inside the unit circle: a stable
        limit cycle.
    - quantity: map defined from (m/s)
      analysis: zero_dynamics
      metric: defined_from_mps
      paper: 0.918
      ref: ch. 2.4 text, Fig. 6
      note: >
        Below it there is too little energy to pass over the stance foot (the text's reason too).
        Ours on a 0.05 m/s grid over [0.5, 1.5]; our gait differs from seed 002's (a single
        gradient-based design, no swing-foot clearance), so its energy threshold does too.
    - quantity: map defined up to (m/s)
      analysis: zero_dynamics
      metric: defined_to_mps
      paper: 1.36
      ref: ch. 2.4 text, Fig. 6
      note: >
        Seed 002's upper limit ("too fast to converge in a single stride") comes from its
        controller; with ideal output control and the stance-foot lift-off and slip checks our
        map meets no limit inside the grid, whose end (1.5 m/s) is shown.
    - quantity: pre-impact hip speed after 25 steps from 1.1 m/s (m/s)
      analysis: zero_dynamics
      metric: return_mps
      paper: 1.037
      ref: ch. 2.4, Fig. 7
      approx: true
      note: >
        Fig. 7 shows the walk from 1.1 m/s converging to the limit cycle. Ours converges
        geometrically with the eigenvalue (0.85 per step), so after 25 steps it is within a few
        mm/s of the fixed point.
