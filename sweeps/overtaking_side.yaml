# Issue #9, the blocked variant: GPS with the lane-change prior and the side term of the cost
# (cost.beta_side: eq. 12's idea for the vehicles beside the ego, so that cutting in next to
# the blocker costs before it hits), its local controllers on the 10 features of
# sweeps/overtaking_local.yaml plus the gap and lateral offset of the 4 neighbour slots the
# side term reads (18). bench/overtaking.py runs this sweep with sweeps/overtaking.yaml.
out: bench/out/overtaking
set: {eval.episodes: 4}
grids:
  - algo: gps
    steps: 3000
    scenario: overtake_blocked
    obstacle: true
    env.cost.beta_side: [10.0, 30.0]
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: [[dy, dphi, v, gap, dv_front, dlat_front, y_route, obst_gap, obst_dv,
                          obst_dlat, left_front_gap, left_front_dlat, left_rear_gap,
                          left_rear_dlat, right_front_gap, right_front_dlat, right_rear_gap,
                          right_rear_dlat]]
    seed: [0, 1, 2, 3, 4]
