id: example/elbow-small
plant: elbow
muscle_form: constant
description: A second illustrative forearm, lighter and weaker (not from the dissertations).
assumptions:
  - Every value is a round illustrative number in the range of adult forearm anthropometry; none is measured.
parameters:
  J: {value: 0.05, unit: kg m^2, source: "assumed: forearm + hand about the elbow"}
  mgl: {value: 1.8, unit: N m, source: "assumed: 1.3 kg at 0.14 m"}
  b: {value: 0.3, unit: N m s/rad, source: assumed}
  k_p: {value: 1.0, unit: N m/rad, source: assumed}
  theta_p: {value: 0.35, unit: rad, source: assumed}
  g_m: {value: 3.2, unit: N m, source: "assumed: electrically stimulated elbow flexors"}
  T_a: {value: 0.1, unit: s, source: "assumed, the order of seed 000 Table 2.1"}
  T_f: {value: 30.0, unit: s, source: assumed}
  T_r: {value: 60.0, unit: s, source: assumed}
  mu_min: {value: 0.2, unit: "1", source: assumed}
