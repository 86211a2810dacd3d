# The roundabout recipe's runs of sweeps/roundabout_tuning.yaml at twice the budget (issue #14:
# does the cost stay where it converged?), without and with gps.step_starts: pooled. Its own
# folder: run folders are named by the config without its budget.
#   python bench/roundabout_tuning.py   (runs this sweep too)
out: bench/out/roundabout_long
set: {algo: gps, scenario: roundabout, steps: 6000, gps.global_policy: false}
grids:
  - {seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9], eval.episodes: 10, env.observation: preview,
     gps.samples_per_condition: 6, gps.init_variance: 0.3, gps.init_step_mult: 4.0,
     gps.step_starts: [batch, pooled]}
  - {seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9], eval.episodes: 10, env.observation: preview,
     gps.samples_per_condition: 6, gps.init_variance: 0.3, gps.init_step_mult: 4.0,
     gps.step_starts: pooled, gps.step_noise_z: [1.0, 2.0]}
  # ... and with the dynamics fit checked against its own samples (gps.dyn_fit_tolerance, the
  # shipped configs/roundabout.yaml)
  - {seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9], eval.episodes: 10, env.observation: preview,
     gps.samples_per_condition: 6, gps.init_variance: 0.3, gps.init_step_mult: 4.0,
     gps.step_starts: pooled, gps.step_noise_z: 2.0, gps.dyn_fit_tolerance: 2.0}
