# Reproduction of seed 000 ch. 5.4: fatigue-switched feedback linearization + super-twisting (VGSTA) on
# the hybrid rig, SCI participant with the smooth ch. 5 muscle model (kirsch2016/SCI-ch5, Table 5.1).
# Switch times come from the controller's stats, stored by the harness in each run's trajectory.npz.
name: ch5_sinusoid
description: >
  Ch. 5.4: 10-50 deg sinusoid with a 4 s period, hybrid FES + motor, switching FES -> motor when the
  estimated fatigue drops below 0.5 and back above 0.9; Table 5.2 gains; 90 s (duration assumed).
seeds: [0]
sweeps:
  - name: switching
    envs: fes_gym/KneeHybrid-v0
    subjects: kirsch2016/SCI-ch5
    tasks: ch5_sinusoid
    policies: [{name: switching_stsmc, label: switching STSMC}]

paper:
  title: "Ch. 5.4: fatigue-switched FES/motor super-twisting control (Fig. 5.4)"
  source: seed 000 ch. 5.4 text, Fig. 5.4, Tables 5.1-5.2
  kind: simulation
  order: 7
  summary: >
    The text's result is a continuous-time simulation with exact model knowledge, like ours. Ours
    samples the controller at 100 Hz with a predictive discretization of the VGSTA and compensates
    the activation lag (baselines/switching_stsmc.py), because the Table 5.2 gains are unstable with
    a plain 100 Hz Euler discretization (spec section 6).
  notes:
    - >
      The duration is not stated; the task assumes 90 s so that the controller can switch FES ->
      motor and back (recovery from 0.5 to 0.9 takes about 46 s with T_r = 28.5 s). The RMS over the
      run depends on it.
    - >
      The plant is Table 5.1's (J, m, l_c give beta = 77.6; Table 6.1 gives 64.1 for the same person)
      with Table 6.1's theta_eq, which Table 5.1 lacks, and T_a = 0.02 s from Table 6.1: ch. 5 neglects
      the activation dynamics that our plant keeps.
  rows:
    - quantity: RMS error over the run (deg)
      sweeps: switching
      policy: switching STSMC
      metric: rmse_deg
      paper: 0.8024
      ref: ch. 5.4 text
      acceptance: {op: "<", value: 1.5}
      note: >
        Below the text's value. Almost all of our error is the first seconds (the leg starts at rest
        below the reference; compare the SS-RMS row); once on the sliding surface the exactly known,
        feedback-linearized plant stays within a few tenths of a degree of the reference, switches
        included. The text does not say where its 0.80 deg comes from; candidates are chattering of
        the super-twisting law with the lightly damped Table 5.2 gains, transients at the switches, and
        a different initial condition or duration (the RMS of a run that starts off the reference
        depends on both).
    - quantity: SS-RMS error 4-90 s (deg)
      sweeps: switching
      policy: switching STSMC
      metric: ss_rmse_deg
      note: Not reported; shows that the run's RMS error is the initial transient.
    - quantity: FES -> motor switches
      sweeps: switching
      policy: switching STSMC
      metric: switches_to_motor
      acceptance: {op: ">=", value: 1}
      note: Fig. 5.4 shows the switching but the text prints no switch times.
    - quantity: motor -> FES switches
      sweeps: switching
      policy: switching STSMC
      metric: switches_to_fes
      acceptance: {op: ">=", value: 1}
      note: As above; needs the assumed 90 s (recovery to 0.9 takes about 46 s).
    - quantity: switch times
      sweeps: switching
      policy: switching STSMC
      metric: switch_log
      note: From the controller's fatigue observer (the estimate, never the plant's true mu).
    - quantity: lowest fatigue mu
      sweeps: switching
      policy: switching STSMC
      metric: min_fatigue
      note: >
        Not printed; the 0.5 switching threshold bounds it from below (the observer is exact, so the
        plant's mu stops falling once the motor takes over).
