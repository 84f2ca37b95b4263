# Controller model for the loaded ch. 4.3 regulation (task ch4_load_60s): kirsch2016/P3 plus the added load.
# Generated from the base subject file; do not edit by hand (tests/test_reproduction.py checks it).
id: reproduce/P3+load
plant: knee
muscle_form: quadratic
description: 'kirsch2016/P3 with the ch. 4.3 load of task ch4_load_60s (6.8 kg at 0.4 m) in J and m g l_c: the controller
  model of the loaded NMPC experiment (Fig. 4.5), whose mass and inertia parameters the text says were adjusted
  to the added weight.'
assumptions:
- Fatigue constants (T_f, T_r, mu_min) are Table 3.1 Subject 3, right leg. The text does not say that the Table
  3.1 subjects are the Table 2.1 participants; the pairing is ours.
- Torque-velocity upper branch c4 of eq. 2.5 is not identified in Table 2.1 and is not used (as in ch. 4 eq. 4.3).
- 'alpha, beta = fes_gym.envs.knee_config.subject_with_load(kirsch2016/P3, AddedLoad(6.8, 0.4)): J += m d^2, m g
  l_c += m g d (point mass; the 0.40 m lever arm is assumed by the task). tests/test_reproduction.py checks this
  file against that function.'
parameters:
  alpha:
    value: 0.5401438184457052
    unit: 1/(kg m^2)
    source: 'derived: kirsch2016/P3 Table 2.1 value with the ch4_load_60s load'
  beta:
    value: 31.276797730571314
    unit: N m/(kg m^2)
    source: 'derived: kirsch2016/P3 Table 2.1 value with the ch4_load_60s load'
  theta_eq:
    value: 0.264
    unit: rad
    source: seed 000 Table 2.1, Participant 3
  phi0:
    value: 3.78e-06
    unit: rad
    source: seed 000 Table 2.1, Participant 3
  d1:
    value: 6.99
    unit: N m
    source: seed 000 Table 2.1, Participant 3
  d2:
    value: 3.52
    unit: N m s
    source: seed 000 Table 2.1, Participant 3
  d3:
    value: 1.19e-11
    unit: N m
    source: seed 000 Table 2.1, Participant 3
  d4:
    value: 15.9
    unit: '1'
    source: seed 000 Table 2.1, Participant 3
  d5:
    value: 0.0302
    unit: N m
    source: seed 000 Table 2.1, Participant 3
  d6:
    value: -45.1
    unit: '1'
    source: seed 000 Table 2.1, Participant 3
  c0:
    value: 41.9
    unit: N m
    source: seed 000 Table 2.1, Participant 3
  c1:
    value: 21.1
    unit: N m
    source: seed 000 Table 2.1, Participant 3
  c2:
    value: -23.0
    unit: N m
    source: seed 000 Table 2.1, Participant 3
  c3:
    value: 0.04
    unit: s
    source: seed 000 Table 2.1, Participant 3
  T_a:
    value: 0.2
    unit: s
    source: seed 000 Table 2.1, Participant 3
  I_t:
    value: 39.0
    unit: mA
    source: seed 000 Table 2.1, Participant 3
  I_s:
    value: 80.0
    unit: mA
    source: seed 000 Table 2.1, Participant 3
  T_f:
    value: 101.7
    unit: s
    source: seed 000 Table 3.1, Subject 3 RL
  T_r:
    value: 119.0
    unit: s
    source: seed 000 Table 3.1, Subject 3 RL
  mu_min:
    value: 4.17e-10
    unit: '1'
    source: seed 000 Table 3.1, Subject 3 RL
