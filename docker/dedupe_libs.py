"""Slim the virtual environment of the image (run in the build: ``python dedupe_libs.py
SITE_PACKAGES``; prints what it saved):

* files of the eclipse-sumo wheel that are byte-identical to files of the libsumo wheel
  (``eclipse_sumo.libs`` and ``libsumo.libs`` ship the same ~230 MB of bundled libraries,
  ``sumo/data`` and ``sumo_data/data`` the same data files) become relative symlinks;
* the GUI programs ``sumo-gui`` and ``netedit`` go (the image is headless; ``sumo``,
  ``netconvert`` and the other command-line programs stay), and so do SUMO's Python scripts
  (``sumo/tools``, 65 MB: gps-sumo imports ``traci`` and ``sumolib`` from their own wheels);
* torch's C++ headers (``torch/include``, only needed to compile extensions) go.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import sys
from pathlib import Path

TWINS = (("libsumo.libs", "eclipse_sumo.libs"), ("sumo/data", "sumo_data/data"))
REMOVE = ("sumo/bin/sumo-gui", "sumo/bin/netedit", "sumo/tools", "torch/include")


def digest(path: Path) -> str:
    h = hashlib.sha256()
    with path.open("rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def size(path: Path) -> int:
    if path.is_file():
        return path.stat().st_size
    return sum(p.stat().st_size for p in path.rglob("*") if p.is_file() and not p.is_symlink())


def link_twins(keep: Path, drop: Path) -> int:
    """Replace files under ``drop`` identical to files under ``keep``; returns bytes saved."""
    originals = {digest(p): p for p in keep.rglob("*") if p.is_file() and not p.is_symlink()}
    saved = 0
    for path in sorted(drop.rglob("*")):
        if path.is_file() and not path.is_symlink():
            twin = originals.get(digest(path))
            if twin is not None:
                saved += path.stat().st_size
                path.unlink()
                path.symlink_to(os.path.relpath(twin, path.parent))
    return saved


def main() -> None:
    site = Path(sys.argv[1])
    saved = 0
    for keep, drop in TWINS:
        if (site / keep).is_dir() and (site / drop).is_dir():
            saved += link_twins(site / keep, site / drop)
    for name in REMOVE:
        path = site / name
        if path.exists():
            saved += size(path)
            shutil.rmtree(path) if path.is_dir() else path.unlink()
    print(f"dedupe_libs: {saved / 1e6:.0f} MB saved")


if __name__ == "__main__":
    main()
