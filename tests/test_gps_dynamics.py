"""Ground truth for the per-step linear-Gaussian dynamics fit and the GMM prior."""

from __future__ import annotations

import numpy as np
import pytest
from synthetic_systems import random_system, sample

from gps_sumo.errors import ConfigError
from gps_sumo.gps.dynamics import fit_dynamics
from gps_sumo.gps.gmm_prior import GMMPrior, GMMPriorConfig
from gps_sumo.gps.policy import pd_init
from gps_sumo.gps.samples import SampleBatch


def test_fit_recovers_linear_gaussian_system() -> None:
    rng = np.random.default_rng(0)
    dx, du, T = 3, 2, 10
    true = random_system(dx, du, T, rng, noise=1e-2, x0_var=1.0)
    pol = pd_init(T, dx, du, 0.1 * rng.standard_normal((du, dx)), 1.0)
    fit = fit_dynamics(sample(true, pol, 1000, rng), prior=None)
    np.testing.assert_allclose(fit.Fm, true.Fm, atol=0.03)
    np.testing.assert_allclose(fit.fv, true.fv, atol=0.03)
    np.testing.assert_allclose(fit.dyn_covar, true.dyn_covar, atol=3e-3)
    np.testing.assert_allclose(fit.x0mu, true.x0mu, atol=0.15)
    np.testing.assert_allclose(fit.x0sigma, true.x0sigma, atol=0.2)


def _fm_error(fit, true) -> float:
    return float(np.mean(np.linalg.norm(fit.Fm - true.Fm, axis=(1, 2))))


def test_gmm_prior_improves_fit_with_four_samples_of_five_d_state() -> None:
    rng = np.random.default_rng(1)
    dx, du, T = 5, 2, 20
    true = random_system(dx, du, T, rng, noise=1e-3)
    pol = pd_init(T, dx, du, 0.1 * rng.standard_normal((du, dx)), 1.0)
    prior = GMMPrior(GMMPriorConfig())
    prior.update(*_xu(sample(true, pol, 20, rng)))  # a buffer of earlier trajectories
    batch = sample(true, pol, 4, rng)
    prior.update(batch.X, batch.U)  # as GPS does: the new batch joins the buffer first
    assert prior.n_trajectories == 20
    assert prior.n_clusters == 10  # max(2, min(20, 20 * 20 // 40))
    plain = fit_dynamics(batch, prior=None)
    with_prior = fit_dynamics(batch, prior=prior)
    e_plain, e_prior = _fm_error(plain, true), _fm_error(with_prior, true)
    assert e_prior < 0.5 * e_plain, (e_prior, e_plain)
    for fit in (plain, with_prior):
        assert np.all(np.isfinite(fit.Fm)) and np.all(np.isfinite(fit.dyn_covar))
        assert np.all(np.linalg.eigvalsh(fit.dyn_covar) > 0)
        assert np.all(np.linalg.eigvalsh(fit.x0sigma) > 0)


def _xu(b: SampleBatch) -> tuple[np.ndarray, np.ndarray]:
    return b.X, b.U


def test_fit_is_robust_to_degenerate_data() -> None:
    """N=4, dx=6, a constant state dimension and identical actions: finite, PD, no NaN."""
    rng = np.random.default_rng(2)
    N, T, dx, du = 4, 15, 6, 2
    X = rng.standard_normal((N, T + 1, dx))
    X[:, :, 3] = 20.0  # e.g. a gap that never changes
    U = np.zeros((N, T, du))
    b = SampleBatch(X=X, U=U, costs=np.zeros((N, T)))
    prior = GMMPrior()
    prior.update(b.X, b.U)
    for p in (None, prior):
        fit = fit_dynamics(b, prior=p)
        for a in (fit.Fm, fit.fv, fit.dyn_covar, fit.x0sigma):
            assert np.all(np.isfinite(a))
        assert np.all(np.linalg.eigvalsh(fit.dyn_covar) > 0)
        assert np.all(np.linalg.eigvalsh(fit.x0sigma) > 0)


