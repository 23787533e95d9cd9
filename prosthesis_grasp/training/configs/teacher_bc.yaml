# The privileged teacher, warm-started: behaviour cloning and one DAgger round of close_at_goal
# (which closes the user's grip, pre-shaped on precision grips), then PPO fine-tuning, on the
# simulator's state (observation: privileged, nothing rendered), motor position targets
# (action: position), reward v2 and the user's precision grip on low and thin objects
# (MiaGrasp-v3's approach v2_grip; the grip is in the state).
# The first stage of the teacher-student pipeline: the point-cloud student is distilled from it.
# `prosthesis-grasp train --config teacher_bc --timesteps T --seed S`.
prosthesis_grasp/MiaGrasp-v3:
  env_kwargs:
    split: seen
    observation: privileged
    action: position
  # Two cores: one env process per core.
  n_envs: 2
  vec_env: subproc
  normalize: true
  # Every key is a vector of mixed units (m, rad, m/s, flags): normalised, as for state-based
  # MuJoCo control in rl-baselines3-zoo (normalize: true).
  norm_obs_keys: [privileged, proprio, task]
  norm_reward: true
  clip_obs: 10.0
  # Fine-tuning the imitation without shaking it off what it imitated: the point-cloud config's
  # settings (lr 3e-5, clip 0.1, 3 epochs), measured there; 2 x 1024 steps a rollout.
  n_steps: 1024
  batch_size: 256
  n_epochs: 3
  learning_rate: 3.0e-5
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.1
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  # Exploration around the imitation: std 0.14 of a target's half range (about 0.1 rad).
  log_std_init: -2.0
  extractor: mlp
  net_arch_pi: [256, 256]
  net_arch_vf: [256, 256]
  checkpoint_freq: 100000
  eval_episodes: 20
  eval_seeds: 1
  torch_threads: 1
  # The demonstrations: 24,000 steps of close_at_goal driving the envs (the point-cloud config's
  # size), then one DAgger round of 12,000 steps labelled by it.
  warm_start_baseline: close_at_goal
  warm_start_steps: 24000
  warm_start_epochs: 10
  warm_start_dagger_rounds: 1
  warm_start_dagger_steps: 12000
  # The imitation's own Adam at 1e-3 on the actions alone (the value head after it): PPO's
  # optimizer at its fine-tuning step size (3e-5), sharing a gradient clip with the values'
  # loss, left the imitation at an action MSE of 0.043 (0.092 after DAgger) and the imitating
  # policy at 56 successes in 154 episodes, where close_at_goal had 299 in 341.
  warm_start_lr: 1.0e-3
