"""A built-in scenario copied without its background traffic (an empty route file): for tests
that place vehicles at known positions themselves."""

from __future__ import annotations

import shutil
from pathlib import Path

from gps_sumo.scenario.loader import nets_root


def quiet_copy(parent: Path, name: str) -> Path:
    """``sumo_nets/<name>`` copied into ``parent`` with its ``<name>.rou.xml`` emptied."""
    folder = parent / name
    shutil.copytree(nets_root() / name, folder, ignore=shutil.ignore_patterns(".build"))
    (folder / f"{name}.rou.xml").write_text("<routes/>\n")
    return folder
