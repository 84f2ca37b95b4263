# SAC learns the FES/motor allocation on the ch. 6 SCI regulation (seed 000 ch. 6.3: step to
# theta = 40 deg at t = 2 s, held for 60 s). Same task, outer law, model and randomization as
# ppo_knee_hybrid_allocation.yaml (see there); only the learner differs.
#
# Reward and gamma: the same weights as ppo_knee_hybrid_allocation.yaml, for the reasons given
# there (battery cost 0.2 per J of motor energy; muscle cost 0.03 per step of lost capacity plus
# 0.5 u^2 as its immediate side; tracking 10 per rad^2; gamma 0.999 for the ~30 s fatigue recovery).
# Subjects: trained on the sampler only (sub-env j seeded seed + j); validation seed 20161; the
# test set heldout/SCI-01..08 (seed 602016) is never seen in training.
#
# Budget: < 30 min wall on 2 CPU cores, and this is at its edge. The shipped run
# (models/sac_knee_hybrid_allocation, train_info.json): 300,000 steps (50 episodes of 60 s over
# the 4 sub-envs), 1735 s in learn (incl. 7 held-out evaluations), 1752 s end to end,
# 173 steps/s, concurrently with the PPO run on a shared 2-core machine at load average 2.4-5.9
# (the author measured 310 steps/s at load 1.3, ~17 min). On a busier machine lower n_timesteps
# or gradient_steps.
env_id: fes_gym/KneeHybrid-v0
algo: sac
policy: MlpPolicy
n_timesteps: 300000
n_envs: 4
seed: 0
mode: allocation
allocation:
  outer_law: pd
  kp: 60.0
  kd: 6.0
  ki: 60.0
  integral_limit: 20.0
  model_subject: kirsch2016/SCI
  residual_torque: 0.0
  lag_compensation: invert
  initial_fatigue_estimate: 1.0
env_kwargs:
  task: ch6_step
  reward_weights: {tracking: 10.0, stimulation: 0.5, motor_power: 0.002, fatigue: 0.03}
domain_randomization:
  subjects:
    bases: [kirsch2016/SCI]
  initial_fatigue: [0.3, 1.0]
normalize:
  norm_obs: true
  norm_reward: true
evaluation:
  freq: 50000
  n_subjects: 4
  seed: 20161
  initial_fatigue: 1.0
checkpoint_freq: 100000
torch_threads: 1
# SAC hyperparameters (SB3 names).
learning_rate: 3.0e-4
buffer_size: 300000
learning_starts: 10000
batch_size: 256
tau: 0.005
gamma: 0.999
train_freq: 1
gradient_steps: 2
ent_coef: auto
policy_kwargs:
  net_arch: [64, 64]
