name: junction
description: >-
  A 4-arm priority junction (no traffic light) at the origin; W-E is the main road, N-S the
  side road, one 3.2 m lane per direction. The ego approaches eastbound on W_in (96 m) and
  turns right into S_out (136 m) along a circular internal lane of radius 12.6 m drawn in
  junction.con.xml. It starts about 18 m before the junction. Background traffic: oncoming
  E->W (priority), crossing N->S and S->N (yield to the main road) and oncoming left turners
  E->S into the ego's exit edge.
net:
  nodes: junction.nod.xml
  edges: junction.edg.xml
  connections: junction.con.xml
  netconvert_args: []
routes: junction.rou.xml
ego:
  route: [W_in, S_out]
  lane: 0
  start_pos: 78.0
  v_ref: 7.0
  length: 4.5
  width: 1.8
  wheelbase: 2.7
  accel_limit: 4.0
  steer_limit: 0.5
  randomize:
    pos: [-2.0, 2.0]
    lateral: [-0.4, 0.4]
    heading: [-0.05, 0.05]
    speed: [5.0, 9.0]
  conditions: 1
  condition_spacing: 5.0
sim:
  step_length: 0.1
  horizon: 60
  warmup: 20.0
  ego_clearance: 8.0
obstacle:
  gap: 20.0
  speed_profile: [[0.0, 4.0], [3.0, 4.0], [4.0, 2.5]]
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
