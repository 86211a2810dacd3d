"""GPS's objects as state-tree types (:mod:`gps_sumo.state_tree`): how a checkpoint stores the
per-condition states, policies, dynamics, cost models and GMM priors without pickle.

A policy keeps all five arrays with their memory layouts (as its pickled form did: numpy picks
its kernel by layout, so a rebuilt policy acts bit for bit as the saved one); the GMM prior's
scikit-learn mixture is stored as its constructor parameters and fitted arrays and rebuilt.
Imported by :mod:`gps_sumo.learners.gps`, so the types are known wherever GPS is trained or
resumed; it lives outside the GPS core, which imports nothing of the project but its errors.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from gps_sumo.gps.algorithm import GPS, ConditionState, GPSConfig
from gps_sumo.gps.cost import CostFunction
from gps_sumo.gps.dynamics import LinearGaussianDynamics
from gps_sumo.gps.gmm_prior import GMMPrior, GMMPriorConfig
from gps_sumo.gps.policy import LinearGaussianPolicy
from gps_sumo.gps.traj_opt import CostQuadratic, EtaSearchConfig
from gps_sumo.state_tree import (
    StateFileError,
    check_keys,
    load_state,
    register,
    register_dataclass,
    save_state,
)

_POLICY_ARRAYS = ("K", "k", "cov", "chol", "inv_cov")
# a fitted GaussianMixture: its constructor's parameters plus these attributes
_GMM_FITTED = frozenset({"weights_", "means_", "covariances_", "precisions_",
                         "precisions_cholesky_", "converged_", "n_iter_", "lower_bound_",
                         "lower_bounds_", "n_features_in_"})


def _policy_from_tree(tree: Any) -> LinearGaussianPolicy:
    """The five arrays as stored (their layouts kept), after checking their shapes:
    ``K (T, du, dx)``, ``k (T, du)``, ``cov``/``chol``/``inv_cov (T, du, du)``, float64."""
    a = check_keys(tree, frozenset(_POLICY_ARRAYS), what="LinearGaussianPolicy")
    if not all(isinstance(a[n], np.ndarray) and a[n].dtype == np.float64 for n in a):
        raise ValueError("LinearGaussianPolicy: every array must be float64")
    K = a["K"]
    if K.ndim != 3:
        raise ValueError(f"LinearGaussianPolicy: K has shape {K.shape}, expected (T, du, dx)")
    T, du, _ = K.shape
    for n in ("cov", "chol", "inv_cov"):
        if a[n].shape != (T, du, du):
            raise ValueError(f"LinearGaussianPolicy: {n} has shape {a[n].shape}, expected "
                             f"{(T, du, du)}")
    if a["k"].shape != (T, du):
        raise ValueError(f"LinearGaussianPolicy: k has shape {a['k'].shape}, expected {(T, du)}")
    if not all(np.all(np.isfinite(a[n])) for n in _POLICY_ARRAYS):
        raise ValueError("LinearGaussianPolicy: arrays must be finite")
    policy = object.__new__(LinearGaussianPolicy)
    for n in _POLICY_ARRAYS:
        a[n].setflags(write=False)
        object.__setattr__(policy, n, a[n])
    return policy


def _gmm_tree(gmm: Any) -> dict[str, Any]:
    fitted = {k: v for k, v in vars(gmm).items() if k in _GMM_FITTED}
    return {"params": gmm.get_params(), "fitted": fitted}


def _gmm_from_tree(tree: Any) -> Any:
    from sklearn.mixture import GaussianMixture

    check_keys(tree, {"params", "fitted"}, what="GaussianMixture")
    known = frozenset(GaussianMixture().get_params())
    params = check_keys(tree["params"], known, what="GaussianMixture params")
    fitted = check_keys(tree["fitted"], frozenset(), _GMM_FITTED, "GaussianMixture fitted")
    gmm = GaussianMixture(**params)
    k = gmm.n_components
    for name in ("weights_", "means_", "covariances_", "precisions_", "precisions_cholesky_"):
        value = fitted.get(name)
        if value is not None and (not isinstance(value, np.ndarray) or value.shape[:1] != (k,)):
            raise ValueError(f"GaussianMixture {name}: expected an array of {k} components")
    for name, value in fitted.items():
        setattr(gmm, name, value)
    return gmm


def _prior_tree(prior: GMMPrior) -> dict[str, Any]:
    return {"config": prior.config, "X": prior._X, "U": prior._U, "valid": prior._valid,
            "gmm": None if prior._gmm is None else _gmm_tree(prior._gmm)}


def _prior_from_tree(tree: Any) -> GMMPrior:
    t = check_keys(tree, {"config", "X", "U", "valid", "gmm"}, what="GMMPrior")
    if not isinstance(t["config"], GMMPriorConfig):
        raise ValueError("GMMPrior: 'config' is not a GMMPriorConfig")
    prior = GMMPrior(t["config"])
    for name in ("X", "U", "valid"):
        items = t[name]
        if not isinstance(items, deque) or items.maxlen != prior.config.max_samples:
            raise ValueError(f"GMMPrior: {name} must be a deque of at most "
                             f"{prior.config.max_samples} arrays")
        if not all(isinstance(v, np.ndarray) for v in items):
            raise ValueError(f"GMMPrior: {name} must hold arrays")
    if not len(t["X"]) == len(t["U"]) == len(t["valid"]):
        raise ValueError("GMMPrior: X, U and valid differ in length")
    prior._X, prior._U, prior._valid = t["X"], t["U"], t["valid"]
    prior._gmm = None if t["gmm"] is None else _gmm_from_tree(t["gmm"])
    return prior


register(LinearGaussianPolicy, "gps.LinearGaussianPolicy",
         lambda p: {n: getattr(p, n) for n in _POLICY_ARRAYS}, _policy_from_tree)
register(GMMPrior, "gps.GMMPrior", _prior_tree, _prior_from_tree)
for _cls in (ConditionState, GPSConfig, LinearGaussianDynamics, GMMPriorConfig, CostQuadratic,
             EtaSearchConfig):
    register_dataclass(_cls, f"gps.{_cls.__name__}")


def save_gps(gps: GPS, path: Path) -> None:
    """Write ``gps.state_dict()`` to ``path`` as a state file (an ``.npz`` archive and a JSON
    manifest, no pickle), atomically."""
    save_state(Path(path), gps.state_dict(), "gps")


def load_gps(path: Path, cost_fn: CostFunction | Sequence[CostFunction]) -> GPS:
    """The :class:`GPS` that :func:`save_gps` wrote (never unpickles: a malformed file or an
    old pickle is a one-line :class:`~gps_sumo.state_tree.StateFileError`)."""
    state = load_state(Path(path), "gps")
    try:
        check_keys(state, {"version", "config", "conditions", "iteration_count", "states",
                           "priors"}, what="GPS state")
        return GPS.from_state(state, cost_fn)
    except (ValueError, TypeError) as exc:
        raise StateFileError(f"{path}: {exc}") from None
