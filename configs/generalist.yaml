# One network over many generated roads (issue #31): the one-network recipe
# (configs/one_network.yaml) on a task set of generated roads, with a budget per road.
#
#   gps-sumo generate roads --count 10 --seed 1 --kinds curve junction roundabout
#   gps-sumo train --config configs/generalist.yaml --scenario roads --steps 16000
#   gps-sumo eval RUN --policy global --scenario ANOTHER_ROAD        # zero-shot
#
# Budget: 1,600 env steps per training road (--steps = 1600 x the number of roads; 5 GPS
# iterations). bench/generalist.py measures it against the number of roads on held-out
# generated roads (docs/report/generalisation.md). The preview observation shows the path's
# heading ahead and the road's v_ref, what lets one network tell roads apart; it holds no
# signal features, so signalised roads (kind signal) need a state of their own.
algo: gps
scenario: roads      # a task set: a folder with tasks.yaml (gps-sumo generate writes one)
steps: 16000
env:
  observation: preview
gps:
  global_mode: distil
  samples_per_condition: 3
  global_rollouts: 1
  global_clip_targets: true
  local_state: paper
