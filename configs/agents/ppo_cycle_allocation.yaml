# PPO learns the FES/motor allocation on the FES tricycle (seed 001, Cousin 2019, ch. 3 task
# cycle_power: 50 RPM, rider power target 10 W from t = 10 s, after a 10 s motor-only ramp).
# The agent does not pedal: an inverse-dynamics cadence loop (agents/cycle_allocation.py, (2-1)
# with the model of the episode's rider) demands the crank torque at 500 Hz, and the agent, at
# 50 Hz (action_repeat 10, share held over 10 env steps), chooses the FES share of that demand for
# each muscle group (Q, H, G, both legs alike). The allocator turns the share into pulse widths for
# the muscles the stimulator lets through (regions at q + 0.1 q_dot) through the model's transfer
# ratios, force-length/velocity and inverse Ding recruitment, with fatigue estimated by observers
# driven by the applied pulse widths, and gives the rest of the demand to the motor.
#
# Reward: the env's own (defaults; per env step r = -(e^2 + 0.05 mean (pw/pw_max)^2 + 0.002 P_motor+
# + 0.1 mean (1 - mu) + 0.001 (P_rider - 10 W)^2), summed over the 10 steps of a decision).
# The rider-power term compares the *instantaneous* power-meter power with 10 W. The passive legs
# alone make it swing by +-25 W rms (gravity and inertia of the legs, spec sec. 11), and FES pulses
# add to that swing, so this term mostly prices power ripple, not the mean. Constant shares
# (40 s episodes, cousin2019/AB; terms summed over the episode):
#   share (Q, H, G)   mean P   motor   P-mean term  P-ripple term  motor term  return
#   0, 0, 0 (motor)   -3.0 W   936 J       2517         9525          936     -12978
#   0.5 for all        2.3 W   836 J        887        11739          836     -13478
#   1 for all          8.0 W   826 J         61        16160          826     -17087
#   0, 1, 0 (H only)  -1.8 W   866 J       2083         8633          866     -11592
#   0.5, 1, 1          4.6 W   799 J        432        12641          799     -13898
# so the reward favours little quadriceps/gluteal FES and the hamstrings, and shares that follow
# the crank angle (the agent sees cos q, sin q) to reduce ripple; the 10 W mean is not what it
# optimizes first. The fatigue and stimulation terms are small at these shares (< 50 per episode).
#
# Riders: no perturbing sampler exists for cycle riders, so each training episode draws one of
# the two presets (cousin2019/AB or /SCI, uniformly) with a random initial fatigue mu0 in
# [0.5, 1]; the allocator's model is the episode's rider (model_subject null), as the harness
# gives a model-based controller a model of the plant's rider by default.
#
# Episodes: training episodes last 60 s (10 s motor-only ramp, then 50 s of FES; the random mu0
# covers later, fatigued states); held-out evaluation (best_model selection) and the harness run
# the task's full 180 s on both presets from mu0 = 1.
env_id: fes_gym/Cycle-v0
algo: ppo
policy: MlpPolicy
n_timesteps: 1000000           # decisions (x 10 env steps); the shipped run: 1003520 in 638 s (1573/s, load ~2)
n_envs: 16
seed: 0
mode: allocation
allocation:
  cadence_law: inverse_dynamics   # tau_d = M (q_ddot_d + kp e + ki int e) + V q_dot + G + P + b_c q_dot
  kp: 20.0                        # 1/s
  ki: 100.0                       # 1/s^2
  integral_limit: 20.0            # N m
  shares: per_group               # one share per group Q, H, G
  model_subject: null             # the episode's rider
  lead_time: null                 # the model's t_emd (0.1 s)
  initial_fatigue_estimate: 1.0   # the observers assume rested muscles; the plant may not be
action_repeat: 10                 # 500 Hz env, 50 Hz agent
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
  freq: 500000                    # decisions between held-out evaluations (each 2 x 9000 decisions, ~35 s)
  subjects: [cousin2019/AB, cousin2019/SCI]
  seed: 20191
  initial_fatigue: 1.0
checkpoint_freq: 0
torch_threads: 1
# PPO hyperparameters (SB3 names). gamma 0.99 at 50 Hz: a 2 s horizon, longer than the EMD and
# activation lags (0.1 + 0.1-0.2 s) and a revolution (1.2 s) at 50 RPM.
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
  log_std_init: -1.0              # share std ~0.18 at the start
