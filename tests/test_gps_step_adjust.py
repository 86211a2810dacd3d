"""Step-multiplier adaptation."""

from __future__ import annotations

import numpy as np
import pytest
from synthetic_systems import QuadraticCost, random_system, sample

from gps_sumo.errors import ConfigError
from gps_sumo.gps.policy import pd_init
from gps_sumo.gps.step_adjust import laplace_step_adjust, step_multiplier
from gps_sumo.gps.traj_opt import optimize_eta, quadratize_cost


def test_increases_when_actual_matches_predicted() -> None:
    factor, mult = step_multiplier(1.0, predicted_impr=2.0, actual_impr=2.0)
    assert factor == 5.0 and mult == 5.0


def test_unchanged_when_actual_is_half_the_prediction() -> None:
    factor, mult = step_multiplier(2.0, predicted_impr=2.0, actual_impr=1.0)
    assert factor == pytest.approx(1.0) and mult == pytest.approx(2.0)


def test_decreases_when_actual_is_worse() -> None:
    factor, mult = step_multiplier(1.0, predicted_impr=2.0, actual_impr=0.2)
    assert factor == pytest.approx(2.0 / 3.6) and mult < 1.0
    factor, mult = step_multiplier(1.0, predicted_impr=2.0, actual_impr=-10.0)  # got worse
    assert factor == 0.1 and mult == pytest.approx(0.1)


def test_clipping_bounds() -> None:
    assert step_multiplier(9.0, 1.0, 1.0)[1] == 10.0
    assert step_multiplier(0.05, 1.0, -10.0)[1] == 0.01
    assert step_multiplier(0.05, -1.0, -1.0) == (0.1, 0.01)  # predicted worsening -> min factor
    assert step_multiplier(1.0, 1.0, 1.0, max_step_mult=3.0)[1] == 3.0


def _one_step(seed: int):
    """``(dyn, cost, prev, new)``: a random system, its quadratic cost, a PD policy and the
    policy one KL-bounded LQG step from it on the exact model."""
    rng = np.random.default_rng(seed)
    dyn = random_system(3, 2, 10, rng, x0_scale=2.0)
    cost = QuadraticCost(Q=np.eye(3), R=0.1 * np.eye(2))
    prev = pd_init(10, 3, 2, np.zeros((2, 3)), 0.5)
    cq = quadratize_cost(sample(dyn, prev, 2, rng, cost), cost)
    return dyn, cq, prev, optimize_eta(dyn, cq, prev, 2.0, 1.0).policy


def test_laplace_adjust_on_exact_model_grows_the_step() -> None:
    """With the true model as both fits, actual = predicted improvement -> factor 5."""
    dyn, cq, prev, new = _one_step(0)
    adj = laplace_step_adjust(1.0, prev, new, dyn, cq, dyn, cq)
    assert adj.predicted_impr > 0
    assert adj.actual_impr == pytest.approx(adj.predicted_impr)
    assert adj.factor == 5.0 and adj.step_mult == 5.0
    mc = laplace_step_adjust(1.0, prev, new, dyn, cq, dyn, cq, actual_cost=adj.prev_cost + 1.0)
    assert mc.actual_impr == pytest.approx(-1.0)
    p = adj.predicted_impr
    assert mc.factor == pytest.approx(p / (2 * (p + 1))) and mc.step_mult < 1.0


def test_laplace_adjust_with_two_different_fits_uses_each_where_it_belongs() -> None:
    """prev / predicted come from the previous fit, actual from the new fit (cbfinn's order):
    checked against expected_cost computed by hand on two deliberately different systems."""
    from gps_sumo.gps.dynamics import LinearGaussianDynamics
    from gps_sumo.gps.traj_opt import expected_cost

    rng = np.random.default_rng(1)
    old = random_system(3, 2, 10, rng, x0_scale=2.0)
    weaker = LinearGaussianDynamics(  # the new fit says the controls work half as well
        Fm=np.concatenate([old.Fm[:, :, :3], 0.5 * old.Fm[:, :, 3:]], axis=2),
        fv=old.fv, dyn_covar=old.dyn_covar, x0mu=old.x0mu, x0sigma=old.x0sigma)
    cost = QuadraticCost(Q=np.eye(3), R=0.1 * np.eye(2))
    prev = pd_init(10, 3, 2, np.zeros((2, 3)), 0.5)
    cq_old = quadratize_cost(sample(old, prev, 3, rng, cost), cost)
    new = optimize_eta(old, cq_old, prev, 2.0, 1.0).policy
    cq_new = quadratize_cost(sample(weaker, new, 3, rng, cost), cost)
    adj = laplace_step_adjust(1.0, prev, new, old, cq_old, weaker, cq_new)
    j_prev = expected_cost(prev, old, cq_old)
    assert adj.prev_cost == pytest.approx(j_prev)
    assert adj.predicted_impr == pytest.approx(j_prev - expected_cost(new, old, cq_old))
    assert adj.actual_impr == pytest.approx(j_prev - expected_cost(new, weaker, cq_new))
    assert adj.actual_impr != pytest.approx(adj.predicted_impr)


