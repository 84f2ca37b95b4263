# Controller model for the loaded ch. 4.3 regulation (task ch4_load_60s): kirsch2016/P2 plus the added load.
# Generated from the base subject file; do not edit by hand (tests/test_reproduction.py checks it).
id: reproduce/P2+load
plant: knee
muscle_form: quadratic
description: 'kirsch2016/P2 with the ch. 4.3 load of task ch4_load_60s (6.8 kg at 0.4 m) in J and m g l_c: the controller
  model of the loaded NMPC experiment (Fig. 4.5), whose mass and inertia parameters the text says were adjusted
  to the added weight.'
assumptions:
- Fatigue constants (T_f, T_r, mu_min) are Table 3.1 Subject 2, right leg. The text does not say that the Table
  3.1 subjects are the Table 2.1 participants; the pairing is ours.
- Torque-velocity upper branch c4 of eq. 2.5 is not identified in Table 2.1 and is not used (as in ch. 4 eq. 4.3).
- 'alpha, beta = fes_gym.envs.knee_config.subject_with_load(kirsch2016/P2, AddedLoad(6.8, 0.4)): J += m d^2, m g
  l_c += m g d (point mass; the 0.40 m lever arm is assumed by the task). tests/test_reproduction.py checks this
  file against that function.'
parameters:
  alpha:
    value: 0.5147472898775165
    unit: 1/(kg m^2)
    source: 'derived: kirsch2016/P2 Table 2.1 value with the ch4_load_60s load'
  beta:
    value: 32.38919470646206
    unit: N m/(kg m^2)
    source: 'derived: kirsch2016/P2 Table 2.1 value with the ch4_load_60s load'
  theta_eq:
    value: 0.309
    unit: rad
    source: seed 000 Table 2.1, Participant 2
  phi0:
    value: 0.00091
    unit: rad
    source: seed 000 Table 2.1, Participant 2
  d1:
    value: 9.03
    unit: N m
    source: seed 000 Table 2.1, Participant 2
  d2:
    value: 5.52
    unit: N m s
    source: seed 000 Table 2.1, Participant 2
  d3:
    value: 1.0e-12
    unit: N m
    source: seed 000 Table 2.1, Participant 2
  d4:
    value: 16.0
    unit: '1'
    source: seed 000 Table 2.1, Participant 2
  d5:
    value: 3.68
    unit: N m
    source: seed 000 Table 2.1, Participant 2
  d6:
    value: -1.72
    unit: '1'
    source: seed 000 Table 2.1, Participant 2
  c0:
    value: 58.1
    unit: N m
    source: seed 000 Table 2.1, Participant 2
  c1:
    value: 68.3
    unit: N m
    source: seed 000 Table 2.1, Participant 2
  c2:
    value: -47.9
    unit: N m
    source: seed 000 Table 2.1, Participant 2
  c3:
    value: 0.99
    unit: s
    source: seed 000 Table 2.1, Participant 2
  T_a:
    value: 0.24
    unit: s
    source: seed 000 Table 2.1, Participant 2
  I_t:
    value: 26.0
    unit: mA
    source: seed 000 Table 2.1, Participant 2
  I_s:
    value: 79.0
    unit: mA
    source: seed 000 Table 2.1, Participant 2
  T_f:
    value: 19.7
    unit: s
    source: seed 000 Table 3.1, Subject 2 RL
  T_r:
    value: 126.0
    unit: s
    source: seed 000 Table 3.1, Subject 2 RL
  mu_min:
    value: 0.138
    unit: '1'
    source: seed 000 Table 3.1, Subject 2 RL
