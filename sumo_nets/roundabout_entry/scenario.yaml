name: roundabout_entry
description: >-
  A roundabout entry with dense ring traffic: the four-arm single-lane roundabout of
  sumo_nets/roundabout (ring lane radius 21.6 m, counter-clockwise). The ego enters from the
  south arm (S_in) and leaves at the first exit, east (E_out), a quarter turn, starting about
  20 m before the entry. Ring traffic from the west and north arms passes the entry (a car
  every 9 s from the west, two every 27 s from the north) and has priority: the ego must wait
  at the entry for a safe gap (the give-way rule, docs/junctions.md) and then merge. The
  traffic is deterministic; each start waits a seeded extra warm-up of up to 54 s
  (sim.warmup_jitter, two of the north arm's periods), split into 8 slices.
net:
  nodes: roundabout_entry.nod.xml
  edges: roundabout_entry.edg.xml
routes: roundabout_entry.rou.xml
observation: conflicts
ego:
  route: [S_in, ring_SE, E_out]
  start_pos: 70.0
  v_ref: 8.0
  randomize:
    pos: [-2.0, 2.0]
    lateral: [-0.4, 0.4]
    heading: [-0.05, 0.05]
    speed: [5.0, 9.0]
sim:
  step_length: 0.1
  horizon: 100
  warmup: 40.0
  warmup_jitter: 54.0
  phase_slices: 8
