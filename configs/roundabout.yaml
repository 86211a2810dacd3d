# GPS on the built-in roundabout, converged in 3,000 env steps (issue #14):
#
#   gps-sumo train --config configs/roundabout.yaml
#
# The setting measured in docs/bench/roundabout_tuning.json (sweeps/roundabout_tuning.yaml;
# tests/test_configs.py keeps the two the same, seed 0), and why each line:
# - the path ahead in the state (env.observation: preview): the heading change 5 and 15 m
#   ahead tells the dynamics fit where the ring's curvature starts and ends;
# - 6 samples an iteration and a larger exploration noise (0.3, against 0.1) with a first KL
#   step 4x as large, so that the first step spends its budget on the mean rather than on
#   shrinking the noise;
# - the step rule on the last two batches' starts pooled (gps.step_starts): with random starts
#   the measured improvement otherwise moves with how easy a batch's starts were, and the step
#   multiplier jumps to its cap on it;
# - the step rule taking 2 standard errors of the two batches' mean cost off the measured
#   improvement (gps.step_noise_z), so that late improvements within the noise shrink the step
#   rather than grow it: the cost then stays where it converged (at 6,000 steps too);
# - the dynamics fit checked against its own samples (gps.dyn_fit_tolerance): a fit whose Laplace
#   cost of the sampled policy is off the batch's Monte Carlo cost by more than 2x is refitted
#   with 10x the ridge (up to gps.dyn_reg_max, 1e-3). With 6 samples the fit leans on the GMM
#   prior where the samples did not spread (the preview barely moves between samples), and on
#   one seed's first batch that made a model that amplifies it (3,079 against 280);
# - 10 evaluation starts (the oracle on the same 10): 2 are a small sample of a policy's cost.
# The network is off (the local controllers are what converges here); drop that line to train
# it too.
algo: gps
scenario: roundabout
steps: 3000
env:
  observation: preview
eval:
  episodes: 10
gps:
  global_policy: false
  samples_per_condition: 6
  init_variance: 0.3
  init_step_mult: 4.0
  step_starts: pooled
  step_noise_z: 2.0
  dyn_fit_tolerance: 2.0
