# GPS with the lane-change prior on the free overtaking task at 8,000 env steps (beyond the
# comparison's 3,000: how close it gets to the oracle). Its own folder root: a sweep resumes a
# run of the same keys, whatever its budget, so these must not share folders with the
# 3,000-step runs of sweeps/overtaking.yaml. bench/overtaking.py runs both.
out: bench/out/overtaking_long
set: {eval.episodes: 4}
grid:
  algo: gps
  steps: 8000
  scenario: overtake
  obstacle: true
  gps.initial_controllers: [[lane_keep, lane_change_left]]
  seed: [0, 1, 2, 3, 4]
