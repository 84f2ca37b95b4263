# Parameter mismatch: each model-based controller on its own task with its model built from P1 while
# the plant is P2, next to the same run with the exact (P2) model. Plus the NMPC with a P3 model on the
# P1 plant, the case in which it never stimulates (see the row notes). The ch. 4 NMPC sweeps hold the
# plant's fatigue off so that the exact run is exact for its time-invariant model; the others fatigue.
# The NMPC, DCA and switching STSMC sweeps also run the offset-free variants (issue 11,
# `offset_free: true`: an augmented-state EKF of the unmodelled torque); POPULATION.md has them on
# the held-out populations.
name: mismatch
description: >
  Model-based controllers (NMPC, FC, DCA, switching STSMC, motor-only PD) with a P1 model on the P2
  plant against the exact P2 model; NMPC with a P3 model on the P1 plant.
seeds: [0]
sweeps:
  - name: nmpc
    envs: fes_gym/KneeFES-v0
    subjects: kirsch2016/P2
    tasks: ch4_step
    model_subjects: [same, kirsch2016/P1]
    policies: [{name: nmpc, label: NMPC}, {name: nmpc, config: {offset_free: true}, label: NMPC offset-free}]
    env_kwargs: {fatigue: false}
  - name: nmpc_p3_model_on_p1
    envs: fes_gym/KneeFES-v0
    subjects: kirsch2016/P1
    tasks: ch4_step
    model_subjects: [same, kirsch2016/P3]
    policies: [{name: nmpc, label: NMPC}, {name: nmpc, config: {offset_free: true}, label: NMPC offset-free}]
    env_kwargs: {fatigue: false}
  - name: fc
    envs: fes_gym/KneeFES-v0
    subjects: kirsch2016/P2
    tasks: ch3_sinusoid_120s
    model_subjects: [same, kirsch2016/P1]
    policies: [{name: fatigue_compensation_nn, config: {k_s: 0.07, alpha: 4, k: 3.33}, label: FC}]  # S2-RL
  - name: dca
    envs: fes_gym/KneeHybrid-v0
    subjects: kirsch2016/P2
    tasks: ch6_step
    model_subjects: [same, kirsch2016/P1]
    policies: [{name: dca, label: DCA}, {name: dca, config: {offset_free: true}, label: DCA offset-free}]
  - name: switching
    envs: fes_gym/KneeHybrid-v0
    subjects: kirsch2016/P2
    tasks: ch5_sinusoid
    model_subjects: [same, kirsch2016/P1]
    policies: [{name: switching_stsmc, label: switching STSMC},
               {name: switching_stsmc, config: {offset_free: true}, label: switching STSMC offset-free}]
  - name: motor_only
    envs: fes_gym/KneeHybrid-v0
    subjects: kirsch2016/P2
    tasks: ch6_step
    model_subjects: [same, kirsch2016/P1]
    policies: [{name: motor_only, label: motor-only PD}]