def test_gps_passes_the_previous_and_the_new_fit_to_the_step_adjustment(monkeypatch) -> None:
    from gps_sumo.gps import algorithm
    from gps_sumo.gps.algorithm import GPS, GPSConfig

    calls: list[dict] = []
    real = algorithm.laplace_step_adjust

    def spy(step_mult, prev_policy, new_policy, prev_dyn, prev_cost, new_dyn, new_cost,
            **kwargs):
        calls.append(dict(prev_policy=prev_policy, new_policy=new_policy, prev_dyn=prev_dyn,
                          new_dyn=new_dyn))
        return real(step_mult, prev_policy, new_policy, prev_dyn, prev_cost, new_dyn, new_cost,
                    **kwargs)

    monkeypatch.setattr(algorithm, "laplace_step_adjust", spy)
    rng = np.random.default_rng(2)
    true = random_system(3, 2, 10, rng)
    cost = QuadraticCost(Q=np.eye(3), R=0.1 * np.eye(2))
    gps = GPS(GPSConfig(use_prior=False), 1, [pd_init(10, 3, 2, np.zeros((2, 3)), 0.5)], cost)
    first_policy = gps.policies[0]
    gps.iteration([sample(true, first_policy, 4, rng, cost)])
    fit_1, second_policy = gps.states[0].dynamics, gps.policies[0]
    assert calls == []  # nothing to compare against on the first iteration
    gps.iteration([sample(true, second_policy, 4, rng, cost)])
    fit_2 = gps.states[0].dynamics
    assert len(calls) == 1
    call = calls[0]
    assert call["prev_policy"] is first_policy and call["new_policy"] is second_policy
    assert call["prev_dyn"] is fit_1 and call["new_dyn"] is fit_2


def test_a_non_finite_prediction_shrinks_the_step() -> None:
    for pred in (float("nan"), float("inf")):
        factor, mult = step_multiplier(1.0, pred, 1.0)
        assert factor == 0.1 and mult == pytest.approx(0.1)


def test_pooled_starts_remove_the_batches_start_difference_from_the_improvement() -> None:
    """The true system twice, fitted from batches whose starts differ (one easy, one hard):
    cbfinn's estimate charges the difference to the policy, the pooled one does not, so the
    measured improvement equals the predicted one as on the exact model."""
    from gps_sumo.gps.step_adjust import pooled_start, with_start

    dyn, cq, prev, new = _one_step(3)
    easy = with_start(dyn, (0.2 * dyn.x0mu, 0.5 * dyn.x0sigma))
    hard = with_start(dyn, (3.0 * dyn.x0mu + 1.0, 2.0 * dyn.x0sigma))
    rng = np.random.default_rng(4)
    batch = laplace_step_adjust(1.0, prev, new, easy, cq, hard, cq)
    pooled = laplace_step_adjust(1.0, prev, new, easy, cq, hard, cq, pooled_starts=True)
    assert batch.actual_impr < 0 < batch.predicted_impr  # the hard starts read as a worse policy
    assert batch.step_mult < 1.0  # so the step shrinks
    assert pooled.actual_impr == pytest.approx(pooled.predicted_impr)
    assert pooled.factor == 5.0  # and grows, as on the exact model
    # the pooled start is the two batches' moments taken together (equal weights)
    mean, cov = pooled_start(easy, hard)
    x_easy = rng.multivariate_normal(easy.x0mu, easy.x0sigma, 200_000)
    x_hard = rng.multivariate_normal(hard.x0mu, hard.x0sigma, 200_000)
    both = np.concatenate([x_easy, x_hard])
    np.testing.assert_allclose(mean, both.mean(axis=0), atol=0.02)
    np.testing.assert_allclose(cov, np.cov(both.T), atol=0.05 * np.abs(cov).max())


def _spy_step_adjust(monkeypatch, key: str) -> list:
    """The ``key`` keyword of every call GPS makes to its Laplace step adjustment."""
    from gps_sumo.gps import algorithm

    seen: list = []
    real = algorithm.laplace_step_adjust

    def spy(*args, **kwargs):
        seen.append(kwargs[key])
        return real(*args, **kwargs)

    monkeypatch.setattr(algorithm, "laplace_step_adjust", spy)
    return seen


