"""A copy of the run's scenario folder(s) in the run folder, so editing a scenario later does not
silently change what an old run evaluates, replays or resumes on.

``<run>/scenario/<folder name>/`` holds the scenario.yaml and the XML it names (the same
relative paths); ``<run>/scenario/sources.yaml`` lists where each came from and the SHA-256 of
every file as copied. When a run is loaded, each file of the copy and of its source is checked
against that hash: all sources unchanged, they are used as is (their build cache is reused); a
source changed or gone, every scenario of the run comes from the copies, with one warning line
naming the source; a copy edited (its source unchanged), the sources are used, with one warning
line naming the edited copy; both changed, a one-line error. (A run recorded before the hashes
compares each source with its copy, and the warning says that they differ.)

A run of several tasks (a task set, :mod:`gps_sumo.scenario.task_set`) also gets
``<run>/scenario/tasks.yaml``, the tasks with their obstacle flags over the copies, so that the
copies, when used, make the same env (the folder is then a task set).
"""

from __future__ import annotations

import hashlib
import shutil
import sys
from collections.abc import Sequence
from pathlib import Path

import yaml

from gps_sumo.errors import GpsSumoError
from gps_sumo.safe_write import atomic_write_bytes
from gps_sumo.scenario.spec import SCENARIO_FILE, ScenarioSpec
from gps_sumo.scenario.task_set import TASKS_FILE
from gps_sumo.yaml_io import load_yaml

SNAPSHOT_DIR = "scenario"
SOURCES_FILE = "sources.yaml"


def _files(spec: ScenarioSpec) -> list[Path]:
    """The scenario's files relative to its folder (None if one lies outside it)."""
    paths = [spec.folder / SCENARIO_FILE, *spec.input_files]
    return [p.resolve().relative_to(spec.folder.resolve()) for p in paths]


def snapshot_scenarios(run_dir: Path, specs: Sequence[ScenarioSpec],
                       with_obstacle: Sequence[bool] | None = None) -> None:
    """Copy each scenario's files into ``<run>/scenario/`` (skipped, with a warning, for a
    scenario whose files lie outside its folder); with several tasks, ``with_obstacle`` (one
    flag per spec) goes into its ``tasks.yaml``."""
    root = Path(run_dir) / SNAPSHOT_DIR
    entries: list[dict] = []
    copies: dict[str, str] = {}  # source folder -> its copy's name (one copy per folder)
    for spec in specs:
        source = str(spec.folder.resolve())
        if source in copies:
            continue
        try:
            files = _files(spec)
        except ValueError:
            print(f"gps-sumo: warning: {spec.folder}: files outside the folder; the run keeps "
                  "no copy of its scenario", file=sys.stderr)
            return
        name = spec.folder.name
        if name in copies.values():  # two folders of one name: the later gets its index
            name = f"{len(copies)}_{name}"
        copies[source] = name
        dst = root / name
        for rel in files:
            (dst / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(spec.folder / rel, dst / rel)
        entries.append({"source": source, "copy": name,
                        "files": [str(rel) for rel in files],
                        "sha256": {str(rel): _sha256(dst / rel) for rel in files}})
    if len(specs) > 1:
        flags = list(with_obstacle) if with_obstacle is not None else [None] * len(specs)
        tasks = [{"scenario": copies[str(spec.folder.resolve())], "obstacle": flag}
                 if flag is not None else copies[str(spec.folder.resolve())]
                 for spec, flag in zip(specs, flags, strict=True)]
        atomic_write_bytes(root / TASKS_FILE, yaml.safe_dump(
            {"description": "this run's tasks over its copies of their scenarios",
             "tasks": tasks}, sort_keys=False).encode("utf-8"))
    atomic_write_bytes(root / SOURCES_FILE,
                       yaml.safe_dump(entries, sort_keys=False).encode("utf-8"))


def _sha256(path: Path) -> str | None:
    """The hex SHA-256 of a file's bytes; None if it is not a readable file."""
    try:
        return hashlib.sha256(path.read_bytes()).hexdigest()
    except OSError:
        return None


def _entries(root: Path) -> list[dict]:
    """``sources.yaml``'s entries, checked: a copy is a folder name, files are relative paths
    inside it (one-line GpsSumoError otherwise)."""
    path = root / SOURCES_FILE
    try:
        entries = load_yaml(path.read_text(encoding="utf-8")) or []
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
        raise GpsSumoError(f"{path}: unreadable ({str(exc).splitlines()[0]})") from None
    ok = isinstance(entries, list) and all(
        isinstance(e, dict) and isinstance(e.get("source"), str)
        and isinstance(e.get("copy"), str) and Path(e["copy"]).name == e["copy"]
        and e["copy"] not in ("", ".", "..") and isinstance(e.get("files"), list)
        and all(isinstance(f, str) and not Path(f).is_absolute() and ".." not in Path(f).parts
                for f in e["files"])
        and isinstance(e.get("sha256", {}), dict) for e in entries)
    if not ok:
        raise GpsSumoError(f"{path}: not a list of scenario copies (source, copy, files)")
    return entries


def snapshot_paths(run_dir: Path) -> tuple[str, ...]:
    """The scenario folders a stored run should use: ``()`` (its config's own scenario: no
    copy, or every source unchanged) or the copies' paths (a source changed; warned). An edited
    copy is never used: its unchanged source is (warned), else a one-line GpsSumoError."""
    root = Path(run_dir) / SNAPSHOT_DIR
    if not (root / SOURCES_FILE).is_file():
        return ()
    entries = _entries(root)
    source_changed: list[str] = []
    copy_edited: list[tuple[str, str]] = []  # (the copy's file, its source)
    for entry in entries:
        source, copy, hashes = Path(entry["source"]), root / entry["copy"], entry.get("sha256")
        for rel in entry["files"]:
            src, dup = source / rel, copy / rel
            if not hashes:  # recorded before the hashes: only a comparison
                if _sha256(src) is None or _sha256(src) != _sha256(dup):
                    print(f"gps-sumo: warning: {src} differs from the run's copy {dup} (or is "
                          f"gone); using the run's copy of its scenario ({root})",
                          file=sys.stderr)
                    return _copies(root, entries)
                continue
            if _sha256(dup) != hashes.get(rel):
                copy_edited.append((str(dup), str(src)))
            if _sha256(src) != hashes.get(rel):
                source_changed.append(str(src))
    if copy_edited and source_changed:
        raise GpsSumoError(f"{copy_edited[0][0]}: edited since the run started (its SHA-256 is not "
                           f"the one in {root / SOURCES_FILE}), and {source_changed[0]} changed "
                           "or is gone too: no copy of the run's scenario is left")
    if copy_edited:
        print(f"gps-sumo: warning: {copy_edited[0][0]} was edited since the run started (its "
              f"SHA-256 is not the one in {root / SOURCES_FILE}); using the unchanged source "
              f"{copy_edited[0][1]}", file=sys.stderr)
        return ()
    if not source_changed:
        return ()
    print(f"gps-sumo: warning: {source_changed[0]} changed or is gone since this run started; "
          f"using the run's copy of its scenario ({root})", file=sys.stderr)
    return _copies(root, entries)


def _copies(root: Path, entries: list[dict]) -> tuple[str, ...]:
    """The scenario the copies make: the snapshot's task set (``root``) when it has one."""
    if (root / TASKS_FILE).is_file():
        return (str(root),)
    return tuple(str(root / entry["copy"]) for entry in entries)
