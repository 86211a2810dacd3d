# The paper's comparison (docs/results.md): GPS and CEM 5 seeds, SAC 3 seeds, on the three
# scenarios with and without the slow front vehicle, at the budgets of the stored comparison.
#   gps-sumo sweep sweeps/paper_comparison.yaml --workers 2
# Re-running skips finished runs and resumes interrupted ones. SAC's 18 runs take ~23 min each
# with two at once on 2 cores; bench/paper_comparison.py builds the report from such runs.
out: runs/sweeps/paper_comparison
# Every grid keeps the stored comparison's training evaluation (2 starts a round: the default
# now, auto, evaluates 10) and GPS the paper's PD start (the default now, auto, also brakes for
# the front vehicle on the obstacle tasks).
grids:
  - algo: gps
    steps: 3000
    eval.episodes: 2
    gps.initial_controllers: [[lane_keep]]
    scenario: [straight, junction, roundabout]
    obstacle: [false, true]
    seed: [0, 1, 2, 3, 4]
  - algo: cem
    steps: 6000
    # the stored runs' start, as GPS's PD start (auto now also brakes for the front vehicle)
    cem.initial_controller: lane_keep
    eval.episodes: 2
    scenario: [straight, junction, roundabout]
    obstacle: [false, true]
    seed: [0, 1, 2, 3, 4]
  - algo: sac
    steps: 100000
    eval.episodes: 2
    scenario: [straight, junction, roundabout]
    obstacle: [false, true]
    seed: [0, 1, 2]
