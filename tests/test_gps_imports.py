"""gps_sumo.gps must stay pure numpy/scipy/sklearn (no SUMO, gymnasium or torch)."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import gps_sumo.gps

FORBIDDEN = {"libsumo", "traci", "sumolib", "gymnasium", "gym", "torch"}
GPS_DIR = Path(gps_sumo.gps.__file__).parent


def test_gps_sources_import_no_heavy_dependencies() -> None:
    for path in sorted(GPS_DIR.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module]
            else:
                continue
            for name in names:
                assert name.split(".")[0] not in FORBIDDEN, f"{path.name} imports {name}"
                if name.startswith("gps_sumo.") and not name.startswith("gps_sumo.gps"):
                    assert name in ("gps_sumo.envs.cost", "gps_sumo.errors"), f"{path.name}: {name}"


def test_gps_import_starts_no_sumo_or_torch() -> None:
    code = (
        "import sys, gps_sumo.gps.algorithm, gps_sumo.gps.ilqr, gps_sumo.gps.synthetic\n"
        "print(','.join(m for m in sys.modules if m.split('.')[0] in "
        "('libsumo', 'traci', 'sumolib', 'torch')))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "", out.stdout
