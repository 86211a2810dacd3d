# Issue #9: the unsafe gap on the second geometry (overtake_curve_blocked: the bend of
# overtake_curve with the blocker of overtake_blocked). GPS with the lane-change prior (all 22
# features; the 10 of sweeps/overtaking_local.yaml), GPS on the passing state with the near term
# (as sweeps/overtaking_near.yaml's default-gradient rows) and CEM, at the budgets of the
# straight blocked task. bench/overtaking.py runs this sweep with sweeps/overtaking.yaml.
out: bench/out/overtaking
set: {eval.episodes: 4}
grids:
  - algo: gps
    steps: 3000
    scenario: overtake_curve_blocked
    obstacle: true
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: [[], [dy, dphi, v, gap, dv_front, dlat_front, y_route, obst_gap,
                              obst_dv, obst_dlat]]
    seed: [0, 1, 2, 3, 4]
  - algo: gps
    steps: 6000
    scenario: overtake_curve_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: [[dy, dphi, v, gap, dv_front, dlat_front, y_route, obst_gap, obst_dv,
                          obst_dlat, near_ds, near_dv, near_dlat]]
    seed: [0, 1, 2, 3, 4]
  # ... and with the lane-change prior keeping its lane for 3 s first (pd.lane_change_delay, as
  # in sweeps/overtaking_near.yaml), 10 seeds
  - algo: gps
    steps: 6000
    scenario: overtake_curve_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: [[dy, dphi, v, gap, dv_front, dlat_front, y_route, obst_gap, obst_dv,
                          obst_dlat, near_ds, near_dv, near_dlat]]
    pd.lane_change_delay: 3.0
    seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  # ... and with one lane-change local solution per delay (pd.lane_change_delays)
  - algo: gps
    steps: 6000
    scenario: overtake_curve_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: [[dy, dphi, v, gap, dv_front, dlat_front, y_route, obst_gap, obst_dv,
                          obst_dlat, near_ds, near_dv, near_dlat]]
    pd.lane_change_delays: [[2.0, 3.0, 4.0]]
    seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  # ... and with the network also on its own states (DAgger-style: one network-driven episode
  # per iteration, labelled by the local controllers, targets clipped to the action bounds, as
  # configs/one_network.yaml) over 15,000 env steps: the distilled network's row (its held-out
  # evaluation is bench/overtaking.py's eval_global.json)
  - algo: gps
    steps: 15000
    scenario: overtake_curve_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: [[dy, dphi, v, gap, dv_front, dlat_front, y_route, obst_gap, obst_dv,
                          obst_dlat, near_ds, near_dv, near_dlat]]
    pd.lane_change_delays: [[2.0, 3.0, 4.0]]
    gps.global_rollouts: 1
    gps.global_clip_targets: true
    seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  # ... and the same with a wall beyond the passing lane's centre (cost.alpha_left_edge: every
  # run above swerves about 1 m past it, towards the oncoming lane, where seed 7 meets a car)
  - algo: gps
    steps: 15000
    scenario: overtake_curve_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    env.cost.alpha_left_edge: [10.0, 100.0]
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: [[dy, dphi, v, gap, dv_front, dlat_front, y_route, obst_gap, obst_dv,
                          obst_dlat, near_ds, near_dv, near_dlat]]
    pd.lane_change_delays: [[2.0, 3.0, 4.0]]
    gps.global_rollouts: 1
    gps.global_clip_targets: true
    seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  - algo: cem
    steps: 6000
    # the stored runs' start, as GPS's PD start (auto now also brakes for the front vehicle)
    cem.initial_controller: lane_keep
    scenario: overtake_curve_blocked
    obstacle: true
    seed: [0, 1, 2, 3, 4]
  # SAC on the state and cost of the near-term rows, at its budget of the comparison (about
  # 30 min a run here)
  - algo: sac
    steps: 100000
    scenario: overtake_curve_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    seed: [0, 1, 2]
  # the network on its own states with GPS's step rule on pooled starts (gps.step_starts: with
  # random starts the measured improvement otherwise moves with how easy a batch's starts were;
  # issue #14's roundabout recipe), as sweeps/overtaking_near.yaml's row on the straight road
  - algo: gps
    steps: 15000
    scenario: overtake_curve_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: [[dy, dphi, v, gap, dv_front, dlat_front, y_route, obst_gap, obst_dv,
                          obst_dlat, near_ds, near_dv, near_dlat]]
    pd.lane_change_delays: [[2.0, 3.0, 4.0]]
    gps.global_rollouts: 1
    gps.global_clip_targets: true
    gps.step_starts: pooled
    seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  # ... and the same with the wall beyond the passing lane's centre (cost.alpha_left_edge 10)
  - algo: gps
    steps: 15000
    scenario: overtake_curve_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    env.cost.alpha_left_edge: 10.0
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: [[dy, dphi, v, gap, dv_front, dlat_front, y_route, obst_gap, obst_dv,
                          obst_dlat, near_ds, near_dv, near_dlat]]
    pd.lane_change_delays: [[2.0, 3.0, 4.0]]
    gps.global_rollouts: 1
    gps.global_clip_targets: true
    gps.step_starts: pooled
    seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  # ... and the step rule on pooled starts taking 2 standard errors of the batches' mean cost
  # off the measured improvement (gps.step_noise_z, issue #14's roundabout recipe)
  - algo: gps
    steps: 15000
    scenario: overtake_curve_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: [[dy, dphi, v, gap, dv_front, dlat_front, y_route, obst_gap, obst_dv,
                          obst_dlat, near_ds, near_dv, near_dlat]]
    pd.lane_change_delays: [[2.0, 3.0, 4.0]]
    gps.global_rollouts: 1
    gps.global_clip_targets: true
    gps.step_starts: pooled
    gps.step_noise_z: 2.0
    seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  # ... and the dynamics fit checked against its own samples (gps.dyn_fit_tolerance 2: a fit
  # whose Laplace cost of the sampled policy is off the batch's cost by more than 2x is refitted
  # with 10x the ridge; issue #14's roundabout recipe)
  - algo: gps
    steps: 15000
    scenario: overtake_curve_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: [[dy, dphi, v, gap, dv_front, dlat_front, y_route, obst_gap, obst_dv,
                          obst_dlat, near_ds, near_dv, near_dlat]]
    pd.lane_change_delays: [[2.0, 3.0, 4.0]]
    gps.global_rollouts: 1
    gps.global_clip_targets: true
    gps.step_starts: pooled
    gps.step_noise_z: 2.0
    gps.dyn_fit_tolerance: 2.0
    seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  # ... and the same with the wall beyond the passing lane's centre (cost.alpha_left_edge 10),
  # and with the network also on 3 perturbed copies of each state (gps.global_augment 3)
  - algo: gps
    steps: 15000
    scenario: overtake_curve_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    env.cost.alpha_left_edge: 10.0
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: [[dy, dphi, v, gap, dv_front, dlat_front, y_route, obst_gap, obst_dv,
                          obst_dlat, near_ds, near_dv, near_dlat]]
    pd.lane_change_delays: [[2.0, 3.0, 4.0]]
    gps.global_rollouts: 1
    gps.global_clip_targets: true
    gps.step_starts: pooled
    gps.step_noise_z: 2.0
    gps.dyn_fit_tolerance: 2.0
    seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  - algo: gps
    steps: 15000
    scenario: overtake_curve_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: [[dy, dphi, v, gap, dv_front, dlat_front, y_route, obst_gap, obst_dv,
                          obst_dlat, near_ds, near_dv, near_dlat]]
    pd.lane_change_delays: [[2.0, 3.0, 4.0]]
    gps.global_rollouts: 1
    gps.global_augment: 3
    gps.global_clip_targets: true
    gps.step_starts: pooled
    gps.step_noise_z: 2.0
    gps.dyn_fit_tolerance: 2.0
    seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  # ... and the network on more of its own states: 2 network episodes an iteration
  - algo: gps
    steps: 15000
    scenario: overtake_curve_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: [[dy, dphi, v, gap, dv_front, dlat_front, y_route, obst_gap, obst_dv,
                          obst_dlat, near_ds, near_dv, near_dlat]]
    pd.lane_change_delays: [[2.0, 3.0, 4.0]]
    gps.global_rollouts: 2
    gps.global_clip_targets: true
    gps.step_starts: pooled
    gps.step_noise_z: 2.0
    gps.dyn_fit_tolerance: 2.0
    seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
