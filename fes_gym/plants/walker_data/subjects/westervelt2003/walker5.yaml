# Five-link planar walker of Westervelt, Grizzle and Koditschek (2003): RABBIT's femurs and tibias with a heavier torso (spec gait.md A.2).
id: westervelt2003/walker5
plant: biped5
muscle_form: gaussian
description: Five-link biped (torso, two femurs, two tibias, point feet) with the parameters Westervelt, Grizzle and Koditschek (2003) used for RABBIT (20 kg torso, other inertias); hip and knee FES groups and a motor per actuated joint as chevallereau2003/walker5.
assumptions:
  - No rotor inertia or gear ratio; the FES and motor torques act on the joints directly.
  - Muscle groups, fatigue, friction and gravity as chevallereau2003/walker5 (assumed).
  - Fatigue is the seed 002 Table 5 able-bodied mean (quadriceps), the same for every group; mu_min from seed 000 Table 5.1.
  - No passive joint moments (eq. 2.2 has no numbers in seed 002).
parameters:
  n_links: {value: 5, unit: '1', source: "seed 002 ch. 4.4 (N = 5 walking simulation)"}
  torso_mass_kg: {value: 20.0, unit: 'kg', source: "[RAB] OptimTraj getPhysicalParameters.m (Westervelt-Grizzle-Koditschek 2003; spec gait.md A.2 Westervelt 2003 variant)"}
  torso_length_m: {value: 0.625, unit: 'm', source: "[RAB] OptimTraj getPhysicalParameters.m (Westervelt-Grizzle-Koditschek 2003; spec gait.md A.2 Westervelt 2003 variant)"}
  torso_com_m: {value: 0.2, unit: 'm', source: "[RAB] OptimTraj getPhysicalParameters.m (Westervelt-Grizzle-Koditschek 2003; spec gait.md A.2 Westervelt 2003 variant): from the hip"}
  torso_inertia_kgm2: {value: 2.22, unit: 'kg m^2', source: "[RAB] OptimTraj getPhysicalParameters.m (Westervelt-Grizzle-Koditschek 2003; spec gait.md A.2 Westervelt 2003 variant): about the COM"}
  thigh_mass_kg: {value: 6.8, unit: 'kg', source: "[RAB] OptimTraj getPhysicalParameters.m (Westervelt-Grizzle-Koditschek 2003; spec gait.md A.2 Westervelt 2003 variant): femur"}
  thigh_length_m: {value: 0.4, unit: 'm', source: "[RAB] OptimTraj getPhysicalParameters.m (Westervelt-Grizzle-Koditschek 2003; spec gait.md A.2 Westervelt 2003 variant): femur"}
  thigh_com_m: {value: 0.163, unit: 'm', source: "[RAB] OptimTraj getPhysicalParameters.m (Westervelt-Grizzle-Koditschek 2003; spec gait.md A.2 Westervelt 2003 variant): femur COM from the hip (c2 = l2 - 0.163 from the knee)"}
  thigh_inertia_kgm2: {value: 1.08, unit: 'kg m^2', source: "[RAB] OptimTraj getPhysicalParameters.m (Westervelt-Grizzle-Koditschek 2003; spec gait.md A.2 Westervelt 2003 variant): femur about the COM"}
  shank_mass_kg: {value: 3.2, unit: 'kg', source: "[RAB] OptimTraj getPhysicalParameters.m (Westervelt-Grizzle-Koditschek 2003; spec gait.md A.2 Westervelt 2003 variant): tibia"}
  shank_length_m: {value: 0.4, unit: 'm', source: "[RAB] OptimTraj getPhysicalParameters.m (Westervelt-Grizzle-Koditschek 2003; spec gait.md A.2 Westervelt 2003 variant): tibia"}
  shank_com_m: {value: 0.128, unit: 'm', source: "[RAB] OptimTraj getPhysicalParameters.m (Westervelt-Grizzle-Koditschek 2003; spec gait.md A.2 Westervelt 2003 variant): tibia COM from the knee (c1 = l1 - 0.128 from the foot)"}
  shank_inertia_kgm2: {value: 0.93, unit: 'kg m^2', source: "[RAB] OptimTraj getPhysicalParameters.m (Westervelt-Grizzle-Koditschek 2003; spec gait.md A.2 Westervelt 2003 variant): tibia about the COM"}
  hip_mass_kg: {value: 0.0, unit: 'kg', source: "assumed: RABBIT has no separate hip mass"}
  gravity_mps2: {value: 9.81, unit: 'm/s^2', source: "assumed: standard gravity"}
  friction_coefficient: {value: 0.7, unit: '1', source: "assumed: static friction of the point foot (M20 prints none)"}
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
  knee_flexor_c1: {value: 40.0, unit: 'N m', source: "assumed: peak torque of the knee flexors, order of spec gait.md sec. 8.2 knee rows (40-60 N m)"}
  knee_flexor_c2: {value: 0.5, unit: 'rad', source: "assumed: optimal anatomical angle (flexion positive; M20 requires c2 >= 0)"}
  knee_flexor_c3: {value: 0.82, unit: 'rad^2', source: "assumed: K16 Table 5.1 quadriceps template (M20 eqs. 2.6-2.7 print no numbers; spec gait.md A.1)"}
  knee_flexor_c4: {value: 0.587, unit: '1', source: "assumed: K16 Table 5.1 quadriceps template (M20 eqs. 2.6-2.7 print no numbers; spec gait.md A.1)"}
  knee_flexor_c5: {value: 1.105, unit: 's/rad', source: "assumed: K16 Table 5.1 quadriceps template (M20 eqs. 2.6-2.7 print no numbers; spec gait.md A.1)"}
  knee_extensor_c1: {value: 60.0, unit: 'N m', source: "assumed: peak torque of the knee extensors, order of spec gait.md sec. 8.2 knee rows (40-60 N m)"}
  knee_extensor_c2: {value: 0.8, unit: 'rad', source: "assumed: optimal anatomical angle (flexion positive; M20 requires c2 >= 0)"}
  knee_extensor_c3: {value: 0.82, unit: 'rad^2', source: "assumed: K16 Table 5.1 quadriceps template (M20 eqs. 2.6-2.7 print no numbers; spec gait.md A.1)"}
  knee_extensor_c4: {value: 0.587, unit: '1', source: "assumed: K16 Table 5.1 quadriceps template (M20 eqs. 2.6-2.7 print no numbers; spec gait.md A.1)"}
  knee_extensor_c5: {value: 1.105, unit: 's/rad', source: "assumed: K16 Table 5.1 quadriceps template (M20 eqs. 2.6-2.7 print no numbers; spec gait.md A.1)"}
  T_f: {value: 22.1, unit: 's', source: "seed 002 Table 5 (M20 L1344): mean T_f of S1-S3, both legs"}
  T_r: {value: 45.1, unit: 's', source: "seed 002 Table 5 (M20 L1345): mean T_r of S1-S3, both legs"}
  mu_min: {value: 0.1, unit: '1', source: "seed 000 Table 5.1 (K16): mu_min; M20 prints none for the walker"}
