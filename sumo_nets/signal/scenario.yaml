name: signal
description: >-
  A signalised 4-arm intersection at the origin with netconvert's fixed-time program (90 s
  cycle: W-E green 42 s, yellow 3 s, then N-S), one 3.2 m lane per direction. The ego drives
  straight through eastbound, W_in (about 113 m) to E_out, starting about 40 m before its stop
  line; crossing traffic on its green, oncoming traffic and left turners, none ahead of
  the ego on its approach. Each start waits a seeded extra
  warm-up of up to one cycle (sim.warmup_jitter: auto), so some starts meet red, some green and
  some a light that turns yellow on the way.
net:
  nodes: signal.nod.xml
  edges: signal.edg.xml
routes: signal.rou.xml
ego:
  route: [W_in, E_out]
  start_pos: 72.0
  v_ref: 8.0
  randomize:
    pos: [-2.0, 2.0]
    lateral: [-0.4, 0.4]
    heading: [-0.05, 0.05]
    speed: [5.0, 9.0]
sim:
  step_length: 0.1
  horizon: 80
  warmup: 20.0
