"""``gps-sumo migrate RUN --trust-pickles``: convert a run folder of the old pickle format once.

Before state files (:mod:`gps_sumo.state_tree`), a run folder held ``policy.pkl`` and
``checkpoint.pkl``, read with Python's plain unpickler, which runs whatever code a crafted
file names. gps-sumo no longer opens them anywhere else; this is the one place that does, and
only with ``--trust-pickles`` and a warning that says why. Even then never the plain unpickler:
one that resolves only :data:`ALLOWED_GLOBALS` (the types and rebuild functions the old loop's
files hold, found by loading the old format of every learner) refuses anything else by name,
and torch's storage rebuild, which would load torch's full (unsafe) format, is replaced by one
with ``weights_only=True``. Each pickle is loaded, converted (torch tensors to arrays, an SB3
replay buffer to its filled rows, dataclass configs to mappings), written as ``policy.npz`` /
``checkpoint.npz``, read back, and only then deleted. The
checkpoint gains the run's algorithm and config (from ``config.yaml``), so ``--resume`` checks
them as for a new run.
"""

from __future__ import annotations

import dataclasses
import pickle
import sys
from pathlib import Path
from typing import Any

from gps_sumo.errors import GpsSumoError
from gps_sumo.experiment.run_folder import (
    CHECKPOINT_FILE,
    LEGACY_FILES,
    load_run_file,
    save_run_file,
)

__all__ = ["migrate_run"]

WHY = ("unpickling a file runs any code it was crafted to hold, so gps-sumo reads run folders "
       "only as plain data now")


# (module, name) of every global the old run files name: numpy arrays, scalars and generator
# states, the GPS core's objects, scikit-learn's mixture, SB3's replay buffer (with its
# gymnasium space and torch device), and the network state of older runs (torch tensors and
# its config); numpy 1.x's module names beside numpy 2's
ALLOWED_GLOBALS = frozenset({
    ("builtins", "set"), ("builtins", "frozenset"), ("builtins", "complex"),
    ("collections", "deque"), ("collections", "OrderedDict"),
    ("numpy", "dtype"), ("numpy", "ndarray"),
    *((f"numpy.{core}.multiarray", name) for core in ("core", "_core")
      for name in ("scalar", "_reconstruct")),
    *((f"numpy.{core}.numeric", "_frombuffer") for core in ("core", "_core")),
    ("numpy.random._pcg64", "PCG64"), ("numpy.random._mt19937", "MT19937"),
    ("numpy.random._pickle", "__bit_generator_ctor"), ("numpy.random._pickle", "__generator_ctor"),
    ("numpy.random._pickle", "__randomstate_ctor"), ("numpy.random.mtrand", "RandomState"),
    ("numpy.random.bit_generator", "SeedSequence"),
    ("numpy.random.bit_generator", "__pyx_unpickle_SeedSequence"),
    ("gps_sumo.gps.algorithm", "ConditionState"), ("gps_sumo.gps.algorithm", "GPSConfig"),
    ("gps_sumo.gps.dynamics", "LinearGaussianDynamics"),
    ("gps_sumo.gps.gmm_prior", "GMMPrior"), ("gps_sumo.gps.gmm_prior", "GMMPriorConfig"),
    ("gps_sumo.gps.policy", "_restore_policy"), ("gps_sumo.gps.policy", "LinearGaussianPolicy"),
    ("gps_sumo.gps.traj_opt", "CostQuadratic"), ("gps_sumo.gps.traj_opt", "EtaSearchConfig"),
    ("gps_sumo.learners.gps", "GPSSettings"), ("gps_sumo.learners.gps_settings", "GPSSettings"),
    ("gps_sumo.nn.global_policy", "GlobalPolicyConfig"),
    ("sklearn.mixture._gaussian_mixture", "GaussianMixture"),
    ("stable_baselines3.common.buffers", "ReplayBuffer"), ("gymnasium.spaces.box", "Box"),
    ("torch", "device"), ("torch._utils", "_rebuild_tensor_v2"),
    ("torch.storage", "_load_from_bytes"),
})


