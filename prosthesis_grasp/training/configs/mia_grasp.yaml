# PPO on fused point clouds for the Mia grasp env (rl-baselines3-zoo style: keyed by env id).
# Sized for a run of at most 3 h on 2 CPU cores: `prosthesis-grasp train --config mia_grasp
# --timesteps T --seed S`. The comments give the source or the measurement behind each choice.
prosthesis_grasp/MiaGrasp-v3:
  env_kwargs:
    split: seen
    # DexPoint (Qin et al., CoRL 2022) used 512 observed + 96 imagined points; half of that
    # here, for the budget: measured on 2 CPU cores, one PPO minibatch of 256 through the
    # PointNet takes 0.93 s forward + backward at 608 points and (64, 256) channels, which
    # holds training at 45 env steps/s; 256 + 64 points and (64, 128) channels cut that time
    # to a fraction.
    n_points: 256
    n_imagined: 64
    control_hz: 20.0
  # Training only, per worker: one env with 3 % observation noise, one with the simulated EMG
  # trigger, the conditions the policy is deployed in (the demo runs it with the trigger).
  # Measured: a policy trained on the nominal env alone scores 17.5 % at 10 % observation noise
  # (83.3 % nominal, 40 x 3 seen episodes) and times out more with the trigger's states (10.6
  # against 5.6 % of 160 unseen episodes).
  env_variants:
  - obs_noise: 0.03
  - emg: simulated
  # Two cores: one env process per core.
  n_envs: 2
  vec_env: subproc
  normalize: true
  # Points stay raw (the extractor reads the label channel); proprio is already in [-1, 1] but
  # the task vector holds a time to goal in s.
  norm_obs_keys: [proprio, task]
  norm_reward: true
  clip_obs: 10.0
  # 2 x 1024 = 2048 steps per rollout, about 20 episodes of 80-120 steps.
  n_steps: 1024
  batch_size: 256
  n_epochs: 3
  # Fine-tuning the warm-started policy without shaking it off what it imitated: measured, at
  # 1e-4, clip 0.2 and log_std -1 its deterministic success falls to 17 % within 40k steps.
  learning_rate: 3.0e-5
  # Horizon of about 100 control steps: gamma 0.99 (effective horizon 100 steps, 5 s at 20 Hz).
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.1
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  target_kl: 0.05
  # Velocity actions integrate: noise of std 0.37 drifts a motor by about 0.5 rad over an
  # approach (the hand closes early); std 0.14 drifts it by about 0.17 rad.
  log_std_init: -2.0
  net_arch_pi: [256, 128]
  net_arch_vf: [256, 128]
  # DexPoint's per-point MLP is 3-64-256; 5-64-128 here for the budget (see n_points).
  point_hidden: [64, 128]
  state_hidden: [64, 64]
  checkpoint_freq: 50000
  eval_episodes: 20
  eval_seeds: 1
  torch_threads: 1
  # Behaviour-cloning warm start from the close-at-goal baseline (training/warmstart.py): from a
  # random policy PPO reached 17-23 % success on seen objects after 75k steps here, against the
  # baseline's 58 %; imitating the baseline first, then improving on it, fits the CPU budget.
  # 24,000 steps (406 episodes) fit the actions to an MSE of 0.011 (16,000 steps: 0.026), yet
  # the imitation still scores below the baseline it imitates (64.4 against 73.8 % seen on the
  # report episodes); PPO closes that gap within 25k steps.
  warm_start_baseline: close_at_goal
  warm_start_steps: 24000
  warm_start_epochs: 10
  # Then DAgger (training/warmstart.py): the imitation drives the envs and close_at_goal labels
  # its states, twice, refitting on all labels. Measured on the training envs' own episodes of
  # the shipped policy's run of this config: the demonstrator 75.5 % of 396, behaviour cloning
  # alone 72.7 % of 194, after one DAgger refit 82.9 % of 199. Cost: the fits, on one thread,
  # take 65 of the warm start's 80 minutes.
  warm_start_dagger_rounds: 2
  warm_start_dagger_steps: 12000
