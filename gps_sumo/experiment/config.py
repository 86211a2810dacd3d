"""Training configuration: defaults, a YAML file and ``--set key=value`` merged and validated once.

Layout (every key is checked; unknown keys are errors naming the key and the source)::

    algo: gps | cem | sac
    scenario: straight | junction | roundabout | mixed | PATH
    obstacle: false
    seed: 0
    steps: null            # env-step budget for learning (null: the algorithm's default)
    eval: {episodes: 2, seed: 100000}     # per condition; fixed, seeded starts
    env: {}                # scenario.yaml overrides, dotted keys: {"sim.horizon": 40}
    gps: {...}             # gps_sumo.gps.algorithm.GPSConfig fields + init_variance
    cem: {...}             # gps_sumo.baselines.cem.CEMConfig fields + CEMSettings
    sac: {...}             # SACSettings fields
"""

from __future__ import annotations

import copy
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any

import yaml

from gps_sumo.envs.controllers import PDGains
from gps_sumo.envs.driving_env import flatten_config
from gps_sumo.errors import ConfigError

ALGOS = ("gps", "cem", "sac")
DEFAULT_STEPS = {"gps": 1500, "cem": 3000, "sac": 100_000}


@dataclass(frozen=True)
class EvalSettings:
    """Evaluation starts: ``episodes`` per condition; reset seeds derived from
    ``(seed, condition, k)`` (:func:`gps_sumo.experiment.rollout.evaluation_starts`)."""

    episodes: int = 2
    seed: int = 100_000


@dataclass(frozen=True)
class GPSSettings:
    """GPS run settings on top of :class:`gps_sumo.gps.algorithm.GPSConfig`."""

    init_variance: float = 0.1  # variance of the PD initialisation (normalised action units)
    # PD gains of the initialisation (gps_sumo.envs.controllers.PDGains owns the defaults)
    k_dy: float = PDGains.k_dy
    k_dphi: float = PDGains.k_dphi
    k_v: float = PDGains.k_v
    global_policy: bool = True  # distil a global MLP from the local controllers every iteration
    global_epochs: int = 100
    global_hidden: tuple[int, ...] = (64, 64)
    global_buffer_iterations: int = 10  # visited states kept for re-labelling


@dataclass(frozen=True)
class CEMSettings:
    """CEM run settings on top of :class:`gps_sumo.baselines.cem.CEMConfig`."""

    # False: one (K, k) for all t (3000 steps, paired starts: junction 18.5 -> 6.5, roundabout
    # 30.8 -> 13.3); True: (K_t, k_t) for every t, ~400 numbers that 4 rollouts per generation
    # barely move (junction -> 10.7, roundabout diverged). Both are the GPS policy class.
    time_varying: bool = False
    paired_starts: bool = True  # a generation's samples share one start (common random numbers)


@dataclass(frozen=True)
class SACSettings:
    """stable-baselines3 SAC as the paper configured it."""

    learning_rate: float = 3e-4
    batch_size: int = 256
    hidden: tuple[int, ...] = (256, 256)
    buffer_size: int = 1_000_000
    learning_starts: int = 1000
    gamma: float = 0.99
    train_freq: int = 1
    eval_every: int = 2000
    checkpoint_every: int = 10_000
    torch_threads: int = 1  # intra-op threads of the training process (0: torch's default)


def defaults() -> dict[str, Any]:
    """The full default configuration tree (algorithm sections included)."""
    from gps_sumo.baselines.cem import CEMConfig
    from gps_sumo.gps.algorithm import GPSConfig

    hidden = ("eta_search", "seed")  # nested search settings keep their defaults; seed is top-level
    gps = {f.name: getattr(GPSConfig(), f.name) for f in fields(GPSConfig) if f.name not in hidden}
    gps.update(asdict(GPSSettings()))
    gps["global_hidden"] = list(gps["global_hidden"])
    cem = {f.name: getattr(CEMConfig(), f.name) for f in fields(CEMConfig) if f.name != "seed"}
    # In the normalised search space of the trainers' CEMParameterisation a unit moves the action
    # by ~1 (of [-1, 1]): start at 0.1, floor 0.02, and re-evaluate the best (4 samples are few).
    cem.update(init_std=0.1, min_std=0.02, keep_elite=True)
    cem.update(asdict(CEMSettings()))
    sac = asdict(SACSettings())
    sac["hidden"] = list(sac["hidden"])
    return {
        "algo": "gps",
        "scenario": "straight",
        "obstacle": False,
        "seed": 0,
        "steps": None,
        "eval": asdict(EvalSettings()),
        "env": {},
        "gps": gps,
        "cem": cem,
        "sac": sac,
    }