def test_prior_eval_moments() -> None:
    rng = np.random.default_rng(3)
    true = random_system(2, 1, 30, rng)
    b = sample(true, pd_init(30, 2, 1, np.zeros((1, 2)), 1.0), 5, rng)
    prior = GMMPrior(GMMPriorConfig(strength=2.0))
    with pytest.raises(ConfigError):
        prior.eval(np.zeros((3, 5)))
    prior.update(b.X, b.U)
    pts = np.concatenate([b.X[:, 3], b.U[:, 3], b.X[:, 4]], axis=1)
    niw = prior.eval(pts)
    assert niw.mu0.shape == (5,) and niw.Phi.shape == (5, 5)
    assert niw.m == niw.n0 == 2.0
    np.testing.assert_allclose(niw.Phi, niw.Phi.T)
    assert np.all(np.linalg.eigvalsh(niw.Phi) > 0)


def test_sample_batch_validates_shapes() -> None:
    with pytest.raises(ConfigError):
        SampleBatch(X=np.zeros((2, 5, 3)), U=np.zeros((2, 5, 2)), costs=np.zeros((2, 4)))
    b = SampleBatch(X=np.zeros((2, 5, 3)), U=np.zeros((2, 4, 2)), costs=np.zeros((2, 4)))
    assert (b.N, b.T, b.dx, b.du) == (2, 4, 3, 2)
    np.testing.assert_array_equal(b.terminated_at, [4, 4])
    nan_cost = SampleBatch(X=b.X, U=b.U, costs=np.array([[0, 0, 0, np.nan], [1, 1, 1, 1]]))
    assert nan_cost.mean_cost() == np.inf  # a NaN rollout counts as the worst


def _terminate_early(batch: SampleBatch, ends: np.ndarray) -> SampleBatch:
    """Pad samples after ``ends`` the way the env sampler does: held state, zero action."""
    X, U = batch.X.copy(), batch.U.copy()
    for i, n in enumerate(ends):
        X[i, n + 1:] = X[i, n]
        U[i, n:] = 0.0
    return SampleBatch(X=X, U=U, costs=batch.costs, terminated_at=ends)


def test_padding_after_early_termination_is_kept_out_of_the_fit() -> None:
    rng = np.random.default_rng(7)
    dx, du, T = 2, 1, 12
    true = random_system(dx, du, T, rng, noise=1e-4, x0_var=1.0)
    pol = pd_init(T, dx, du, np.zeros((du, dx)), 1.0)
    batch = sample(true, pol, 16, rng)
    ends = np.where(np.arange(16) < 8, 3, T)  # half the samples end at step 3
    padded = _terminate_early(batch, ends)
    masked = fit_dynamics(padded)
    as_if_real = fit_dynamics(SampleBatch(X=padded.X, U=padded.U, costs=padded.costs))
    late = slice(4, T)
    err_masked = np.abs(masked.Fm[late] - true.Fm[late]).max()
    err_naive = np.abs(as_if_real.Fm[late] - true.Fm[late]).max()
    assert err_masked < 0.05  # 8 real transitions per step recover the true system
    assert err_naive > 0.2  # the held states would have taught "the car ignores u"
    prior = GMMPrior(GMMPriorConfig(min_samples_per_cluster=10))
    prior.update(padded.X, padded.U, padded.valid())
    assert prior.fitted and prior._gmm.n_components <= (8 * T + 8 * 3) // 10


def test_penalties_outside_the_cost_model_reach_the_expected_cost() -> None:
    from synthetic_systems import QuadraticCost

    from gps_sumo.gps.traj_opt import expected_cost, quadratize_cost

    rng = np.random.default_rng(8)
    dx, du, T = 2, 1, 6
    true = random_system(dx, du, T, rng)
    cost = QuadraticCost(Q=np.eye(dx), R=np.eye(du))
    pol = pd_init(T, dx, du, np.zeros((du, dx)), 0.5)
    batch = sample(true, pol, 4, rng, cost_fn=cost)
    penalised = SampleBatch(X=batch.X, U=batch.U, costs=batch.costs.copy())
    penalised.costs[0, 2] += 1000.0  # one sample charged a collision penalty at t = 2
    plain, with_penalty = quadratize_cost(batch, cost), quadratize_cost(penalised, cost)
    np.testing.assert_allclose(with_penalty.cc - plain.cc, [0, 0, 250.0, 0, 0, 0], atol=1e-9)
    np.testing.assert_array_equal(with_penalty.Cm, plain.Cm)
    np.testing.assert_array_equal(with_penalty.cv, plain.cv)
    fit = fit_dynamics(batch)
    assert expected_cost(pol, fit, with_penalty) == pytest.approx(
        expected_cost(pol, fit, plain) + 250.0)
