# PPO drives the six pulse widths and the motor current of fes_gym/Cycle-v0 directly (direct
# mode: no cadence loop, no allocation wrapper) on the ch. 3 task cycle_power (seed 001, Cousin
# 2019: 50 RPM and 10 W rider power after a 10 s motor-only ramp). The env runs at 500 Hz (seed
# 001 line 277); the agent decides at 50 Hz and each action is held for 10 env steps
# (action_repeat). The stimulator still gates the pulse widths with the regions at
# q + 0.1 q_dot and zeroes them before fes_start, so the agent only chooses amplitudes.
# The agent observes the measured signals only (observe: measured); reward: the env's defaults
# (see ppo_cycle_allocation.yaml for what its instantaneous rider-power term prices).
#
# Riders: each training episode draws cousin2019/AB or /SCI (no perturbing cycle sampler exists)
# with a random initial fatigue in [0.5, 1]; training episodes last 60 s, held-out evaluation runs
# the full 180 s on both presets from mu0 = 1.
#
# Budget: the adapter runs the plain env (no allocation arithmetic): measured 2680 decisions/s
# including the PPO updates (fes-gym train --n-timesteps 32768, shared 2-core machine, load ~2),
# against 1570 in allocation mode; 1.5M decisions take ~9-10 min plus 3 held-out evaluations.
# Untrained here: this config is provided, not shipped (an untrained agent leaves the safe cadence).
env_id: fes_gym/Cycle-v0
algo: ppo
policy: MlpPolicy
n_timesteps: 1500000
n_envs: 16
seed: 0
mode: direct
action_repeat: 10
env_kwargs:
  task: cycle_power
train_env_kwargs:
  duration: 60.0
domain_randomization:
  subjects:
    choice: [cousin2019/AB, cousin2019/SCI]
  initial_fatigue: [0.5, 1.0]
normalize:
  norm_obs: true
  norm_reward: true
evaluation:
  freq: 500000
  subjects: [cousin2019/AB, cousin2019/SCI]
  seed: 20191
  initial_fatigue: 1.0
checkpoint_freq: 0
torch_threads: 1
learning_rate: lin_3.0e-4
n_steps: 256
batch_size: 512
n_epochs: 10
gamma: 0.99
gae_lambda: 0.95
clip_range: 0.2
ent_coef: 0.0
policy_kwargs:
  net_arch: [64, 64]
  activation_fn: tanh
  log_std_init: -1.0