def parse_set(items: Sequence[str]) -> dict[str, Any]:
    """``["gps.kl_step=0.5", "env.sim.horizon=40"]`` -> ``{dotted key: YAML-parsed value}``."""
    out: dict[str, Any] = {}
    for item in items:
        if "=" not in item:
            raise ConfigError(f"--set {item!r}: expected key=value")
        key, raw = item.split("=", 1)
        try:
            out[key.strip()] = yaml.safe_load(raw)
        except yaml.YAMLError as exc:
            raise ConfigError(f"--set {key}: cannot parse value {raw!r} ({exc})") from exc
    return out


def load_config_file(path: Path) -> dict[str, Any]:
    """Read a YAML run configuration (a mapping)."""
    if not path.is_file():
        raise ConfigError(f"{path}: config file not found")
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: invalid YAML ({exc})".replace("\n", " ")) from exc
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: must be a mapping of keys to values")
    return data


def _merge(base: dict[str, Any], update: Mapping[str, Any], source: str, prefix: str = "") -> None:
    for key, value in update.items():
        name = f"{prefix}{key}"
        if key not in base:
            valid = ", ".join(sorted(base))
            raise ConfigError(f"{source}: unknown key '{name}' (valid: {valid})")
        if name == "env":  # free-form: validated against scenario.yaml when the env is built
            if not isinstance(value, Mapping):
                raise ConfigError(f"{source}: 'env' must be a mapping of scenario keys")
            base[key] = {**base[key], **flatten_config(value)}
        elif isinstance(base[key], dict):
            if not isinstance(value, Mapping):
                raise ConfigError(f"{source}: '{name}' must be a mapping")
            _merge(base[key], value, source, prefix=f"{name}.")
        else:
            base[key] = value


def _nest(dotted: Mapping[str, Any]) -> dict[str, Any]:
    tree: dict[str, Any] = {}
    for key, value in dotted.items():
        head, *rest = key.split(".")
        if head == "env":
            tree.setdefault("env", {})[".".join(rest)] = value
            continue
        node = tree
        parts = key.split(".")
        for part in parts[:-1]:
            node = node.setdefault(part, {})
        node[parts[-1]] = value
    return tree


def resolve_config(file_config: Mapping[str, Any] | None = None,
                   overrides: Mapping[str, Any] | None = None, *,
                   file_name: str = "config file") -> dict[str, Any]:
    """Defaults <- file <- overrides (dotted keys), validated; returns the resolved tree."""
    config = copy.deepcopy(defaults())
    if file_config:
        _merge(config, file_config, file_name)
    if overrides:
        _merge(config, _nest(overrides), "--set/flags")
    validate(config)
    if config["steps"] is None:
        config["steps"] = DEFAULT_STEPS[config["algo"]]
    return config


def _typed(section: str, cls: type, values: Mapping[str, Any]) -> Any:
    try:
        return cls(**values)
    except TypeError as exc:
        raise ConfigError(f"{section}: {exc}") from exc


