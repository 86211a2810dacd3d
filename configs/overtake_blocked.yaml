# Overtaking the slow car past a blocker (issue #9): overtake_blocked, a car beside the ego in
# the passing lane at the start, so changing lanes at once hits it.
#
#   gps-sumo train --config configs/overtake_blocked.yaml
#   gps-sumo eval RUN --episodes 10 --seed 7000000          # the held-out starts of the report
#
# The recipe measured in docs/overtaking.md (sweeps/overtaking_near.yaml, variant
# gps-prior-near1000-delays2-3-4; tests/test_configs.py keeps the two the same): 9 of 10 seeds
# pass on every held-out start, no collision.
# - the passing state (the nearest car beside the ego, with a signed centre-to-centre offset
#   that keeps changing while the cars overlap) and the near term of the cost, with its
#   gradient along the road;
# - the local controllers on the 13 features the pass needs (the network sees all 25);
# - one lane-change local solution per delay of 2, 3 and 4 s in lane before it steers left,
#   besides lane keeping: GPS's samples choose among them.
algo: gps
scenario: overtake_blocked
obstacle: true
steps: 6000
env:
  observation: passing
  cost.beta_near: 1000.0
eval:
  episodes: 4
gps:
  initial_controllers: [lane_keep, lane_change_left]
  local_features: [dy, dphi, v, gap, dv_front, dlat_front, y_route, obst_gap, obst_dv, obst_dlat,
                   near_ds, near_dv, near_dlat]
pd:
  lane_change_delays: [2.0, 3.0, 4.0]
