# Reproduction of seed 000 ch. 6.3: dynamic control allocation (DCA) between FES and a motor vs FES-only
# NMPC with fatigue in its model, SCI participant (Table 6.1), one minute at 40 deg.
name: ch6_step
description: >
  Ch. 6.3: step from 0 to 40 deg at 2 s, 60 s, SCI participant (kirsch2016/SCI); DCA on the hybrid rig
  (Q = diag(200, 20, 20, 50), R = diag(1, 20), 50/50 target) against FES-only NMPC with the fatigue
  state in its model (same Q, R = 20), both with exact model knowledge.
seeds: [0]
sweeps:
  - name: dca
    envs: fes_gym/KneeHybrid-v0
    subjects: kirsch2016/SCI
    tasks: ch6_step
    policies: [{name: dca, label: DCA}]
  - name: fes_only
    envs: fes_gym/KneeFES-v0
    subjects: kirsch2016/SCI
    tasks: ch6_step
    policies: [{name: nmpc, config: {fatigue_model: true}, label: FES-only NMPC}]

paper:
  title: "Ch. 6.3: DCA vs FES-only NMPC on the SCI participant (Figs. 6.2, 6.3)"
  source: seed 000 ch. 6.3-6.4 text, Figs. 6.2-6.3, Table 6.1
  kind: simulation
  order: 8
  summary: >
    Both sides are exact-model simulations (the text: "the dynamics used by the gradient projection
    algorithm were equivalent to the dynamics used by the model"), so this is the closest comparison
    of the reproduction.
  notes:
    - >
      (6.11) prints mu_des = 0, which would reward fatiguing the muscle; the printed linearization
      uses mu = 1 and both our controllers use mu_des = 1 (spec section 6). With mu_des = 1 and the
      weight 50 on mu the FES-only NMPC also spares the muscle: it lets the angle sag rather than
      stimulate into full fatigue, so its mu falls more slowly than the text's (which reaches about 0
      by 40 s) and its error is smaller. Checked outside these configs (baselines/nmpc.py has no
      option for mu_des, so its target was patched for the check): with mu_des = 0 the FES-only NMPC
      stimulates harder, its mu collapses within the first 20 s and its SS-RMS comes close to the
      text's 28.7 deg, but the DCA's mu then collapses too, against the text's "barely below 0.5".
      The text's two results thus fit different readings of (6.11); ours use mu_des = 1 for both.
    - >
      The printed linearization (6.12)-(6.13) does not follow from Table 6.1 (it appears evaluated at
      the FES-only equilibrium, with A23, A24 of flipped sign and a B31 without source; spec section 6);
      our terminal weight comes from the Jacobian at the 50/50 target, and the motor torque target is
      +10 N m, not the printed -10 N m.
  rows:
    - id: dca
      quantity: SS-RMS error 5-60 s (deg)
      sweeps: dca
      policy: DCA
      metric: ss_rmse_deg
      paper: 5.28
      ref: ch. 6.3 text, Fig. 6.2
      note: >
        Close to the text. The error comes from the trade in the cost: as the muscle fatigues, the DCA
        keeps the motor torque near its 10 N m target (R = 1 per (N m)^2 weighs a 1 N m deviation like
        4 deg of angle error under Q = 200 per rad^2) and lets the angle sag by a few degrees instead,
        while its muscle keeps about half its force.
    - id: fes_only
      quantity: SS-RMS error 5-60 s (deg)
      sweeps: fes_only
      policy: FES-only NMPC
      metric: ss_rmse_deg
      paper: 28.7
      ref: ch. 6.3 text, Fig. 6.3
      note: >
        Smaller than the text's: with mu_des = 1 (see the notes) our FES-only NMPC rations the
        stimulation as the muscle fatigues, so it loses the angle gradually instead of collapsing; the
        text's mu near 0 after 40 s leaves the leg hanging far below 40 deg.
    - quantity: FES-only / DCA SS-RMS error
      ratio: [fes_only, dca]
      paper: 5.44
      ref: ratio of the two printed values ("more than five times greater", ch. 6.4)
      acceptance: {op: ">=", value: 3}
      note: >
        The hybrid rig keeps the angle several times better than FES alone, as in the text; the ratio
        is smaller because our FES-only NMPC fails more gently (see its row).
    - quantity: lowest fatigue mu
      sweeps: dca
      policy: DCA
      metric: min_fatigue
      paper: 0.5
      approx: true
      ref: ch. 6.4 text ("barely dropped below 0.5"), Fig. 6.2
      note: Same order as the text; the DCA shares the holding torque with the motor.
    - quantity: fatigue mu at 60 s
      sweeps: fes_only
      policy: FES-only NMPC
      metric: final_fatigue
      paper: 0.0
      approx: true
      ref: ch. 6.4 text ("approximately reaches zero around 40 s"), Fig. 6.3
      note: Above the text's near zero, because our FES-only NMPC rations its stimulation (mu_des = 1, see the notes).
    - quantity: share of the delivered torque from FES
      sweeps: dca
      policy: DCA
      metric: fes_torque_share
      note: >
        Not printed. The target splits the holding torque 50/50 (6.11); the motor stays near its share
        while the FES torque falls with mu, so FES ends up delivering less than half.
    - quantity: median solve time per 10 ms step (ms)
      sweeps: dca
      policy: DCA
      metric: solve_ms_median
      note: Not printed for ch. 6 (ch. 4 reports 2.0 ms for the FES-only NMPC on the rig).
