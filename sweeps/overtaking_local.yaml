# Issue #9: GPS with the lane-change prior, its local controllers on the 10 features the pass
# needs (the ego's, the front vehicle's, y_route and the obstacle's), not the 4 neighbours' 12:
# the dynamics fit of 22 features from 4 samples a controller is what kept GPS 1.1-2x above the
# oracle (docs/overtaking.md). bench/overtaking.py runs this sweep with sweeps/overtaking.yaml.
out: bench/out/overtaking
set: {eval.episodes: 4}
grids:
  - algo: gps
    steps: 3000
    scenario: [overtake, overtake_blocked, overtake_curve]
    obstacle: true
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: [[dy, dphi, v, gap, dv_front, dlat_front, y_route, obst_gap, obst_dv,
                          obst_dlat]]
    seed: [0, 1, 2, 3, 4]
  # ... and with GPS's step rule on pooled starts (gps.step_starts, issue #14's roundabout
  # recipe)
  - algo: gps
    steps: 3000
    scenario: [overtake, overtake_blocked, overtake_curve]
    obstacle: true
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: [[dy, dphi, v, gap, dv_front, dlat_front, y_route, obst_gap, obst_dv,
                          obst_dlat]]
    gps.step_starts: pooled
    seed: [0, 1, 2, 3, 4]
