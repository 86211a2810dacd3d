"""Linear-Gaussian policy container and the generic PD initialisation (the driving one:
tests/test_controllers.py)."""

from __future__ import annotations

import numpy as np
import pytest

from gps_sumo.errors import ConfigError
from gps_sumo.gps.policy import LinearGaussianPolicy, pd_init


def test_act_and_noise() -> None:
    rng = np.random.default_rng(0)
    T, dx, du = 5, 3, 2
    L = np.array([[1.0, 0.0], [0.5, 0.3]])
    pol = LinearGaussianPolicy(
        K=rng.standard_normal((T, du, dx)),
        k=rng.standard_normal((T, du)),
        cov=np.stack([L @ L.T] * T),
    )
    x = rng.standard_normal(dx)
    np.testing.assert_allclose(pol.mean_action(2, x), pol.K[2] @ x + pol.k[2])
    noise = pol.sample_noise(rng, 50000)
    assert noise.shape == (50000, T, du)
    us = np.stack([pol.act(1, x, n) for n in noise[:, 1]])
    np.testing.assert_allclose(np.cov(us.T), L @ L.T, atol=0.02)
    np.testing.assert_allclose(pol.chol[0], L, atol=1e-12)
    np.testing.assert_allclose(pol.inv_cov[0] @ pol.cov[0], np.eye(du), atol=1e-12)
    lp = pol.log_prob(1, x[None], us[:3])
    from scipy.stats import multivariate_normal

    np.testing.assert_allclose(
        lp, multivariate_normal(pol.mean_action(1, x), pol.cov[1]).logpdf(us[:3])
    )


def test_round_trip_through_npz(tmp_path) -> None:
    pol = pd_init(4, 3, 2, np.arange(6.0).reshape(2, 3), 0.7, np.array([0.0, 0.0, 8.0]))
    np.savez(tmp_path / "p.npz", **pol.to_arrays())
    back = LinearGaussianPolicy.from_arrays(np.load(tmp_path / "p.npz"))
    for name in ("K", "k", "cov"):
        np.testing.assert_array_equal(getattr(back, name), getattr(pol, name))


def test_pd_init_is_a_pd_controller_around_the_target() -> None:
    gains = np.array([[0.0, 0.0, 0.25], [0.1, 1.0, 0.0]])
    target = np.array([0.0, 0.0, 8.0])
    pol = pd_init(10, 3, 2, gains, 0.5, target)
    x = np.array([0.5, -0.1, 6.0])
    np.testing.assert_allclose(pol.mean_action(3, x), -gains @ (x - target))
    np.testing.assert_allclose(pol.cov, np.broadcast_to(0.5 * np.eye(2), (10, 2, 2)))
    with pytest.raises(ConfigError):
        pd_init(10, 3, 2, gains, -1.0)
    with pytest.raises(ConfigError):
        pd_init(10, 3, 2, gains.T, 1.0)


def test_rejects_bad_covariance() -> None:
    with pytest.raises(ConfigError):
        LinearGaussianPolicy(K=np.zeros((2, 1, 1)), k=np.zeros((2, 1)), cov=-np.ones((2, 1, 1)))
    with pytest.raises(ConfigError):
        LinearGaussianPolicy(K=np.zeros((2, 1, 1)), k=np.zeros((2, 2)), cov=np.ones((2, 1, 1)))
