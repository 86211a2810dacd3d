name: straight
description: >-
  A straight 400 m road with two 3.2 m lanes per direction. The ego follows lane 0 (the
  rightmost) of the eastbound edge 'fwd'; background traffic drives in the eastbound
  overtaking lane (lane 1, no lane changes) and in both oncoming lanes. In the obstacle
  variant a slow front vehicle in the ego's lane can be overtaken on the left.
net:
  nodes: straight.nod.xml
  edges: straight.edg.xml
  connections: null
  netconvert_args: []
routes: straight.rou.xml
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
sim:
  step_length: 0.1
  horizon: 50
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
  collision_cost: 1000.0
  offroad_cost: 1000.0