def _storage_from_bytes(data: bytes) -> Any:
    """torch's ``_load_from_bytes`` with ``weights_only=True`` (a storage: no code runs)."""
    import io

    import torch

    return torch.load(io.BytesIO(data), map_location="cpu", weights_only=True)


class _AllowListUnpickler(pickle.Unpickler):
    """An unpickler that resolves only :data:`ALLOWED_GLOBALS` (UnpicklingError otherwise)."""

    def find_class(self, module: str, name: str) -> Any:
        if (module, name) not in ALLOWED_GLOBALS:
            raise pickle.UnpicklingError(f"{module}.{name} is not a type of the old run files")
        if (module, name) == ("torch.storage", "_load_from_bytes"):
            return _storage_from_bytes
        return super().find_class(module, name)


def _plain(obj: Any) -> Any:
    """``obj`` with the old pickles' non-plain parts made plain (recursively)."""
    if type(obj).__module__.startswith("torch") and hasattr(obj, "detach"):
        return obj.detach().cpu().numpy().copy()
    if type(obj).__name__.endswith("ReplayBuffer") and hasattr(obj, "buffer_size"):
        from gps_sumo.learners.sac_state import buffer_arrays

        return buffer_arrays(obj)
    if type(obj).__name__ == "GlobalPolicyConfig" and dataclasses.is_dataclass(obj):
        return dataclasses.asdict(obj)
    if type(obj) is dict:
        return {k: _plain(v) for k, v in obj.items()}
    if type(obj) is list:
        return [_plain(v) for v in obj]
    if type(obj) is tuple:
        return tuple(_plain(v) for v in obj)
    return obj


def migrate_run(run_dir: Path, trust_pickles: bool = False) -> list[Path]:
    """Convert the old pickle files of ``run_dir``; returns the files written. Without
    ``trust_pickles`` a one-line error says what the flag means, and nothing is read."""
    from gps_sumo.experiment.config import load_run_config
    from gps_sumo.experiment.run_mismatch import config_text
    from gps_sumo.learners import TRAINERS  # noqa: F401  (registers the learners' state types)

    run_dir = Path(run_dir)
    config = load_run_config(run_dir)
    old = [(new, run_dir / name) for new, name in LEGACY_FILES.items()
           if (run_dir / name).is_file()]
    if not old:
        names = ", ".join(LEGACY_FILES.values())
        raise GpsSumoError(f"{run_dir}: no old-format pickle files ({names}); nothing to "
                           "migrate")
    if not trust_pickles:
        raise GpsSumoError(f"{run_dir}: migrating loads its pickle files, and {WHY}: add "
                           "--trust-pickles only for a run folder you trust (your own, or from "
                           "someone you trust)")
    written = []
    for new, path in old:
        print(f"gps-sumo: warning: unpickling {path} because of --trust-pickles ({WHY}); "
              "do this only for run folders you trust", file=sys.stderr)
        try:
            with path.open("rb") as f:
                tree = _plain(_AllowListUnpickler(f).load())
        except pickle.UnpicklingError as exc:
            raise GpsSumoError(f"{path}: not an old run file ({exc})") from None
        except (EOFError, AttributeError, ImportError, ValueError, TypeError) as exc:
            raise GpsSumoError(f"{path}: not a readable pickle ({type(exc).__name__})") from None
        if new == CHECKPOINT_FILE and isinstance(tree, dict):
            tree = {"algo": config.algo, "config": config_text(config), **tree}
        try:
            save_run_file(run_dir, new, tree)
        except TypeError as exc:
            raise GpsSumoError(f"{path}: cannot convert ({exc})") from None
        load_run_file(run_dir, new)  # it reads back before the pickle goes
        path.unlink()
        written.append(run_dir / new)
    return written
