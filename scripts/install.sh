#!/usr/bin/env bash
# The install steps shared by scripts/setup.sh (and so by .ci/run) and docker/Dockerfile, so that
# CI proves the image's installation too.
#
#   install.sh system              the host: the system libraries libsumo and netconvert link
#                                  (ldd), libGL, and xvfb/xauth for headless sumo-gui screenshots;
#                                  apt-get (sudo when not root), only what is missing
#   install.sh system --runtime    a Docker image: the same libraries, but libGL from the glvnd
#                                  packages alone, unpacked rather than installed (nothing opens a
#                                  GL context, so Mesa and LLVM, ~350 MB, stay out); no xvfb
#   install.sh python VENV TARGET [--wheels DIR] [--torch-index URL]
#                                  a virtual environment VENV (made when missing) with CPU torch
#                                  2.13.0 first, then `pip install TARGET` (e.g. '-e .[dev]' or
#                                  /src; '-': torch alone, a Docker layer of its own). torch comes from DIR when it holds the wheel, else from
#                                  URL when given, else from pip's own configuration: pip never
#                                  resolves an unpinned torch (that pulls a multi-GB CUDA build)
set -euo pipefail

# what libsumo and netconvert link, besides libGL (one list for the host and the image)
LINKED_LIBS=(libx11-6 libxext6 libxrender1 libexpat1 libatomic1)
GL_DEBS=(libgl1 libglvnd0 libglx0)   # --runtime: unpacked; the host installs libgl1 itself
HOST_TOOLS=(xvfb xauth)              # headless sumo-gui (replay --screenshot, its test)
TORCH="torch==2.13.0"

die() { echo "install.sh: $*" >&2; exit 2; }

apt_install() {  # apt_install [--no-install-recommends] PKG...
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "$@" >/dev/null
}

system() {
  if [ "${1:-}" = "--runtime" ]; then
    apt_install --no-install-recommends "${LINKED_LIBS[@]}"
    local tmp
    tmp=$(mktemp -d)
    (cd "$tmp" && apt-get download "${GL_DEBS[@]}" >/dev/null)
    for deb in "$tmp"/*.deb; do dpkg-deb -x "$deb" /; done
    rm -rf "$tmp" /var/lib/apt/lists/* /var/cache/apt/*
    return
  fi
  [ $# -eq 0 ] || die "system: unknown option '$1' (valid: --runtime)"
  local need=() pkg
  for pkg in "${LINKED_LIBS[@]}" libgl1 "${HOST_TOOLS[@]}"; do
    dpkg -s "$pkg" >/dev/null 2>&1 || need+=("$pkg")
  done
  if [ ${#need[@]} -gt 0 ]; then
    echo "install.sh: installing system libraries: ${need[*]}" >&2
    apt_install "${need[@]}"
  fi
}

quiet_pip() {  # pip's output without its noise about script locations
  "$VENV/bin/python" -m pip install -q "$@" 2>&1 | { grep -v "^WARNING: Location" || true; }
  return "${PIPESTATUS[0]}"
}

python_env() {
  [ $# -ge 2 ] || die "python: usage: install.sh python VENV TARGET [--wheels DIR] [--torch-index URL]"
  VENV=$1 TARGET=$2
  shift 2
  local wheels="" index=""
  while [ $# -gt 0 ]; do
    case $1 in
      --wheels) wheels=${2:?--wheels needs a folder}; shift 2 ;;
      --torch-index) index=${2:?--torch-index needs a URL}; shift 2 ;;
      *) die "python: unknown option '$1' (valid: --wheels DIR, --torch-index URL)" ;;
    esac
  done
  [ -x "$VENV/bin/python" ] || "${PYTHON:-python3}" -m venv "$VENV"
  quiet_pip --upgrade pip
  local wheel=""
  if [ -n "$wheels" ]; then
    wheel=$(find "$wheels" -maxdepth 1 -name 'torch-2.13.0*.whl' 2>/dev/null | head -n 1)
  fi
  if [ -n "$wheel" ]; then
    quiet_pip "$wheel"
  elif [ -n "$index" ]; then
    quiet_pip "$TORCH" --index-url "$index"
  else
    quiet_pip "$TORCH"
  fi
  [ "$TARGET" != "-" ] || return 0
  # shellcheck disable=SC2086  # TARGET may be '-e .[extras]'
  quiet_pip $TARGET
  "$VENV/bin/python" -c "import torch, libsumo, sumolib, gymnasium, stable_baselines3, sklearn" \
    || die "the Python environment in $VENV is incomplete (see pip's output above)"
}

case ${1:-} in
  system) shift; system "$@" ;;
  python) shift; python_env "$@" ;;
  *) die "usage: install.sh system [--runtime] | install.sh python VENV TARGET [options]" ;;
esac
