# PPO learns the knee FES/motor allocation of the sit-to-stand (seed 002 ch. 5) in place of
# nnilc_mpc's fatigue-weighted MPC allocation (eqs. 5.20-5.22): nnilc_mpc's own top level (the NN
# iterative learning controller, agents/sit_to_stand_allocation.py) demands each leg's knee torque
# and drives the hip motors; the agent picks each leg's FES share, the allocator turns it into
# stimulation and knee-motor torque. Task sts_a (STS-A: 4 trials of 20 s, rise 10 s, 60 s rest),
# the protocol the harness evaluates (configs/learned/sts_allocation.yaml).
#
# Reward (env_kwargs.reward_weights; per 10 ms step r = -(w_t (e_knee^2 + e_hip^2) + w_s mean(u^2) +
# w_m P_motors / 100 W + w_f (1 - mean mu))), weights chosen from a sweep of CONSTANT shares on the
# training bases S1-S3 (LEARNED.md, "Reward") so that the best constant share is interior (0.75 on
# the mean, 0.75 on S1 and S2, 0.5 on S3) and away from the untrained policy's 0.5:
# motor_power 1: 1 per J of the four motors' electrical energy (falls with the share, flattening
# above 0.75). stimulation 0.04 per step per unit of mean(u^2): the FES effort, convex in the share
# and, as u = s U / (psi mu_hat), rising as the muscle fatigues, so the best share falls with the
# fatigue (as the MPC's). fatigue 0.05 per step per unit of lost capacity (1 - mu): its integral,
# which ends in the final fatigue. tracking 1.0 per rad^2 per step (the env's; the top level tracks:
# it does not depend on the share). handle 0. With fatigue 0.3 and no stimulation term (the first
# model) every constant share from 0.25 to 1 cost within 1.6 % on S1: the energy saved per unit of
# fatigue integral hardly changes with the share, so a linear trade-off of the two is flat.
# termination_penalty 2000 (about an episode's cost): a fall would otherwise save the rest of the
# episode's costs.
#
# Subjects: the training bases S1-S3 (molazadeh2020, the able-bodied participants), a new virtual
# subject every episode (SubjectSampler, the sit-to-stand spread of the muscles, fatigue and passive
# joints; the segments stay the bases': with their 5 % spread nnilc_mpc's own top level ended 6 of
# 8 first rises, the trunk falling back whatever the FES share); the in-training evaluation
# (best_model selection) runs on S1-S3 themselves; the test set heldout/STS-01..04
# (scripts/make_heldout_subjects.py, its own seed) is never trained or tuned on. The controller's
# model (twin, quadriceps gain, observers) is each episode's own subject, the condition nnilc_mpc
# runs in; with the nominal S1 model every S3 rise ended in its first trial (shares 0.25-1).
env_id: fes_gym/SitToStand-v0
algo: ppo
policy: MlpPolicy
n_timesteps: 64000
n_envs: 8
seed: 0
mode: allocation
allocation:
  shares: per_leg
  model_subject: null        # each episode's own subject, as nnilc_mpc (a nominal S1 model ends S3-like rises)
  top_level: {}              # nnilc_mpc's defaults
  initial_fatigue_estimate: 1.0
action_repeat: 10            # the agent decides at 10 Hz; the allocator runs at 100 Hz
termination_penalty: 2000.0
env_kwargs:
  task: sts_a
  reward_weights: {tracking: 1.0, stimulation: 0.04, motor_power: 1.0, fatigue: 0.05, handle: 0.0}
domain_randomization:
  subjects:                # the sampler's spread with the segments held at the bases' (as heldout/STS-*)
    bases: [molazadeh2020/S1, molazadeh2020/S2, molazadeh2020/S3]
    spread: {m_shank: 0.0, L_shank: 0.0, com_shank: 0.0, I_shank: 0.0, m_thigh: 0.0, L_thigh: 0.0, com_thigh: 0.0,
             I_thigh: 0.0, m_hat: 0.0, L_hat: 0.0, com_hat: 0.0, I_hat: 0.0}
  initial_fatigue: [0.8, 1.0]
normalize:
  norm_obs: true
  norm_reward: true
evaluation:
  freq: 32000
  subjects: [molazadeh2020/S1, molazadeh2020/S2, molazadeh2020/S3]
  initial_fatigue: 1.0
checkpoint_freq: 16000
torch_threads: 1
learning_rate: lin_5.0e-4
n_steps: 400                 # half an 80 s episode per sub-env per update
batch_size: 800
n_epochs: 10
gamma: 0.995                 # 20 s at 10 Hz: the quadriceps' fatigue time constant
gae_lambda: 0.95
clip_range: 0.2
ent_coef: 0.0
policy_kwargs:
  net_arch: [64, 64]
  activation_fn: tanh
  log_std_init: -1.0
