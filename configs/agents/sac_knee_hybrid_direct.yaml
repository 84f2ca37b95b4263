# SAC drives [stimulation, motor current] directly (direct mode: no outer law) on the ch. 6 SCI
# regulation (seed 000 ch. 6.3: step to theta = 40 deg at t = 2 s, held for 60 s). Same task
# and randomization as ppo_knee_hybrid_direct.yaml (see there); only the learner differs.
#
# Budget: < 30 min wall on 2 CPU cores. Measured with exactly these settings (4 envs, 2 gradient
# steps of batch 256 per vector step; learning phase, shared 2-core dev machine, load average
# 1.3): 290 env steps/s, so 300k steps take ~17 min (50 episodes of 60 s) plus 6 held-out
# evaluations of ~8 s. Under load ~4 from other jobs a gradient step took 15 ms instead of ~6 ms:
# there the run would take ~40 min; lower n_timesteps or gradient_steps on a busy machine.
env_id: fes_gym/KneeHybrid-v0
algo: sac
policy: MlpPolicy
n_timesteps: 300000
n_envs: 4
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
gamma: 0.995
train_freq: 1
gradient_steps: 2
ent_coef: auto
policy_kwargs:
  net_arch: [64, 64]