paper:
  title: "Parameter mismatch: P1 models on the P2 plant"
  source: none printed (the dissertation's experiments are the mismatch case, with models identified on the same people)
  kind: experiment
  order: 9
  summary: >
    No dissertation numbers: this section shows how much of each exact-model result survives a
    wrong model. The models differ in every Table 2.1 parameter (P1's theta_eq is 0.416 rad against
    P2's 0.309, its passive stiffness d1 0.86 against 9.0 N m, its muscle gain at 40 deg 99 against
    81 N m) and, for the fatiguing tasks, in the Table 3.1 fatigue constants. The offset-free rows
    are the same controllers with `offset_free: true` (not in the dissertation; its ch. 4.5 and 9
    name robust MPC as the remedy): an augmented-state EKF on the controller's own model estimates
    the torque the model leaves out from the measured angle and velocity and feeds it to the
    prediction and the target (baselines/nmpc.py), or to the feedback linearization
    (baselines/switching_stsmc.py, which also corrects its fatigue estimate).
  notes:
    - >
      None of the ch. 3-6 controllers has integral action or a disturbance estimate except the FC
      controller's adaptive NN and the super-twisting integral, so a model error becomes a steady
      offset for NMPC, DCA and the motor-only PD. The offset-free variants remove most of it; with
      the exact model their torque estimate stays at zero and they repeat the exact-model rows.
  rows:
    - quantity: SS-RMS 10-30 s (deg), ch4_step, no fatigue
      sweeps: nmpc
      policy: NMPC
      metric: ss_rmse_deg
      note: Exact model (as in ch4_step).
    - quantity: SS-RMS 10-30 s (deg), ch4_step, no fatigue
      sweeps: nmpc
      policy: NMPC
      model_subject: kirsch2016/P1
      metric: ss_rmse_deg
      note: >
        P1's model puts the 40 deg equilibrium at a different stimulation than P2 needs, and without
        integral action the NMPC settles where its model's u_des puts the leg.
    - quantity: SS-RMS 10-30 s (deg), ch4_step, no fatigue, offset-free
      sweeps: nmpc
      policy: NMPC offset-free
      model_subject: kirsch2016/P1
      metric: ss_rmse_deg
      note: >
        The estimated torque moves the target stimulation to where P2 holds 40 deg and corrects the
        prediction, so the offset goes.
    - quantity: RMS stimulation, NMPC on the P1 plant with its own model
      sweeps: nmpc_p3_model_on_p1
      policy: NMPC
      metric: stim_rms
      note: Exact model for reference.
    - id: p3_model_stim
      quantity: RMS stimulation, NMPC on the P1 plant with a P3 model
      sweeps: nmpc_p3_model_on_p1
      policy: NMPC
      model_subject: kirsch2016/P3
      metric: stim_rms
      note: >
        Zero: the P3 model never stimulates. This is the receding-horizon fixed point of a wrong
        model, not a fallback of the target (40 deg is feasible for P3, u_eq = 0.46). The P1 leg
        rests at theta = -18.5 deg (KneePlant.equilibrium_angle); in P3's coordinates (theta_eq 0.264
        against 0.416 rad) and with P3's passive torques that angle lies 20 deg below P3's own rest
        angle (+1.5 deg), so the model
        predicts that the leg rises by itself within the 0.5 s horizon. Stimulating now would add to
        that predicted rise, so the optimal plan (the exact optimum of an SQP solve as well as the
        gradient projection) keeps the first inputs at 0 and stimulates only late in the horizon. The
        plant does not move, the next measurement is the same, and the same plan is made again.
        Offset-free MPC (a disturbance torque estimated from the prediction error and added to the
        prediction model) breaks the fixed point: see the offset-free row below.
    - quantity: SS-RMS 10-30 s (deg), NMPC on the P1 plant with a P3 model
      sweeps: nmpc_p3_model_on_p1
      policy: NMPC
      model_subject: kirsch2016/P3
      metric: ss_rmse_deg
      note: The leg stays at its rest angle, far below the reference, for the whole run.
    - quantity: SS-RMS 10-30 s (deg), NMPC on the P1 plant with a P3 model, offset-free
      sweeps: nmpc_p3_model_on_p1
      policy: NMPC offset-free
      model_subject: kirsch2016/P3
      metric: ss_rmse_deg
      note: >
        The leg that does not rise as predicted moves the torque estimate within a few control
        periods; the prediction then no longer expects the rise, and the NMPC stimulates.
    - id: fc_exact
      quantity: RMS error 0-120 s (deg), ch3_sinusoid_120s
      sweeps: fc
      policy: FC
      metric: rmse_deg
      note: Exact model; the task is infeasible for P2 (velocity limit, see ch3_sinusoid_120s).
    - id: fc_p1
      quantity: RMS error 0-120 s (deg), ch3_sinusoid_120s
      sweeps: fc
      policy: FC
      model_subject: kirsch2016/P1
      metric: rmse_deg
      note: >
        The FC controller uses its model only for the observers' constants (T_a, T_f, T_r, mu_min) and
        the current range, and learns the rest online, so the mismatch changes little.
    - quantity: mismatched / exact RMS, FC
      ratio: [fc_p1, fc_exact]
      note: Close to 1.
    - id: dca_exact
      quantity: SS-RMS 5-60 s (deg), ch6_step
      sweeps: dca
      policy: DCA
      metric: ss_rmse_deg
      note: Exact model, P2 on the hybrid rig.
    - id: dca_p1
      quantity: SS-RMS 5-60 s (deg), ch6_step
      sweeps: dca
      policy: DCA
      model_subject: kirsch2016/P1
      metric: ss_rmse_deg
      note: >
        The error grows: the DCA has no integral action, so P1's holding torque and muscle gain in the
        model shift where the leg settles.
    - quantity: mismatched / exact SS-RMS, DCA
      ratio: [dca_p1, dca_exact]
      note: See the two rows above.
    - quantity: SS-RMS 5-60 s (deg), ch6_step, offset-free
      sweeps: dca
      policy: DCA offset-free
      model_subject: kirsch2016/P1
      metric: ss_rmse_deg
      note: >
        Far below the plain exact-model error: the offset-free target is computed at the estimated
        torque and fatigue (the motor makes up what the fatigued muscle lacks), which removes the
        model's offset and also the plain DCA's own, whose target assumes a rested muscle so that
        the optimizer trades tracking against the fatigue weight.
    - quantity: SS-RMS 5-60 s (deg), ch6_step, offset-free, exact model
      sweeps: dca
      policy: DCA offset-free
      metric: ss_rmse_deg
      note: The same with the exact model.
    - quantity: final fatigue, ch6_step
      sweeps: dca
      policy: DCA
      metric: final_fatigue
      note: Exact model, plain.
    - quantity: final fatigue, ch6_step, offset-free
      sweeps: dca
      policy: DCA offset-free
      model_subject: kirsch2016/P1
      metric: final_fatigue
      note: >
        Less fatigued than the plain exact-model DCA: P1's larger muscle gain in the model asks
        for less stimulation for the FES half of the holding torque, and the motor does the rest.
    - id: sw_exact
      quantity: SS-RMS 4-90 s (deg), ch5_sinusoid
      sweeps: switching
      policy: switching STSMC
      metric: ss_rmse_deg
      note: Exact model; the quadratic ch. 2 muscle form of P2 can reach zero gain, where the controller floors it.
    - id: sw_p1
      quantity: SS-RMS 4-90 s (deg), ch5_sinusoid
      sweeps: switching
      policy: switching STSMC
      model_subject: kirsch2016/P1
      metric: ss_rmse_deg
      note: >
        Feedback linearization cancels the model's gravity, passive and muscle torques; with P1's the
        residual is a large disturbance that the super-twisting gains of Table 5.2 (tuned for the SCI
        plant) only partly reject. The observer also runs on P1's slower fatigue (T_f = 43.3 s against
        P2's 19.7 s), so it hands over to the motor much later, by which time the P2 muscle is weaker
        than the controller believes.
    - quantity: switch times, exact model
      sweeps: switching
      policy: switching STSMC
      metric: switch_log
      note: >
        From the controller's observer. P2 recovers slowly (T_r = 126 s against 28.5 s for the ch. 5
        subject), so it does not return to FES within the 90 s.
    - quantity: switch times, P1 model
      sweeps: switching
      policy: switching STSMC
      model_subject: kirsch2016/P1
      metric: switch_log
      note: From the controller's observer, which runs on P1's constants.
    - quantity: mismatched / exact SS-RMS, switching STSMC
      ratio: [sw_p1, sw_exact]
      note: See the two rows above.
    - quantity: SS-RMS 4-90 s (deg), ch5_sinusoid, offset-free
      sweeps: switching
      policy: switching STSMC offset-free
      model_subject: kirsch2016/P1
      metric: ss_rmse_deg
      note: >
        The estimated torque completes the linearization, and the EKF's fatigue estimate, corrected
        by the measured motion, hands over to the motor before the P2 muscle fails.
    - quantity: switch times, P1 model, offset-free
      sweeps: switching
      policy: switching STSMC offset-free
      model_subject: kirsch2016/P1
      metric: switch_log
      note: Close to the exact model's switch time.
    - quantity: SS-RMS 5-60 s (deg), ch6_step
      sweeps: motor_only
      policy: motor-only PD
      metric: ss_rmse_deg
      note: Exact gravity and passive-torque feedforward.
    - quantity: SS-RMS 5-60 s (deg), ch6_step
      sweeps: motor_only
      policy: motor-only PD
      model_subject: kirsch2016/P1
      metric: ss_rmse_deg
      note: The feedforward holding torque is P1's, so the PD loop settles where its error term makes up the difference.
