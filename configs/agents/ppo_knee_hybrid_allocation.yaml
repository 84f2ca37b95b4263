# PPO learns the FES/motor allocation on the ch. 6 SCI regulation (seed 000 ch. 6.3: step to
# theta = 40 deg at t = 2 s, held for 60 s). The agent only chooses the FES share of the torque
# that a PD + I outer law demands (agents/allocation.py); the muscle model and the fatigue
# observer are the nominal SCI subject's, while the plant is a new virtual SCI-like subject every
# episode (fes_gym.subjects.SubjectSampler around kirsch2016/SCI) with a random initial fatigue.
#
# Reward (env_kwargs.reward_weights; per step r = -(w_t e^2 + w_s u^2 + w_m max(P_m, 0) + w_f (1 - mu))).
# The env's defaults make motor-only optimal for this agent (constant share 0 scored -140 per
# episode, share 0.5 -430: the fatigue term, 0.1 per step of lost capacity, outweighs the motor
# term by far), so the weights here state the real trade-off instead:
# * motor_power 0.002 per W (per step), i.e. 0.2 per J of motor electrical energy: the battery cost.
# * fatigue 0.03 per unit of lost capacity (1 - mu) per step: the muscle's cost. Chosen so that the
#   two extremes cost the same: motor only draws ~680 J per 60 s episode (cost 135), FES only
#   (share 1) integrates sum(1 - mu) ~ 4800 steps on these SCI-like muscles (cost 145); measured
#   with constant shares on kirsch2016/SCI and the 4 validation subjects below (mu0 = 1).
# * stimulation 0.5 per u^2 per step: the immediate side of the muscle's cost. The fatigue term
#   arrives seconds after the stimulation that causes it (T_f = 2.9 s, recovery T_r = 30 s), and
#   with it alone (stimulation 0) a 600k-step PPO pilot learned to *raise* the share as the muscle
#   tired (the motor saving is immediate, the lost reserve delayed) and scored worse than a constant
#   share. u^2 is paid at once and grows as 1/mu^2 for a given FES torque (a = tau / (g mu)), so the
#   per-step optimum of motor R i^2 against w_s u^2 is a share of ~0.6 on a rested muscle that falls
#   to ~0.3 at mu = 0.5 and ~0.13 at mu = 0.3: the share follows the remaining reserve. (The
#   stimulator's own electrical power, mW, is negligible; this term stands for the muscle.)
#   With all four weights a constant share has a flat optimum at 0.1-0.2 (return -163 vs -169 for
#   motor only and -176 for 0.3, kirsch2016/SCI + the 4 validation subjects, mu0 = 1).
# * tracking 10 per rad^2 per step: the outer PD + I loop does the tracking, but an allocation can
#   spoil it (FES lag and saturation, model mismatch); 1 deg of steady error over the episode then
#   costs ~18, 13 % of the motor-only battery cost.
# gamma 0.999 (a ~10 s horizon): activation now costs lost capacity for the next ~T_r = 30 s
# (recovery, seed 000 Table 6.1); with 0.995 (2 s) the agent would see the motor saving but only a
# fraction of the fatigue it causes, i.e. it would overuse FES.
#
# Subjects: training draws a new virtual subject per episode from the sampler (sub-env j seeded
# seed + j = 0..7) and the in-training evaluation (best_model selection) uses held_out_subjects(4,
# seed 20161); neither is the test set heldout/SCI-01..08 (seed 602016,
# scripts/make_heldout_subjects.py) on which LEARNED.md reports.
#
# Budget: < 30 min wall on 2 CPU cores. The shipped run (models/ppo_knee_hybrid_allocation,
# train_info.json): 3,506,176 steps, 1480 s in learn (incl. 17 held-out evaluations), 1514 s end
# to end, 2370 steps/s, concurrently with the SAC run on a shared 2-core machine at load average
# 2.4-4.3. Alone on a quiet machine the same settings ran at ~3400-3560 steps/s (~17 min).
env_id: fes_gym/KneeHybrid-v0
algo: ppo
policy: MlpPolicy
n_timesteps: 3500000
n_envs: 8
seed: 0
mode: allocation
allocation:
  outer_law: pd            # tau = tau_hold(r) + kp e + kd e_dot + ki int(e); robust to model mismatch
  kp: 60.0                 # N m/rad
  kd: 6.0                  # N m s/rad
  ki: 60.0                 # N m/(rad s)
  integral_limit: 20.0     # N m
  model_subject: kirsch2016/SCI
  residual_torque: 0.0     # > 0 adds a bounded residual torque action (N m)
  lag_compensation: invert
  initial_fatigue_estimate: 1.0   # the observer assumes a rested muscle; the plant may not be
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
  freq: 200000             # timesteps between held-out evaluations
  n_subjects: 4            # fes_gym.subjects.held_out_subjects(4, seed, the sampler above)
  seed: 20161
  initial_fatigue: 1.0
checkpoint_freq: 500000
torch_threads: 1
# PPO hyperparameters (SB3 names); gamma: see Reward above. Pilots (600k steps, validation reward):
# lr 3e-4 with log_std_init -0.5 drifted to bang-bang shares; lr 1e-4, log_std_init -1.5 learned
# smoothly but slowly; the shipped run decays linearly from 3e-4 (a choice, not piloted). n_steps
# 2048 x 8 envs = 2.7 episodes per update. gSDE (use_sde) pilots got stuck at share 1.
learning_rate: lin_3.0e-4
n_steps: 2048
batch_size: 512
n_epochs: 10
gamma: 0.999
gae_lambda: 0.95
clip_range: 0.2
ent_coef: 0.0
policy_kwargs:
  net_arch: [64, 64]
  activation_fn: tanh
  log_std_init: -1.5     # share std ~0.11: with -0.5 a pilot's mean drifted past the bounds (bang-bang shares)
