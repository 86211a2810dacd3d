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
"""

from __future__ import annotations

import numpy as np

from gps_sumo.gps.dynamics import LinearGaussianDynamics
from gps_sumo.gps.policy import LinearGaussianPolicy
from gps_sumo.gps.traj_opt import forward


def state_spread(policy: LinearGaussianPolicy, dyn: LinearGaussianDynamics) -> np.ndarray:
    """Square-root factors ``L (T, dx, dx)`` with ``L_t L_t^T = Sigma_t``, the state marginal
    of ``policy`` under ``dyn`` (eigen-decomposed, negative round-off clipped to 0)."""
    _, sigma = forward(policy, dyn)
    w, V = np.linalg.eigh(sigma[:, : dyn.dx, : dyn.dx])
    return V * np.sqrt(np.clip(w, 0.0, None))[:, None, :]


def perturbations(spread: np.ndarray, t: np.ndarray, rng: np.random.Generator,
                  scale: float = 1.0) -> np.ndarray:
    """State perturbations ``delta (n, dx)``, ``delta_i ~ N(0, scale^2 L_{t_i} L_{t_i}^T)``, for
    the time steps ``t (n,)`` of the states to perturb, from ``spread`` (:func:`state_spread`)."""
    z = rng.standard_normal((len(t), spread.shape[2]))
    return scale * np.einsum("nij,nj->ni", spread[t], z)
