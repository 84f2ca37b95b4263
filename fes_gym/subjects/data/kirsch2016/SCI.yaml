# SCI participant of Kirsch (2016), seed 000, ch. 6 (dynamic control allocation).
id: kirsch2016/SCI
plant: knee
muscle_form: quadratic
description: Female, T10 SCI, 1.61 m, 52 kg; passive/active parameters from ref. [110], fatigue averaged over five paraplegic participants (ref. [117]), Table 6.1.
assumptions:
  - I_t and I_s are not given for this participant; the means of the three Table 2.1 participants (29.4 and 78.6 mA) are used. They only convert normalized stimulation to mA in reports.
  - mu_min = 0 as printed in Table 6.1 (full fatigue removes all force); the same person in Table 5.1 has mu_min = 0.1.
parameters:
  alpha: {value: 3.64, unit: '1/(kg m^2)', source: 'seed 000 Table 6.1'}
  beta: {value: 64.1, unit: 'N m/(kg m^2)', source: 'seed 000 Table 6.1'}
  theta_eq: {value: 0.561, unit: 'rad', source: 'seed 000 Table 6.1'}
  phi0: {value: 0.5, unit: 'rad', source: 'seed 000 Table 6.1'}
  d1: {value: 17.0, unit: 'N m', source: 'seed 000 Table 6.1'}
  d2: {value: 0.6, unit: 'N m s', source: 'seed 000 Table 6.1'}
  d3: {value: 0.005, unit: 'N m', source: 'seed 000 Table 6.1'}
  d4: {value: 5.05, unit: '1', source: 'seed 000 Table 6.1'}
  d5: {value: 98.6, unit: 'N m', source: 'seed 000 Table 6.1'}
  d6: {value: -28.6, unit: '1', source: 'seed 000 Table 6.1'}
  c0: {value: 43.2, unit: 'N m', source: 'seed 000 Table 6.1'}
  c1: {value: 282.0, unit: 'N m', source: 'seed 000 Table 6.1'}
  c2: {value: -98.6, unit: 'N m', source: 'seed 000 Table 6.1'}
  c3: {value: 0.3, unit: 's', source: 'seed 000 Table 6.1'}
  T_a: {value: 0.02, unit: 's', source: 'seed 000 Table 6.1'}
  I_t: {value: 29.4, unit: 'mA', source: 'assumed: mean of Table 2.1 participants'}
  I_s: {value: 78.6, unit: 'mA', source: 'assumed: mean of Table 2.1 participants'}
  T_f: {value: 2.9, unit: 's', source: 'seed 000 Table 6.1'}
  T_r: {value: 30.0, unit: 's', source: 'seed 000 Table 6.1'}
  mu_min: {value: 0.0, unit: '1', source: 'seed 000 Table 6.1'}
