name: overtake_curve
description: >-
  The overtaking task of 'overtake' on a second geometry: a two-lane-per-direction road with a
  90-degree left bend of radius 60 m (40 m straight, the arc, 100 m straight). The slow front
  vehicle (4 m/s, slowing to 2 m/s after 3 s) starts 25 m ahead of the ego in lane 0, so the
  pass happens in the bend; the passing lane has the sparse eastbound traffic of 'straight'.
  Ten seconds (100 steps), lane-relative reference, overtaking state. Run it with --obstacle.
net:
  nodes: overtake_curve.nod.xml
  edges: overtake_curve.edg.xml
  connections: null
  netconvert_args: []
routes: overtake_curve.rou.xml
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
