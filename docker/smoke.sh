#!/usr/bin/env bash
# Build the image on a machine without registry access and prove it: a short GPS training, an
# evaluation and a self-contained recording inside the container, files owned by the caller, a
# screenshot of that recording on the host (the image has no GUI; needs xvfb-run and the host's
# .venv from scripts/setup.sh), and the image size.
#   bash docker/smoke.sh            (needs docker + debootstrap: apt-get install docker.io debootstrap;
#                                    a running dockerd, e.g. dockerd --storage-driver=vfs &)
# With a registry, skip step 1: `docker pull python:3.11-slim` gives the same base image name.
set -euo pipefail
cd "$(dirname "$0")/.."
IMAGE=${IMAGE:-gps-sumo}

# 1. the base image, made locally when no registry is reachable
if ! docker image inspect python:3.11-slim >/dev/null 2>&1; then
  ROOTFS=$(mktemp -d /tmp/gps-sumo-rootfs.XXXXXX)
  debootstrap --variant=minbase --include=python3,python3-pip,python3-venv,ca-certificates \
    bookworm "$ROOTFS" >/dev/null
  rm -f "$ROOTFS"/usr/lib/python3*/EXTERNALLY-MANAGED
  tar -C "$ROOTFS" -c . | docker import - python:3.11-slim >/dev/null
  rm -rf "$ROOTFS"
fi

# 2. a local torch wheel and this machine's CA bundle, when there are
for wheel in /opt/wheels/torch-2.13.0*.whl; do [ -f "$wheel" ] && cp -n "$wheel" docker/wheels/; done
[ -f /etc/ssl/certs/ca-certificates.crt ] && cp /etc/ssl/certs/ca-certificates.crt docker/certs/

# 3. build (host network: pip and apt inside the build use the machine's network set-up)
t0=$(date +%s)
docker build --network host -f docker/Dockerfile -t "$IMAGE" . >/tmp/gps-sumo-docker-build.log
echo "smoke: built $IMAGE in $(( $(date +%s) - t0 )) s (log: /tmp/gps-sumo-docker-build.log)"

# 4. train, evaluate, as the calling user, into a host folder
RUNS=$(mktemp -d /tmp/gps-sumo-docker-runs.XXXXXX)
run() { docker run --rm --user "$(id -u):$(id -g)" -v "$RUNS:/app/runs" "$IMAGE" "$@"; }
RUN=$(run train --algo gps --scenario straight --steps 200 --set eval.episodes=1 | tail -n 1)
echo "smoke: trained $RUN"
run eval "$RUN" --episodes 1 | grep -E '"(cost_mean|success_rate)"'
stat -c "smoke: metrics.csv owned by %U" "$RUNS/${RUN#runs/}/metrics.csv"
run replay "$RUN" --record >/dev/null
if [ -x .venv/bin/gps-sumo ]; then
  t0=$(date +%s)
  .venv/bin/gps-sumo replay "$RUNS/${RUN#runs/}" --episode 0 --screenshot "$RUNS/frame.png" \
    --at 2 >/dev/null 2>&1
  echo "smoke: the container's recording rendered on the host in $(( $(date +%s) - t0 )) s:" \
    "$(stat -c %s "$RUNS/frame.png") bytes, $RUNS/frame.png"
fi
docker image inspect "$IMAGE" --format 'smoke: image size {{.Size}} bytes'
