# SAC (SB3; Haarnoja et al. 2018) on the Mia grasp env, with an optional behaviour-cloning term
# on a recorded dataset (training/sac.py): `prosthesis-grasp train --config sac --timesteps T
# [--dataset DEMOS]`. Keyed by env id like mia_grasp.yaml; the comments give the source or the
# measurement behind each choice.
prosthesis_grasp/MiaGrasp-v3:
  algo: sac
  # Set by `train --dataset DIR` (written into the run's config.yaml as an absolute path).
  dataset: null
  # The shipped config's env, on which `record`'s scripted demonstrators run, so their datasets
  # fit it; no per-worker variants (the demonstrations are of the nominal env).
  env_kwargs:
    split: seen
    n_points: 256
    n_imagined: 64
    control_hz: 20.0
  # Two cores: one env process per core, as mia_grasp.yaml.
  n_envs: 2
  vec_env: subproc
  # Proprio and task normalised as PPO's (the task vector holds a time to goal in s); the
  # replay buffer stores raw observations and SB3 normalises its samples with the current
  # statistics. Rewards stay raw: SAC's temperature is learned against the return's own scale
  # (SB3 zoo's SAC configs normalise none).
  normalize: true
  norm_obs_keys: [proprio, task]
  norm_reward: false
  clip_obs: 10.0
  # SAC's paper: Adam at 3e-4 for the actor, the critics and the temperature, gamma 0.99
  # (about 100 control steps, 5 s at 20 Hz, an episode's length). Minibatches of 128, not the
  # paper's 256: measured on this 2-core machine beside other jobs (load about 4.8), one
  # gradient step (the five PointNet passes of an update plus the BC term's) took 2.0 s at 256
  # and 0.7 s at 128.
  learning_rate: 3.0e-4
  batch_size: 128
  gamma: 0.99
  # The PPO policy's PointNet widths (mia_grasp.yaml), so SAC, PPO and BC compare on one
  # extractor; the actor and each critic have their own (SB3's default for SAC).
  point_hidden: [64, 128]
  state_hidden: [64, 64]
  checkpoint_freq: 10000
  eval_episodes: 20
  eval_seeds: 1
  torch_threads: 1
  warm_start_baseline: null
  sac:
    # One transition is 12,928 B here (256 + 64 points x 5 float32 = 6,400 B, 13 float32
    # state values, each observation twice, plus action, reward, done, timeout): 100,000 take
    # 1.29 GB of RAM, more than the budget run's steps, so nothing is overwritten.
    buffer_size: 100000
    # 1,000 env steps (about 10 episodes) of uniform random actions before the first update;
    # with a dataset the buffer is prefilled with demonstrations as well.
    learning_starts: 1000
    # One gradient step every 4 steps of each env (8 transitions with 2 envs): measured, a
    # gradient step (0.7 s at batch 128) costs about 30 env steps (24 ms each with predict, one
    # process, same load), so SAC's one update per transition would spend 97 % of a CPU budget
    # on updates and collect about 1 step/s; 1 per 8 keeps the update ratio of SB3 zoo's
    # train_freq 8 configs and collects about 10 steps/s.
    train_freq: 4
    gradient_steps: 1
    # SAC's paper: Polyak tau 0.005, target update every step.
    tau: 0.005
    target_update_interval: 1
    # Learned temperature (SAC's second paper) from 0.1, target entropy -3 (minus the action
    # dimension): from SB3's 1.0 the first policy's pre-tanh std near 1 integrates into
    # closing the hand early (mia_grasp.yaml: a noise std of 0.37 drifts a motor by 0.5 rad).
    ent_coef: auto_0.1
    target_entropy: auto
    net_arch_pi: [256, 128]
    net_arch_qf: [256, 128]
    # Off: the filled part of the buffer is up to 1.29 GB a save (resume then starts from an
    # empty buffer, refilled with the demonstrations).
    save_replay_buffer: false
  bc:
    # Used with --dataset only (without one: plain SAC). TD3+BC (Fujimoto & Gu 2021): alpha =
    # 2.5 on the Q-normalised RL term, i.e. a weight 1 / 2.5 = 0.4 on the BC term here.
    weight: 0.4
    final_weight: null
    decay_steps: 0
    batch_size: 128
    normalize_q: true
    prefill: true
