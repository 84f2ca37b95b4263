# Able-bodied participant 2 of Kirsch (2016), seed 000.
id: kirsch2016/P2
plant: knee
muscle_form: quadratic
description: Able-bodied participant 2, leg-extension rig, 400 us / 35 Hz current-controlled stimulation.
assumptions:
  - Fatigue constants (T_f, T_r, mu_min) are Table 3.1 Subject 2, right leg. The text does not say that the Table 3.1 subjects are the Table 2.1 participants; the pairing is ours.
  - Torque-velocity upper branch c4 of eq. 2.5 is not identified in Table 2.1 and is not used (as in ch. 4 eq. 4.3).
parameters:
  alpha: {value: 1.17, unit: '1/(kg m^2)', source: 'seed 000 Table 2.1, Participant 2'}
  beta: {value: 42.4, unit: 'N m/(kg m^2)', source: 'seed 000 Table 2.1, Participant 2'}
  theta_eq: {value: 0.309, unit: 'rad', source: 'seed 000 Table 2.1, Participant 2'}
  phi0: {value: 0.00091, unit: 'rad', source: 'seed 000 Table 2.1, Participant 2'}
  d1: {value: 9.03, unit: 'N m', source: 'seed 000 Table 2.1, Participant 2'}
  d2: {value: 5.52, unit: 'N m s', source: 'seed 000 Table 2.1, Participant 2'}
  d3: {value: 1.0e-12, unit: 'N m', source: 'seed 000 Table 2.1, Participant 2'}
  d4: {value: 16.0, unit: '1', source: 'seed 000 Table 2.1, Participant 2'}
  d5: {value: 3.68, unit: 'N m', source: 'seed 000 Table 2.1, Participant 2'}
  d6: {value: -1.72, unit: '1', source: 'seed 000 Table 2.1, Participant 2'}
  c0: {value: 58.1, unit: 'N m', source: 'seed 000 Table 2.1, Participant 2'}
  c1: {value: 68.3, unit: 'N m', source: 'seed 000 Table 2.1, Participant 2'}
  c2: {value: -47.9, unit: 'N m', source: 'seed 000 Table 2.1, Participant 2'}
  c3: {value: 0.99, unit: 's', source: 'seed 000 Table 2.1, Participant 2'}
  T_a: {value: 0.24, unit: 's', source: 'seed 000 Table 2.1, Participant 2'}
  I_t: {value: 26.0, unit: 'mA', source: 'seed 000 Table 2.1, Participant 2'}
  I_s: {value: 79.0, unit: 'mA', source: 'seed 000 Table 2.1, Participant 2'}
  T_f: {value: 19.7, unit: 's', source: 'seed 000 Table 3.1, Subject 2 RL'}
  T_r: {value: 126.0, unit: 's', source: 'seed 000 Table 3.1, Subject 2 RL'}
  mu_min: {value: 0.138, unit: '1', source: 'seed 000 Table 3.1, Subject 2 RL'}
