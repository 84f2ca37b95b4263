# Sit-to-stand subject S3 of seed 002 (Molazadeh 2020) ch. 4-5; see spec sit_to_stand.md.
id: molazadeh2020/S3
plant: sit_to_stand
muscle_form: quadratic_capped
description: Able-bodied participant 3 of seed 002 ch. 5 (fatigue constants of Table 5) in the hybrid exoskeleton, with a standard 75 kg, 1.75 m body.
assumptions:
- Segments are Winter's 75 kg, 1.75 m adult (spec sec. 3); M20 reports no participant anthropometry and no exoskeleton masses (taken as 0).
- 'M20 prints no muscle parameters (spec sec. 1); the quadriceps and passive knee of seed 000 Table 2.1 Participant 3 (same lab and protocol) are used for S3: the pairing is ours.'
parameters:
  m_shank:
    value: 6.975
    unit: kg
    source: spec sit_to_stand.md sec. 3 (Winter Table 4.1, 75 kg, 1.75 m; lumped legs)
  L_shank:
    value: 0.4305
    unit: m
    source: spec sit_to_stand.md sec. 3 (Winter Table 4.1, 75 kg, 1.75 m; lumped legs)
  com_shank:
    value: 0.2441
    unit: m
    source: spec sit_to_stand.md sec. 3 (Winter Table 4.1, 75 kg, 1.75 m; lumped legs), from the ankle
  I_shank:
    value: 0.1179
    unit: kg m^2
    source: spec sit_to_stand.md sec. 3 (Winter Table 4.1, 75 kg, 1.75 m; lumped legs), about the COM
  m_thigh:
    value: 15.0
    unit: kg
    source: spec sit_to_stand.md sec. 3 (Winter Table 4.1, 75 kg, 1.75 m; lumped legs)
  L_thigh:
    value: 0.4287
    unit: m
    source: spec sit_to_stand.md sec. 3 (Winter Table 4.1, 75 kg, 1.75 m; lumped legs)
  com_thigh:
    value: 0.2431
    unit: m
    source: spec sit_to_stand.md sec. 3 (Winter Table 4.1, 75 kg, 1.75 m; lumped legs), from the knee
  I_thigh:
    value: 0.2877
    unit: kg m^2
    source: spec sit_to_stand.md sec. 3 (Winter Table 4.1, 75 kg, 1.75 m; lumped legs), about the COM
  m_hat:
    value: 50.85
    unit: kg
    source: spec sit_to_stand.md sec. 3 (Winter Table 4.1, 75 kg, 1.75 m; lumped legs), HAT incl. arms
  L_hat:
    value: 0.504
    unit: m
    source: spec sit_to_stand.md sec. 3 (Winter Table 4.1, 75 kg, 1.75 m; lumped legs), hip to shoulder
  com_hat:
    value: 0.3155
    unit: m
    source: spec sit_to_stand.md sec. 3 (Winter Table 4.1, 75 kg, 1.75 m; lumped legs), above the hip
  I_hat:
    value: 3.178
    unit: kg m^2
    source: spec sit_to_stand.md sec. 3 (Winter Table 4.1, 75 kg, 1.75 m; lumped legs), about the COM
  h_ankle:
    value: 0.068
    unit: m
    source: spec sit_to_stand.md sec. 3 (Winter Table 4.1, 75 kg, 1.75 m; lumped legs), ankle height 0.039 H
  bos_back:
    value: -0.05
    unit: m
    source: 'assumed: spec sec. 5.1, [JB] base of support scaled to 1.75 m'
  bos_front:
    value: 0.22
    unit: m
    source: 'assumed: spec sec. 5.1, [JB] base of support scaled to 1.75 m'
  k_afo:
    value: 10000.0
    unit: N m/rad
    source: 'assumed: a stiff ankle-foot orthosis holding the unactuated ankle (M20''s exoskeleton drives knees and hips only): 15x the toppling stiffness m g h_com, so the shanks stay within a few degrees of their seated angle'
  b_afo:
    value: 300.0
    unit: N m s/rad
    source: 'assumed: orthosis damping (damping ratio about 0.2 standing)'
  h_seat:
    value: 0.5085
    unit: m
    source: 'derived from spec sec. 5.2: knee height h_ankle + L_shank plus the static seat deflection 0.01 m, so the seated thighs are level'
  k_seat:
    value: 64600.0
    unit: N/m
    source: 'derived: spec sec. 5.2, (m_HAT + m_thighs) g / 0.01 m'
  v_seat:
    value: 0.03
    unit: m/s
    source: 'assumed: spec sec. 5.2 (Geyer-type damping)'
  mu_seat:
    value: 0.5
    unit: '1'
    source: spec sec. 5.2 [JB]
  v_slip:
    value: 0.03
    unit: m/s
    source: 'assumed: friction regularization; spec sec. 5.2 writes 0.01 m/s, which makes the seated friction a 27 kN s/m damper that a 3.3 ms substep cannot integrate explicitly (the env refuses such substeps)'
  handle_x:
    value: -0.15
    unit: m
    source: 'assumed: hands on the walker handles beside the thighs, relative to the ankle; spec sec. 5.3 model b puts them at 0.30 m ahead, where a shoulder-to-hand strut pushes the body backwards, not up'
  handle_z:
    value: 0.65
    unit: m
    source: 'assumed: hands 0.72 m above the floor (relative to the ankle), below the seated shoulders so the arms push up; spec sec. 5.3 model b says 0.95 m'
  arm_length:
    value: 0.38
    unit: m
    source: 'assumed: rest length of the virtual arm: just out of load when seated upright (shoulder 0.40 m from the hands), pushing as the trunk leans over the handles'
  k_arm:
    value: 5000.0
    unit: N/m
    source: 'assumed: spec sec. 5.3 model b'
  c_arm:
    value: 300.0
    unit: N s/m
    source: 'assumed: spec sec. 5.3 model b'
  handle_cap_bw:
    value: 0.3
    unit: '1'
    source: 'assumed: spec sec. 5.3 model b, force cap in body weights'
  c0:
    value: 41.9
    unit: N m
    source: seed 000 Table 2.1, Participant 3 (one leg)
  c1:
    value: 21.1
    unit: N m
    source: seed 000 Table 2.1, Participant 3 (one leg)
  c2:
    value: -23.0
    unit: N m
    source: seed 000 Table 2.1, Participant 3 (one leg)
  c3:
    value: 0.04
    unit: s
    source: seed 000 Table 2.1, Participant 3 (one leg)
  T_a:
    value: 0.2
    unit: s
    source: seed 000 Table 2.1, Participant 3 (one leg)
  I_t:
    value: 39.0
    unit: mA
    source: seed 000 Table 2.1, Participant 3 (one leg)
  I_s:
    value: 80.0
    unit: mA
    source: seed 000 Table 2.1, Participant 3 (one leg)
  c4:
    value: 1.5
    unit: '1'
    source: 'assumed: spec sec. 6.2 eccentric cap'
  T_f_L:
    value: 25.2
    unit: s
    source: seed 002 Table 5, S3 left
  T_r_L:
    value: 43.3
    unit: s
    source: seed 002 Table 5, S3 left
  T_f_R:
    value: 21.6
    unit: s
    source: seed 002 Table 5, S3 right
  T_r_R:
    value: 49.1
    unit: s
    source: seed 002 Table 5, S3 right
  mu_min:
    value: 0.19
    unit: '1'
    source: 'spec sec. 7: seed 000 Table 3.1 mean (same lab and protocol)'
  knee_phi0:
    value: 3.78e-06
    unit: rad
    source: seed 000 Table 2.1, Participant 3 (one leg)
  knee_d1:
    value: 6.99
    unit: N m/rad
    source: seed 000 Table 2.1, Participant 3 (one leg)
  knee_d2:
    value: 3.52
    unit: N m s/rad
    source: seed 000 Table 2.1, Participant 3 (one leg)
  knee_d3:
    value: 1.19e-11
    unit: N m
    source: seed 000 Table 2.1, Participant 3 (one leg)
  knee_d4:
    value: 15.9
    unit: 1/rad
    source: seed 000 Table 2.1, Participant 3 (one leg)
  knee_d5:
    value: 0.0302
    unit: N m
    source: seed 000 Table 2.1, Participant 3 (one leg)
  knee_d6:
    value: -45.1
    unit: 1/rad
    source: seed 000 Table 2.1, Participant 3 (one leg)
  hip_phi0:
    value: 0.0
    unit: rad
    source: spec sec. 6.3 [AP] converted (one leg)
  hip_d1:
    value: 0.0
    unit: N m/rad
    source: spec sec. 6.3 [AP] converted (one leg)
  hip_d2:
    value: 0.6
    unit: N m s/rad
    source: 'assumed: spec sec. 6.3'
  hip_d3:
    value: 0.000262
    unit: N m
    source: spec sec. 6.3 [AP] converted (one leg)
  hip_d4:
    value: 5.05
    unit: 1/rad
    source: spec sec. 6.3 [AP] converted (one leg)
  hip_d5:
    value: 3.51e-07
    unit: N m
    source: spec sec. 6.3 [AP] converted (one leg)
  hip_d6:
    value: -21.88
    unit: 1/rad
    source: spec sec. 6.3 [AP] converted (one leg)
  ankle_phi0:
    value: 0.0
    unit: rad
    source: spec sec. 6.3 [AP] converted (one leg)
  ankle_d1:
    value: 0.0
    unit: N m/rad
    source: spec sec. 6.3 [AP] converted (one leg)
  ankle_d2:
    value: 0.6
    unit: N m s/rad
    source: 'assumed: spec sec. 6.3'
  ankle_d3:
    value: 5.03e-09
    unit: N m
    source: spec sec. 6.3 [AP] converted (one leg)
  ankle_d4:
    value: 38.11
    unit: 1/rad
    source: spec sec. 6.3 [AP] converted (one leg)
  ankle_d5:
    value: 2.29e-05
    unit: N m
    source: spec sec. 6.3 [AP] converted (one leg)
  ankle_d6:
    value: -12.12
    unit: 1/rad
    source: spec sec. 6.3 [AP] converted (one leg)
  hip_Km:
    value: 6.0
    unit: N m/A
    source: 'spec sec. 6.1: Harmonic Drive LPA-17-100-SP [K16 L1917]'
  hip_i_max:
    value: 9.0
    unit: A
    source: 'spec sec. 6.1: 54 N m peak [M20 sec. 5.5] / Km'
  hip_omega_max:
    value: 3.1416
    unit: rad/s
    source: 'spec sec. 6.1: 30 rpm [M20 sec. 5.5]'
  knee_tau_max:
    value: 100.0
    unit: N m
    source: 'assumed: spec sec. 6.1 leaves the Maxon 90 W EC-flat gearing unreported (60 N m there); seed 002 Table 7 reports mean knee |u_M| up to 94.7 per knee, and a 60 N m pair cannot lift the seated body with the spec''s hip limit'
  motor_efficiency:
    value: 0.8
    unit: '1'
    source: spec sec. 6.1 [K16 L1955]
  stim_frequency:
    value: 35.0
    unit: Hz
    source: seed 002 sec. 4.3 and 5.5 (RehaStim, 35 Hz)
  stim_pulse_width:
    value: 400.0
    unit: us
    source: seed 002 sec. 4.3 and 5.5 (400 us)
  skin_resistance:
    value: 1000.0
    unit: ohm
    source: spec sec. 8 [K16 L1955]
