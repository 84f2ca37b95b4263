# A human-scale three-link walker: seed 002's three-link topology with Winter's segments (91 kg, 1.80 m).
id: winter2009/walker3
plant: biped
muscle_form: gaussian
description: Three-link walker (torso = head-arms-trunk, two rigid legs with locked knees, point feet) with the segment data of a 91 kg, 1.80 m person from Winter's Table 4.1 as transcribed in spec gait.md sec. 3 and A.2; hip FES groups and hip motors as grizzle2001/walker3.
assumptions:
  - The feet (2 x 1.32 kg) are left out (point feet); modelled mass 88.4 kg.
  - Knees locked (the stance-leg row of spec gait.md sec. 3 for both legs).
  - Muscle groups and fatigue as grizzle2001/walker3 (assumed shapes, seed 002 Table 5 fatigue).
parameters:
  n_links: {value: 3, unit: '1', source: "assumed: the seed 002 three-link topology with human segments"}
  torso_mass_kg: {value: 61.698, unit: 'kg', source: "spec gait.md A.2 human-scale row ([WIN]): HAT 0.678 M"}
  torso_length_m: {value: 0.5184, unit: 'm', source: "spec gait.md A.2 human-scale row ([WIN]): L_HAT = 0.288 H"}
  torso_com_m: {value: 0.3245, unit: 'm', source: "spec gait.md A.2 human-scale row ([WIN]): COM 0.626 L_HAT above the hip"}
  torso_inertia_kgm2: {value: 4.0791, unit: 'kg m^2', source: "spec gait.md A.2 human-scale row ([WIN]): radius of gyration k = 0.496 L_HAT"}
  leg_mass_kg: {value: 13.332, unit: 'kg', source: "spec gait.md sec. 3 ([WIN] Winter 2009 Table 4.1 fractions, 91 kg, 1.80 m): rigid thigh+shank row (knee locked)"}
  leg_length_m: {value: 0.8838, unit: 'm', source: "spec gait.md sec. 3 ([WIN] Winter 2009 Table 4.1 fractions, 91 kg, 1.80 m): L_l = 0.491 H"}
  leg_com_m: {value: 0.3312, unit: 'm', source: "spec gait.md sec. 3 ([WIN] Winter 2009 Table 4.1 fractions, 91 kg, 1.80 m): 0.5526 m from the ankle, so 0.3312 m from the hip [DER]"}
  leg_inertia_kgm2: {value: 0.824, unit: 'kg m^2', source: "spec gait.md sec. 3 ([WIN] Winter 2009 Table 4.1 fractions, 91 kg, 1.80 m): I_COM of the rigid leg"}
  hip_mass_kg: {value: 0.0, unit: 'kg', source: "assumed: no separate hip mass (the HAT is the torso)"}
  gravity_mps2: {value: 9.81, unit: 'm/s^2', source: "assumed: standard gravity"}
  friction_coefficient: {value: 0.7, unit: '1', source: "assumed: static friction of the point foot (M20 prints none)"}
  hip_mass_kg: {value: 15.0, unit: 'kg', source: "[WGCCM] model_params_three_link.m (Grizzle, Abba, Plestan 2001; spec gait.md A.2): M_H"}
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
