# The privileged teacher: PPO from scratch on the simulator's state (observation: privileged,
# nothing rendered), motor position targets (action: position), reward v2 and the
# user's precision grip on low and thin objects (MiaGrasp-v3's approach v2_grip; the grip is in
# the state).
# The first stage of the teacher-student pipeline: the point-cloud student is distilled from it.
# `prosthesis-grasp train --config teacher --timesteps T --seed S`.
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
  # rl-baselines3-zoo's PPO settings for MuJoCo state-based tasks: 2 x 1024 steps a rollout
  # (about 20 episodes), 10 epochs of minibatches of 256, lr 3e-4, clip 0.2, GAE 0.95.
  n_steps: 1024
  batch_size: 256
  n_epochs: 10
  learning_rate: 3.0e-4
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  # Position actions do not integrate: the exploration noise moves a motor's target, not its
  # drift, so a larger initial std than the velocity config's is safe (std 0.61).
  log_std_init: -0.5
  extractor: mlp
  net_arch_pi: [256, 256]
  net_arch_vf: [256, 256]
  checkpoint_freq: 100000
  eval_episodes: 20
  eval_seeds: 1
  torch_threads: 1
