# Reproduction of seed 000 (Kirsch 2016) ch. 7.3, Table 7.1: electrical energy of the first and last step
# of a walk of per-step dynamic optimizations, FES-only, motor-only and hybrid, fatigue carried over.
# Small (3 steps per case): part of the default fes-gym reproduce.
name: gait_ch7_table71
description: >
  Seed 000 ch. 7.3: 3 optimized steps per actuation case on kirsch2016/gait-APknee, walker bound
  800 N m, 50 collocation intervals (baselines/gait_dynamic_optimization.py).
paper:
  title: "Kirsch ch. 7: per-step dynamic optimization, energy of the first and last step (Table 7.1), 3 steps"
  source: seed 000 ch. 7.3, Table 7.1, Figs. 7.5-7.9
  kind: simulation
  order: 1
  summary: >
    A 3-step walk per case, small enough for the default `fes-gym reproduce`
    (one to three minutes on one core); the text's 100-step walk is the opt-in config `gait_ch7_table71_100steps`.
    Seed 000 optimizes each 0.75 s step (min of the weighted squared inputs, eqs.
    7.6-7.8) from the previous step's fatigue and prints the first and last step's electrical
    energy. Ours: trapezoidal collocation with casadi + IPOPT on the spec's four-link swing leg, the
    ground as a rigid toe push-off schedule instead of the plant's spring-damper law, on the
    Anderson-Pandy knee row (gait-APknee: the stiff SCI row does not converge) and with the walker
    moment bound raised from 200 to 800 N m (GAIT.md: no step converges at 200 N m).
  notes:
    - >
      Energies are spec gait.md sec. 10's first convention (idle stimulation channels billed
      nothing; the threshold-floor convention differs by under 1e-3 J here). Motor energy is
      |K_m i phi_dot| / 0.8 as in the text; the walker moment is not billed.
    - >
      The FES-only and hybrid first steps warm-start from the motor-only solution (they do not
      converge from the interpolation); each later step warm-starts from the previous converged one.
  analyses:
    - name: fes
      entry: baselines.gait_walk_energy:walk_energy
      args: {subject: kirsch2016/gait-APknee, case: fes, steps: 3, intervals: 50, walker_max_Nm: 800}
      label: FES-only optimization
    - name: motor
      entry: baselines.gait_walk_energy:walk_energy
      args: {subject: kirsch2016/gait-APknee, case: motor, steps: 3, intervals: 50, walker_max_Nm: 800}
      label: motor-only optimization
    - name: hybrid
      entry: baselines.gait_walk_energy:walk_energy
      args: {subject: kirsch2016/gait-APknee, case: hybrid, steps: 3, intervals: 50, walker_max_Nm: 800}
      label: hybrid optimization
  rows:
    - quantity: electrical energy, first step (J)
      id: fes_first
      analysis: fes
      metric: first_energy_J
      paper: 0.000685
      ref: Table 7.1
      note: >
        Ours is above the text's: K16's number (a few 1e-4 J) fits stimulation near the threshold on every channel, and so does ours, billed by the same eq. 7.4 with seed 000's pulse train; the assumed input weights R (GAIT.md) and muscle numbers (spec gait.md, placeholders for the hip, hamstring and ankle groups) set how much stimulation the optimum uses.
    - quantity: electrical energy, step 3 (J)
      id: fes_last
      analysis: fes
      metric: last_energy_J
      paper: 0.000735
      ref: Table 7.1 (last of 100 steps)
      note: >
        The text's last step is the 100th; ours is the last step this config optimizes. Each step starts from the previous step's fatigue (legs alternating, the stance leg recovering).
    - quantity: converged steps
      analysis: fes
      metric: converged_steps
      note: >
        IPOPT's Solve_Succeeded or Solved_To_Acceptable_Level, of the 3 steps; a step that does not
        converge still hands its fatigue on (GAIT.md reports where each case stops converging).
    - quantity: electrical energy, first step (J)
      id: motor_first
      analysis: motor
      metric: first_energy_J
      paper: 41.7
      ref: Table 7.1
      note: >
        Ours is about 45 % below: with the walker bound raised to 800 N m (GAIT.md: at seed 000's 200 N m no step starts from q0, the body leans back with 357 N m of gravity about the stance ankle) the walker, which is not billed, does more of the work.
    - quantity: electrical energy, step 3 (J)
      id: motor_last
      analysis: motor
      metric: last_energy_J
      paper: 41.7
      ref: Table 7.1 (last of 100 steps)
      note: >
        The text's last step is the 100th; ours is the last step this config optimizes. Each step starts from the previous step's fatigue (legs alternating, the stance leg recovering).
    - quantity: converged steps
      analysis: motor
      metric: converged_steps
      note: >
        IPOPT's Solve_Succeeded or Solved_To_Acceptable_Level, of the 3 steps; a step that does not
        converge still hands its fatigue on (GAIT.md reports where each case stops converging).
    - quantity: electrical energy, first step (J)
      id: hybrid_first
      analysis: hybrid
      metric: first_energy_J
      paper: 21.3
      ref: Table 7.1
      note: >
        Ours saves less than the text's half on the first step: the assumed R weighs a full stimulation like 9 A of motor current, so the optimum stimulates little.
    - quantity: electrical energy, step 3 (J)
      id: hybrid_last
      analysis: hybrid
      metric: last_energy_J
      paper: 21.4
      ref: Table 7.1 (last of 100 steps)
      note: >
        The text's last step is the 100th; ours is the last step this config optimizes. Each step starts from the previous step's fatigue (legs alternating, the stance leg recovering).
    - quantity: converged steps
      analysis: hybrid
      metric: converged_steps
      note: >
        IPOPT's Solve_Succeeded or Solved_To_Acceptable_Level, of the 3 steps; a step that does not
        converge still hands its fatigue on (GAIT.md reports where each case stops converging).
    - quantity: hybrid energy per converged step (J)
      id: hybrid_total
      analysis: hybrid
      metric: mean_energy_J
      note: >
        Mean over the steps IPOPT solved (idle channels billed nothing): a step that did not converge
        hands its fatigue on, but its inputs are no optimum, so its energy is left out.
    - quantity: motor-only energy per converged step (J)
      id: motor_total
      analysis: motor
      metric: mean_energy_J
      note: As above.
    - quantity: FES-only stimulation energy per converged step (J)
      id: fes_stim
      analysis: fes
      metric: fes_mean_energy_J
      note: Stimulation part of the mean energy per converged step.
    - quantity: hybrid stimulation energy per converged step (J)
      id: hybrid_stim
      analysis: hybrid
      metric: fes_mean_energy_J
      note: As above.
    - quantity: hybrid / motor-only energy per converged step
      id: ratio_total
      ratio: [hybrid_total, motor_total]
      paper: 0.5
      approx: true
      ref: ch. 7.3 text ("approximately 50 % throughout 100 steps")
      acceptance: {op: "<", value: 1.0}
      note: >
        The issue's claim is about half; ours saves less (the hybrid rows' note). Over many steps the
        hybrid walk can fall into a worse local optimum (GAIT.md: from step 26 of 100).
    - quantity: stimulation energy per converged step, FES-only / hybrid
      ratio: [fes_stim, hybrid_stim]
      paper: 2
      approx: true
      ref: issue 12's reading of Figs. 7.5-7.8
      note: >
        The issue reads the figures as FES-only using about twice the hybrid's stimulation.
    - quantity: most fatigued group after the last step (mu)
      analysis: fes
      metric: final_fatigue_min
      note: >
        Fig. 7.8 shows little fatigue over 100 steps (the text: "the muscle fatigue model had little
        effect"). Ours is the lowest mu of the six groups of the last step's swing leg; FES-only
        stimulates more than hybrid (the stimulation ratio row), so it fatigues more.
    - quantity: most fatigued group after the last step (mu)
      analysis: hybrid
      metric: final_fatigue_min
      note: >
        Fig. 7.8 shows little fatigue over 100 steps (the text: "the muscle fatigue model had little
        effect"). Ours is the lowest mu of the six groups of the last step's swing leg; FES-only
        stimulates more than hybrid (the stimulation ratio row), so it fatigues more.
    - quantity: median solve time of a step (s)
      analysis: fes
      metric: median_solve_s
      note: >
        Not printed (K16 used fmincon). Wall time on the machine that ran it; issue 12 asks for under
        10 s on 2 cores.
    - quantity: median solve time of a step (s)
      analysis: motor
      metric: median_solve_s
      note: >
        Not printed (K16 used fmincon). Wall time on the machine that ran it; issue 12 asks for under
        10 s on 2 cores.
    - quantity: median solve time of a step (s)
      analysis: hybrid
      metric: median_solve_s
      note: >
        Not printed (K16 used fmincon). Wall time on the machine that ran it; issue 12 asks for under
        10 s on 2 cores.
