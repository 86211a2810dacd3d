name: overtake_blocked
description: >-
  The overtaking task of 'overtake' with an unsafe gap: a scripted car (the blocker) starts
  beside the ego in the passing lane, its front level with the ego's, and drives at 7 m/s
  without braking for the ego. Changing lanes at once hits it; the ego has to get clear of it
  first (out-accelerate it, the cheap way, or drop back behind it) or follow the slow vehicle.
  The passing lane's sparse background traffic is there as in 'overtake'. Run it with
  --obstacle.
net:
  nodes: overtake_blocked.nod.xml
  edges: overtake_blocked.edg.xml
  connections: null
  netconvert_args: []
routes: overtake_blocked.rou.xml
observation: overtaking
ego:
  route: [fwd]
  lane: 0
  start_pos: 30.0
  v_ref: 8.0
  length: 4.5
  width: 1.8
  wheelbase: 2.7
  accel_limit: 4.0
  steer_limit: 0.5
  randomize:
    pos: [-2.0, 2.0]
    lateral: [-0.4, 0.4]
    heading: [-0.05, 0.05]
    speed: [6.0, 10.0]
  conditions: 1
  condition_spacing: 20.0
  reference: nearest_lane
  lane_hysteresis: 0.2
sim:
  step_length: 0.1
  horizon: 100
  warmup: 20.0
  ego_clearance: 8.0
obstacle:
  gap: 25.0
  speed_profile: [[0.0, 4.0], [3.0, 4.0], [4.0, 2.0]]
  length: 4.5
  width: 1.8
blocker:
  lane: 1
  gap: 0.0
  speed_profile: [[0.0, 7.0]]
  length: 4.5
  width: 1.8
cost:
  alpha_lat: 1.0
  alpha_yaw: 2.0
  alpha_v: 0.2
  alpha_acc: 0.05
  alpha_steer: 2.0
  beta_gap: 1.0
  beta_dv: 1.0
  gap_threshold: 20.0
  lane_corridor: 2.6
  alpha_keep_right: 0.0
  collision_cost: 1000.0
  offroad_cost: 1000.0
