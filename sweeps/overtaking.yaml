# The overtaking comparison (issue #9, docs/overtaking.md) on overtake, overtake_blocked and
# overtake_curve (a second geometry, the pass in a bend): GPS (from the paper's
# lane-keeping PD start alone, and with a second local controller per condition started from a
# lane-change prior), CEM and SAC on the overtaking tasks, at the budgets of the paper
# comparison (GPS 3,000, CEM 6,000, SAC 100,000 env steps; GPS/CEM 5 seeds, SAC 3).
#   gps-sumo sweep sweeps/overtaking.yaml --workers 1
# Re-running skips finished runs and resumes interrupted ones; bench/overtaking.py builds the
# report from them (and runs this sweep itself).
out: bench/out/overtaking
set: {eval.episodes: 4}
grids:
  - algo: gps
    steps: 3000
    scenario: [overtake, overtake_blocked, overtake_curve]
    obstacle: true
    seed: [0, 1, 2, 3, 4]
  - algo: gps
    steps: 3000
    scenario: [overtake, overtake_blocked, overtake_curve]
    obstacle: true
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    seed: [0, 1, 2, 3, 4]
  - algo: cem
    steps: 6000
    # the stored runs' start, as GPS's PD start (auto now also brakes for the front vehicle)
    cem.initial_controller: lane_keep
    scenario: [overtake, overtake_blocked, overtake_curve]
    obstacle: true
    seed: [0, 1, 2, 3, 4]
  - algo: sac
    steps: 100000
    scenario: [overtake, overtake_curve]
    obstacle: true
    seed: [0, 1, 2]
  - algo: gps
    steps: 3000
    scenario: overtake_blocked
    obstacle: true
    gps.samples_per_condition: 8
    seed: [0, 1, 2, 3, 4]
