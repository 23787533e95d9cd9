# The point-cloud student distilled from the privileged teacher: DAgger with the teacher as
# labeller (training/labellers.py), then PPO fine-tuning, on the fused cloud (the shipped
# policy's observation and network) with motor position targets (action: position, the
# teacher's actions).
# The teacher-student pipeline's second stage; the first trains the teacher:
#   prosthesis-grasp train --config teacher_bc --timesteps 300000 --out runs/teacher_bc
#   prosthesis-grasp train --config student --timesteps T --seed S --out runs/student
# (another teacher: --set warm_start_teacher=DIR).
prosthesis_grasp/MiaGrasp-v3:
  env_kwargs:
    split: seen
    # The point-cloud config's cloud (see mia_grasp.yaml for the measurements behind it).
    n_points: 256
    n_imagined: 64
    control_hz: 20.0
    action: position
  # Per worker: one nominal env, one with 3 % observation noise on the student's observation
  # (the teacher labels the true state, so the student learns the teacher's action through the
  # noise). No EMG trigger: the teacher never met its states in the task vector.
  env_variants:
  - {}
  - obs_noise: 0.03
  n_envs: 2
  vec_env: subproc
  normalize: true
  # Points stay raw (the extractor reads the label channel); the task vector holds a time to
  # goal in s.
  norm_obs_keys: [proprio, task]
  norm_reward: true
  clip_obs: 10.0
  # Fine-tuning the distilled student: the settings of the point-cloud and teacher_bc configs'
  # fine-tuning (lr 3e-5, clip 0.1, 3 epochs), measured there.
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
  # The teacher_bc config's exploration around an imitation on position actions.
  log_std_init: -2.0
  net_arch_pi: [256, 128]
  net_arch_vf: [256, 128]
  point_hidden: [64, 128]
  state_hidden: [64, 64]
  checkpoint_freq: 50000
  eval_episodes: 20
  eval_seeds: 1
  torch_threads: 1
  # Distillation: 24,000 steps of the teacher driving the envs, then two DAgger rounds of
  # 12,000 steps each driven by the student and labelled by the teacher (the point-cloud
  # config's sizes), each fit by the imitation's own Adam at 1e-3 (teacher_bc.yaml: PPO's
  # optimizer at 3e-5 left its imitation far from its labels).
  warm_start_teacher: runs/teacher_bc
  warm_start_steps: 24000
  warm_start_epochs: 10
  warm_start_dagger_rounds: 2
  warm_start_dagger_steps: 12000
  warm_start_lr: 1.0e-3
  # The fits run while the envs wait for their next actions: both cores are free for them.
  # Measured (bench/warmstart.py, this config's network and minibatch, a quiet 2-core machine):
  # 0.149 s a fit step on 2 threads against 0.260 s on 1, 1.75x; on one thread the fits took
  # about 27 of the distillation's 34 minutes.
  warm_start_threads: 2
