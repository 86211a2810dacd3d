name: roundabout
description: >-
  A four-arm single-lane roundabout (ring lane radius 21.6 m, counter-clockwise), declared
  explicitly with <roundabout> in roundabout.edg.xml; ring nodes have a 8 m corner radius so
  entries and exits are gentle (radius about 11 m). The ego enters from the south arm
  (S_in), passes the east exit, and leaves at the second exit, north (N_out): a half turn
  round the ring. It starts about 10 m before the entry. Circulating background traffic
  enters from the west, east and north arms.
net:
  nodes: roundabout.nod.xml
  edges: roundabout.edg.xml
  connections: null
  netconvert_args: []
routes: roundabout.rou.xml
ego:
  route: [S_in, ring_SE, ring_EN, N_out]
  lane: 0
  start_pos: 80.0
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
  condition_spacing: 5.0
sim:
  step_length: 0.1
  horizon: 110
  warmup: 30.0
  ego_clearance: 8.0
obstacle:
  gap: 20.0
  speed_profile: [[0.0, 5.0], [4.0, 5.0], [5.0, 3.0]]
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
