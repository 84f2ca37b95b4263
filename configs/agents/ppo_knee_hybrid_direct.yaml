# PPO drives [stimulation, motor current] of fes_gym/KneeHybrid-v0 directly (direct mode: no
# outer law, no allocation wrapper) on the ch. 6 SCI regulation (seed 000 ch. 6.3: step to
# theta = 40 deg at t = 2 s, 60 s). The plant is a new virtual SCI-like subject every episode
# (SubjectSampler around kirsch2016/SCI) with a random initial fatigue. The agent observes the
# measured signals only (observe: measured).
#
# Budget: < 30 min wall on 2 CPU cores. Measured with exactly these settings (fes-gym train
# --n-timesteps 49152, shared 2-core dev machine, load average 1.5): 4420 env steps/s including
# the PPO updates (no allocation arithmetic). 3M steps take 11-20 min (the low end at that load,
# the high end at the ~35 % slow-down seen under load ~4), plus ~15 evaluations of ~5 s.
env_id: fes_gym/KneeHybrid-v0
algo: ppo
policy: MlpPolicy
n_timesteps: 3000000
n_envs: 8
seed: 0
mode: direct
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
  freq: 200000
  n_subjects: 4
  seed: 20161
  initial_fatigue: 1.0
checkpoint_freq: 500000
torch_threads: 1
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
