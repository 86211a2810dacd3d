"""Task sets: several scenarios (with or without the obstacle) driven in one env.

A task set is a folder with a ``tasks.yaml``::

    description: the three built-ins, without and with the slow front vehicle
    tasks:
      - straight                              # a built-in name
      - roads/road_003                        # a scenario folder inside this one
      - {scenario: junction, obstacle: true}  # a fixed obstacle variant

An entry without ``obstacle`` takes the command's (``--obstacle``, ``DrivingEnv(obstacle=)``);
one with it keeps its own. Folders are relative to the task set's folder and must lie inside
it (a task set from elsewhere cannot point a build at other folders); a task set inside a task
set is refused. The built-in sets ``mixed`` (the three built-in roads) and ``mixed_all`` (the
three without and with the obstacle) are such folders in ``sumo_nets/``. The env's state is the
union of the tasks' features (:class:`gps_sumo.envs.driving_env.DrivingEnv`).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import yaml

from gps_sumo.errors import ScenarioError
from gps_sumo.scenario.loader import builtin_scenarios, nets_root
from gps_sumo.scenario.spec import SCENARIO_FILE
from gps_sumo.yaml_io import load_yaml, read_utf8, yaml_problem

TASKS_FILE = "tasks.yaml"
MAX_TASKS = 1000  # entries of one tasks.yaml
OBSTACLE_SUFFIX = "_obstacle"  # a task's name with the obstacle in a set that has both


@dataclass(frozen=True)
class Task:
    """One task of an env: a scenario (a built-in name or a folder) and whether it has the
    obstacle (None: the command's choice)."""

    scenario: str
    obstacle: bool | None = None


def builtin_task_sets() -> list[str]:
    """Names of the built-in task sets (``sumo_nets/<name>/tasks.yaml``)."""
    root = nets_root()
    return sorted(p.name for p in root.iterdir() if (p / TASKS_FILE).is_file()) \
        if root.is_dir() else []


def task_set_file(name_or_path: str | os.PathLike[str]) -> Path | None:
    """The ``tasks.yaml`` of a built-in task set name or a task-set folder; None otherwise."""
    text = os.fspath(name_or_path)
    if text in builtin_task_sets() and not Path(text).exists():
        return nets_root() / text / TASKS_FILE
    path = Path(text).expanduser()
    if path.is_dir() and (path / TASKS_FILE).is_file() and not (path / SCENARIO_FILE).is_file():
        return path / TASKS_FILE
    if path.name == TASKS_FILE and path.is_file():
        return path
    return None


def load_task_set(path: Path) -> tuple[Task, ...]:
    """The tasks of a ``tasks.yaml`` (one-line ScenarioError naming the file and entry)."""
    try:
        data = load_yaml(read_utf8(path, ScenarioError))
    except yaml.YAMLError as exc:
        raise ScenarioError(f"{path}: YAML syntax error ({yaml_problem(exc)})") from None
    if not isinstance(data, dict) or set(data) - {"description", "tasks"}:
        raise ScenarioError(f"{path}: must be a mapping with 'tasks' (and 'description')")
    entries = data.get("tasks")
    if not isinstance(entries, list) or not entries:
        raise ScenarioError(f"{path}: tasks: must be a non-empty list of scenarios")
    if len(entries) > MAX_TASKS:
        raise ScenarioError(f"{path}: tasks: at most {MAX_TASKS} entries, got {len(entries)}")
    folder = path.parent.resolve()
    tasks = []
    for i, entry in enumerate(entries):
        where = f"{path}: tasks[{i}]"
        if isinstance(entry, dict):
            if set(entry) - {"scenario", "obstacle"} or "scenario" not in entry:
                raise ScenarioError(f"{where}: a mapping has 'scenario' and 'obstacle' only")
            obstacle = entry.get("obstacle")
            if obstacle is not None and not isinstance(obstacle, bool):
                raise ScenarioError(f"{where}: obstacle: must be true or false")
            entry = entry["scenario"]
        else:
            obstacle = None
        if not isinstance(entry, str) or not entry:
            raise ScenarioError(f"{where}: a built-in name or a folder, got {entry!r}"[:200])
        tasks.append(Task(_task_scenario(entry, folder, where), obstacle))
    return tuple(tasks)


def _task_scenario(entry: str, folder: Path, where: str) -> str:
    """A task entry as a built-in name or an absolute scenario folder inside ``folder``."""
    local = (folder / entry).resolve()
    if not (folder / entry).exists() and entry in builtin_scenarios():
        return entry
    if Path(entry).is_absolute() or not local.is_relative_to(folder):
        raise ScenarioError(f"{where}: {entry!r} is not a folder inside {folder} (nor a "
                            "built-in name)")
    if (local / TASKS_FILE).is_file() and not (local / SCENARIO_FILE).is_file():
        raise ScenarioError(f"{where}: {entry!r} is a task set; a task set lists scenarios")
    if not (local / SCENARIO_FILE).is_file():
        raise ScenarioError(f"{where}: {local} has no {SCENARIO_FILE}")
    return str(local)


def resolve_tasks(scenario: str | os.PathLike[str] | Sequence[str | os.PathLike[str]],
                  obstacle: bool) -> list[Task]:
    """The tasks of ``scenario`` (a scenario, a task set, or a list of scenarios), each with
    its obstacle decided (a task's own, else ``obstacle``)."""
    items = [scenario] if isinstance(scenario, str | os.PathLike) else list(scenario)
    tasks: list[Task] = []
    for item in items:
        file = task_set_file(item)
        found = load_task_set(file) if file is not None else (Task(os.fspath(item)),)
        tasks += [Task(t.scenario, obstacle if t.obstacle is None else t.obstacle)
                  for t in found]
    return tasks


def task_names(spec_names: Sequence[str], with_obstacle: Sequence[bool]) -> tuple[str, ...]:
    """A name per task (metrics columns, ``info["scenario"]``): the scenario's, with
    ``OBSTACLE_SUFFIX`` where the set holds tasks without the obstacle too; a one-line
    ScenarioError when two tasks would share one."""
    mixed = any(with_obstacle) and not all(with_obstacle)
    names = tuple(name + (OBSTACLE_SUFFIX if ob and mixed else "")
                  for name, ob in zip(spec_names, with_obstacle, strict=True))
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise ScenarioError(f"task set: the task {repeated[0]!r} is listed twice (two "
                            "scenario folders of one name, or one scenario twice)")
    return names
