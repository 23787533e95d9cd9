# Behaviour cloning on a recorded dataset (training/offline.py), keyed by env id like
# mia_grasp.yaml: `prosthesis-grasp record --agent close_at_goal --episodes 200 --out DEMOS`,
# then `prosthesis-grasp train --config offline_bc --dataset DEMOS --out RUN` and
# `prosthesis-grasp eval --policy RUN`. The env settings are the shipped config's, on which the
# scripted baselines (the demonstrators) run, so `record`'s datasets fit it.
prosthesis_grasp/MiaGrasp-v3:
  algo: bc
  # Set by `train --dataset DIR` (written into the run's config.yaml as an absolute path).
  dataset: null
  env_kwargs:
    split: seen
    n_points: 256
    n_imagined: 64
    control_hz: 20.0
  # The PPO policy's PointNet widths (mia_grasp.yaml), so BC and PPO compare on one extractor.
  point_hidden: [64, 128]
  state_hidden: [64, 64]
  # Adam at 1e-3 (PyTorch's default scale for a supervised fit), not PPO's 3e-5 fine-tuning
  # rate: at that rate the warm start's fit stops at an action MSE of 0.011 after 10 epochs.
  learning_rate: 1.0e-3
  batch_size: 256
  max_grad_norm: 1.0
  torch_threads: 1
  # Episodes of the check at the end of training; the protocol's figures come from `eval`.
  eval_episodes: 20
  eval_seeds: 1
  offline:
    epochs: 30
    loss: mse
    head_hidden: [256, 256]
    weight_decay: 0.0
    # 10 % of the episodes held out for the validation loss in training_log.csv.
    holdout: 0.1
    # The demonstrator's failures stay in: the target is the demonstrator's own rate.
    successes_only: false
