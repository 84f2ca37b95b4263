env_id: fes_gym/Cycle-v0
algo: sac
policy: MlpPolicy
n_timesteps: 150000
n_envs: 4
seed: 0
mode: allocation
allocation:
  cadence_law: inverse_dynamics
  kp: 20.0
  ki: 100.0
  integral_limit: 20.0
  shares: per_group
  model_subject: null
  lead_time: null
  initial_fatigue_estimate: 1.0
  torque_scale: null
  observer_substeps: 1
action_repeat: 10
env_kwargs:
  task: cycle_power
train_env_kwargs:
  duration: 60.0
domain_randomization:
  subjects:
    choice:
    - cousin2019/AB
    - cousin2019/SCI
  initial_fatigue:
  - 0.5
  - 1.0
normalize:
  norm_obs: true
  norm_reward: true
  clip_obs: 10.0
  clip_reward: 10.0
  gamma: 0.99
  epsilon: 1.0e-08
evaluation:
  freq: 50000
  n_subjects: 4
  seed: 20191
  subjects:
  - cousin2019/AB
  - cousin2019/SCI
  initial_fatigue: 1.0
checkpoint_freq: 100000
torch_threads: 1
device: cpu
learning_rate: 0.0003
buffer_size: 150000
learning_starts: 5000
batch_size: 256
tau: 0.005
gamma: 0.99
train_freq: 1
gradient_steps: 1
ent_coef: auto
policy_kwargs:
  net_arch:
  - 64
  - 64
