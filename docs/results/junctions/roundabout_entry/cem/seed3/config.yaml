algo: cem
cem:
  elite_frac: 0.5
  init_std: 0.1
  initial_controller: auto
  keep_elite: true
  min_std: 0.02
  paired_starts: true
  population: 4
  smoothing: 0.8
  time_varying: false
env: {}
eval:
  episodes: auto
  seed: 100000
gps:
  dyn_fit_tolerance: 0.0
  dyn_reg: 1.0e-06
  dyn_reg_max: 0.001
  global_augment: 0
  global_augment_scale: 1.0
  global_buffer_iterations: 10
  global_clip_targets: auto
  global_epochs: 100
  global_hidden:
  - 64
  - 64
  global_lin_strength: 0.01
  global_mode: distil
  global_policy: true
  global_rollouts: 0
  global_shuffle: auto
  global_worker: true
  gmm_max_clusters: 20
  gmm_max_iter: 100
  gmm_min_samples_per_cluster: 40
  gmm_reg_covar: 1.0e-06
  init_eta: 1.0
  init_step_mult: 1.0
  init_variance: auto
  initial_controllers:
  - auto
  kl_step: 0.2
  local_features: []
  local_state: auto
  max_prior_samples: 20
  max_step_mult: 10.0
  min_step_mult: 0.01
  prior_strength: 1.0
  sample_spread: auto
  samples_per_condition: auto
  step_actual: laplace
  step_noise_z: 0.0
  step_starts: batch
  use_prior: true
  x0_var_floor: 1.0e-06
obstacle: false
pd:
  k_dphi: 1.5
  k_dv_front: 0.15
  k_dy: 0.3
  k_gap: 0.03
  k_stop: 0.1
  k_v: 0.25
  lane_change_delay: 0.0
  lane_change_delays: []
sac:
  batch_size: 256
  buffer_size: 1000000
  eval_every: 2000
  gamma: 0.99
  hidden:
  - 256
  - 256
  learning_rate: 0.0003
  learning_starts: 1000
  round_seconds: 60.0
  torch_threads: 1
  train_freq: 1
scenario: roundabout_entry
seed: 3
steps: 12000
stop:
  patience: 0
  rel_tol: 0.01
