# ACT-style action chunking on a recorded dataset (training/offline.py, policies/act.py; Zhao
# et al. 2023), keyed by env id like mia_grasp.yaml: `prosthesis-grasp train --config
# offline_act --dataset DEMOS --out RUN`, then `prosthesis-grasp eval --policy RUN`. The env
# settings are the shipped config's, on which `record`'s scripted demonstrators run.
prosthesis_grasp/MiaGrasp-v3:
  algo: act
  dataset: null
  env_kwargs:
    split: seen
    n_points: 256
    n_imagined: 64
    control_hz: 20.0
  point_hidden: [64, 128]
  state_hidden: [64, 64]
  # ACT's own optimiser settings are AdamW at 1e-5 over thousands of epochs; 1e-3 here for a
  # CPU budget of minutes (a small transformer on one observation's three tokens).
  learning_rate: 1.0e-3
  batch_size: 256
  max_grad_norm: 1.0
  torch_threads: 1
  eval_episodes: 20
  eval_seeds: 1
  offline:
    epochs: 30
    loss: l1
    # k = 10 actions, 0.5 s at 20 Hz: ACT's chunk is 100 at 50 Hz (2 s) for a bimanual task;
    # a grasp's closing here lasts 0.3-0.6 s, and a longer chunk averages over the moment it
    # starts.
    chunk: 10
    # ACT's m = 0.01: nearly uniform weights over the k overlapping predictions.
    temporal_m: 0.01
    d_model: 128
    heads: 4
    layers: 2
    feedforward: 256
    dropout: 0.1
    weight_decay: 0.0
    holdout: 0.1
    successes_only: false
