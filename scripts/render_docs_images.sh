#!/usr/bin/env bash
# Regenerate docs/images/ (see docs/replay.md): trains three tiny GPS runs (800 env steps,
# seed 0, ~1 min each on 2 cores) into RUNS (default: a temporary folder) and renders one
# episode of each in sumo-gui with bench/render_replay.py (needs xvfb-run or a display).
#   bash scripts/render_docs_images.sh [RUNS]
set -euo pipefail
cd "$(dirname "$0")/.."
PY=.venv/bin/python
RUNS=${1:-$(mktemp -d /tmp/render_docs_runs.XXXXXX)}
OUT=docs/images
mkdir -p "$OUT"

train() {  # prints the run folder (the last line gps-sumo train prints)
  "$PY" -m gps_sumo.cli train --algo gps --steps 800 --seed 0 --out "$RUNS" "$@" | tail -n 1
}

junction=$(train --scenario junction)
roundabout=$(train --scenario roundabout)
straight=$(train --scenario straight --obstacle)

render() { "$PY" bench/render_replay.py --out "$OUT" "$@"; }
# the right turn: the ego's outline every 0.5 s, the car mid-turn
render "$junction" --name junction_turn --at 3.8 --ghosts 0.5 --margin 6
# the same moment as sumo-gui shows it, around the ego, without overlays
render "$junction" --name junction_view --at 3.8 --view track --radius 22 --no-trail
# entry, half a turn round the ring, exit north
render "$roundabout" --name roundabout --at 7.0 --ghosts 1.0 --margin 8
# the slow obstacle (blue) ahead in the ego's lane, background traffic in the other lanes
render "$straight" --name straight_obstacle --at 4.5 --ghosts 1.0 --frame 24,-8,90,8 --aspect 3
# the CLI's own headless frame of a self-contained recording (gps-sumo replay --screenshot)
"$PY" -m gps_sumo.cli replay "$roundabout" --record > /dev/null
"$PY" -m gps_sumo.cli replay "$roundabout" --episode 0 --screenshot "$OUT/replay_screenshot.png" --at 7.0
ls -l "$OUT"
