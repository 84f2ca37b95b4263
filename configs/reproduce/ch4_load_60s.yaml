# Reproduction of seed 000 ch. 4.3, Fig. 4.5: one minute holding 40 deg with a 15 lb weight, NMPC vs PID.
# The text says the mass and inertia parameters of the NMPC's model were adjusted to the weight; the
# harness's model factory does not know a task's load, so each subject's NMPC also runs with a model
# that includes it: configs/reproduce/subjects/P<k>+load.yaml (the task's 6.80 kg at the assumed 0.40 m
# added to J and m g l_c; tests/test_reproduction.py checks them). PID gains: baselines/pid.py defaults.
name: ch4_load_60s
description: >
  Ch. 4.3: step to 40 deg at 5 s with a 6.80 kg weight 0.40 m from the knee, 60 s, FES only, on
  P1-P3 with fatiguing plants; NMPC with the loaded model (as in the text) and with the unloaded
  plant model, and PID.
seeds: [0]
sweeps:
  - name: P1
    envs: fes_gym/KneeFES-v0
    subjects: kirsch2016/P1
    tasks: ch4_load_60s
    model_subjects: [configs/reproduce/subjects/P1+load.yaml, same]
    policies: [{name: nmpc, label: NMPC}, {name: pid, label: PID}]
  - name: P2
    envs: fes_gym/KneeFES-v0
    subjects: kirsch2016/P2
    tasks: ch4_load_60s
    model_subjects: [configs/reproduce/subjects/P2+load.yaml, same]
    policies: [{name: nmpc, label: NMPC}, {name: pid, label: PID}]
  - name: P3
    envs: fes_gym/KneeFES-v0
    subjects: kirsch2016/P3
    tasks: ch4_load_60s
    model_subjects: [configs/reproduce/subjects/P3+load.yaml, same]
    policies: [{name: nmpc, label: NMPC}, {name: pid, label: PID}]

paper:
  title: "Ch. 4.3: loaded one-minute regulation, NMPC vs PID (Fig. 4.5)"
  source: seed 000 ch. 4.3, Fig. 4.5 and its text
  kind: experiment
  order: 6
  summary: >
    One participant (not named) on two days, one controller per day (experiments). The printed
    numbers belong to that one person, so they are compared with our mean over P1-P3 and shown
    beside each subject. The text's SS window is not stated (10-60 s assumed, as the task's); the
    lever arm of the 15 lb weight is not stated (0.40 m assumed by the task).
  notes:
    - >
      Exact-model simulation against an experiment on one person (spec section 6): our PID sees no
      noise or tremor and its integrator compensates the modelled fatigue almost perfectly until
      the stimulation saturates.
    - >
      The lever arm of the weight (0.40 m, assumed) sets the extra holding torque (6.80 kg x 9.81 x
      0.40 m x sin(theta + theta_eq), about 24 N m at 40 deg on P1, nearly doubling the unloaded 28 N m);
      a shorter arm would make the task easier for both controllers.
  rows:
    - id: nmpc_ss
      quantity: SS-RMS error 10-60 s (deg)
      sweeps: [P1, P2, P3]
      policy: NMPC
      model_subject: [configs/reproduce/subjects/P1+load.yaml, configs/reproduce/subjects/P2+load.yaml,
                      configs/reproduce/subjects/P3+load.yaml]
      metric: ss_rmse_deg
      paper: 6.17
      ref: Fig. 4.5(b) text
      note: >
        Same mechanism as in the text: the NMPC's time-invariant model (mu = 1) and no integral action,
        so as fatigue sets in the leg sags further below 40 deg. With the assumed lever arm the loaded
        hold at 40 deg needs a rested-muscle stimulation of 0.52 (P1), 0.61 (P2) and 0.94 (P3) of full
        (KneePlant.equilibrium_input of the loaded models), against 0.28-0.46 unloaded: P3 has no
        reserve at all and P2 fatigues fastest (T_f = 19.7 s), so only P1 is comparable with the
        text's one participant, and its sag grows from the start of the hold rather than "around 30 s".
    - quantity: SS-RMS error 10-60 s (deg), model without the load
      sweeps: [P1, P2, P3]
      policy: NMPC
      metric: ss_rmse_deg
      note: >
        No printed value: the text's NMPC knew the weight. Without it the model's u_des holds the
        unloaded leg only, so the error is far larger: the load is a model error the NMPC cannot
        correct without integral action.
    - id: pid_ss
      quantity: SS-RMS error 10-60 s (deg)
      sweeps: [P1, P2, P3]
      policy: PID
      metric: ss_rmse_deg
      paper: 3.70
      ref: Fig. 4.5(b) text
      note: >
        On P1 the integrator raises the current as the muscle fatigues and holds the reference almost
        exactly (it reaches full stimulation only at the end of the minute); on P2 and P3 the
        stimulation saturates early in the hold (see the NMPC row for why) and the leg sags like the
        NMPC's.
    - quantity: NMPC / PID SS-RMS error
      ratio: [nmpc_ss, pid_ss]
      paper: 1.67
      ref: ratio of the two printed values
      acceptance: {op: ">", value: 1}
      note: >
        PID tracks better than NMPC on every subject, as in the text. On P1 the ratio is large because
        PID's simulated error is nearly zero; on P2 and P3 both saturate and the ratio is near 1.
    - quantity: RMS stimulation current (mA)
      sweeps: [P1, P2, P3]
      policy: NMPC
      model_subject: [configs/reproduce/subjects/P1+load.yaml, configs/reproduce/subjects/P2+load.yaml,
                      configs/reproduce/subjects/P3+load.yaml]
      metric: stim_rms_mA
      paper: 51
      ref: Fig. 4.5 text
      note: >
        NMPC raises its stimulation only as far as the growing error is worth in its cost, PID until the
        error is gone or the stimulation saturates. Both use more current than in the text because,
        with the assumed lever arm, the loaded hold needs more stimulation (row 1) and our currents
        follow each subject's Table 2.1 threshold and saturation.
    - quantity: RMS stimulation current (mA)
      sweeps: [P1, P2, P3]
      policy: PID
      metric: stim_rms_mA
      paper: 55
      ref: Fig. 4.5 text
      note: PID uses more current than NMPC, as in the text ("by increasing the current amplitude as fatigue occurred").
    - id: nmpc_mu
      quantity: fatigue mu at 60 s
      sweeps: [P1, P2, P3]
      policy: NMPC
      model_subject: [configs/reproduce/subjects/P1+load.yaml, configs/reproduce/subjects/P2+load.yaml,
                      configs/reproduce/subjects/P3+load.yaml]
      metric: final_fatigue
      note: Not measured in the text (it measures the torque integral of a 30 s isometric test after the trial).
    - id: pid_mu
      quantity: fatigue mu at 60 s
      sweeps: [P1, P2, P3]
      policy: PID
      metric: final_fatigue
      note: Not measured in the text.
    - quantity: fatigue capacity after the trial, NMPC / PID
      ratio: [nmpc_mu, pid_mu]
      paper: 1.345
      approx: true
      ref: "Fig. 4.5(c) text: normalized torque-time integral 19.1 s (NMPC) / 14.2 s (PID)"
      acceptance: {op: ">", value: 1}
      note: >
        PID fatigues the muscle more than NMPC, as in the text. Our measure is the ratio of the
        fatigue states at the end of the trial; the text's is the ratio of the normalized torque
        integrals of a 30 s isometric contraction after it (its second value is printed as "for the
        NMPC" too, a typo for PID), a related but not equal quantity.
