# Gait subject for the four-link swing-leg plant (seed 000 ch. 7; shared/spec/gait.md sec. 3-10).
# Provenance tags as in the spec: [K16 x] the dissertation, [WIN] Winter Table 4.1, [GEY] Geyer & Herr,
# [AP] Anderson & Pandy via 3dpredictsim, [DER] arithmetic on sourced numbers; 'assumed:' = a placeholder.
id: kirsch2016/gait-APknee
plant: gait
muscle_form: quadratic_capped
description: As kirsch2016/gait with the Anderson & Pandy knee passive row in place of the stiff SCI row (spec sec. 7).
assumptions:
  - The hip and ankle passive rows, the hip, hamstring and ankle muscle rows and every c4 are placeholders (marked 'assumed:'); Popovic 1999 [110] and Anderson & Pandy 2001 [5] tables were not available. Replace them when obtained.
  - The quadriceps row belongs to a 52 kg woman with SCI (Popovic [110]) and is used unscaled for the 91 kg person, as K16 apparently did.
  - Ankle angles are dorsiflexion positive (phi_a = q4 - q3 - pi/2); the ankle rows are defined in that convention (spec sec. 4).
  - The stance leg is this subject's thigh and shank welded at a straight knee (derived in fes_gym.plants.gait_subject.stance_leg); the stance foot is ground.
  - The same fatigue set (Riener 1996, as K16 Table 5.1 transcribes it) for all six groups.
  - The knee passive row is Anderson & Pandy's (able-bodied), not the SCI subject's.
