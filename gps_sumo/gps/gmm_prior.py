"""GMM prior over recent transitions ``[x_t, u_t, x_{t+1}]`` giving NIW prior moments."""

from __future__ import annotations

import warnings
from collections import deque
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from gps_sumo.errors import ConfigError

if TYPE_CHECKING:  # scikit-learn (~1 s to import) loads on the first fit, not with the package
    from sklearn.mixture import GaussianMixture


@dataclass(frozen=True)
class GMMPriorConfig:
    """Buffer and mixture sizes (cbfinn defaults: 20 clusters, 40 points each, 20 trajectories)."""

    max_clusters: int = 20
    min_samples_per_cluster: int = 40
    max_samples: int = 20
    strength: float = 1.0
    reg_covar: float = 1e-6
    max_iter: int = 100
    seed: int = 0

    def __post_init__(self) -> None:
        for name in ("max_clusters", "min_samples_per_cluster", "max_samples", "max_iter"):
            if int(getattr(self, name)) < 1:
                raise ConfigError(f"gmm_prior.{name}: must be >= 1, got {getattr(self, name)!r}")
        if not (self.strength > 0 and self.reg_covar > 0):
            raise ConfigError("gmm_prior.strength and reg_covar must be positive")


@dataclass(frozen=True)
class NIWPrior:
    """Normal-inverse-Wishart prior for one step: ``mu0 (d,)``, ``Phi (d, d)``, ``m``, ``n0``."""

    mu0: np.ndarray
    Phi: np.ndarray
    m: float
    n0: float


class GMMPrior:
    """Mixture of Gaussians over the transitions of the last ``max_samples`` trajectories.

    Mutable (it is the learner's memory); checkpointed with its sklearn model as plain arrays
    (gps_sumo/learners/gps_state.py).
    """

    def __init__(self, config: GMMPriorConfig | None = None) -> None:
        self.config = config or GMMPriorConfig()
        self._X: deque[np.ndarray] = deque(maxlen=self.config.max_samples)
        self._U: deque[np.ndarray] = deque(maxlen=self.config.max_samples)
        self._valid: deque[np.ndarray] = deque(maxlen=self.config.max_samples)
        self._gmm: GaussianMixture | None = None

    @property
    def fitted(self) -> bool:
        return self._gmm is not None

    @property
    def n_trajectories(self) -> int:
        return len(self._X)

    @property
    def n_clusters(self) -> int:
        return 0 if self._gmm is None else int(self._gmm.n_components)

    def update(self, X: np.ndarray, U: np.ndarray, valid: np.ndarray | None = None,
               refit: bool = True) -> None:
        """Add trajectories ``X (N, T+1, dx)``, ``U (N, T, du)`` to the buffer; refit (warm EM)
        unless ``refit`` is False (more batches follow).

        ``valid (N, T)`` marks real transitions (default all); padding is kept out of the GMM.
        """
        X = np.asarray(X, dtype=float)
        U = np.asarray(U, dtype=float)
        valid = np.ones(U.shape[:2], dtype=bool) if valid is None else np.asarray(valid, bool)
        for n in range(X.shape[0]):
            self._X.append(X[n].copy())
            self._U.append(U[n].copy())
            self._valid.append(valid[n].copy())
        if not refit:
            return
        Xb = np.stack(self._X)
        Ub = np.stack(self._U)
        points = np.concatenate([Xb[:, :-1], Ub, Xb[:, 1:]], axis=2)[np.stack(self._valid)]
        cfg = self.config
        K = int(max(2, min(cfg.max_clusters, len(points) // cfg.min_samples_per_cluster)))
        K = min(K, points.shape[0])
        if self._gmm is None or self._gmm.n_components != K:
            from sklearn.mixture import GaussianMixture

            self._gmm = GaussianMixture(
                n_components=K,
                covariance_type="full",
                reg_covar=cfg.reg_covar,
                max_iter=cfg.max_iter,
                warm_start=True,
                random_state=cfg.seed,
            )
        with warnings.catch_warnings():
            from sklearn.exceptions import ConvergenceWarning

            warnings.simplefilter("ignore", ConvergenceWarning)
            self._gmm.fit(points)

    def eval(self, points: np.ndarray) -> NIWPrior:
        """NIW moments for one time step from its points ``(n, d)``, d = dx + du + dx.

        Cluster weights are the points' responsibilities averaged; ``mu0`` and ``Phi`` are the
        moments of the mixture under those weights (within- plus between-cluster spread);
        ``m = n0 = strength`` pseudo-samples and ``Phi`` is scaled by ``m``
        (../shared/reference/NOTES.md §2).
        """
        if self._gmm is None:
            raise ConfigError("GMMPrior.eval: the prior has no data yet (call update first)")
        gmm = self._gmm
        wts = gmm.predict_proba(np.asarray(points, dtype=float)).mean(axis=0)
        wts = wts / wts.sum()
        mu0 = wts @ gmm.means_
        diff = gmm.means_ - mu0
        Phi = np.einsum("k,kij->ij", wts, gmm.covariances_) + np.einsum(
            "k,ki,kj->ij", wts, diff, diff
        )
        Phi = 0.5 * (Phi + Phi.T)
        s = float(self.config.strength)
        return NIWPrior(mu0=mu0, Phi=Phi * s, m=s, n0=s)
