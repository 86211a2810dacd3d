name: left_turn
description: >-
  An unprotected left turn across an oncoming flow: a 4-arm priority junction (no light) at the
  origin, W-E the main road, one 3.2 m lane per direction. The ego drives eastbound on W_in and
  turns left into N_out, starting about 25 m before the junction. The oncoming flow (straight
  on every 10 s, turning right into the ego's exit every 30 s) has priority: the ego must wait
  at the junction's edge for a safe gap (the give-way rule, docs/junctions.md) and then turn.
  The traffic is deterministic; each start waits a seeded extra warm-up of up to 60 s
  (sim.warmup_jitter), split into 8 slices, so starts meet an open road, a closing gap and a
  queue of oncoming cars.
net:
  nodes: left_turn.nod.xml
  edges: left_turn.edg.xml
routes: left_turn.rou.xml
observation: conflicts
ego:
  route: [W_in, N_out]
  start_pos: 85.0
  v_ref: 8.0
  randomize:
    pos: [-2.0, 2.0]
    lateral: [-0.4, 0.4]
    heading: [-0.05, 0.05]
    speed: [5.0, 9.0]
sim:
  step_length: 0.1
  horizon: 100
  warmup: 30.0
  warmup_jitter: 60.0
  phase_slices: 8
