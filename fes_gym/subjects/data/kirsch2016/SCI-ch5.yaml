# SCI participant of Kirsch (2016), seed 000, ch. 5 (fatigue-based switching), smooth muscle form.
id: kirsch2016/SCI-ch5
plant: knee
muscle_form: gaussian
description: The Table 6.1 participant as parameterized in ch. 5 (Table 5.1) with the Gaussian torque-length and tanh torque-velocity relationships fitted to the parabolic ones.
assumptions:
  - alpha and beta are derived from Table 5.1 (J = 0.275 kg m^2, m = 6.09 kg, l_c = 0.357 m, g = 9.81 m/s^2). Table 6.1 gives beta = 64.1 for the same person; the two tables disagree.
  - Table 5.1 gives no theta_eq; Table 6.1's 0.561 rad is used.
  - Chapter 5 neglects activation dynamics (stimulation acts directly); T_a = 0.02 s from Table 6.1 is used so the plant keeps its activation state. Chapter 5 also drives fatigue with the stimulation; here activation drives it, as in eq. 3.6.
  - I_t and I_s are the means of the Table 2.1 participants, as for kirsch2016/SCI.
parameters:
  alpha: {value: 3.6363636363636362, unit: '1/(kg m^2)', source: 'derived from seed 000 Table 5.1: 1/J'}
  beta: {value: 77.55714654545454, unit: 'N m/(kg m^2)', source: 'derived from seed 000 Table 5.1: m g l_c / J'}
  theta_eq: {value: 0.561, unit: 'rad', source: 'assumed: seed 000 Table 6.1'}
  phi0: {value: 0.5, unit: 'rad', source: 'seed 000 Table 5.1'}
  d1: {value: 17.0, unit: 'N m', source: 'seed 000 Table 5.1'}
  d2: {value: 0.6, unit: 'N m s', source: 'seed 000 Table 5.1'}
  d3: {value: 0.005, unit: 'N m', source: 'seed 000 Table 5.1'}
  d4: {value: 5.048, unit: '1', source: 'seed 000 Table 5.1'}
  d5: {value: 98.57, unit: 'N m', source: 'seed 000 Table 5.1'}
  d6: {value: -28.56, unit: '1', source: 'seed 000 Table 5.1'}
  c1: {value: 248.7, unit: 'N m', source: 'seed 000 Table 5.1'}
  c2: {value: 1.382, unit: 'rad', source: 'seed 000 Table 5.1'}
  c3: {value: 0.820, unit: 'rad^2', source: 'seed 000 Table 5.1'}
  c4: {value: 0.587, unit: '1', source: 'seed 000 Table 5.1'}
  c5: {value: 1.105, unit: 's', source: 'seed 000 Table 5.1'}
  T_a: {value: 0.02, unit: 's', source: 'assumed: seed 000 Table 6.1'}
  I_t: {value: 29.4, unit: 'mA', source: 'assumed: mean of Table 2.1 participants'}
  I_s: {value: 78.6, unit: 'mA', source: 'assumed: mean of Table 2.1 participants'}
  T_f: {value: 2.9, unit: 's', source: 'seed 000 Table 5.1'}
  T_r: {value: 28.5, unit: 's', source: 'seed 000 Table 5.1'}
  mu_min: {value: 0.1, unit: '1', source: 'seed 000 Table 5.1'}
