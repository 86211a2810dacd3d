"""A copy of the run's scenario folder(s) in the run folder, so editing a scenario later does not
silently change what an old run evaluates, replays or resumes on.

``<run>/scenario/<folder name>/`` holds the scenario.yaml and the XML it names (the same
relative paths); ``<run>/scenario/sources.yaml`` lists where each came from. When a run is
loaded, a source that still matches its copy is used as is (its build cache is reused); if any
differs or is gone, every scenario of the run comes from the copies and one warning line on
stderr says so.
"""

from __future__ import annotations

import shutil
import sys
from collections.abc import Sequence
from pathlib import Path

import yaml

from gps_sumo.scenario.spec import SCENARIO_FILE, ScenarioSpec
from gps_sumo.yaml_io import load_yaml

SNAPSHOT_DIR = "scenario"
SOURCES_FILE = "sources.yaml"


def _files(spec: ScenarioSpec) -> list[Path]:
    """The scenario's files relative to its folder (None if one lies outside it)."""
    paths = [spec.folder / SCENARIO_FILE, *spec.net.sources(), spec.routes_file]
    return [p.resolve().relative_to(spec.folder.resolve()) for p in paths]


def snapshot_scenarios(run_dir: Path, specs: Sequence[ScenarioSpec]) -> None:
    """Copy each scenario's files into ``<run>/scenario/`` (skipped, with a warning, for a
    scenario whose files lie outside its folder)."""
    root = Path(run_dir) / SNAPSHOT_DIR
    entries = []
    for spec in specs:
        try:
            files = _files(spec)
        except ValueError:
            print(f"gps-sumo: warning: {spec.folder}: files outside the folder; the run keeps "
                  "no copy of its scenario", file=sys.stderr)
            return
        dst = root / spec.folder.name
        for rel in files:
            (dst / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(spec.folder / rel, dst / rel)
        entries.append({"source": str(spec.folder.resolve()), "copy": spec.folder.name,
                        "files": [str(rel) for rel in files]})
    (root / SOURCES_FILE).write_text(yaml.safe_dump(entries, sort_keys=False))


def snapshot_paths(run_dir: Path) -> tuple[str, ...]:
    """The scenario folders a stored run should use: ``()`` (its config's own scenario: no
    copy, or every source unchanged) or the copies' paths (a source changed; warned)."""
    root = Path(run_dir) / SNAPSHOT_DIR
    if not (root / SOURCES_FILE).is_file():
        return ()
    entries = load_yaml((root / SOURCES_FILE).read_text()) or []
    changed = []
    for entry in entries:
        source, copy = Path(entry["source"]), root / entry["copy"]
        for rel in entry["files"]:
            src = source / rel
            if not src.is_file() or src.read_bytes() != (copy / rel).read_bytes():
                changed.append(str(src))
                break
    if not changed:
        return ()
    print(f"gps-sumo: warning: {changed[0]} changed or is gone since this run started; using "
          f"the run's copy of its scenario ({root})", file=sys.stderr)
    return tuple(str(root / entry["copy"]) for entry in entries)
