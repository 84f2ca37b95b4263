# PPO learns the FES/motor allocation on the ch. 6 SCI regulation (seed 000 ch. 6.3: step to
# theta = 40 deg at t = 2 s, held for 60 s). The agent only chooses the FES share of the torque
# that a PD + I outer law demands (agents/allocation.py); the muscle model and the fatigue
# observer are the nominal SCI subject's, while the plant is a new virtual SCI-like subject every
# episode (fes_gym.subjects.SubjectSampler around kirsch2016/SCI) with a random initial fatigue.
#
# Reward: the env's default weights (tracking 1, stimulation 0.05, motor_power 0.002, fatigue 0.1).
# With them a constant share 0 (motor only) scores -140 per 60 s episode on the 4 held-out
# subjects and a constant share 0.5 scores -430 (the fatigue and stimulation terms: these
# SCI-like muscles end the 60 s at mu = 0.00-0.20 with share 0.5), so expect the agent to learn
# little FES; set env_kwargs.reward_weights to study other trade-offs.
#
# Budget: < 30 min wall on 2 CPU cores. Measured with exactly these settings (fes-gym train
# --n-timesteps 49152, shared 2-core dev machine, load average 1.7): 3560 env steps/s including
# the PPO updates; a similar config under load average ~4 ran at 2400 steps/s. 3M steps take
# 14-21 min, plus ~15 held-out evaluations of ~6 s (4 subjects x 6000 steps).
env_id: fes_gym/KneeHybrid-v0
algo: ppo
policy: MlpPolicy
n_timesteps: 3000000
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
# PPO hyperparameters (SB3 names). gamma 0.995: a ~2 s horizon, the order of the SCI fatigue
# time constant (T_f = 2.9 s), so the agent sees what stimulating now costs in force later.
learning_rate: 3.0e-4
n_steps: 1024
batch_size: 256
n_epochs: 10
gamma: 0.995
gae_lambda: 0.95
clip_range: 0.2
ent_coef: 0.0
policy_kwargs:
  net_arch: [64, 64]
  activation_fn: tanh
  log_std_init: -0.5
