# AB rider preset for the FES cycle (seed 001, Cousin 2019, ch. 2; shared/spec/cycle.md).
# Provenance tags: [S] stated in a public source, [D] derived, [A] assumed (spec conventions).
id: cousin2019/AB
plant: cycle
muscle_form: gaussian_linear
description: Able-bodied (sensate, comfort-limited) rider, 75 kg, 1.75 m, on the motorized recumbent FES tricycle of Cousin (2019), seed 001 ch. 2; parameters of shared/spec/cycle.md sec. 13.
assumptions:
  - Kinematics and dynamics are derived from first principles (closed four-bar chain hip-knee-pedal-crank); Bellman et al.'s equations and values were not available (spec caveat).
  - Segment parameters scale Winter's anthropometric fractions to a typical 75 kg, 1.75 m adult; the seat position is chosen, not measured.
  - Strength and recruitment are calibrated to reported FES-cycling power, not identified on a person (spec sec. 7, 14).
  - Passive elastic moments (Riener & Edrich 1999) are used with their cycle mean removed per leg so they do no net work (spec sec. 6.2).
parameters:
  l_t: {value: 0.43, unit: 'm', source: '[S] Winter Table 4.1 thigh 0.245 H for H = 1.75 m (spec cycle.md sec. 13)'}
  l_s: {value: 0.5, unit: 'm', source: '[D] Winter knee height 0.285 H = 0.50 m, knee centre to pedal spindle with the foot fixed at the spindle [A] (spec sec. 13)'}
  l_c: {value: 0.17, unit: 'm', source: '[A] crank length (spec sec. 13)'}
  x_c: {value: 0.74, unit: 'm', source: '[A] crank centre ahead of the hip; with y_c gives 21 deg minimum knee flexion >= the 15 deg rule of seed 001 lines 752-753 (spec sec. 13)'}
  y_c: {value: 0.08, unit: 'm', source: '[A] crank centre above the hip (spec sec. 13)'}
  psi: {value: 0.8726646259971648, unit: 'rad', source: '[A] trunk recline 50 deg above horizontal (spec sec. 13)'}
  m_t: {value: 7.5, unit: 'kg', source: '[S/D] Winter thigh 0.100 M for M = 75 kg (spec sec. 13)'}
  r_t: {value: 0.186, unit: 'm', source: '[S/D] Winter thigh COM 0.433 l_t from the hip (spec sec. 13)'}
  I_t: {value: 0.144, unit: 'kg m^2', source: '[S/D] Winter thigh radius of gyration 0.323 l_t about the COM (spec sec. 13)'}
  m_s: {value: 4.58, unit: 'kg', source: '[S/D] Winter foot + leg 0.061 M (spec sec. 13)'}
  r_s: {value: 0.261, unit: 'm', source: '[S/D] Winter leg COM 0.606 of 0.246 H from the knee (spec sec. 13)'}
  I_s: {value: 0.147, unit: 'kg m^2', source: '[S/D] Winter leg radius of gyration 0.416 of 0.246 H (spec sec. 13)'}
  J_c: {value: 0.4, unit: 'kg m^2', source: '[A] cycle inertia at the crank, range 0.2-1.5 (spec sec. 9)'}
  b_c: {value: 0.37, unit: 'N m s/rad', source: '[D] least-squares fit to seed 001 Tables 4-2/4-3 (lines 1117-1150; spec sec. 9)'}
  b_e: {value: 0.93, unit: 'N m/A', source: '[D] same fit, per-participant 0.91-0.94 (spec sec. 9)'}
  b_h: {value: 0.15, unit: 'N m s/rad', source: '[D] calibrated to the passive torque tau_p of seed 001 Tables 4-2/4-3 (spec sec. 6.3)'}
  b_k: {value: 0.15, unit: 'N m s/rad', source: '[D] calibrated to the passive torque tau_p of seed 001 Tables 4-2/4-3 (spec sec. 6.3)'}
  k_P: {value: 1.0, unit: '1', source: '[A] elastic passive scale, 1 = Riener-Edrich able-bodied (spec sec. 6.3)'}
  tau_max_Q: {value: 40.0, unit: 'N m', source: '[A] AB preset, per leg at full recruitment, calibrated to power (spec sec. 7 table)'}
  tau_max_H: {value: 20.0, unit: 'N m', source: '[A] AB preset, per leg at full recruitment, calibrated to power (spec sec. 7 table)'}
  tau_max_G: {value: 25.0, unit: 'N m', source: '[A] AB preset, per leg at full recruitment, calibrated to power (spec sec. 7 table)'}
  strength_L: {value: 1.0, unit: '1', source: '[A] left/right strength ratio, 1 = symmetric (spec sec. 7 side-asymmetry option)'}
  kappa_H: {value: 1.0, unit: '1', source: '[A] hamstring unit torque at hip relative to knee (spec sec. 4)'}
  pd0: {value: 40.0, unit: 'us', source: '[A/D] sensate riders at 70-90 mA produced torque at 30-130 us (seed 001 lines 1185-1271, 1446-1456; spec sec. 7)'}
  pdt: {value: 200.0, unit: 'us', source: '[A/D] spec sec. 7 AB recruitment scale'}
  theta_opt_Q: {value: 1.0471975511965976, unit: 'rad', source: '[A] quadriceps optimum knee flexion 60 deg (spec sec. 7)'}
  width_Q: {value: 0.8726646259971648, unit: 'rad', source: '[A] quadriceps torque-angle width 50 deg (spec sec. 7)'}
  theta_opt_H: {value: 0.5235987755982988, unit: 'rad', source: '[A] hamstrings optimum knee flexion 30 deg (spec sec. 7)'}
  width_H: {value: 1.0471975511965976, unit: 'rad', source: '[A] hamstrings torque-angle width 60 deg (spec sec. 7)'}
  theta_opt_G: {value: 1.7453292519943295, unit: 'rad', source: '[A] gluteals optimum hip flexion 100 deg (spec sec. 7)'}
  width_G: {value: 1.0471975511965976, unit: 'rad', source: '[A] gluteals torque-angle width 60 deg (spec sec. 7)'}
  c_v: {value: 0.12, unit: 's/rad', source: '[A] force-velocity slope, ~64 % of isometric at 180 deg/s (spec sec. 7)'}
  f_v_max: {value: 1.3, unit: '1', source: '[A] eccentric force-velocity cap (spec sec. 7)'}
  T_act: {value: 0.1, unit: 's', source: '[A] activation time constant (spec sec. 7)'}
  T_deact: {value: 0.2, unit: 's', source: '[A] deactivation time constant (spec sec. 7)'}
  t_emd: {value: 0.1, unit: 's', source: '[A] electromechanical delay; seed 001 compensates 0.1 s of lead (line 760; spec sec. 7)'}
  T_f: {value: 80.0, unit: 's', source: '[D] Bickel 2004 able-bodied -44 % after 180 contractions at 50 % duty (spec sec. 12)'}
  T_r: {value: 127.0, unit: 's', source: '[D] Ding 2003 tau_fat = 127 s as recovery time (spec sec. 12)'}
  mu_min: {value: 0.0, unit: '1', source: '[D] full fatigue removes all force (spec sec. 12 able-bodied row)'}
