# Five-link planar walker RABBIT (Chevallereau et al. 2003), the N = 5 walker of spec gait.md A.2.
id: chevallereau2003/walker5
plant: biped5
muscle_form: gaussian
description: Five-link biped RABBIT (torso, two femurs, two tibias, point feet) with hip and knee FES groups and a motor per actuated joint (seed 002 ch. 4.4 walks five links).
assumptions:
  - Rotor inertia and gear ratio of RABBIT (3.32e-4 kg m^2, 50) are not modelled; the FES and motor torques act on the joints directly.
  - Muscle groups as for grizzle2001/walker3 (seed 000 Table 5.1 shape, assumed c1, c2); knee groups likewise assumed.
  - Fatigue is the seed 002 Table 5 able-bodied mean (quadriceps), the same for every group; mu_min from seed 000 Table 5.1.
  - No passive joint moments (eq. 2.2 has no numbers in seed 002).
parameters:
  n_links: {value: 5, unit: '1', source: "seed 002 ch. 4.4 (N = 5 walking simulation)"}
  torso_mass_kg: {value: 12.0, unit: 'kg', source: "[RAB] RabbitParam.m (Chevallereau et al. 2003; spec gait.md A.2)"}
  torso_length_m: {value: 0.63, unit: 'm', source: "[RAB] RabbitParam.m (Chevallereau et al. 2003; spec gait.md A.2)"}
  torso_com_m: {value: 0.24, unit: 'm', source: "[RAB] RabbitParam.m (Chevallereau et al. 2003; spec gait.md A.2): from the hip"}
  torso_inertia_kgm2: {value: 1.33, unit: 'kg m^2', source: "[RAB] RabbitParam.m (Chevallereau et al. 2003; spec gait.md A.2): about the COM"}
  thigh_mass_kg: {value: 6.8, unit: 'kg', source: "[RAB] RabbitParam.m (Chevallereau et al. 2003; spec gait.md A.2): femur"}
  thigh_length_m: {value: 0.4, unit: 'm', source: "[RAB] RabbitParam.m (Chevallereau et al. 2003; spec gait.md A.2): femur"}
  thigh_com_m: {value: 0.11, unit: 'm', source: "[RAB] RabbitParam.m (Chevallereau et al. 2003; spec gait.md A.2): femur COM from the hip"}
  thigh_inertia_kgm2: {value: 0.47, unit: 'kg m^2', source: "[RAB] RabbitParam.m (Chevallereau et al. 2003; spec gait.md A.2): femur about the COM"}
  shank_mass_kg: {value: 3.2, unit: 'kg', source: "[RAB] RabbitParam.m (Chevallereau et al. 2003; spec gait.md A.2): tibia"}
  shank_length_m: {value: 0.4, unit: 'm', source: "[RAB] RabbitParam.m (Chevallereau et al. 2003; spec gait.md A.2): tibia"}
  shank_com_m: {value: 0.24, unit: 'm', source: "[RAB] RabbitParam.m (Chevallereau et al. 2003; spec gait.md A.2): tibia COM from the knee"}
  shank_inertia_kgm2: {value: 0.2, unit: 'kg m^2', source: "[RAB] RabbitParam.m (Chevallereau et al. 2003; spec gait.md A.2): tibia about the COM"}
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
