"""gps_sumo.gps is a GPS core that knows nothing about driving: its modules import, of this
package, only gps_sumo.gps.* and gps_sumo.errors, and of the rest only numpy/scipy/sklearn
(no SUMO, gymnasium or torch)."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import gps_sumo.gps

FORBIDDEN = {"libsumo", "traci", "sumolib", "gymnasium", "gym", "torch"}
GPS_DIR = Path(gps_sumo.gps.__file__).parent
GPS_PACKAGE = "gps_sumo.gps"


def _imported_modules(source: str, package: str) -> list[str]:
    """Absolute names of every module ``source`` (a module of ``package``) imports,
    function-level imports included; ``from a import b`` counts as ``a`` and ``a.b`` (``b`` may
    be a module); relative imports are resolved against ``package``."""
    names = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            names.extend(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                parts = package.split(".")
                base = ".".join(parts[: len(parts) - node.level + 1])
                module = f"{base}.{node.module}" if node.module else base
            else:
                module = node.module or ""
            names.append(module)
            names.extend(f"{module}.{a.name}" for a in node.names)
    return names


def _package_of(path: Path) -> str:
    return ".".join([GPS_PACKAGE, *path.relative_to(GPS_DIR).parent.parts])


def _allowed(name: str) -> bool:
    if name.split(".")[0] in FORBIDDEN:
        return False
    if name == "gps_sumo" or not name.startswith("gps_sumo."):
        return True
    return (name == GPS_PACKAGE or name.startswith(f"{GPS_PACKAGE}.")
            or name == "gps_sumo.errors" or name.startswith("gps_sumo.errors."))


def test_gps_sources_import_only_the_gps_core_and_errors() -> None:
    paths = sorted(GPS_DIR.rglob("*.py"))
    assert len(paths) > 5
    for path in paths:
        for name in _imported_modules(path.read_text(), _package_of(path)):
            assert _allowed(name), f"{path.relative_to(GPS_DIR)} imports {name}"


def test_the_import_check_catches_driving_imports() -> None:
    def found(source: str) -> list[str]:
        return [n for n in _imported_modules(source, GPS_PACKAGE) if not _allowed(n)]

    assert found("from gps_sumo import envs\n") == ["gps_sumo.envs"]
    assert found("def f():\n    from gps_sumo.sim.vehicle import VehicleParams\n")
    assert found("from .. import experiment\n") == ["gps_sumo.experiment"]
    assert found("import torch.nn\n") == ["torch.nn"]
    ok = "import numpy\nfrom gps_sumo.errors import ConfigError\nfrom . import cost\n"
    assert found(ok + "from gps_sumo.gps.cost import CostExpansion\n") == []


def test_gps_import_loads_no_driving_modules_sumo_or_torch() -> None:
    """Importing every gps module loads nothing of this package beyond gps_sumo.gps.* (and what
    ``import gps_sumo`` itself loads: the gymnasium registration), and no SUMO or torch."""
    code = (
        "import importlib, pkgutil, sys, gps_sumo\n"
        "before = set(sys.modules)\n"
        "import gps_sumo.gps\n"
        "for m in pkgutil.walk_packages(gps_sumo.gps.__path__, 'gps_sumo.gps.'):\n"
        "    importlib.import_module(m.name)\n"
        "new = [m for m in sys.modules if m not in before and m.startswith('gps_sumo.')\n"
        "       and not m.startswith(('gps_sumo.gps', 'gps_sumo.errors'))]\n"
        "heavy = [m for m in sys.modules\n"
        "         if m.split('.')[0] in ('libsumo', 'traci', 'sumolib', 'torch')]\n"
        "print(','.join(new + heavy))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "", out.stdout
