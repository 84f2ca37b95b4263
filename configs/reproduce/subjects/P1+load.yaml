# Controller model for the loaded ch. 4.3 regulation (task ch4_load_60s): kirsch2016/P1 plus the added load.
# Generated from the base subject file; do not edit by hand (tests/test_reproduction.py checks it).
id: reproduce/P1+load
plant: knee
muscle_form: quadratic
description: 'kirsch2016/P1 with the ch. 4.3 load of task ch4_load_60s (6.8 kg at 0.4 m) in J and m g l_c: the controller
  model of the loaded NMPC experiment (Fig. 4.5), whose mass and inertia parameters the text says were adjusted
  to the added weight.'
assumptions:
- Fatigue constants (T_f, T_r, mu_min) are Table 3.1 Subject 1, right leg. The text does not say that the Table
  3.1 subjects are the Table 2.1 participants; the pairing is ours.
- Torque-velocity upper branch c4 of eq. 2.5 is not identified in Table 2.1 and is not used (as in ch. 4 eq. 4.3).
- 'alpha, beta = fes_gym.envs.knee_config.subject_with_load(kirsch2016/P1, AddedLoad(6.8, 0.4)): J += m d^2, m g
  l_c += m g d (point mass; the 0.40 m lever arm is assumed by the task). tests/test_reproduction.py checks this
  file against that function.'
parameters:
  alpha:
    value: 0.5367128211955797
    unit: 1/(kg m^2)
    source: 'derived: kirsch2016/P1 Table 2.1 value with the ch4_load_60s load'
  beta:
    value: 31.08829050725602
    unit: N m/(kg m^2)
    source: 'derived: kirsch2016/P1 Table 2.1 value with the ch4_load_60s load'
  theta_eq:
    value: 0.416
    unit: rad
    source: seed 000 Table 2.1, Participant 1
  phi0:
    value: 2.81e-14
    unit: rad
    source: seed 000 Table 2.1, Participant 1
  d1:
    value: 0.863
    unit: N m
    source: seed 000 Table 2.1, Participant 1
  d2:
    value: 2.56
    unit: N m s
    source: seed 000 Table 2.1, Participant 1
  d3:
    value: 1.0e-10
    unit: N m
    source: seed 000 Table 2.1, Participant 1
  d4:
    value: 15.9
    unit: '1'
    source: seed 000 Table 2.1, Participant 1
  d5:
    value: 0.405
    unit: N m
    source: seed 000 Table 2.1, Participant 1
  d6:
    value: -94.2
    unit: '1'
    source: seed 000 Table 2.1, Participant 1
  c0:
    value: 50.9
    unit: N m
    source: seed 000 Table 2.1, Participant 1
  c1:
    value: 163.0
    unit: N m
    source: seed 000 Table 2.1, Participant 1
  c2:
    value: -125.0
    unit: N m
    source: seed 000 Table 2.1, Participant 1
  c3:
    value: 1.28
    unit: s
    source: seed 000 Table 2.1, Participant 1
  T_a:
    value: 0.18
    unit: s
    source: seed 000 Table 2.1, Participant 1
  I_t:
    value: 23.2
    unit: mA
    source: seed 000 Table 2.1, Participant 1
  I_s:
    value: 76.8
    unit: mA
    source: seed 000 Table 2.1, Participant 1
  T_f:
    value: 43.3
    unit: s
    source: seed 000 Table 3.1, Subject 1 RL
  T_r:
    value: 72.0
    unit: s
    source: seed 000 Table 3.1, Subject 1 RL
  mu_min:
    value: 0.188
    unit: '1'
    source: seed 000 Table 3.1, Subject 1 RL
