# PPO fine-tuning of the distilled point-cloud student (student.yaml's checkpoint 0), a stage of
# its own: the teacher-student pipeline's third.
#   prosthesis-grasp train --config student_ppo --timesteps T --seed S --out runs/student_ppo
# (another start: --set init_from=RUN_OR_CHECKPOINT). What keeps PPO from undoing the
# imitation (training/finetune.py): the actor and the critic with extractors of their own (the
# student's one extractor copied to both), the critic trained alone for the first updates, the
# observation statistics held at the distillation's.
prosthesis_grasp/MiaGrasp-v3:
  env_kwargs:
    split: seen
    n_points: 256
    n_imagined: 64
    control_hz: 20.0
    action: position
  env_variants:
  - {}
  - obs_noise: 0.03
  n_envs: 2
  vec_env: subproc
  normalize: true
  norm_obs_keys: [proprio, task]
  norm_reward: true
  clip_obs: 10.0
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
  log_std_init: -2.0
  net_arch_pi: [256, 128]
  net_arch_vf: [256, 128]
  point_hidden: [64, 128]
  state_hidden: [64, 64]
  share_extractor: false
  checkpoint_freq: 50000
  eval_episodes: 20
  eval_seeds: 1
  torch_threads: 1
  init_from: runs/student/checkpoints/rl_model_0_steps.zip
  # Ten rollouts (about 200 episodes) of the critic alone on the student's own returns: its
  # value head was fitted to the teacher's demonstrations, not to the student's behaviour.
  critic_warmup_steps: 20480
  freeze_normalization: true