parameters:
  m_hat: {value: 61.698, unit: 'kg', source: '[WIN/DER] HAT 0.678 M, a point mass at the hip (K16 sec. 7.1; spec sec. 3)'}
  m_thigh: {value: 9.1, unit: 'kg', source: '[WIN/DER] thigh mass 0.1 M; [WIN] Winter Table 4.1 fraction for M = 91 kg, H = 1.8 m (K16 sec. 7.3 ''anthropometric data from [147]''; spec gait.md sec. 3)'}
  L_thigh: {value: 0.441, unit: 'm', source: '[WIN/DER] thigh length 0.245 H; spec sec. 3'}
  com_thigh: {value: 0.190953, unit: 'm', source: '[WIN/DER] thigh centre of mass 0.433 L from the proximal joint; spec sec. 3'}
  I_thigh: {value: 0.1846391, unit: 'kg m^2', source: '[WIN/DER] thigh radius of gyration 0.323 L about the centre of mass; spec sec. 3'}
  m_shank: {value: 4.2315, unit: 'kg', source: '[WIN/DER] shank mass 0.0465 M; [WIN] Winter Table 4.1 fraction for M = 91 kg, H = 1.8 m (K16 sec. 7.3 ''anthropometric data from [147]''; spec gait.md sec. 3)'}
  L_shank: {value: 0.4428, unit: 'm', source: '[WIN/DER] shank length 0.246 H; spec sec. 3'}
  com_shank: {value: 0.1917324, unit: 'm', source: '[WIN/DER] shank centre of mass 0.433 L from the proximal joint; spec sec. 3'}
  I_shank: {value: 0.07567, unit: 'kg m^2', source: '[WIN/DER] shank radius of gyration 0.302 L about the centre of mass; spec sec. 3'}
  m_foot: {value: 1.3195, unit: 'kg', source: '[WIN/DER] foot mass 0.0145 M; [WIN] Winter Table 4.1 fraction for M = 91 kg, H = 1.8 m (K16 sec. 7.3 ''anthropometric data from [147]''; spec gait.md sec. 3)'}
  L_foot: {value: 0.2736, unit: 'm', source: '[WIN/DER] foot length 0.152 H; spec sec. 3'}
  com_foot: {value: 0.1368, unit: 'm', source: '[WIN/DER] foot centre of mass 0.5 L from the proximal joint; spec sec. 3'}
  I_foot: {value: 0.0222858, unit: 'kg m^2', source: '[WIN/DER] foot radius of gyration 0.475 L about the centre of mass; spec sec. 3'}
  heel_m: {value: 0.0, unit: 'm', source: 'assumed: heel contact at the ankle point, ankle at sole level (spec sec. 2, 3 [ASSUMED]; K16 says only ''heel and toe'')'}
  step_length: {value: 0.8046, unit: 'm', source: '[K16 eq. 7.7 L1915, from Murray 1964 [105]] step length 0.447 H'}
  k_ground: {value: 89271.0, unit: 'N/m', source: '[GEY/DER] body weight / 0.01 m = 91 kg 9.81 m/s^2 / 0.01 m (Geyer''s nms_model_MechInit.m; spec sec. 6)'}
  v_ground_max: {value: 0.03, unit: 'm/s', source: '[GEY] Geyer''s v_y,max (spec sec. 6)'}
  mu_ground: {value: 0.8, unit: '1', source: '[GEY] Geyer''s sliding coefficient; K16 Fig. 7.2 Coulomb friction (spec sec. 6)'}
  phi0_h: {value: 0.0, unit: 'rad', source: 'assumed: d1 = 0 and d2 copied from the knee (spec sec. 7 [ASSUMED]); hip row substitutes Popovic 1999 [110] (paywalled)'}
  d1_h: {value: 0.0, unit: 'N m/rad', source: 'assumed: d1 = 0 and d2 copied from the knee (spec sec. 7 [ASSUMED]); hip row substitutes Popovic 1999 [110] (paywalled)'}
  d2_h: {value: 0.6, unit: 'N m s/rad', source: 'assumed: d1 = 0 and d2 copied from the knee (spec sec. 7 [ASSUMED]); hip row substitutes Popovic 1999 [110] (paywalled)'}
  d3_h: {value: 0.000262, unit: 'N m', source: 'assumed: substitute for Popovic 1999 [110] (paywalled); value [AP/DER] Anderson & Pandy hip exponentials converted (3dpredictsim PassiveMomentsData.m; spec sec. 7)'}
  d4_h: {value: 5.05, unit: '1/rad', source: 'assumed: substitute for Popovic 1999 [110] (paywalled); value [AP/DER] Anderson & Pandy hip exponentials converted (3dpredictsim PassiveMomentsData.m; spec sec. 7)'}
  d5_h: {value: 3.51e-07, unit: 'N m', source: 'assumed: substitute for Popovic 1999 [110] (paywalled); value [AP/DER] Anderson & Pandy hip exponentials converted (3dpredictsim PassiveMomentsData.m; spec sec. 7)'}
  d6_h: {value: -21.88, unit: '1/rad', source: 'assumed: substitute for Popovic 1999 [110] (paywalled); value [AP/DER] Anderson & Pandy hip exponentials converted (3dpredictsim PassiveMomentsData.m; spec sec. 7)'}
  phi0_k: {value: 0.0, unit: 'rad', source: 'assumed: substitute for the SCI knee row; value [AP/DER] Anderson & Pandy knee exponentials converted (spec sec. 7 ''knee (AP, for comparison)'')'}
  d1_k: {value: 0.0, unit: 'N m/rad', source: 'assumed: substitute for the SCI knee row; value [AP/DER] Anderson & Pandy knee exponentials converted (spec sec. 7 ''knee (AP, for comparison)'')'}
  d2_k: {value: 0.1, unit: 'N m s/rad', source: 'assumed: substitute for the SCI knee row; value [AP/DER] Anderson & Pandy knee exponentials converted (spec sec. 7 ''knee (AP, for comparison)'')'}
  d3_k: {value: 1.71e-11, unit: 'N m', source: 'assumed: substitute for the SCI knee row; value [AP/DER] Anderson & Pandy knee exponentials converted (spec sec. 7 ''knee (AP, for comparison)'')'}
  d4_k: {value: 11.33, unit: '1/rad', source: 'assumed: substitute for the SCI knee row; value [AP/DER] Anderson & Pandy knee exponentials converted (spec sec. 7 ''knee (AP, for comparison)'')'}
  d5_k: {value: 0.0739, unit: 'N m', source: 'assumed: substitute for the SCI knee row; value [AP/DER] Anderson & Pandy knee exponentials converted (spec sec. 7 ''knee (AP, for comparison)'')'}
  d6_k: {value: -33.94, unit: '1/rad', source: 'assumed: substitute for the SCI knee row; value [AP/DER] Anderson & Pandy knee exponentials converted (spec sec. 7 ''knee (AP, for comparison)'')'}
  phi0_a: {value: 0.0, unit: 'rad', source: 'assumed: d1 = 0, d2 copied from the knee (spec sec. 7 [ASSUMED]); ankle row substitutes Anderson & Pandy 2001 [5] (paywalled)'}
  d1_a: {value: 0.0, unit: 'N m/rad', source: 'assumed: d1 = 0, d2 copied from the knee (spec sec. 7 [ASSUMED]); ankle row substitutes Anderson & Pandy 2001 [5] (paywalled)'}
  d2_a: {value: 0.6, unit: 'N m s/rad', source: 'assumed: d1 = 0, d2 copied from the knee (spec sec. 7 [ASSUMED]); ankle row substitutes Anderson & Pandy 2001 [5] (paywalled)'}
  d3_a: {value: 5.03e-09, unit: 'N m', source: 'assumed: substitute for Anderson & Pandy 2001 [5] (paywalled); value [AP/DER] the 3dpredictsim ankle exponentials converted, dorsiflexion positive (spec sec. 7)'}
  d4_a: {value: 38.11, unit: '1/rad', source: 'assumed: substitute for Anderson & Pandy 2001 [5] (paywalled); value [AP/DER] the 3dpredictsim ankle exponentials converted, dorsiflexion positive (spec sec. 7)'}
  d5_a: {value: 2.29e-05, unit: 'N m', source: 'assumed: substitute for Anderson & Pandy 2001 [5] (paywalled); value [AP/DER] the 3dpredictsim ankle exponentials converted, dorsiflexion positive (spec sec. 7)'}
  d6_a: {value: -12.12, unit: '1/rad', source: 'assumed: substitute for Anderson & Pandy 2001 [5] (paywalled); value [AP/DER] the 3dpredictsim ankle exponentials converted, dorsiflexion positive (spec sec. 7)'}
  c0_hf: {value: 40.0, unit: 'N m', source: 'assumed: peak 40 N m at phi_h = 0, half-width 1.6 rad (spec sec. 8.2 [ASSUMED]; Popovic 1999 [110] paywalled)'}
  c1_hf: {value: 0.0, unit: 'N m/rad', source: 'assumed: peak 40 N m at phi_h = 0, half-width 1.6 rad (spec sec. 8.2 [ASSUMED]; Popovic 1999 [110] paywalled)'}
  c2_hf: {value: -15.63, unit: 'N m/rad^2', source: 'assumed: peak 40 N m at phi_h = 0, half-width 1.6 rad (spec sec. 8.2 [ASSUMED]; Popovic 1999 [110] paywalled)'}
  c3_hf: {value: 0.3, unit: 's/rad', source: 'assumed: the quadriceps'' c3 of K16 Table 6.1 (spec sec. 8.2 [ASSUMED])'}
  c4_hf: {value: 1.5, unit: '1', source: 'assumed: eccentric cap (spec sec. 8.2 [ASSUMED]; K16 prints the form, not the value)'}
  c0_he: {value: 36.56, unit: 'N m', source: 'assumed: peak 60 N m at phi_h = 1.0 rad, half-width 1.6 rad (spec sec. 8.2 [ASSUMED]; [110] paywalled)'}
  c1_he: {value: 46.88, unit: 'N m/rad', source: 'assumed: peak 60 N m at phi_h = 1.0 rad, half-width 1.6 rad (spec sec. 8.2 [ASSUMED]; [110] paywalled)'}
  c2_he: {value: -23.44, unit: 'N m/rad^2', source: 'assumed: peak 60 N m at phi_h = 1.0 rad, half-width 1.6 rad (spec sec. 8.2 [ASSUMED]; [110] paywalled)'}
  c3_he: {value: 0.3, unit: 's/rad', source: 'assumed: the quadriceps'' c3 of K16 Table 6.1 (spec sec. 8.2 [ASSUMED])'}
  c4_he: {value: 1.5, unit: '1', source: 'assumed: eccentric cap (spec sec. 8.2 [ASSUMED]; K16 prints the form, not the value)'}
  c0_kf: {value: 35.56, unit: 'N m', source: 'assumed: hamstrings peak 40 N m at phi_k = 0.5 rad, half-width 1.5 rad (spec sec. 8.2 [ASSUMED]; [110] paywalled)'}
  c1_kf: {value: 17.78, unit: 'N m/rad', source: 'assumed: hamstrings peak 40 N m at phi_k = 0.5 rad, half-width 1.5 rad (spec sec. 8.2 [ASSUMED]; [110] paywalled)'}
  c2_kf: {value: -17.78, unit: 'N m/rad^2', source: 'assumed: hamstrings peak 40 N m at phi_k = 0.5 rad, half-width 1.5 rad (spec sec. 8.2 [ASSUMED]; [110] paywalled)'}
  c3_kf: {value: 0.3, unit: 's/rad', source: 'assumed: the quadriceps'' c3 of K16 Table 6.1 (spec sec. 8.2 [ASSUMED])'}
  c4_kf: {value: 1.5, unit: '1', source: 'assumed: eccentric cap (spec sec. 8.2 [ASSUMED]; K16 prints the form, not the value)'}
  c0_ke: {value: 43.2, unit: 'N m', source: '[K16 Table 6.1, from Popovic 1999 [110]] quadriceps of the SCI subject (52 kg), unscaled as K16 (spec sec. 8.2)'}
  c1_ke: {value: 282.0, unit: 'N m/rad', source: '[K16 Table 6.1, from Popovic 1999 [110]] quadriceps of the SCI subject (52 kg), unscaled as K16 (spec sec. 8.2)'}
  c2_ke: {value: -98.6, unit: 'N m/rad^2', source: '[K16 Table 6.1, from Popovic 1999 [110]] quadriceps of the SCI subject (52 kg), unscaled as K16 (spec sec. 8.2)'}
  c3_ke: {value: 0.3, unit: 's/rad', source: '[K16 Table 6.1] quadriceps torque-velocity slope'}
  c4_ke: {value: 1.5, unit: '1', source: 'assumed: eccentric cap (spec sec. 8.2 [ASSUMED]; K16 prints the form, not the value)'}
  c0_af: {value: 18.75, unit: 'N m', source: 'assumed: dorsiflexors peak 20 N m at phi_a = -0.2 rad, half-width 0.8 rad (spec sec. 8.2 [ASSUMED]; Anderson & Pandy [5] paywalled)'}
  c1_af: {value: -12.5, unit: 'N m/rad', source: 'assumed: dorsiflexors peak 20 N m at phi_a = -0.2 rad, half-width 0.8 rad (spec sec. 8.2 [ASSUMED]; Anderson & Pandy [5] paywalled)'}
  c2_af: {value: -31.25, unit: 'N m/rad^2', source: 'assumed: dorsiflexors peak 20 N m at phi_a = -0.2 rad, half-width 0.8 rad (spec sec. 8.2 [ASSUMED]; Anderson & Pandy [5] paywalled)'}
  c3_af: {value: 0.3, unit: 's/rad', source: 'assumed: the quadriceps'' c3 of K16 Table 6.1 (spec sec. 8.2 [ASSUMED])'}
  c4_af: {value: 1.5, unit: '1', source: 'assumed: eccentric cap (spec sec. 8.2 [ASSUMED]; K16 prints the form, not the value)'}
  c0_ae: {value: 56.25, unit: 'N m', source: 'assumed: plantarflexors peak 60 N m at phi_a = +0.2 rad, half-width 0.8 rad (spec sec. 8.2 [ASSUMED]; [5] paywalled)'}
  c1_ae: {value: 37.5, unit: 'N m/rad', source: 'assumed: plantarflexors peak 60 N m at phi_a = +0.2 rad, half-width 0.8 rad (spec sec. 8.2 [ASSUMED]; [5] paywalled)'}
  c2_ae: {value: -93.75, unit: 'N m/rad^2', source: 'assumed: plantarflexors peak 60 N m at phi_a = +0.2 rad, half-width 0.8 rad (spec sec. 8.2 [ASSUMED]; [5] paywalled)'}
  c3_ae: {value: 0.3, unit: 's/rad', source: 'assumed: the quadriceps'' c3 of K16 Table 6.1 (spec sec. 8.2 [ASSUMED])'}
  c4_ae: {value: 1.5, unit: '1', source: 'assumed: eccentric cap (spec sec. 8.2 [ASSUMED]; K16 prints the form, not the value)'}
  T_f_hf: {value: 2.9, unit: 's', source: '[K16 Table 5.1, from Riener et al. 1996 [117]] average of five paraplegics; the same set for all six groups (K16 L1915); per-group differences assumed none'}
  T_r_hf: {value: 28.5, unit: 's', source: '[K16 Table 5.1, from [117]] (Table 6.1 prints 30 s)'}
  mu_min_hf: {value: 0.1, unit: '1', source: '[K16 Table 5.1, from [117]] (Table 6.1 prints 0; eq. 7.5 needs mu_min in (0, 1))'}
  T_f_he: {value: 2.9, unit: 's', source: '[K16 Table 5.1, from Riener et al. 1996 [117]] average of five paraplegics; the same set for all six groups (K16 L1915); per-group differences assumed none'}
  T_r_he: {value: 28.5, unit: 's', source: '[K16 Table 5.1, from [117]] (Table 6.1 prints 30 s)'}
  mu_min_he: {value: 0.1, unit: '1', source: '[K16 Table 5.1, from [117]] (Table 6.1 prints 0; eq. 7.5 needs mu_min in (0, 1))'}
  T_f_kf: {value: 2.9, unit: 's', source: '[K16 Table 5.1, from Riener et al. 1996 [117]] average of five paraplegics; the same set for all six groups (K16 L1915); per-group differences assumed none'}
  T_r_kf: {value: 28.5, unit: 's', source: '[K16 Table 5.1, from [117]] (Table 6.1 prints 30 s)'}
  mu_min_kf: {value: 0.1, unit: '1', source: '[K16 Table 5.1, from [117]] (Table 6.1 prints 0; eq. 7.5 needs mu_min in (0, 1))'}
  T_f_ke: {value: 2.9, unit: 's', source: '[K16 Table 5.1, from Riener et al. 1996 [117]] average of five paraplegics; the same set for all six groups (K16 L1915); per-group differences assumed none'}
  T_r_ke: {value: 28.5, unit: 's', source: '[K16 Table 5.1, from [117]] (Table 6.1 prints 30 s)'}
  mu_min_ke: {value: 0.1, unit: '1', source: '[K16 Table 5.1, from [117]] (Table 6.1 prints 0; eq. 7.5 needs mu_min in (0, 1))'}
  T_f_af: {value: 2.9, unit: 's', source: '[K16 Table 5.1, from Riener et al. 1996 [117]] average of five paraplegics; the same set for all six groups (K16 L1915); per-group differences assumed none'}
  T_r_af: {value: 28.5, unit: 's', source: '[K16 Table 5.1, from [117]] (Table 6.1 prints 30 s)'}
  mu_min_af: {value: 0.1, unit: '1', source: '[K16 Table 5.1, from [117]] (Table 6.1 prints 0; eq. 7.5 needs mu_min in (0, 1))'}
  T_f_ae: {value: 2.9, unit: 's', source: '[K16 Table 5.1, from Riener et al. 1996 [117]] average of five paraplegics; the same set for all six groups (K16 L1915); per-group differences assumed none'}
  T_r_ae: {value: 28.5, unit: 's', source: '[K16 Table 5.1, from [117]] (Table 6.1 prints 30 s)'}
  mu_min_ae: {value: 0.1, unit: '1', source: '[K16 Table 5.1, from [117]] (Table 6.1 prints 0; eq. 7.5 needs mu_min in (0, 1))'}
  I_t: {value: 100.0, unit: 'mA', source: '[K16 L1955] threshold current assumed by K16 for the power estimate'}
  I_s: {value: 300.0, unit: 'mA', source: '[K16 L1955, Parastep [76]] saturation = the Parastep''s maximum amplitude'}
  R_s: {value: 1000.0, unit: 'ohm', source: '[K16 L1955, from Reilly [115]] 60-80 kOhm cm^2 over an 80 cm^2 pad, over-approximated to 1 kOhm'}
