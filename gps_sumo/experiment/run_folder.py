"""Run folders (rl-zoo / CleanRL style): one NEW folder per (scenario, algorithm, seed) run.

Layout, a contract other tools rely on::

    <out_root>/<scenario>[-obstacle]/<algo>/seed<seed>-<YYYYmmdd-HHMMSS>[-<n>]/
        config.yaml     fully resolved config (yaml.safe_dump, sorted keys)
        command.txt     the exact command (shlex-joined argv)
        metrics.csv     see :mod:`gps_sumo.experiment.metrics`
        policy.npz      the saved policy (:func:`save_run_file`, kind "policy")
        checkpoint.npz  learner state + loop counters (kind "checkpoint")

Nothing read back from a run folder is unpickled: ``policy.npz`` and ``checkpoint.npz`` are
state files (:mod:`gps_sumo.state_tree`: arrays in an ``.npz`` read with
``allow_pickle=False``, structure in JSON). A run folder from before this format (``policy.pkl``,
``checkpoint.pkl``) is converted once by ``gps-sumo migrate RUN --trust-pickles``
(:mod:`gps_sumo.experiment.migrate`).

A folder is a run folder iff it contains ``config.yaml``. Folders are never reused or
overwritten: a name clash (two runs started in the same second) appends ``-1``, ``-2``, ...
"""

from __future__ import annotations

import datetime as _dt
import os
import shlex
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from gps_sumo.errors import ConfigError, GpsSumoError
from gps_sumo.nn import GLOBAL_POLICY_FILE  # a run folder file, named where the network is
from gps_sumo.safe_write import atomic_write_bytes
from gps_sumo.state_tree import LegacyPickleError, load_state, save_state
from gps_sumo.yaml_io import load_yaml_file

__all__ = [
    "BEST_POLICY_FILE",
    "CHECKPOINT_FILE",
    "COMMAND_FILE",
    "CONFIG_FILE",
    "GLOBAL_POLICY_FILE",
    "LEGACY_FILES",
    "POLICY_FILE",
    "RunLock",
    "atomic_write_bytes",
    "create_run_folder",
    "load_run_file",
    "read_run_config_file",
    "run_folder_name",
    "save_run_file",
    "write_run_files",
]

CONFIG_FILE = "config.yaml"
COMMAND_FILE = "command.txt"
POLICY_FILE = "policy.npz"  # the saved policy that eval and replay load
# the policy of the round with the lowest training-evaluation cost so far (row 0 included)
BEST_POLICY_FILE = "policy_best.npz"
CHECKPOINT_FILE = "checkpoint.npz"  # what train --resume continues from
# the pickle files of the format before, by the file that replaces each
LEGACY_FILES = {POLICY_FILE: "policy.pkl", CHECKPOINT_FILE: "checkpoint.pkl"}
_KINDS = {POLICY_FILE: "policy", BEST_POLICY_FILE: "policy", CHECKPOINT_FILE: "checkpoint"}
_MAX_SUFFIX = 10_000


def _check_name(key: str, value: str) -> str:
    if (
        not isinstance(value, str)
        or not value
        or value in (".", "..")
        or any(c in value for c in ("/", "\\", os.sep))
    ):
        raise ConfigError(f"{key}: must be a non-empty name without path separators, got {value!r}")
    return value


def run_folder_name(
    scenario: str, algo: str, seed: int, obstacle: bool, now: _dt.datetime | None = None
) -> Path:
    """Relative path ``<scenario>[-obstacle]/<algo>/seed<seed>-<YYYYmmdd-HHMMSS>`` (no suffix)."""
    _check_name("scenario", scenario)
    _check_name("algo", algo)
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer):
        raise ConfigError(f"seed: must be an integer, got {seed!r}")
    stamp = (now or _dt.datetime.now()).strftime("%Y%m%d-%H%M%S")
    scen_dir = f"{scenario}-obstacle" if obstacle else scenario
    return Path(scen_dir) / algo / f"seed{int(seed)}-{stamp}"


def create_run_folder(out_root: Path, scenario: str, algo: str, seed: int, obstacle: bool) -> Path:
    """Create and return a NEW run folder under ``out_root``; never reuses an existing one."""
    base = Path(out_root) / run_folder_name(scenario, algo, seed, obstacle)
    for n in range(_MAX_SUFFIX):
        candidate = base if n == 0 else base.with_name(f"{base.name}-{n}")
        try:
            os.makedirs(candidate, exist_ok=False)
        except FileExistsError:
            continue
        except OSError as exc:
            raise GpsSumoError(f"{candidate}: cannot create run folder ({exc.strerror})") from None
        return candidate
    raise GpsSumoError(f"{base}: more than {_MAX_SUFFIX} run folders with this name")


