"""What a checkpoint records about its run, and the checks ``train --resume`` makes with it.

A checkpoint (``checkpoint.npz``) holds, beside the learner's state, the facts of
:func:`checkpoint_facts`: the run's algorithm, its config as YAML text (the budget aside: a
resume may raise it) and its env's shape (conditions, observation size, horizons, scenarios).
:func:`check_resumable` reads the checkpoint and compares the first two with ``config.yaml``
before anything is rewritten; the loop compares the env's shape once the env is built. A
mismatch (a CEM checkpoint in a GPS run, an edited config or scenario) is one line naming the
file and the keys; a setting that only one side has (added by a newer gps-sumo, with its
default) is not a mismatch, so a run recorded before it still resumes.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from gps_sumo.errors import GpsSumoError
from gps_sumo.experiment.run_folder import CHECKPOINT_FILE, LEGACY_FILES, _plain, load_run_file
from gps_sumo.run_config import RunConfig
from gps_sumo.state_tree import StateFileError
from gps_sumo.yaml_io import load_yaml

__all__ = ["LEGACY_CHECKPOINT", "check_resumable", "checkpoint_facts", "config_text",
           "env_shape"]

LEGACY_CHECKPOINT = LEGACY_FILES[CHECKPOINT_FILE]
_LOOP_KEYS = frozenset({"trainer", "env_steps", "round", "wall_s"})  # and "rows" (newer)


def config_text(config: RunConfig) -> str:
    """``config.yaml``'s tree without ``steps``, as sorted YAML text."""
    tree = {k: v for k, v in config.to_dict().items() if k != "steps"}
    return yaml.safe_dump(_plain(tree, ""), sort_keys=True, default_flow_style=False)


def env_shape(env: Any) -> dict[str, Any]:
    """``{"conditions", "dx", "horizons" (one per condition), "scenarios"}`` of a DrivingEnv."""
    return {"conditions": int(env.num_conditions), "dx": int(env.observation_space.shape[0]),
            "horizons": [int(env.horizon(c)) for c in range(env.num_conditions)],
            "scenarios": [str(name) for name in env.scenario_names]}


def checkpoint_facts(config: RunConfig, env: Any) -> dict[str, Any]:
    """The run facts every checkpoint records (:func:`check_resumable` checks them)."""
    return {"algo": config.algo, "config": config_text(config), "env": env_shape(env)}


_MISSING = object()


def _diff(a: Any, b: Any, key: str = "") -> list[str]:
    """The dotted keys where two YAML trees differ; a key only one of them has is a setting
    added (or retired) by another gps-sumo version, not an edit, and is skipped."""
    if a is _MISSING or b is _MISSING:
        return []
    if isinstance(a, dict) and isinstance(b, dict):
        return [d for k in sorted(set(a) | set(b), key=str)
                for d in _diff(a.get(k, _MISSING), b.get(k, _MISSING),
                               f"{key}.{k}" if key else str(k))]
    return [] if a == b else [key or "(all)"]


def check_resumable(run_dir: Path, config: RunConfig) -> dict[str, Any]:
    """The checkpoint of ``run_dir``, checked against its ``config.yaml`` (``config``): a
    checkpoint of this format, of the same algorithm and of the same config (budget aside).
    One-line GpsSumoError otherwise; reads only."""
    path = Path(run_dir) / CHECKPOINT_FILE
    state = load_run_file(run_dir, CHECKPOINT_FILE)
    if not isinstance(state, dict) or not set(state) >= _LOOP_KEYS:
        missing = sorted(_LOOP_KEYS - set(state)) if isinstance(state, dict) else "a mapping"
        raise StateFileError(f"{path}: not a checkpoint of this version (missing {missing})")
    algo = state.get("algo")
    if algo is not None and algo != config.algo:
        raise GpsSumoError(f"{path}: a checkpoint of a {algo!r} run, but config.yaml says algo "
                           f"{config.algo!r}: cannot resume (restore config.yaml or start a "
                           "new run)")
    stored = state.get("config")
    try:
        keys = (_diff(load_yaml(stored), load_yaml(config_text(config)))
                if isinstance(stored, str) else [])
    except yaml.YAMLError:
        raise StateFileError(f"{path}: its recorded config is not YAML") from None
    if keys:
        changed = ", ".join(keys[:5])
        raise GpsSumoError(f"{path}: config.yaml was edited since this checkpoint ({changed} "
                           "changed): cannot resume; restore it, or start a new run with the "
                           "new config")
    return state
