"""Noise-augmented regression targets (``gps.global_augment``): the perturbations follow the
state spread that rollouts of the local controller really have (Monte Carlo on a known linear
system), leave a feature that never varies alone, and the learner labels each perturbed state
with its local controller."""

from __future__ import annotations

import numpy as np
import pytest
from synthetic_systems import lti_dynamics, random_system, sample

from gps_sumo.gps.augment import perturbations, state_spread
from gps_sumo.gps.policy import LinearGaussianPolicy
from gps_sumo.gps.traj_opt import forward

DX, DU, T = 3, 2, 10


def _policy(rng: np.random.Generator) -> LinearGaussianPolicy:
    return LinearGaussianPolicy(K=rng.normal(scale=0.3, size=(T, DU, DX)),
                                k=rng.normal(scale=0.2, size=(T, DU)),
                                cov=np.broadcast_to(0.2 * np.eye(DU), (T, DU, DU)).copy())


def test_spread_factors_reproduce_the_predicted_marginals() -> None:
    rng = np.random.default_rng(0)
    dyn = random_system(DX, DU, T, rng, noise=1e-2, x0_var=0.05)
    policy = _policy(rng)
    L = state_spread(policy, dyn)
    _, sigma = forward(policy, dyn)
    np.testing.assert_allclose(L @ np.swapaxes(L, 1, 2), sigma[:, :DX, :DX], atol=1e-12)


def test_perturbations_have_the_spread_of_real_rollouts() -> None:
    """At every step the perturbations' covariance is the covariance of the states that
    rollouts of the controller in the true system visit (Monte Carlo, 20,000 each)."""
    rng = np.random.default_rng(1)
    dyn = random_system(DX, DU, T, rng, noise=1e-2, x0_var=0.05)
    policy = _policy(rng)
    rollouts = sample(dyn, policy, 20_000, rng).X[:, :T]  # (n, T, dx)
    L = state_spread(policy, dyn)
    for t in (0, 4, T - 1):
        delta = perturbations(L, np.full(20_000, t), rng)
        reference = np.cov(rollouts[:, t].T)
        np.testing.assert_allclose(np.cov(delta.T), reference, atol=0.06 * reference.max())
        np.testing.assert_allclose(delta.mean(axis=0), 0.0, atol=0.03 * np.sqrt(reference.max()))
    scaled = perturbations(L, np.full(20_000, 4), rng, scale=0.5)
    np.testing.assert_allclose(np.cov(scaled.T), 0.25 * np.cov(rollouts[:, 4].T),
                               atol=0.02 * np.cov(rollouts[:, 4].T).max())


def test_the_cap_bounds_each_features_spread_and_keeps_the_correlations() -> None:
    """``max_std``: a feature whose predicted std exceeds its cap is scaled to it (a diverging
    forward pass); the correlation between features is the uncapped one; uncapped features and
    steps within the cap are as they were."""
    rng = np.random.default_rng(3)
    dyn = random_system(DX, DU, T, rng, noise=1e-2, x0_var=0.05)
    policy = _policy(rng)
    L = state_spread(policy, dyn)
    sigma = L @ np.swapaxes(L, 1, 2)
    std = np.sqrt(np.einsum("tii->ti", sigma))
    cap = np.array([np.median(std[:, 0]), np.inf, np.inf])
    capped = state_spread(policy, dyn, cap)
    sigma_c = capped @ np.swapaxes(capped, 1, 2)
    std_c = np.sqrt(np.einsum("tii->ti", sigma_c))
    np.testing.assert_allclose(std_c[:, 0], np.minimum(std[:, 0], cap[0]), rtol=1e-10)
    np.testing.assert_allclose(std_c[:, 1:], std[:, 1:], rtol=1e-10)
    corr = sigma / (std[:, :, None] * std[:, None, :])
    corr_c = sigma_c / (std_c[:, :, None] * std_c[:, None, :])
    np.testing.assert_allclose(corr_c, corr, atol=1e-10)


def test_a_feature_that_never_varies_is_not_perturbed() -> None:
    """Like an absent front vehicle's constant "none" values: no start spread, no noise and no
    input reach the third state, so its perturbations are zero."""
    rng = np.random.default_rng(2)
    A = np.array([[0.9, 0.1, 0.0], [0.0, 0.95, 0.0], [0.0, 0.0, 1.0]])
    B = np.array([[0.1, 0.0], [0.0, 0.2], [0.0, 0.0]])
    W = np.diag([1e-2, 1e-2, 0.0])
    dyn = lti_dynamics(A, B, np.zeros(3), W, np.array([0.0, 0.0, 50.0]), np.diag([0.1, 0.1, 0.0]),
                       T)
    policy = _policy(rng)
    delta = perturbations(state_spread(policy, dyn), np.arange(T).repeat(100), rng)
    assert np.abs(delta[:, 2]).max() < 1e-9
    assert delta[:, :2].std() > 0.1


@pytest.mark.sumo
def test_the_learner_labels_each_perturbed_state_with_its_controller() -> None:
    """With ``gps.global_augment=2`` the regression data is the visited states (exactly those
    without it) plus two perturbed copies of each, moved only in the local controllers'
    features and within the observation space, each labelled ``K_t x + k_t`` at the moved
    state with the same precision."""
    from gps_sumo.experiment.config import resolve_config
    from gps_sumo.experiment.loop import make_learner

    data = {}
    for copies in (0, 2):
        config = resolve_config(overrides={
            "algo": "gps", "scenario": "junction", "steps": 240, "env.observation": "preview",
            "gps.local_state": "paper", "gps.global_augment": copies})
        env = config.make_env()
        try:
            learner = make_learner(env, config)
            learner.learn_round(0, 240, lambda n: None)
            data[copies] = learner._global_targets()
            features = learner._local.features
            low, high = env.layout.low, env.layout.high
            (c, trajectories), = learner.buffer.entries
            policy = learner.gps.policies[c]
        finally:
            env.close()
    (X0, U0, P0), (X2, U2, P2) = data[0], data[2]
    assert len(X2) == 3 * len(X0)
    lengths = [len(X) for X in trajectories]
    offsets = np.cumsum([0, *lengths])
    for i, n in enumerate(lengths):
        base = X0[offsets[i]:offsets[i] + n]
        block = 3 * offsets[i]
        np.testing.assert_array_equal(X2[block:block + n], base)
        np.testing.assert_array_equal(U2[block:block + n], U0[offsets[i]:offsets[i] + n])
        np.testing.assert_array_equal(P2[block:block + n], P0[offsets[i]:offsets[i] + n])
        for j in (1, 2):
            moved = X2[block + j * n:block + (j + 1) * n]
            others = np.setdiff1d(np.arange(X0.shape[1]), features)
            np.testing.assert_array_equal(moved[:, others], base[:, others])
            assert np.all(moved >= low) and np.all(moved <= high)  # the observation space
            assert np.abs(moved[:, features] - base[:, features]).max() > 0
            U, P = policy.regression_targets(moved[:, features], np.arange(n))
            np.testing.assert_allclose(U2[block + j * n:block + (j + 1) * n], U, atol=1e-12)
            np.testing.assert_array_equal(P2[block + j * n:block + (j + 1) * n], P)
