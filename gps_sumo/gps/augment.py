"""Noise-augmented regression targets for the global policy (``gps.global_augment``).

A local controller ``u = K_t x + k_t`` is a label for every state near its trajectory, not only
for the states it visited. Perturbing each visited state by ``delta ~ N(0, scale^2 Sigma_t)``,
where ``Sigma_t`` is the state marginal the controller predicts under its fitted dynamics
(:func:`gps_sumo.gps.traj_opt.forward`: the start spread, the exploration noise and the
dynamics' residual carried forward), teaches the network the controller's feedback around the
trajectory (how it corrects a drift), which a handful of samples per condition leave
unconstrained. The perturbation follows the fitted covariance, so features that do not vary at
a step (an absent front vehicle's constant "none" values) are not perturbed, and correlated
features (a lateral offset and the front vehicle's lateral offset to it) move together.

The fitted dynamics are only trusted near the samples: where their forward pass diverges (a
poor fit of few samples, an unstable step), the predicted spread can grow without bound, so
each feature's standard deviation is capped (``max_std``); the correlations are kept.
"""

from __future__ import annotations

import numpy as np

from gps_sumo.gps.dynamics import LinearGaussianDynamics
from gps_sumo.gps.policy import LinearGaussianPolicy
from gps_sumo.gps.traj_opt import forward


def state_spread(policy: LinearGaussianPolicy, dyn: LinearGaussianDynamics,
                 max_std: np.ndarray | None = None) -> np.ndarray:
    """Square-root factors ``L (T, dx, dx)`` with ``L_t L_t^T = Sigma_t``, the state marginal
    of ``policy`` under ``dyn`` (eigen-decomposed, negative round-off clipped to 0). With
    ``max_std (dx,)``, a feature whose standard deviation exceeds it at a step is scaled down
    to it there (``D Sigma_t D``, ``D`` diagonal: its correlations with the others kept)."""
    _, sigma = forward(policy, dyn)
    sx = sigma[:, : dyn.dx, : dyn.dx]
    w, V = np.linalg.eigh(sx)
    L = V * np.sqrt(np.clip(w, 0.0, None))[:, None, :]
    if max_std is None:
        return L
    std = np.sqrt(np.clip(np.einsum("tii->ti", sx), 0.0, None))
    shrink = np.minimum(1.0, np.asarray(max_std, dtype=float) / np.maximum(std, 1e-300))
    return L * shrink[:, :, None]


def perturbations(spread: np.ndarray, t: np.ndarray, rng: np.random.Generator,
                  scale: float = 1.0) -> np.ndarray:
    """State perturbations ``delta (n, dx)``, ``delta_i ~ N(0, scale^2 L_{t_i} L_{t_i}^T)``, for
    the time steps ``t (n,)`` of the states to perturb, from ``spread`` (:func:`state_spread`)."""
    z = rng.standard_normal((len(t), spread.shape[2]))
    return scale * np.einsum("nij,nj->ni", spread[t], z)
