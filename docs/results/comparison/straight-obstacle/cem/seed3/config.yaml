algo: cem
cem:
  elite_frac: 0.5
  init_std: 0.1
  initial_controller: lane_keep
  keep_elite: true
  min_std: 0.02
  paired_starts: true
  population: 4
  smoothing: 0.8
  time_varying: false
env: {}
eval:
  episodes: 2
  seed: 100000
gps:
  dyn_reg: 1.0e-06
  global_buffer_iterations: 10
  global_epochs: 100
  global_hidden:
  - 64
  - 64
  global_policy: true
  gmm_max_clusters: 20
  gmm_max_iter: 100
  gmm_min_samples_per_cluster: 40
  gmm_reg_covar: 1.0e-06
  init_eta: 1.0
  init_step_mult: 1.0
  init_variance: 0.1
  k_dphi: 1.5
  k_dy: 0.3
  k_v: 0.25
  kl_step: 0.2
  max_prior_samples: 20
  max_step_mult: 10.0
  min_step_mult: 0.01
  prior_strength: 1.0
  samples_per_condition: 4
  step_actual: laplace
  use_prior: true
  x0_var_floor: 1.0e-06
obstacle: true
sac:
  batch_size: 256
  buffer_size: 1000000
  checkpoint_every: 10000
  eval_every: 2000
  gamma: 0.99
  hidden:
  - 256
  - 256
  learning_rate: 0.0003
  learning_starts: 1000
  torch_threads: 1
  train_freq: 1
scenario: straight
seed: 3
steps: 6000
