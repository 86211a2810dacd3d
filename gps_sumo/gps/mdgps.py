"""Mirror-descent GPS (Montgomery & Levine 2016; cbfinn/gps's MDGPS, described in our words).

Each iteration, per condition:

1. **linearise** the global policy at the condition's samples: regress its actions on the
   states, per time step, with the dynamics fit's machinery
   (:func:`gps_sumo.gps.dynamics.gauss_fit_joint_prior`: a Gaussian over ``[x_t, u_t]``
   conditioned on ``x_t``, under an NIW prior, here the Gaussian of every point of the batch
   worth ``strength`` pseudo-samples), giving ``pi_lin_t(u|x) = N(K_t x + k_t, S_t)`` where
   ``S_t`` is the residual covariance plus the global policy's own covariance;
2. **C-step**: the local controller minimises its cost under the KL bound to ``pi_lin``
   (:meth:`gps_sumo.gps.algorithm.GPS.iteration` with ``anchors``) instead of to the previous
   local controller;
3. **S-step**: the global policy is regressed onto the new local controllers' mean actions at
   every condition's sample states, each residual weighted by the controller's precision.

On the first iteration the global policy is first fitted to the initial controllers, so the
first linearisation is not arbitrary. The global policy enters as a :class:`GlobalModel`
(any object with ``predict`` / ``fit`` / ``loss``): this module imports no network library.
The global policy's covariance is the inverse of the local controllers' mean precision (cbfinn
does the same).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from gps_sumo.errors import ConfigError
from gps_sumo.gps.algorithm import GPS, IterationLog
from gps_sumo.gps.dynamics import gauss_fit_joint_prior
from gps_sumo.gps.gmm_prior import NIWPrior
from gps_sumo.gps.policy import LinearGaussianPolicy
from gps_sumo.gps.samples import SampleBatch


class GlobalModel(Protocol):
    """A global policy ``u = f(x)`` that MDGPS can query and train."""

    def predict(self, X: np.ndarray) -> np.ndarray:
        """Mean actions ``(n, du)`` at states ``X (n, dx)``."""
        ...

    def fit(self, X: np.ndarray, U: np.ndarray, precision: np.ndarray) -> float:
        """Regress onto targets ``U (n, du)`` weighted by ``precision (n, du, du)``; returns the
        final loss."""
        ...

    def loss(self, X: np.ndarray, U: np.ndarray, precision: np.ndarray) -> float:
        """Mean ``r^T P r`` of ``r = predict(X) - U``."""
        ...


@dataclass(frozen=True)
class MDGPSLog:
    """One MDGPS iteration: the GPS log (``kl`` = KL to the linearisation), the global policy's
    regression loss on the new targets before (NaN when not anchored: the model may be new)
    and after the S-step, the linearisations (none when not anchored) and the seconds spent
    outside the C-step (the catch-up fit, the linearisations, the S-step's data and fit)."""

    gps: IterationLog
    loss_before: float
    loss_after: float
    anchors: tuple[LinearGaussianPolicy, ...]
    network_seconds: float = 0.0


def global_covariance(policies: Sequence[LinearGaussianPolicy]) -> np.ndarray:
    """``(du, du)``: inverse of the mean precision of every policy at every step."""
    precision = np.mean([p.inv_cov.mean(axis=0) for p in policies], axis=0)
    cov = np.linalg.inv(0.5 * (precision + precision.T))
    return 0.5 * (cov + cov.T)


def linearise_policy(X: np.ndarray, U: np.ndarray, cov: np.ndarray, strength: float = 1.0,
                     reg: float = 1e-6) -> LinearGaussianPolicy:
    """Time-varying linear-Gaussian fit ``N(K_t x + k_t, S_t)`` of a policy's actions.

    ``X (N, T, dx)`` states, ``U (N, T, du)`` the policy's mean actions there, ``cov (du, du)``
    its own covariance (added to each step's residual covariance). Each step's Gaussian over
    ``[x, u]`` has an NIW prior (mean and covariance of all ``N*T`` points, ``strength``
    pseudo-samples), so a few samples per step (N <= dx) give a well-posed fit. Exact (up to
    ``reg``) for a time-invariant linear policy; a time-varying one is shrunk towards the pooled
    fit, the more so the larger ``strength`` is against N.
    """
    X = np.asarray(X, dtype=float)
    U = np.asarray(U, dtype=float)
    if X.ndim != 3 or U.shape[:2] != X.shape[:2] or U.ndim != 3:
        raise ConfigError(f"linearise_policy: need X (N, T, dx), U (N, T, du); got {X.shape}, "
                          f"{U.shape}")
    if not strength > 0:
        raise ConfigError(f"linearise_policy: strength must be positive, got {strength!r}")
    N, T, dx = X.shape
    du = U.shape[2]
    pts = np.concatenate([X, U], axis=2)
    flat = pts.reshape(N * T, dx + du)
    mu0 = flat.mean(axis=0)
    d = flat - mu0
    pooled = d.T @ d / len(flat) + reg * np.eye(dx + du)
    prior = NIWPrior(mu0=mu0, Phi=strength * pooled, m=strength, n0=strength)
    K = np.empty((T, du, dx))
    k = np.empty((T, du))
    S = np.empty((T, du, du))
    for t in range(T):
        K[t], k[t], resid = gauss_fit_joint_prior(pts[:, t], dx, 0, prior, reg)
        S[t] = resid + cov
    return LinearGaussianPolicy(K=K, k=k, cov=S)


def regression_data(batches: Sequence[SampleBatch], policies: Sequence[LinearGaussianPolicy]
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The S-step's data: every real (not padded) state of every condition's batch, ``X (n, dx)``,
    the condition's policy's mean action there ``U (n, du)`` and its precision ``P (n, du, du)``."""
    xs, us, ps = [], [], []
    for batch, policy in zip(batches, policies, strict=True):
        valid = batch.valid()
        for i in range(batch.N):
            t = np.flatnonzero(valid[i])
            X = batch.X[i, t]
            U, P = policy.regression_targets(X, t)
            xs.append(X)
            us.append(U)
            ps.append(P)
    return np.concatenate(xs), np.concatenate(us), np.concatenate(ps)


def linearisations(model: GlobalModel, batches: Sequence[SampleBatch],
                   policies: Sequence[LinearGaussianPolicy], strength: float = 1.0
                   ) -> list[LinearGaussianPolicy]:
    """The global policy's linearisation at each condition's samples (steps 0..T-1), with the
    covariance :func:`global_covariance` of ``policies``."""
    cov = global_covariance(policies)
    out = []
    for batch in batches:
        X = batch.X[:, : batch.T]
        U = model.predict(X.reshape(-1, batch.dx)).reshape(batch.N, batch.T, -1)
        out.append(linearise_policy(X, U, cov, strength))
    return out


RegressionData = tuple[np.ndarray, np.ndarray, np.ndarray]  # X (n, dx), U (n, du), P (n, du, du)


def mdgps_iteration(gps: GPS, batches: Sequence[SampleBatch], model: GlobalModel, *,
                    strength: float = 1.0, anchored: bool = True,
                    catch_up: RegressionData | None = None,
                    s_step_data: Callable[[], RegressionData] | None = None) -> MDGPSLog:
    """One MDGPS iteration on the batches sampled with ``gps.policies`` (the one training runs:
    :class:`gps_sumo.learners.gps.GPSLearner` calls it every round).

    ``catch_up``: data to fit ``model`` to first (the first iteration: the controllers that
    sampled, so that the first linearisation is not arbitrary); ``anchored``: bound each
    controller's KL to the model's linearisation (False: to its previous self, cbfinn's
    distillation, then only the S-step runs here); ``s_step_data``: called after the C-step,
    the S-step's regression data (default :func:`regression_data` of this iteration's batches
    under the new controllers; the learner's buffer of visited states)."""
    start = time.perf_counter()
    if catch_up is not None:
        model.fit(*catch_up)
    anchors = linearisations(model, batches, gps.policies, strength) if anchored else None
    c_step = time.perf_counter()
    log = gps.iteration(list(batches), anchors=anchors)
    s_step = time.perf_counter()
    data = s_step_data() if s_step_data is not None else regression_data(batches, gps.policies)
    before = model.loss(*data) if anchored else float("nan")
    after = model.fit(*data)
    return MDGPSLog(log, before, after, tuple(anchors or ()),
                    network_seconds=(c_step - start) + (time.perf_counter() - s_step))
