"""The dynamics fit checked against its own samples' Monte Carlo cost (gps.dyn_fit_tolerance)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from synthetic_systems import QuadraticCost, lti_dynamics, random_system, sample

from gps_sumo.errors import ConfigError
from gps_sumo.gps.checked_fit import cost_mismatch, fit_dynamics_checked
from gps_sumo.gps.dynamics import fit_dynamics
from gps_sumo.gps.gmm_prior import NIWPrior
from gps_sumo.gps.policy import pd_init
from gps_sumo.gps.traj_opt import expected_cost, quadratize_cost

T = 20
COST = QuadraticCost(Q=np.eye(3), R=0.1 * np.eye(1))
# x1, x2 driven by the action; x3 a feature the samples never vary (as the roundabout's preview
# of the path ahead on one seed's first batch): it stays at 0.5
A = np.array([[0.9, 0.1, 0.0], [0.0, 0.8, 0.0], [0.0, 0.0, 1.0]])
B = np.array([[0.0], [0.5], [0.0]])
TRUE = lti_dynamics(A, B, np.zeros(3), np.diag([1e-3, 1e-3, 1e-12]),
                    np.array([1.0, -0.5, 0.5]), np.diag([0.05, 0.05, 1e-12]), T)


class MisleadingPrior:
    """An NIW prior (one pseudo-sample) that believes x3 triples every step, with a spread in x3
    (1e-3) the samples do not have: the fit leans on it in that direction alone."""

    fitted = True

    def __init__(self) -> None:
        F = np.concatenate([A, B], axis=1)
        F[2, 2] = 3.0
        S = np.diag([0.05, 0.05, 1e-3, 0.1])
        self.Phi = np.block([[S, S @ F.T], [F @ S, F @ S @ F.T + 1e-3 * np.eye(3)]])

    def update(self, *args, **kwargs) -> None:  # GPS feeds every batch to its prior
        pass

    def eval(self, pts: np.ndarray) -> NIWPrior:
        return NIWPrior(mu0=pts.mean(axis=0), Phi=self.Phi, m=1.0, n0=1.0)


def _batch(seed: int = 0, n: int = 5):
    policy = pd_init(T, 3, 1, np.array([[0.0, -0.5, 0.0]]), 0.3)
    batch = sample(TRUE, policy, n, np.random.default_rng(seed), COST)
    return batch, policy, quadratize_cost(batch, COST)


def test_off_is_one_plain_fit() -> None:
    batch, policy, cq = _batch()
    fit = fit_dynamics_checked(batch, MisleadingPrior(), policy, cq, reg=1e-6, tolerance=0.0,
                               max_reg=1e-3)
    plain = fit_dynamics(batch, MisleadingPrior(), reg=1e-6)
    assert fit.reg == 1e-6
    np.testing.assert_array_equal(fit.dynamics.Fm, plain.Fm)
    np.testing.assert_array_equal(fit.dynamics.dyn_covar, plain.dyn_covar)
    assert fit.laplace_cost == expected_cost(policy, plain, cq)


def test_a_fit_that_explains_its_samples_is_kept_as_is() -> None:
    """Enough samples of a random stable system, no prior: the first fit is within the tolerance
    of the batch's Monte Carlo cost, and it is the plain fit, bit for bit."""
    rng = np.random.default_rng(3)
    true = random_system(3, 2, T, rng)
    policy = pd_init(T, 3, 2, np.zeros((2, 3)), 0.5)
    cost = QuadraticCost(Q=np.eye(3), R=0.1 * np.eye(2))
    batch = sample(true, policy, 40, rng, cost)
    cq = quadratize_cost(batch, cost)
    fit = fit_dynamics_checked(batch, None, policy, cq, reg=1e-6, tolerance=1.2, max_reg=1e-3)
    assert fit.reg == 1e-6
    assert cost_mismatch(fit.laplace_cost, batch.mean_cost()) < math.log(1.2)
    np.testing.assert_array_equal(fit.dynamics.Fm, fit_dynamics(batch, None, reg=1e-6).Fm)