def _two_iterations(config) -> list:
    """Two GPS iterations of one condition on a fixed random system; their two batches."""
    from gps_sumo.gps.algorithm import GPS

    rng = np.random.default_rng(2)
    true = random_system(3, 2, 10, rng)
    cost = QuadraticCost(Q=np.eye(3), R=0.1 * np.eye(2))
    gps = GPS(config, 1, [pd_init(10, 3, 2, np.zeros((2, 3)), 0.5)], cost)
    batches = []
    for _ in range(2):
        batches.append(sample(true, gps.policies[0], 4, rng, cost))
        gps.iteration([batches[-1]])
    return batches


def test_gps_pools_the_starts_only_when_asked(monkeypatch) -> None:
    from gps_sumo.gps.algorithm import GPSConfig

    seen = _spy_step_adjust(monkeypatch, "pooled_starts")
    for starts in ("batch", "pooled"):
        _two_iterations(GPSConfig(use_prior=False, step_starts=starts))
    assert seen == [False, True]
    with pytest.raises(ConfigError, match=r"gps\.step_starts"):
        GPSConfig(step_starts="own")


def test_mdgps_anchor_step_pools_the_starts_too() -> None:
    """MDGPS's step rule on the same exact system fitted from easy and from hard starts, with the
    new anchor the sampled policy itself: pooled, the measured improvement is the predicted one."""
    from gps_sumo.gps.algorithm import GPS, ConditionState, GPSConfig
    from gps_sumo.gps.step_adjust import with_start

    dyn, cq, prev, new = _one_step(5)
    easy = with_start(dyn, (0.2 * dyn.x0mu, 0.5 * dyn.x0sigma))
    hard = with_start(dyn, (3.0 * dyn.x0mu + 1.0, 2.0 * dyn.x0sigma))
    improvements = {}
    for starts in ("batch", "pooled"):
        gps = GPS(GPSConfig(use_prior=False, step_starts=starts), 1, [prev],
                  QuadraticCost(Q=np.eye(3), R=0.1 * np.eye(2)))
        state = ConditionState(policy=new, eta=1.0, step_mult=1.0, sampled_policy=prev,
                               dynamics=easy, cost=cq, mc_cost=0.0, anchor=prev)
        _, pred, act = gps._anchor_step(state, new, new, hard, cq, 0.0)
        improvements[starts] = (pred, act)
    pred, act = improvements["pooled"]
    assert pred > 0 and act == pytest.approx(pred)
    pred, act = improvements["batch"]
    assert act < 0 < pred


def test_an_improvement_margin_is_taken_off_the_actual_improvement() -> None:
    """On the exact model (actual = predicted = p) a margin m gives factor p / (2 m), clipped."""
    dyn, cq, prev, new = _one_step(0)
    exact = laplace_step_adjust(1.0, prev, new, dyn, cq, dyn, cq)
    p = exact.predicted_impr
    for margin, factor in ((p / 4, 2.0), (p, 0.5), (100 * p, 0.1), (0.0, 5.0)):
        adj = laplace_step_adjust(1.0, prev, new, dyn, cq, dyn, cq, improvement_margin=margin)
        assert adj.actual_impr == pytest.approx(p)  # reported as measured
        assert adj.factor == pytest.approx(factor) and adj.step_mult == pytest.approx(factor)


def test_the_batch_mean_cost_standard_error() -> None:
    from gps_sumo.gps.samples import SampleBatch

    rng = np.random.default_rng(6)
    costs = rng.normal(1.0, 0.5, size=(7, 5))
    batch = SampleBatch(X=np.zeros((7, 6, 2)), U=np.zeros((7, 5, 1)), costs=costs)
    totals = costs.sum(axis=1)
    assert batch.mean_cost_se() == pytest.approx(np.std(totals, ddof=1) / np.sqrt(7))
    one = SampleBatch(X=np.zeros((1, 6, 2)), U=np.zeros((1, 5, 1)), costs=costs[:1])
    assert one.mean_cost_se() == 0.0
    costs[2, 3] = np.inf
    assert SampleBatch(X=np.zeros((7, 6, 2)), U=np.zeros((7, 5, 1)),
                       costs=costs).mean_cost_se() == np.inf


def test_gps_takes_z_standard_errors_of_the_two_batches_off_the_improvement(monkeypatch) -> None:
    from gps_sumo.gps.algorithm import GPSConfig

    margins = _spy_step_adjust(monkeypatch, "improvement_margin")
    for z in (0.0, 2.0):
        batches = _two_iterations(GPSConfig(use_prior=False, step_noise_z=z))
        se = [b.costs.sum(axis=1).std(ddof=1) / 2.0 for b in batches]  # sqrt(4) samples
        assert margins[-1] == pytest.approx(z * np.hypot(*se))
    assert margins[0] == 0.0 and margins[1] > 0
    with pytest.raises(ConfigError, match=r"gps\.step_noise_z"):
        GPSConfig(step_noise_z=-1.0)
