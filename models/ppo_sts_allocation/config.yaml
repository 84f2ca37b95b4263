env_id: fes_gym/SitToStand-v0
algo: ppo
policy: MlpPolicy
n_timesteps: 64000
n_envs: 8
seed: 0
mode: allocation
allocation:
  shares: per_leg
  model_subject: null
  top_level: {}
  initial_fatigue_estimate: 1.0
action_repeat: 10
termination_penalty: 2000.0
env_kwargs:
  task: sts_a
  reward_weights:
    tracking: 1.0
    stimulation: 0.04
    motor_power: 1.0
    fatigue: 0.05
    handle: 0.0
train_env_kwargs: {}
domain_randomization:
  subjects:
    bases:
    - molazadeh2020/S1
    - molazadeh2020/S2
    - molazadeh2020/S3
    spread:
      m_shank: 0.0
      L_shank: 0.0
      com_shank: 0.0
      I_shank: 0.0
      m_thigh: 0.0
      L_thigh: 0.0
      com_thigh: 0.0
      I_thigh: 0.0
      m_hat: 0.0
      L_hat: 0.0
      com_hat: 0.0
      I_hat: 0.0
  initial_fatigue:
  - 0.8
  - 1.0
normalize:
  norm_obs: true
  norm_reward: true
  clip_obs: 10.0
  clip_reward: 10.0
  gamma: 0.995
  epsilon: 1.0e-08
evaluation:
  freq: 32000
  n_subjects: 4
  seed: 20161
  subjects:
  - molazadeh2020/S1
  - molazadeh2020/S2
  - molazadeh2020/S3
  initial_fatigue: 1.0
checkpoint_freq: 16000
torch_threads: 1
device: cpu
learning_rate: lin_5.0e-4
n_steps: 400
batch_size: 800
n_epochs: 10
gamma: 0.995
gae_lambda: 0.95
clip_range: 0.2
ent_coef: 0.0
policy_kwargs:
  net_arch:
  - 64
  - 64
  activation_fn: tanh
  log_std_init: -1.0
