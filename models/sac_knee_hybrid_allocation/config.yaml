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
  model_K_m: null
  residual_torque: 0.0
  lag_compensation: invert
  initial_fatigue_estimate: 1.0
  torque_scale: null
  observer_substeps: 2
env_kwargs:
  task: ch6_step
  reward_weights:
    tracking: 10.0
    stimulation: 0.5
    motor_power: 0.002
    fatigue: 0.03
domain_randomization:
  subjects:
    bases:
    - kirsch2016/SCI
  initial_fatigue:
  - 0.3
  - 1.0
normalize:
  norm_obs: true
  norm_reward: true
  clip_obs: 10.0
  clip_reward: 10.0
  gamma: 0.999
  epsilon: 1.0e-08
evaluation:
  freq: 50000
  n_subjects: 4
  seed: 20161
  subjects: null
  initial_fatigue: 1.0
checkpoint_freq: 100000
torch_threads: 1
device: cpu
learning_rate: 0.0003
buffer_size: 300000
learning_starts: 10000
batch_size: 256
tau: 0.005
gamma: 0.999
train_freq: 1
gradient_steps: 2
ent_coef: auto
policy_kwargs:
  net_arch:
  - 64
  - 64
