# Overtaking the slow car past a blocker (issue #9): overtake_blocked, a car beside the ego in
# the passing lane at the start, so changing lanes at once hits it.
#
#   gps-sumo train --config configs/overtake_blocked.yaml
#   gps-sumo eval RUN --episodes 10 --seed 7000000            # the held-out starts of the report
#   gps-sumo eval RUN --episodes 10 --seed 7000000 --policy global   # ... of its network
#
# The recipe measured in docs/overtaking.md (sweeps/overtaking_near.yaml, variant
# gps-prior-near1000-delays2-3-4-dagger15k; tests/test_configs.py keeps the two the same): the
# local controllers of 9 of 10 seeds pass on every held-out start without a collision, and the
# distilled network of 7 (it collides on 8% of the held-out starts, in 2 seeds).
# - the passing state (the nearest car beside the ego, with a signed centre-to-centre offset
#   that keeps changing while the cars overlap) and the near term of the cost, with its
#   gradient along the road;
# - the local controllers on the 13 features the pass needs (the network sees all 25);
# - one lane-change local solution per delay of 2, 3 and 4 s in lane before it steers left,
#   besides lane keeping: GPS's samples choose among them;
# - the network also regressed on its own states (one network-driven episode an iteration,
#   labelled by the local controllers, the targets clipped to the action bounds), over 15,000
#   env steps (25-50 s of training on these shared 2 cores, metrics.csv wall_s).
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
pd:
  lane_change_delays: [2.0, 3.0, 4.0]
