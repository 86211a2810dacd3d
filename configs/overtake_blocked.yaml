# Overtaking the slow car past a blocker (issue #9): overtake_blocked, a car beside the ego in
# the passing lane at the start, so changing lanes at once hits it.
#
#   gps-sumo train --config configs/overtake_blocked.yaml
#   gps-sumo eval RUN --episodes 10 --seed 7000000            # the held-out starts of the report
#   gps-sumo eval RUN --episodes 10 --seed 7000000 --policy global   # ... of its network
#
# The recipe measured in docs/overtaking.md (sweeps/overtaking_near.yaml, variant
# gps-prior-near1000-delays2-3-4-dagger15k-pooled-z2-fit2; tests/test_configs.py keeps the two
# the same). On the held-out starts (10 seeds, 10 starts each) the local controllers collide in
# none of the 100 episodes and pass on every start in 9 seeds (seed 8 follows the slow car); the
# distilled network passes in 78% of them and collides in 5%. The same recipe with the blocker
# in the bend (sweeps/overtaking_curve_blocked.yaml): the local controllers pass on all 100
# starts without a collision, the network on 98% (1% collisions).
# - the passing state (the nearest car beside the ego, with a signed centre-to-centre offset
#   that keeps changing while the cars overlap) and the near term of the cost, with its
#   gradient along the road;
# - the local controllers on the 13 features the pass needs (the network sees all 25);
# - one lane-change local solution per delay of 2, 3 and 4 s in lane before it steers left,
#   besides lane keeping: GPS's samples choose among them;
# - the network also regressed on its own states (one network-driven episode an iteration,
#   labelled by the local controllers, the targets clipped to the action bounds), over 15,000
#   env steps (25-50 s of training on these shared 2 cores, metrics.csv wall_s);
# - GPS's step rule on the last two batches' starts pooled, less 2 standard errors of their
#   mean cost (gps.step_starts, gps.step_noise_z), and each dynamics fit checked against its
#   own samples (gps.dyn_fit_tolerance): issue #14's roundabout recipe. Without them the local
#   controllers in the bend pass in 6 seeds and collide in one, the network there in 21% of
#   its episodes.
algo: gps
scenario: overtake_blocked
obstacle: true
steps: 15000
env:
  observation: passing
  cost.beta_near: 1000.0
eval:
  episodes: 4
gps:
  initial_controllers: [lane_keep, lane_change_left]
  local_features: [dy, dphi, v, gap, dv_front, dlat_front, y_route, obst_gap, obst_dv, obst_dlat,
                   near_ds, near_dv, near_dlat]
  global_rollouts: 1
  global_clip_targets: true
  step_starts: pooled
  step_noise_z: 2.0
  dyn_fit_tolerance: 2.0
pd:
  lane_change_delays: [2.0, 3.0, 4.0]
