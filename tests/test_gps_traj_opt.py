"""Ground truth for the LQG backward pass, the closed-form KL and the eta search."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import solve_discrete_are
from synthetic_systems import QuadraticCost, lqr_finite_horizon, lti_dynamics, random_system, sample

from gps_sumo.gps.dynamics import LinearGaussianDynamics
from gps_sumo.gps.policy import pd_init
from gps_sumo.gps.traj_opt import (
    CostQuadratic,
    NonPDError,
    backward,
    expected_cost,
    forward,
    kl_divergence,
    optimize_eta,
    quadratize_cost,
)


def _lti(
    dx: int, du: int, T: int, seed: int = 0
) -> tuple[np.ndarray, np.ndarray, LinearGaussianDynamics]:
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((dx, dx)) * 0.5 + np.eye(dx)
    B = rng.standard_normal((dx, du))
    dyn = lti_dynamics(A, B, np.zeros(dx), 1e-2 * np.eye(dx), np.ones(dx), 0.1 * np.eye(dx), T)
    return A, B, dyn


def _quad(cost: QuadraticCost, dyn: LinearGaussianDynamics, seed: int = 0) -> CostQuadratic:
    pol = pd_init(dyn.T, dyn.dx, dyn.du, np.zeros((dyn.du, dyn.dx)), 1.0)
    return quadratize_cost(sample(dyn, pol, 2, np.random.default_rng(seed), cost), cost)


def test_backward_without_kl_term_equals_finite_horizon_riccati() -> None:
    dx, du, T = 4, 2, 15
    A, B, dyn = _lti(dx, du, T)
    Q = np.diag([1.0, 2.0, 0.5, 1.0])
    R = np.array([[0.3, 0.05], [0.05, 0.2]])
    cq = _quad(QuadraticCost(Q=Q, R=R), dyn)
    pol = backward(dyn, cq, eta=1.0, prev_policy=None)
    K_ref, P = lqr_finite_horizon(A, B, Q, R, T)
    np.testing.assert_allclose(pol.K, K_ref, rtol=1e-8, atol=1e-10)
    np.testing.assert_allclose(pol.k, 0.0, atol=1e-10)
    for t in range(T):  # max-entropy LQG covariance = inv(Q_uu)
        np.testing.assert_allclose(pol.cov[t], np.linalg.inv(R + B.T @ P[t + 1] @ B), rtol=1e-8)


def test_backward_long_horizon_gain_matches_dare() -> None:
    dx, du, T = 3, 1, 300
    A, B, dyn = _lti(dx, du, T, seed=1)
    Q, R = np.eye(dx), np.array([[0.5]])
    pol = backward(dyn, _quad(QuadraticCost(Q=Q, R=R), dyn), eta=1.0, prev_policy=None)
    P = solve_discrete_are(A, B, Q, R)
    K_inf = -np.linalg.solve(R + B.T @ P @ B, B.T @ P @ A)
    np.testing.assert_allclose(pol.K[0], K_inf, rtol=1e-7, atol=1e-9)


def test_large_eta_keeps_previous_policy() -> None:
    dx, du, T = 3, 2, 10
    _, _, dyn = _lti(dx, du, T)
    prev = pd_init(T, dx, du, 0.1 * np.ones((du, dx)), 0.5)
    cq = _quad(QuadraticCost(Q=np.eye(dx), R=np.eye(du)), dyn)
    pol = backward(dyn, cq, eta=1e12, prev_policy=prev)
    np.testing.assert_allclose(pol.K, prev.K, atol=1e-6)
    np.testing.assert_allclose(pol.cov, prev.cov, atol=1e-6)
    mu, sigma = forward(pol, dyn)
    assert kl_divergence(pol, prev, mu, sigma) < 1e-8


def test_forward_matches_monte_carlo_marginals() -> None:
    rng = np.random.default_rng(3)
    dyn = random_system(3, 2, 8, rng, noise=0.05)
    pol = pd_init(8, 3, 2, 0.3 * rng.standard_normal((2, 3)), 0.2)
    mu, sigma = forward(pol, dyn)
    b = sample(dyn, pol, 40000, rng)
    xu = np.concatenate([b.X[:, :-1], b.U], axis=2)
    np.testing.assert_allclose(xu.mean(axis=0), mu, atol=0.02)
    emp = np.einsum("nti,ntj->tij", xu - mu, xu - mu) / xu.shape[0]
    np.testing.assert_allclose(emp, sigma, atol=0.03)


def _kl_problem(seed: int = 0):
    rng = np.random.default_rng(seed)
    dx, du, T = 3, 2, 10
    dyn = random_system(dx, du, T, rng, noise=0.01, x0_scale=1.0)
    cost = QuadraticCost(Q=np.eye(dx), R=0.1 * np.eye(du))
    prev = pd_init(T, dx, du, 0.2 * rng.standard_normal((du, dx)), 0.5)
    return dyn, _quad(cost, dyn, seed), prev


def test_closed_form_kl_matches_monte_carlo() -> None:
    dyn, cq, prev = _kl_problem()
    new = backward(dyn, cq, eta=0.5, prev_policy=prev)
    mu, sigma = forward(new, dyn)
    kl = kl_divergence(new, prev, mu, sigma)
    rng = np.random.default_rng(7)
    n = 20000
    b = sample(dyn, new, n, rng)
    log_ratio = sum(
        new.log_prob(t, b.X[:, t], b.U[:, t]) - prev.log_prob(t, b.X[:, t], b.U[:, t])
        for t in range(dyn.T)
    )
    mc, se = log_ratio.mean(), log_ratio.std() / np.sqrt(n)
    assert kl > 1.0
    assert abs(kl - mc) < 4 * se, (kl, mc, se)


@pytest.mark.parametrize("epsilon", [0.3, 1.0, 3.0, 10.0])
@pytest.mark.parametrize("eta0", [1e-6, 1.0, 1e6])
def test_eta_search_meets_kl_target(epsilon: float, eta0: float) -> None:
    dyn, cq, prev = _kl_problem(seed=1)
    res = optimize_eta(dyn, cq, prev, epsilon, eta0)
    assert res.converged
    assert abs(res.kl - epsilon) <= 0.1 * epsilon
    mu, sigma = forward(res.policy, dyn)
    assert kl_divergence(res.policy, prev, mu, sigma) == pytest.approx(res.kl)
    # a step inside the trust region improves the expected cost
    assert expected_cost(res.policy, dyn, cq) < expected_cost(prev, dyn, cq)


def test_eta_search_unreachable_target_returns_feasible_greedy_policy() -> None:
    dyn, cq, prev = _kl_problem(seed=2)
    res = optimize_eta(dyn, cq, prev, epsilon=1e9, eta0=1.0)
    assert not res.converged
    assert res.kl <= 1.1e9
    assert res.eta <= 1e-6


def test_non_pd_quu_raises_eta() -> None:
    dyn, cq, prev = _kl_problem(seed=3)
    du = dyn.du
    dx = dyn.dx
    Cm = cq.Cm.copy()
    Cm[:, dx:, dx:] -= 3.0 * np.eye(du)  # concave in u: Q_uu = (R - 3 I)/eta + P_prev
    bad = CostQuadratic(Cm=Cm, cv=cq.cv, cc=cq.cc)
    with pytest.raises(NonPDError):
        backward(dyn, bad, eta=0.1, prev_policy=prev)
    res = optimize_eta(dyn, bad, prev, epsilon=0.5, eta0=0.1)
    assert res.eta > 0.1
    assert np.all(np.linalg.eigvalsh(res.policy.cov) > 0)
    assert np.isfinite(res.kl)


def test_expected_cost_is_exact_for_lq() -> None:
    rng = np.random.default_rng(5)
    dyn = random_system(3, 2, 12, rng, noise=0.05)
    cost = QuadraticCost(Q=np.eye(3), R=0.2 * np.eye(2), x_target=np.array([1.0, 0.0, -1.0]))
    pol = pd_init(12, 3, 2, 0.2 * rng.standard_normal((2, 3)), 0.3)
    b = sample(dyn, pol, 40000, rng, cost)
    J = expected_cost(pol, dyn, quadratize_cost(sample(dyn, pol, 3, rng, cost), cost))
    tot = b.costs.sum(axis=1)
    assert abs(J - tot.mean()) < 4 * tot.std() / np.sqrt(len(tot))
