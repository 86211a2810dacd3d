#!/usr/bin/env bash
# One-shot set-up on a fresh Debian/Ubuntu machine: system libraries for the SUMO wheels,
# a virtual environment in .venv with CPU torch 2.13.0 and gps-sumo (editable, with dev
# tools and the docs site's mkdocs).
# Idempotent: a second run only checks. Used by the README's commands and by .ci/run. The
# install steps themselves are scripts/install.sh, which docker/Dockerfile runs too.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install.sh system
stamp=.venv/.gps-sumo-installed
if [ ! -f "$stamp" ] || [ pyproject.toml -nt "$stamp" ] || [ scripts/install.sh -nt "$stamp" ]; then
  echo "setup: installing Python packages (CPU torch 2.13.0 first, never an unpinned torch)" >&2
  bash scripts/install.sh python .venv "-e .[dev,ray,video,docs]"
  touch "$stamp"
fi
echo "setup: ready ($(.venv/bin/python -c 'import torch, libsumo; print("torch", torch.__version__, "|", libsumo.getVersion()[1])'))" >&2
