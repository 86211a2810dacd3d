# Issue #9, the blocked variant: GPS with the lane-change prior on the passing state
# (observation: passing, the overtaking state plus the nearest car beside the ego with a signed
# centre-to-centre offset, near_ds, that keeps changing while the cars overlap) and the near
# term of the cost (cost.beta_near: the blocker beside the ego costs while the cars overlap),
# its local controllers on the 10 features of sweeps/overtaking_local.yaml plus the 3 near
# features (13). bench/overtaking.py runs this sweep with sweeps/overtaking.yaml.
out: bench/out/overtaking
set: {eval.episodes: 4}
grids:
  # the term's full gradient (Gauss-Newton): steering back into the lane is what it teaches
  - algo: gps
    steps: 3000
    scenario: overtake_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: [100.0, 300.0]
    env.cost.near_gradient: full
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: &near13 [[dy, dphi, v, gap, dv_front, dlat_front, y_route, obst_gap,
                                  obst_dv, obst_dlat, near_ds, near_dv, near_dlat]]
    seed: [0, 1, 2, 3, 4]
  # ... and with the lane-keeping start that brakes for the front vehicle as a third local
  # solution (it follows from the first iteration on)
  - algo: gps
    steps: 3000
    scenario: overtake_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 100.0
    env.cost.near_gradient: full
    gps.initial_controllers: [[lane_keep, lane_change_left, lane_keep_follow]]
    gps.local_features: *near13
    seed: [0, 1, 2, 3, 4]
  # the default: the gradient along the road only (the overlap held at the expansion point,
  # as eq. 12's lane gate): clearing the blocker means out-accelerating it (or dropping back)
  - algo: gps
    steps: 6000
    scenario: overtake_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: [300.0, 3000.0]
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: *near13
    seed: [0, 1, 2, 3, 4]
  # ... weight 1000, the one that passes: 10 seeds
  - algo: gps
    steps: 6000
    scenario: overtake_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: *near13
    seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  # ... with the lane-change prior keeping its lane for 2, 3 or 4 s first (pd.lane_change_delay;
  # on its own, noiseless, it hits the blocker or the obstacle on 100 / 70 / 40% of the
  # held-out starts): its early samples then reach the left lane beside or past the blocker,
  # not into it at once
  - algo: gps
    steps: 6000
    scenario: overtake_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: *near13
    pd.lane_change_delay: [2.0, 3.0, 4.0]
    seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  # ... with one lane-change local solution per delay (pd.lane_change_delays), GPS's samples
  # choosing among them
  - algo: gps
    steps: 6000
    scenario: overtake_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: *near13
    pd.lane_change_delays: [[2.0, 3.0, 4.0], [0.0, 2.0, 4.0]]
    seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  # ... over 15,000 env steps with the network's targets clipped to the action bounds, and
  # with the network also on its own states (gps.global_rollouts 1, DAgger-style: one
  # network-driven episode per iteration, labelled by the local controllers, as
  # configs/one_network.yaml) or not (0): the distilled network's rows (its held-out evaluation
  # is bench/overtaking.py's eval_global.json)
  - algo: gps
    steps: 15000
    scenario: overtake_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: *near13
    pd.lane_change_delays: [[2.0, 3.0, 4.0]]
    gps.global_rollouts: [1, 0]
    gps.global_clip_targets: true
    seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  # ... and with 3 perturbed copies of every buffered state in the network's regression
  # (gps.global_augment, labelled by their local controller as in configs/one_network.yaml's
  # measurements, docs/global_policy.md)
  - algo: gps
    steps: 15000
    scenario: overtake_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: *near13
    pd.lane_change_delays: [[2.0, 3.0, 4.0]]
    gps.global_rollouts: 1
    gps.global_clip_targets: true
    gps.global_augment: 3
    seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  # ... and the full gradient at that weight and budget (the rows above differ from it in the
  # gradient only)
  - algo: gps
    steps: 6000
    scenario: overtake_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    env.cost.near_gradient: full
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: *near13
    seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  # CEM on the same state and cost, at its budget of the comparison
  - algo: cem
    steps: 6000
    # the stored runs' start, as GPS's PD start (auto now also brakes for the front vehicle)
    cem.initial_controller: lane_keep
    scenario: overtake_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    seed: [0, 1, 2, 3, 4]
  # SAC on the same state and cost, at its budget of the comparison (about 30 min a run here)
  - algo: sac
    steps: 100000
    scenario: overtake_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    seed: [0, 1, 2]
  # ... and the network on its own states with a wall beyond the passing lane's centre
  # (cost.alpha_left_edge 10, as the bend's row in sweeps/overtaking_curve_blocked.yaml)
  - algo: gps
    steps: 15000
    scenario: overtake_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    env.cost.alpha_left_edge: 10.0
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: *near13
    pd.lane_change_delays: [[2.0, 3.0, 4.0]]
    gps.global_rollouts: 1
    gps.global_clip_targets: true
    seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  # ... and the network on its own states with GPS's step rule on pooled starts
  # (gps.step_starts: with random starts the measured improvement otherwise moves with how easy
  # a batch's starts were; issue #14's roundabout recipe)
  - algo: gps
    steps: 15000
    scenario: overtake_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: *near13
    pd.lane_change_delays: [[2.0, 3.0, 4.0]]
    gps.global_rollouts: 1
    gps.global_clip_targets: true
    gps.step_starts: pooled
    seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  # ... and the same with the wall beyond the passing lane's centre (cost.alpha_left_edge 10)
  - algo: gps
    steps: 15000
    scenario: overtake_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    env.cost.alpha_left_edge: 10.0
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: *near13
    pd.lane_change_delays: [[2.0, 3.0, 4.0]]
    gps.global_rollouts: 1
    gps.global_clip_targets: true
    gps.step_starts: pooled
    seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  # ... and the step rule on pooled starts taking 2 standard errors of the batches' mean cost
  # off the measured improvement (gps.step_noise_z, issue #14's roundabout recipe)
  - algo: gps
    steps: 15000
    scenario: overtake_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: *near13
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
    scenario: overtake_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: *near13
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
    scenario: overtake_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    env.cost.alpha_left_edge: 10.0
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: *near13
    pd.lane_change_delays: [[2.0, 3.0, 4.0]]
    gps.global_rollouts: 1
    gps.global_clip_targets: true
    gps.step_starts: pooled
    gps.step_noise_z: 2.0
    gps.dyn_fit_tolerance: 2.0
    seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  - algo: gps
    steps: 15000
    scenario: overtake_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: *near13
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
    scenario: overtake_blocked
    obstacle: true
    env.observation: passing
    env.cost.beta_near: 1000.0
    gps.initial_controllers: [[lane_keep, lane_change_left]]
    gps.local_features: *near13
    pd.lane_change_delays: [[2.0, 3.0, 4.0]]
    gps.global_rollouts: 2
    gps.global_clip_targets: true
    gps.step_starts: pooled
    gps.step_noise_z: 2.0
    gps.dyn_fit_tolerance: 2.0
    seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
