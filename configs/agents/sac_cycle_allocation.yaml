# SAC on the cycling allocation of ppo_cycle_allocation.yaml (same task, riders, cadence loop,
# per-group FES shares at 50 Hz with action_repeat 10, reward; see that file for the design and
# for what the env's rider-power term prices). Off-policy: fewer decisions, more updates each.
#
# Budget: measured ~180 decisions/s once the updates run (4 sub-envs, train_freq 1,
# gradient_steps 1; fes-gym train --n-timesteps 5000 with learning_starts 1000, shared 2-core
# machine, load ~2), so 150k decisions take ~14 min plus the held-out evaluations (~35 s each).
# The shipped run (models/sac_cycle_allocation): 150000 decisions in 609 s including 3 evaluations.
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
  freq: 50000
  subjects: [cousin2019/AB, cousin2019/SCI]
  seed: 20191
  initial_fatigue: 1.0
checkpoint_freq: 100000
torch_threads: 1
# SAC hyperparameters (SB3 names); gamma as for PPO (a 2 s horizon at 50 Hz).
learning_rate: 3.0e-4
buffer_size: 150000
learning_starts: 5000
batch_size: 256
tau: 0.005
gamma: 0.99
train_freq: 1
gradient_steps: 1
ent_coef: auto
policy_kwargs:
  net_arch: [64, 64]
