"""The run configuration: defaults, a YAML file and ``--set key=value`` merged and validated once
into a frozen :class:`~gps_sumo.run_config.RunConfig`, which is what every consumer receives.

Layout (every key is checked; unknown keys are errors naming the key and the source)::

    algo: gps | cem | sac  # any name in gps_sumo.learners.TRAINERS
    scenario: straight | junction | roundabout | mixed | mixed_all | PATH  # a folder or task set
    obstacle: false        # the variant with a slow front (obstacle) vehicle
    seed: 0                # seeds SUMO, numpy and torch
    steps: null            # env-step budget for learning (null: the learner's default_steps)
    eval: {episodes: 2, seed: 100000}   # EvalSettings: fixed, seeded starts per condition
    stop: {patience: null, rel_tol: 0.01}  # StopSettings: stop early once converged
    env: {}                # scenario.yaml overrides, dotted keys: {"sim.horizon": 40}
    pd: {k_dy: 0.3, ...}   # gps_sumo.envs.controllers.PDGains: the initial controller (GPS, CEM)
    gps: {...}             # one section per learner: its Settings dataclass
    cem: {...}
    sac: {...}

Each setting has one owner and one default: the dataclass that declares it.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import yaml

from gps_sumo.envs.controllers import PDGains
from gps_sumo.errors import ConfigError
from gps_sumo.experiment.run_folder import read_run_config_file
from gps_sumo.learners import TRAINERS
from gps_sumo.run_config import EvalSettings, RunConfig, StopSettings
from gps_sumo.sections import check_in, convert, parse_section
from gps_sumo.yaml_io import load_yaml, load_yaml_file

MAX_SEED = 2**31 - 1  # SUMO's --seed is a C int
MAX_STEPS = 10**9

__all__ = ["EvalSettings", "RunConfig", "config_from_dict", "load_run_config", "resolve_config"]

# keys of config.yaml files written before the architecture change -> their new place (None: gone)
LEGACY_KEYS: dict[tuple[str, str], tuple[str, str] | None] = {
    ("gps", "k_dy"): ("pd", "k_dy"),
    ("gps", "k_dphi"): ("pd", "k_dphi"),
    ("gps", "k_v"): ("pd", "k_v"),
    ("sac", "checkpoint_every"): None,  # the loop checkpoints after every round
}


def default_tree() -> dict[str, Any]:
    """The default YAML tree: top-level values and one empty mapping per section."""
    return {"algo": "gps", "scenario": "straight", "obstacle": False, "seed": 0, "steps": None,
            "eval": {}, "stop": {}, "env": {}, "pd": {}, **{name: {} for name in TRAINERS}}


def parse_set(items: Sequence[str]) -> dict[str, Any]:
    """``["gps.kl_step=0.5", "env.sim.horizon=40"]`` -> ``{dotted key: YAML-parsed value}``."""
    out: dict[str, Any] = {}
    for item in items:
        if "=" not in item:
            raise ConfigError(f"--set {item!r}: expected key=value")
        key, raw = item.split("=", 1)
        try:
            out[key.strip()] = load_yaml(raw)
        except yaml.YAMLError as exc:
            problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
            raise ConfigError(f"--set {key}: cannot parse value {raw!r} ({problem})") from None
    return out


def load_config_file(path: Path) -> dict[str, Any]:
    """Read a YAML run configuration (a mapping)."""
    if not path.is_file():
        raise ConfigError(f"{path}: config file not found")
    data = load_yaml_file(path, ConfigError) or {}
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: must be a mapping of keys to values")
    return data


def _flatten(config: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    flat: dict[str, Any] = {}
    for key, value in config.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            flat.update(_flatten(value, prefix=f"{name}."))
        else:
            flat[name] = value
    return flat


def _merge(base: dict[str, Any], update: Mapping[str, Any], source: str) -> None:
    """Merge a (nested) mapping into the tree: top-level keys and one level of sections."""
    for key, value in update.items():
        if key not in base:
            raise ConfigError(f"{source}: unknown key '{key}' (valid: {', '.join(sorted(base))})")
        if key == "env":  # free-form: validated against scenario.yaml when the env is built
            if not isinstance(value, Mapping):
                raise ConfigError(f"{source}: 'env' must be a mapping of scenario keys")
            base["env"] = {**base["env"], **_flatten(value)}
        elif isinstance(base[key], dict):
            if not isinstance(value, Mapping):
                raise ConfigError(f"{source}: '{key}' must be a mapping")
            for sub, sub_value in value.items():
                moved = LEGACY_KEYS.get((key, str(sub)), ())
                if moved != ():
                    where = "it is gone" if moved is None else f"use '{'.'.join(moved)}'"
                    raise ConfigError(f"{source}: '{key}.{sub}' was renamed or removed ({where})")
                base[key][sub] = sub_value
        else:
            base[key] = value


def _nest(dotted: Mapping[str, Any]) -> dict[str, Any]:
    """``{"gps.kl_step": 1, "env.sim.horizon": 40, "seed": 2}`` -> a nested tree."""
    tree: dict[str, Any] = {}
    for key, value in dotted.items():
        head, _, rest = key.partition(".")
        if not rest:
            tree[head] = value
        elif head == "env":
            tree.setdefault("env", {})[rest] = value
        else:
            tree.setdefault(head, {})[rest] = value
    return tree


def resolve_config(file_config: Mapping[str, Any] | None = None,
                   overrides: Mapping[str, Any] | None = None, *,
                   file_name: str = "config file") -> RunConfig:
    """Defaults <- file <- overrides (dotted keys), validated into a :class:`RunConfig`."""
    tree = copy.deepcopy(default_tree())
    if file_config:
        _merge(tree, file_config, file_name)
    if overrides:
        _merge(tree, _nest(overrides), "--set/flags")
    return build_config(tree)


def build_config(tree: Mapping[str, Any]) -> RunConfig:
    """Validate a full tree (as :func:`default_tree` shaped) into a :class:`RunConfig`."""
    algo = tree["algo"]
    if algo not in TRAINERS:
        raise ConfigError(f"algo: unknown algorithm {algo!r} (valid: {', '.join(TRAINERS)})")
    seed = convert(tree["seed"], int, "seed")
    check_in("seed", seed, 0, MAX_SEED)
    steps = convert(tree["steps"], int | None, "steps")
    if steps is not None:
        check_in("steps", steps, 1, MAX_STEPS)
    obstacle = convert(tree["obstacle"], bool, "obstacle")
    scenario = tree["scenario"]
    if not isinstance(scenario, str | Path):
        raise ConfigError(f"scenario: must be a name or a path, got {scenario!r}")
    learners = tuple((name, parse_section(cls.Settings, tree[name], name))
                     for name, cls in TRAINERS.items())
    stop = parse_section(StopSettings, tree["stop"], "stop")
    if stop.patience is None:  # the rule is the default only where the budget is
        default = getattr(TRAINERS[algo], "default_patience", 0)
        stop = replace(stop, patience=default if steps is None else 0)
    return RunConfig(
        algo=algo, scenario=str(scenario), obstacle=obstacle, seed=seed,
        steps=TRAINERS[algo].default_steps if steps is None else steps,
        eval=parse_section(EvalSettings, tree["eval"], "eval"), stop=stop,
        pd=parse_section(PDGains, tree["pd"], "pd"),
        env=tuple(sorted(dict(tree["env"]).items())), learners=learners)


def config_from_dict(data: Mapping[str, Any], source: str) -> RunConfig:
    """A :class:`RunConfig` from a stored ``config.yaml`` tree (older layouts migrated:
    :data:`LEGACY_KEYS`)."""
    data = copy.deepcopy(dict(data))
    for (section, key), target in LEGACY_KEYS.items():
        if isinstance(data.get(section), dict) and key in data[section]:
            value = data[section].pop(key)
            if target is not None:
                data.setdefault(target[0], {})[target[1]] = value
    return resolve_config(data, None, file_name=source)


def load_run_config(run_dir: Path) -> RunConfig:
    """The :class:`RunConfig` of a run folder (GpsSumoError if it is not one); its scenario is
    the run's copy if the source changed since (:mod:`gps_sumo.experiment.snapshot`)."""
    from gps_sumo.experiment.snapshot import snapshot_paths

    data = read_run_config_file(run_dir)
    config = config_from_dict(data, str(Path(run_dir) / "config.yaml"))
    return replace(config, scenario_paths=snapshot_paths(Path(run_dir)))
