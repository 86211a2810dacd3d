"""Time-varying linear-Gaussian dynamics and their per-step fit under an NIW (GMM) prior.

Convention: ``x_{t+1} = Fm_t [x_t; u_t] + fv_t + w_t``, ``w_t ~ N(0, dyn_covar_t)``, t = 0..T-1,
and ``x_0 ~ N(x0mu, x0sigma)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import LinAlgError, cho_factor, cho_solve, lstsq

from gps_sumo.errors import ConfigError
from gps_sumo.gps.gmm_prior import GMMPrior, NIWPrior
from gps_sumo.gps.samples import SampleBatch


@dataclass(frozen=True, eq=False)
class LinearGaussianDynamics:
    """``Fm: (T, dx, dx+du)``, ``fv: (T, dx)``, ``dyn_covar: (T, dx, dx)``, ``x0mu: (dx,)``,
    ``x0sigma: (dx, dx)``."""

    Fm: np.ndarray
    fv: np.ndarray
    dyn_covar: np.ndarray
    x0mu: np.ndarray
    x0sigma: np.ndarray

    def __post_init__(self) -> None:
        T, dx, dxu = np.shape(self.Fm)
        if (
            np.shape(self.fv) != (T, dx)
            or np.shape(self.dyn_covar) != (T, dx, dx)
            or np.shape(self.x0mu) != (dx,)
            or np.shape(self.x0sigma) != (dx, dx)
            or dxu <= dx
        ):
            raise ConfigError("LinearGaussianDynamics: inconsistent array shapes")

    @property
    def T(self) -> int:  # noqa: N802
        return self.Fm.shape[0]

    @property
    def dx(self) -> int:
        return self.Fm.shape[1]

    @property
    def du(self) -> int:
        return self.Fm.shape[2] - self.Fm.shape[1]

    @property
    def A(self) -> np.ndarray:  # noqa: N802
        """``(T, dx, dx)``."""
        return self.Fm[:, :, : self.dx]

    @property
    def B(self) -> np.ndarray:  # noqa: N802
        """``(T, dx, du)``."""
        return self.Fm[:, :, self.dx :]


def _sym(a: np.ndarray) -> np.ndarray:
    return 0.5 * (a + a.T)


def _psd_floor(a: np.ndarray, floor: float) -> np.ndarray:
    """Symmetric matrix with eigenvalues clipped to at least ``floor``."""
    w, v = np.linalg.eigh(_sym(a))
    return _sym((v * np.maximum(w, floor)) @ v.T)


def gauss_fit_joint_prior(
    pts: np.ndarray, dx: int, du: int, prior: NIWPrior | None, reg: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Fit ``x' | [x, u]`` from ``pts (N, dx+du+dx)``; returns ``Fm (dx, dx+du)``, ``fv (dx,)``,
    ``covar (dx, dx)``.

    Posterior covariance ``(N S + Phi + N m/(N+m) (mu-mu0)(mu-mu0)^T) / (N + n0)`` (S empirical,
    biased); without a prior, ``S`` alone. ``reg`` is added to the ``[x, u]`` block.
    """
    N = pts.shape[0]
    dxu = dx + du
    if N == 0:  # no real transition at this step: the prior alone
        if prior is None:
            raise ConfigError("gauss_fit_joint_prior: no points and no prior")
        mu, sigma = prior.mu0, prior.Phi / prior.n0
    else:
        mu = pts.mean(axis=0)
        diff = pts - mu
        sigma = _sym(diff.T @ diff / N)  # empirical
        if prior is not None:
            d0 = mu - prior.mu0
            sigma = (N * sigma + prior.Phi + (N * prior.m) / (N + prior.m) * np.outer(d0, d0)) / (
                N + prior.n0
            )
    sigma = _sym(sigma)
    sigma[:dxu, :dxu] += reg * np.eye(dxu)
    s_in = sigma[:dxu, :dxu]
    s_cross = sigma[:dxu, dxu:]
    try:
        Fm = cho_solve(cho_factor(s_in), s_cross).T
    except LinAlgError:
        Fm = lstsq(s_in, s_cross)[0].T
    fv = mu[dxu:] - Fm @ mu[:dxu]
    covar = sigma[dxu:, dxu:] - Fm @ s_in @ Fm.T
    covar = _psd_floor(covar, reg)
    return Fm, fv, covar


def fit_dynamics(
    samples: SampleBatch,
    prior: GMMPrior | None = None,
    reg: float = 1e-6,
    x0_var_floor: float = 1e-6,
) -> LinearGaussianDynamics:
    """Per-step linear-Gaussian fit of ``samples`` (NIW posterior with ``prior``'s moments if
    given).

    Only real transitions enter the fit of step t (``samples.valid()``): the padding after an
    early termination (a held state under a zero action) would teach the model that the car
    stops responding to its controls. A step with fewer than 2 real transitions is fitted from
    the prior (plus any real ones); without a fitted prior it falls back to all samples.

    Robust for few samples (N < dx + du): regularised, symmetrised, never singular. The initial
    state distribution is the empirical mean / (biased) covariance plus ``x0_var_floor * I``.
    """
    if reg <= 0 or x0_var_floor <= 0:
        raise ConfigError("fit_dynamics: reg and x0_var_floor must be positive")
    X, U = samples.X, samples.U
    N, T, du = U.shape
    dx = X.shape[2]
    Fm = np.empty((T, dx, dx + du))
    fv = np.empty((T, dx))
    covar = np.empty((T, dx, dx))
    use_prior = prior is not None and prior.fitted
    valid = samples.valid()
    for t in range(T):
        pts = np.concatenate([X[:, t], U[:, t], X[:, t + 1]], axis=1)
        real = pts[valid[:, t]]
        if use_prior:
            # responsibilities from every point at t (padded ones too: they are still where
            # the samples were); the likelihood only from the real transitions
            niw = prior.eval(pts)
            Fm[t], fv[t], covar[t] = gauss_fit_joint_prior(real, dx, du, niw, reg)
        else:
            fit_pts = real if len(real) >= 2 else pts
            Fm[t], fv[t], covar[t] = gauss_fit_joint_prior(fit_pts, dx, du, None, reg)
    x0 = X[:, 0]
    x0mu = x0.mean(axis=0)
    d0 = x0 - x0mu
    x0sigma = _sym(d0.T @ d0 / N) + x0_var_floor * np.eye(dx)
    return LinearGaussianDynamics(Fm=Fm, fv=fv, dyn_covar=covar, x0mu=x0mu, x0sigma=x0sigma)
