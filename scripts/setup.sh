#!/usr/bin/env bash
# One-shot set-up on a fresh Debian/Ubuntu machine: system libraries for the SUMO wheels,
# a virtual environment in .venv with CPU torch 2.13.0 and gps-sumo (editable, with dev tools).
# Idempotent: a second run only checks. Used by the README's commands and by .ci/run.
set -euo pipefail
cd "$(dirname "$0")/.."

need=()
for pkg in libgl1 libx11-6 libxext6 libxrender1 libexpat1 libatomic1 xvfb xauth; do
  dpkg -s "$pkg" >/dev/null 2>&1 || need+=("$pkg")
done
if [ ${#need[@]} -gt 0 ]; then
  echo "setup: installing system libraries: ${need[*]}" >&2
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${need[@]}" >/dev/null
fi

PY=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  echo "setup: creating .venv" >&2
  "$PY" -m venv .venv
fi
stamp=.venv/.gps-sumo-installed
if [ ! -f "$stamp" ] || [ pyproject.toml -nt "$stamp" ]; then
  echo "setup: installing Python packages (CPU torch 2.13.0 first, never an unpinned torch)" >&2
  .venv/bin/python -m pip install -q --upgrade pip 2>&1 | grep -v "^WARNING: Location" || true
  .venv/bin/python -m pip install -q "torch==2.13.0" 2>&1 | grep -v "^WARNING: Location" || true
  .venv/bin/python -m pip install -q -e ".[dev,ray,video]" 2>&1 | grep -v "^WARNING: Location" || true
  .venv/bin/python -c "import torch, libsumo, sumolib, gymnasium, stable_baselines3, sklearn" \
    || { echo "setup: the Python environment is incomplete (see pip's output above)" >&2; exit 1; }
  touch "$stamp"
fi
echo "setup: ready ($(.venv/bin/python -c 'import torch, libsumo; print("torch", torch.__version__, "|", libsumo.getVersion()[1])'))" >&2
