# Three-link planar walker of Grizzle, Abba and Plestan (2001), used by Molazadeh (seed 002) ch. 2-3.
id: grizzle2001/walker3
plant: biped
muscle_form: gaussian
description: Three-link biped (two point-mass legs, hip mass, torso point mass) of Grizzle-Abba-Plestan 2001 as coded in the Westervelt et al. 2007 book software, with hip FES groups and hip motors (seed 002 ch. 2-3).
assumptions:
  - That seed 002 used the Grizzle-Abba-Plestan numbers is assumed (spec gait.md A.2) -- its Fig. 1 labels m, M_H, M_T match, but no values are printed.
  - Each of the two actuated joints (stance hip, swing hip) has one flexor and one extensor group with the seed 000 Table 5.1 quadriceps shape (c3, c4, c5) and an assumed peak torque c1 and optimal angle c2; seed 002 prints no muscle numbers.
  - Fatigue is the seed 002 Table 5 able-bodied mean (quadriceps), the same for every group; mu_min from seed 000 Table 5.1.
  - No passive joint moments (eq. 2.2 has no numbers in seed 002; the Grizzle model has none).
parameters:
  n_links: {value: 3, unit: '1', source: "seed 002 ch. 2.4 (N = 3)"}
  torso_mass_kg: {value: 10.0, unit: 'kg', source: "[WGCCM] model_params_three_link.m (Grizzle, Abba, Plestan 2001; spec gait.md A.2): M_T"}
  torso_length_m: {value: 0.5, unit: 'm', source: "[WGCCM] model_params_three_link.m (Grizzle, Abba, Plestan 2001; spec gait.md A.2): L (torso point mass at its end)"}
  torso_com_m: {value: 0.5, unit: 'm', source: "[WGCCM] model_params_three_link.m (Grizzle, Abba, Plestan 2001; spec gait.md A.2): M_T at L above the hip"}
  torso_inertia_kgm2: {value: 0.0, unit: 'kg m^2', source: "[WGCCM] model_params_three_link.m (Grizzle, Abba, Plestan 2001; spec gait.md A.2): point mass"}
  leg_mass_kg: {value: 5.0, unit: 'kg', source: "[WGCCM] model_params_three_link.m (Grizzle, Abba, Plestan 2001; spec gait.md A.2): m"}
  leg_length_m: {value: 1.0, unit: 'm', source: "[WGCCM] model_params_three_link.m (Grizzle, Abba, Plestan 2001; spec gait.md A.2): r"}
  leg_com_m: {value: 0.5, unit: 'm', source: "[WGCCM] model_params_three_link.m (Grizzle, Abba, Plestan 2001; spec gait.md A.2): m at r/2"}
  leg_inertia_kgm2: {value: 0.0, unit: 'kg m^2', source: "[WGCCM] model_params_three_link.m (Grizzle, Abba, Plestan 2001; spec gait.md A.2): point mass"}
  hip_mass_kg: {value: 15.0, unit: 'kg', source: "[WGCCM] model_params_three_link.m (Grizzle, Abba, Plestan 2001; spec gait.md A.2): M_H"}
  gravity_mps2: {value: 9.8, unit: 'm/s^2', source: "[WGCCM] model_params_three_link.m (Grizzle, Abba, Plestan 2001; spec gait.md A.2): g"}
  friction_coefficient: {value: 0.7, unit: '1', source: "assumed: static friction of the point foot (M20 prints none; the admissibility check of spec A.1 needs one)"}
  hip_flexor_c1: {value: 60.0, unit: 'N m', source: "assumed: peak torque of the hip flexors, order of spec gait.md sec. 8.2 hip rows (40-60 N m)"}
  hip_flexor_c2: {value: 0.3, unit: 'rad', source: "assumed: optimal anatomical angle (flexion positive; M20 requires c2 >= 0)"}
  hip_flexor_c3: {value: 0.82, unit: 'rad^2', source: "assumed: K16 Table 5.1 quadriceps template (M20 eqs. 2.6-2.7 print no numbers; spec gait.md A.1)"}
  hip_flexor_c4: {value: 0.587, unit: '1', source: "assumed: K16 Table 5.1 quadriceps template (M20 eqs. 2.6-2.7 print no numbers; spec gait.md A.1)"}
  hip_flexor_c5: {value: 1.105, unit: 's/rad', source: "assumed: K16 Table 5.1 quadriceps template (M20 eqs. 2.6-2.7 print no numbers; spec gait.md A.1)"}
  hip_extensor_c1: {value: 60.0, unit: 'N m', source: "assumed: peak torque of the hip extensors, order of spec gait.md sec. 8.2 hip rows (40-60 N m)"}
  hip_extensor_c2: {value: 0.8, unit: 'rad', source: "assumed: optimal anatomical angle (flexion positive; M20 requires c2 >= 0)"}
  hip_extensor_c3: {value: 0.82, unit: 'rad^2', source: "assumed: K16 Table 5.1 quadriceps template (M20 eqs. 2.6-2.7 print no numbers; spec gait.md A.1)"}
  hip_extensor_c4: {value: 0.587, unit: '1', source: "assumed: K16 Table 5.1 quadriceps template (M20 eqs. 2.6-2.7 print no numbers; spec gait.md A.1)"}
  hip_extensor_c5: {value: 1.105, unit: 's/rad', source: "assumed: K16 Table 5.1 quadriceps template (M20 eqs. 2.6-2.7 print no numbers; spec gait.md A.1)"}
  T_f: {value: 22.1, unit: 's', source: "seed 002 Table 5 (M20 L1344): mean T_f of S1-S3, both legs"}
  T_r: {value: 45.1, unit: 's', source: "seed 002 Table 5 (M20 L1345): mean T_r of S1-S3, both legs"}
  mu_min: {value: 0.1, unit: '1', source: "seed 000 Table 5.1 (K16): mu_min; M20 prints none for the walker"}