def test_a_fit_that_amplifies_gets_the_smallest_ridge_that_explains_the_samples() -> None:
    """With the misleading prior the plain fit's model of x3 triples every step, so its Laplace
    cost of the sampled policy is far above what the samples cost (x3 stayed at 0.5). The check
    climbs the ridge 10x at a time and stops at the first fit within a factor 2."""
    batch, policy, cq = _batch()
    mc = batch.mean_cost()
    plain = expected_cost(policy, fit_dynamics(batch, MisleadingPrior(), reg=1e-6), cq)
    assert plain > 100 * mc  # the failure it is for
    fit = fit_dynamics_checked(batch, MisleadingPrior(), policy, cq, reg=1e-6, tolerance=2.0,
                               max_reg=1e-1)
    assert 1e-6 < fit.reg <= 1e-1
    assert cost_mismatch(fit.laplace_cost, mc) <= math.log(2.0)
    below = fit.reg / 10
    lower = expected_cost(policy, fit_dynamics(batch, MisleadingPrior(), reg=below), cq)
    assert cost_mismatch(lower, mc) > math.log(2.0)
    assert abs(fit.dynamics.Fm[:, 2, 2]).max() < abs(fit_dynamics(
        batch, MisleadingPrior(), reg=1e-6).Fm[:, 2, 2]).min()


def test_without_a_ridge_in_reach_the_closest_fit_is_kept() -> None:
    batch, policy, cq = _batch()
    mc = batch.mean_cost()
    capped = fit_dynamics_checked(batch, MisleadingPrior(), policy, cq, reg=1e-6, tolerance=2.0,
                                  max_reg=1e-5)
    assert capped.reg in (1e-6, 1e-5)
    others = [expected_cost(policy, fit_dynamics(batch, MisleadingPrior(), reg=r), cq)
              for r in (1e-6, 1e-5)]
    assert cost_mismatch(capped.laplace_cost, mc) == min(cost_mismatch(c, mc) for c in others)


def test_mismatch_of_a_broken_estimate_is_infinite() -> None:
    assert cost_mismatch(-1.0, 2.0) == math.inf
    assert cost_mismatch(float("nan"), 2.0) == math.inf
    assert cost_mismatch(4.0, 2.0) == pytest.approx(math.log(2.0))
    assert cost_mismatch(1.0, 2.0) == pytest.approx(math.log(2.0))


def test_gps_fits_with_the_check_only_when_asked() -> None:
    """GPS's first iteration on the misleading prior: the ridge it used is in its log (and so in
    metrics.csv's dyn_reg column), raised only with gps.dyn_fit_tolerance set."""
    from gps_sumo.gps.algorithm import GPS, GPSConfig

    batch, policy, _ = _batch()
    used = {}
    for tolerance in (0.0, 2.0):
        gps = GPS(GPSConfig(dyn_fit_tolerance=tolerance, dyn_reg_max=1e-1), 1, [policy], COST)
        gps._priors[0] = MisleadingPrior()
        used[tolerance] = gps.iteration([batch]).conditions[0].dyn_reg
    assert used[0.0] == 1e-6 and used[2.0] > 1e-6


@pytest.mark.parametrize("settings, key", [
    ({"dyn_fit_tolerance": 1.0}, "dyn_fit_tolerance"),
    ({"dyn_fit_tolerance": 0.5}, "dyn_fit_tolerance"),
    ({"dyn_fit_tolerance": -2.0}, "dyn_fit_tolerance"),
    ({"dyn_fit_tolerance": 2.0, "dyn_reg_max": 1e-7}, "dyn_reg_max"),
    ({"dyn_fit_tolerance": 2.0, "dyn_reg": 1e-2}, "dyn_reg_max"),
])
def test_bad_settings_are_one_line_errors(settings: dict, key: str) -> None:
    from gps_sumo.gps.algorithm import GPSConfig

    with pytest.raises(ConfigError, match=rf"gps\.{key}") as err:
        GPSConfig(**settings)
    assert "\n" not in str(err.value)


def test_a_large_ridge_without_the_check_needs_no_cap() -> None:
    from gps_sumo.gps.algorithm import GPSConfig

    assert GPSConfig(dyn_reg=1e-2).dyn_reg == 1e-2  # the cap only bounds the check's ladder