def validate(config: Mapping[str, Any]) -> None:
    """Check types and ranges of the top-level keys and build each algorithm's typed config."""
    if config["algo"] not in ALGOS:
        raise ConfigError(f"algo: unknown algorithm '{config['algo']}' (valid: {', '.join(ALGOS)})")
    for key in ("seed",):
        if not isinstance(config[key], int) or isinstance(config[key], bool) or config[key] < 0:
            raise ConfigError(f"{key}: must be a non-negative integer, got {config[key]!r}")
    steps = config["steps"]
    if steps is not None and (not isinstance(steps, int) or isinstance(steps, bool) or steps < 1):
        raise ConfigError(f"steps: must be a positive integer, got {steps!r}")
    if not isinstance(config["obstacle"], bool):
        raise ConfigError(f"obstacle: must be true or false, got {config['obstacle']!r}")
    if not isinstance(config["scenario"], str | Path):
        raise ConfigError(f"scenario: must be a name or a path, got {config['scenario']!r}")
    ev = config["eval"]
    for key in ("episodes", "seed"):
        lowest = int(key == "episodes")
        if not isinstance(ev[key], int) or isinstance(ev[key], bool) or ev[key] < lowest:
            raise ConfigError(f"eval.{key}: must be an integer >= {int(key == 'episodes')}")
    gps_config(config)
    cem_config(config)
    sac_settings(config)


def gps_config(config: Mapping[str, Any]) -> tuple[Any, GPSSettings]:
    """``(GPSConfig, GPSSettings)`` from the resolved tree (seeded by ``seed``)."""
    from gps_sumo.gps.algorithm import GPSConfig

    own = {f.name for f in fields(GPSSettings)}
    section = dict(config["gps"])
    own_values = {k: section.pop(k) for k in own}
    own_values["global_hidden"] = tuple(own_values["global_hidden"])
    settings = _typed("gps", GPSSettings, own_values)
    checks = {
        "init_variance": ("must be > 0", settings.init_variance > 0),
        "global_epochs": ("must be >= 1", settings.global_epochs >= 1),
        "global_buffer_iterations": ("must be >= 1", settings.global_buffer_iterations >= 1),
        "global_hidden": ("every width must be >= 1",
                          all(int(h) >= 1 for h in settings.global_hidden)),
    }
    for key, (rule, ok) in checks.items():
        if not ok:
            raise ConfigError(f"gps.{key}: {rule}, got {getattr(settings, key)!r}")
    section["seed"] = config["seed"]
    return _typed("gps", GPSConfig, section), settings


def cem_config(config: Mapping[str, Any]) -> tuple[Any, CEMSettings]:
    """``(CEMConfig, CEMSettings)`` from the resolved tree (seeded by ``seed``)."""
    from gps_sumo.baselines.cem import CEMConfig

    own = {f.name for f in fields(CEMSettings)}
    section = dict(config["cem"])
    settings = _typed("cem", CEMSettings, {k: section.pop(k) for k in own})
    section["seed"] = config["seed"]
    return _typed("cem", CEMConfig, section), settings


def sac_settings(config: Mapping[str, Any]) -> SACSettings:
    """:class:`SACSettings` from the resolved tree."""
    section = dict(config["sac"])
    section["hidden"] = tuple(section["hidden"])
    settings = _typed("sac", SACSettings, section)
    if settings.learning_rate <= 0 or settings.batch_size < 1 or settings.eval_every < 1:
        raise ConfigError("sac: learning_rate, batch_size and eval_every must be positive")
    ints = {"buffer_size": 1, "learning_starts": 0, "train_freq": 1, "checkpoint_every": 1,
            "torch_threads": 0}
    for key, lowest in ints.items():
        value = getattr(settings, key)
        if not isinstance(value, int) or isinstance(value, bool) or value < lowest:
            raise ConfigError(f"sac.{key}: must be an integer >= {lowest}, got {value!r}")
    gamma = settings.gamma
    if not isinstance(gamma, int | float) or isinstance(gamma, bool) or not 0.0 < gamma <= 1.0:
        raise ConfigError(f"sac.gamma: must be in (0, 1], got {settings.gamma!r}")
    if not settings.hidden or not all(isinstance(h, int) and not isinstance(h, bool) and h > 0
                                      for h in settings.hidden):
        raise ConfigError(f"sac.hidden: must be a list of positive layer sizes, "
                          f"got {list(settings.hidden)!r}")
    return settings