def _plain(value: Any, key: str) -> Any:
    """Config value -> YAML-safe plain data (Path -> str, tuple -> list, numpy -> Python)."""
    if isinstance(value, np.generic):  # before float: np.float64 subclasses float
        return value.item()
    if value is None or isinstance(value, bool | int | float | str):
        return value
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    if isinstance(value, Mapping):
        return {str(k): _plain(v, f"{key}.{k}" if key else str(k)) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v, f"{key}[{i}]") for i, v in enumerate(value)]
    raise TypeError(f"config key {key!r}: cannot write a {type(value).__name__} to YAML")


def write_run_files(run_dir: Path, config: Mapping[str, Any], argv: list[str]) -> None:
    """Write ``config.yaml`` (resolved config, sorted keys) and ``command.txt`` into ``run_dir``."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise GpsSumoError(f"{run_dir}: run folder does not exist")
    text = yaml.safe_dump(_plain(dict(config), ""), sort_keys=True, default_flow_style=False)
    atomic_write_bytes(run_dir / CONFIG_FILE, text.encode("utf-8"))
    atomic_write_bytes(run_dir / COMMAND_FILE, (shlex.join(argv) + "\n").encode("utf-8"))


def read_run_config_file(run_dir: Path) -> dict[str, Any]:
    """The ``config.yaml`` of a run folder as a raw dict; GpsSumoError if it is not a run folder
    (:func:`gps_sumo.experiment.config.load_run_config` validates it)."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise GpsSumoError(f"{run_dir}: run folder does not exist")
    path = run_dir / CONFIG_FILE
    if not path.is_file():
        raise GpsSumoError(f"{run_dir}: not a run folder (no {CONFIG_FILE})")
    data = load_yaml_file(path, GpsSumoError)  # UTF-8, bounded; one line naming the file
    if not isinstance(data, dict):
        raise GpsSumoError(f"{path}: must be a mapping of config keys, got {type(data).__name__}")
    return data


def save_run_file(run_dir: Path, name: str, tree: Any) -> None:
    """Write ``tree`` (a state tree: plain data and arrays) to ``run_dir/name`` (POLICY_FILE,
    BEST_POLICY_FILE or CHECKPOINT_FILE) atomically; never through a link."""
    save_state(Path(run_dir) / name, tree, _KINDS[name])


def load_run_file(run_dir: Path, name: str) -> Any:
    """The tree of ``run_dir/name`` (never unpickled). One-line errors: a
    :class:`~gps_sumo.state_tree.LegacyPickleError` for a run folder of the old pickle format
    (pointing at ``gps-sumo migrate``), a StateFileError for a missing or malformed file."""
    run_dir = Path(run_dir)
    legacy = run_dir / LEGACY_FILES.get(name, name)
    if name in LEGACY_FILES and not (run_dir / name).exists() and legacy.is_file():
        raise LegacyPickleError(
            f"{legacy}: a run folder of the old format, whose pickle files gps-sumo no longer "
            f"opens (unpickling a file runs code from it); convert it once with 'gps-sumo "
            f"migrate {run_dir} --trust-pickles' if you trust where it came from")
    return load_state(run_dir / name, _KINDS[name])


LOCK_FILE = ".lock"


class RunLock:
    """An exclusive ``flock`` on ``<run>/.lock`` (holding the owner's PID) while a process trains
    in the folder; the OS releases it when the process ends, even on SIGKILL."""

    def __init__(self, run_dir: Path) -> None:
        import fcntl

        path = Path(run_dir) / LOCK_FILE
        try:  # O_NOFOLLOW: a .lock linked elsewhere is not truncated and written through
            self._fd: int | None = os.open(path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW, 0o644)
        except OSError as exc:  # a folder, a link, a read-only run folder, ...
            what = "is a folder, not a lock file" if path.is_dir() else (
                "is a symbolic link, not a lock file" if path.is_symlink()
                else f"cannot open ({exc.strerror or exc})")
            raise GpsSumoError(f"{path}: {what}; the run folder is left as it is") from None
        try:
            fcntl.flock(self._fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            owner = os.read(self._fd, 32).decode(errors="replace").strip() or "?"
            os.close(self._fd)
            self._fd = None
            raise GpsSumoError(f"{run_dir}: run in use by PID {owner} (another gps-sumo train "
                               "or --resume of this folder); wait for it to end") from None
        os.ftruncate(self._fd, 0)
        os.write(self._fd, f"{os.getpid()}\n".encode())

    def release(self) -> None:
        """Unlock (idempotent)."""
        if self._fd is not None:
            os.close(self._fd)  # closing the descriptor drops the flock
            self._fd = None
