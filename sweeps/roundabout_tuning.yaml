# What limits GPS on the roundabout (issue #14: final cost <= 1.05x the oracle): the defaults
# against one change each, and the defaults with a narrower start spread (is it the time-indexed
# controllers meeting starts at other speeds?). 3,000 env steps, no global network, 2 seeds.
#   python bench/roundabout_tuning.py   (runs this sweep, writes docs/bench/roundabout_tuning.json)
out: bench/out/roundabout_tuning
set: {algo: gps, scenario: roundabout, steps: 3000, gps.global_policy: false}
grids:
  - {seed: [0, 1]}
  - {seed: [0, 1], gps.kl_step: [0.5, 1.0]}
  - {seed: [0, 1], gps.samples_per_condition: 8}
  - {seed: [0, 1], gps.init_variance: 0.3}
  - {seed: [0, 1], gps.prior_strength: 0.1}
  - {seed: [0, 1], gps.use_prior: false}
  - {seed: [0, 1], env.ego.randomize.speed: [[7.9, 8.1]]}
  - {seed: [0, 1], env.ego.randomize.speed: [[7.9, 8.1]], env.ego.randomize.pos: [[-0.1, 0.1]]}
  # the observation: the paper's 3 features cannot tell where the ring's curvature starts and
  # ends; the preview adds the path's heading change ahead (and v_ref), for the dynamics fit too
  - {seed: [0, 1], env.observation: preview}
  # ... and with 3 samples an iteration (330 env steps instead of 440): fewer steps to converge?
  - {seed: [0, 1], env.observation: preview, gps.samples_per_condition: [3, 2]}
  # ... and a larger first KL step (the step rule adapts it from then on): is the first
  # iteration what keeps "stays within 10%" at 2 iterations (880 env steps)?
  - {seed: [0, 1], env.observation: preview, gps.init_step_mult: [2.0, 4.0, 8.0]}
  - {seed: [0, 1], env.observation: preview, gps.samples_per_condition: 3,
     gps.init_step_mult: 3.0}
  # ... around init_step_mult 4 (both targets missed by < 1% there): its neighbours, a longer
  # prior history, and the step rule on the charged cost
  - {seed: [0, 1], env.observation: preview, gps.init_step_mult: [3.0, 5.0]}
  - {seed: [0, 1], env.observation: preview, gps.init_step_mult: 4.0, gps.max_prior_samples: 40}
  - {seed: [0, 1], env.observation: preview, gps.init_step_mult: 4.0, gps.step_actual: mc}
  # ... and more samples an iteration with a larger first step: with 5-7 samples one iteration
  # is 550-770 env steps, so "stays within 10%" can be met after the first one (<= 800)
  - {seed: [0, 1], env.observation: preview, gps.samples_per_condition: [5, 6, 7],
     gps.init_step_mult: [1.0, 2.0, 3.0, 4.0]}
  # the candidates closest to both targets on seeds 0 and 1, on 3 more seeds
  - {seed: [2, 3, 4], env.observation: preview}
  - {seed: [2, 3, 4], env.observation: preview, gps.init_step_mult: 4.0}
  - {seed: [2, 3, 4], env.observation: preview, gps.samples_per_condition: [6, 7],
     gps.init_step_mult: [2.0, 3.0]}
  # around the best of those (preview, 6 samples, first step 2x: both targets on 2 of 5 seeds,
  # final / oracle 1.042-1.060): less or more exploration noise (0.1 by default),
  # a lower cap on the step multiplier (it sits at 10 late in the default runs) and a smaller
  # KL step, 5 seeds each
  - {seed: [0, 1, 2, 3, 4], env.observation: preview, gps.samples_per_condition: 6,
     gps.init_step_mult: 2.0, gps.init_variance: [0.05, 0.025, 0.2, 0.4]}
  - {seed: [0, 1, 2, 3, 4], env.observation: preview, gps.samples_per_condition: 6,
     gps.init_step_mult: 2.0, gps.max_step_mult: [4.0]}
  - {seed: [0, 1, 2, 3, 4], env.observation: preview, gps.samples_per_condition: 6,
     gps.init_step_mult: 2.0, gps.kl_step: [0.1]}
  # 10 evaluation starts instead of 2 (the oracle on the same 10): the final cost of one policy
  # on 2 starts is a small sample of its cost; 10 seeds each. The previous best as it was, then
  # with the step rule's estimates on the last two batches' starts pooled (gps.step_starts:
  # with random starts the measured improvement otherwise moves with how easy a batch's starts
  # were, and the step multiplier jumps to its cap on it); then a larger exploration noise with a
  # first step large enough to spend the KL budget on the mean, without and with the pooling
  - {seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9], eval.episodes: 10, env.observation: preview,
     gps.samples_per_condition: 6, gps.init_step_mult: 2.0, gps.step_starts: [batch, pooled]}
  - {seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9], eval.episodes: 10, env.observation: preview,
     gps.samples_per_condition: 6, gps.init_variance: 0.3, gps.init_step_mult: 4.0,
     gps.step_starts: [batch, pooled]}
  # ... and that setting's neighbours, with the pooling
  - {seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9], eval.episodes: 10, env.observation: preview,
     gps.samples_per_condition: 6, gps.step_starts: pooled,
     gps.init_variance: [0.2, 0.4], gps.init_step_mult: [3.0, 4.0, 5.0]}
  - {seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9], eval.episodes: 10, env.observation: preview,
     gps.samples_per_condition: 6, gps.step_starts: pooled,
     gps.init_variance: 0.3, gps.init_step_mult: [3.0, 5.0]}
  - {seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9], eval.episodes: 10, env.observation: preview,
     gps.samples_per_condition: 7, gps.step_starts: pooled,
     gps.init_variance: [0.1, 0.3], gps.init_step_mult: [3.0, 4.0]}
  # ... and the recipe with the step rule taking z standard errors of the two batches' mean cost
  # off the measured improvement (gps.step_noise_z), so that late improvements within the noise
  # shrink the step instead of growing it
  - {seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9], eval.episodes: 10, env.observation: preview,
     gps.samples_per_condition: 6, gps.init_variance: 0.3, gps.init_step_mult: 4.0,
     gps.step_starts: pooled, gps.step_noise_z: [1.0, 2.0]}
  # ... and the dynamics fit checked against its own samples (gps.dyn_fit_tolerance: a fit whose
  # Laplace cost of the sampled policy is off the batch's Monte Carlo cost by more than 2x is
  # refitted with 10x the ridge, up to gps.dyn_reg_max 1e-3): on the recipe (the shipped
  # configs/roundabout.yaml) and on the larger noise and first step with cbfinn's step rule
  - {seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9], eval.episodes: 10, env.observation: preview,
     gps.samples_per_condition: 6, gps.init_variance: 0.3, gps.init_step_mult: 4.0,
     gps.step_starts: pooled, gps.step_noise_z: 2.0, gps.dyn_fit_tolerance: 2.0}
  - {seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9], eval.episodes: 10, env.observation: preview,
     gps.samples_per_condition: 6, gps.init_variance: 0.3, gps.init_step_mult: 4.0,
     gps.dyn_fit_tolerance: 2.0}
