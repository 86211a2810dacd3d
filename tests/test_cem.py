"""CEM baseline: convergence on toy problems with known optima, NaN ranking, floor, seeding."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import solve_discrete_are

from gps_sumo.baselines.cem import CEM, CEMConfig, rank_costs, run_cem
from gps_sumo.errors import ConfigError
from gps_sumo.state_tree import from_bytes, to_bytes

# Discretised double integrator (dt = 0.1), one input: the gain K is a (1, 2) row.
DT = 0.1
A = np.array([[1.0, DT], [0.0, 1.0]])
B = np.array([[0.5 * DT * DT], [DT]])
Q = np.eye(2)
R = np.array([[0.1]])
HORIZON = 200


def lqr_rollout_cost(k: np.ndarray) -> float:
    """Sum over x0 in {e1, e2} of sum_t x'Qx + u'Ru under u = -K x; ``k (2,)``."""
    k = np.asarray(k, dtype=float).reshape(1, 2)
    closed = A - B @ k
    weight = Q + k.T @ R @ k
    x = np.eye(2)  # both initial states as columns
    cost = 0.0
    with np.errstate(over="ignore", invalid="ignore"):
        for _ in range(HORIZON):
            cost += float(np.sum(x * (weight @ x)))
            x = closed @ x
    return cost


def optimal_gain() -> tuple[np.ndarray, float]:
    """Closed-form infinite-horizon LQR gain ``(2,)`` and its cost trace(P)."""
    P = solve_discrete_are(A, B, Q, R)
    K = np.linalg.solve(R + B.T @ P @ B, B.T @ P @ A)
    return K.reshape(-1), float(np.trace(P))


def test_cem_finds_lqr_gain_with_paper_population() -> None:
    k_star, j_star = optimal_gain()
    assert lqr_rollout_cost(k_star) == pytest.approx(j_star, rel=1e-9)  # horizon long enough
    cfg = CEMConfig(population=4, elite_frac=0.5, smoothing=0.8, min_std=0.1, seed=0)
    k0 = np.array([0.5, 0.5])
    hist = run_cem(lqr_rollout_cost, cfg, k0, 1.0, iterations=100)
    k = hist.means[-1]
    gap = lqr_rollout_cost(k) / j_star - 1.0
    print(f"LQR: K*={k_star}, K_cem={k}, relative cost gap {gap:.2e}")
    assert lqr_rollout_cost(k0) / j_star - 1.0 > 0.5  # the start is far from optimal
    assert gap < 5e-3
    assert np.allclose(k, k_star, atol=0.3)


def test_cem_quadratic_bowl_10d() -> None:
    rng = np.random.default_rng(123)
    centre = rng.normal(size=10)
    scale = np.geomspace(1.0, 10.0, 10)

    def bowl(x: np.ndarray) -> float:
        return float(np.sum(scale * (x - centre) ** 2))

    cfg = CEMConfig(population=4, min_std=0.02, seed=1)
    hist = run_cem(bowl, cfg, np.zeros(10), 1.0, iterations=300)
    start, end = bowl(np.zeros(10)), bowl(hist.means[-1])
    assert end < 0.01 * start
    assert hist.best_score <= hist.scores.min() + 1e-12
    assert hist.means.shape == (301, 10) and hist.scores.shape == (300, 4)


def test_rank_costs_puts_nonfinite_last() -> None:
    order, finite = rank_costs([3.0, np.nan, -1.0, None, np.inf, -np.inf, 0.5])
    assert list(order[:3]) == [2, 6, 0]
    assert set(order[3:]) == {1, 3, 4, 5}
    assert finite.tolist() == [True, False, True, False, False, False, True]


def test_nan_rollout_never_becomes_elite() -> None:
    cfg = CEMConfig(population=4, elite_frac=0.5, smoothing=1.0, min_std=0.0, seed=0)
    cem = CEM(cfg, np.zeros(2), 1.0)
    params = np.array([[1.0, 1.0], [100.0, 100.0], [2.0, 2.0], [3.0, 3.0]])
    # The NaN sample (far away) must be ranked worst: elites are rows 0 and 2.
    elites = cem.tell(params, [5.0, np.nan, 6.0, 7.0])
    assert list(elites) == [0, 2]
    np.testing.assert_allclose(cem.mean, [1.5, 1.5])
    # -inf is just as invalid as NaN and must not win either; None is accepted too.
    cem2 = CEM(cfg, np.zeros(2), 1.0)
    elites2 = cem2.tell(params, [5.0, -np.inf, None, 7.0])
    assert list(elites2) == [0, 3]
    np.testing.assert_allclose(cem2.mean, [2.0, 2.0])
    assert cem2.best_score == 5.0


def test_only_finite_samples_are_fitted_and_all_nan_keeps_distribution() -> None:
    cfg = CEMConfig(population=4, smoothing=1.0, min_std=0.0)
    cem = CEM(cfg, np.zeros(1), 1.0)
    params = np.array([[1.0], [50.0], [60.0], [70.0]])
    assert list(cem.tell(params, [1.0, np.nan, np.nan, np.inf])) == [0]
    np.testing.assert_allclose(cem.mean, [1.0])
    before_mean, before_std = cem.mean, cem.std
    assert cem.tell(params, [np.nan] * 4).size == 0
    np.testing.assert_array_equal(cem.mean, before_mean)
    np.testing.assert_array_equal(cem.std, before_std)
    assert cem.iteration == 2


def test_failed_lqr_rollouts_do_not_break_cem() -> None:
    """Diverging gains report NaN (a crashed rollout); CEM must rank them worst and converge."""
    _, j_star = optimal_gain()

    def flaky(k: np.ndarray) -> float:
        cost = lqr_rollout_cost(k)
        return float("nan") if cost > 1e3 else cost

    cfg = CEMConfig(population=4, min_std=0.1, seed=3)
    hist = run_cem(flaky, cfg, np.array([0.5, 0.5]), 3.0, iterations=100)
    assert np.sum(~np.isfinite(hist.scores)) >= 5  # many rollouts did fail
    assert np.all(np.isfinite(hist.means))
    assert lqr_rollout_cost(hist.means[-1]) < 1.01 * j_star
    assert np.isfinite(hist.best_score)


def test_variance_floor_respected() -> None:
    cfg = CEMConfig(population=4, min_std=0.05, smoothing=1.0, seed=0)
    hist = run_cem(lambda x: float(x @ x), cfg, np.ones(3), 1.0, iterations=60)
    assert np.all(hist.stds >= 0.05 - 1e-15)
    assert np.any(np.isclose(hist.stds[-1], 0.05))
    # std0 below the floor is raised to it.
    assert np.all(CEM(cfg, np.zeros(3), 1e-6).std == 0.05)


def test_smoothing_update_rule() -> None:
    cfg = CEMConfig(population=4, elite_frac=0.5, smoothing=0.25, min_std=0.0)
    cem = CEM(cfg, np.zeros(1), 2.0)
    params = np.array([[1.0], [3.0], [10.0], [20.0]])
    cem.tell(params, [0.0, 1.0, 2.0, 3.0])
    np.testing.assert_allclose(cem.mean, [0.25 * 2.0])
    np.testing.assert_allclose(cem.std, [0.25 * 1.0 + 0.75 * 2.0])


def test_deterministic_for_fixed_seed() -> None:
    def f(x: np.ndarray) -> float:
        return float(np.sum((x - 1.0) ** 2))

    cfg = CEMConfig(seed=7)
    h1 = run_cem(f, cfg, np.zeros(4), 1.0, 20)
    h2 = run_cem(f, cfg, np.zeros(4), 1.0, 20)
    np.testing.assert_array_equal(h1.means, h2.means)
    h3 = run_cem(f, CEMConfig(seed=8), np.zeros(4), 1.0, 20)
    assert not np.array_equal(h1.means, h3.means)
    # An explicit generator overrides the internal one, also deterministically.
    h4 = run_cem(f, cfg, np.zeros(4), 1.0, 20, rng=np.random.default_rng(0))
    h5 = run_cem(f, cfg, np.zeros(4), 1.0, 20, rng=np.random.default_rng(0))
    np.testing.assert_array_equal(h4.means, h5.means)


def test_state_round_trip_continues_identically() -> None:
    def f(x: np.ndarray) -> float:
        return float(np.sum(x**2))

    cfg = CEMConfig(keep_elite=True, seed=5)
    cem = CEM(cfg, np.full(3, 2.0), 1.0)
    for _ in range(5):
        p = cem.ask()
        cem.tell(p, [f(x) for x in p])
    state = from_bytes(to_bytes(cem.state_dict(), "cem"), "cem")  # as a checkpoint holds it
    clone = CEM.from_state(cfg, state)
    for _ in range(5):
        pa, pb = cem.ask(), clone.ask()
        np.testing.assert_array_equal(pa, pb)
        cem.tell(pa, [f(x) for x in pa])
        clone.tell(pb, [f(x) for x in pb])
    np.testing.assert_array_equal(cem.mean, clone.mean)
    np.testing.assert_array_equal(cem.std, clone.std)
    assert cem.iteration == clone.iteration == 10
    assert cem.best_score == clone.best_score
    with pytest.raises(ConfigError, match="missing key 'std'"):
        CEM.from_state(cfg, {"mean": np.zeros(3)})


def test_keep_elite_reevaluates_previous_best() -> None:
    cfg = CEMConfig(population=4, keep_elite=True, seed=0)
    cem = CEM(cfg, np.zeros(2), 1.0)
    p = cem.ask()
    scores = [3.0, 1.0, 2.0, 4.0]
    cem.tell(p, scores)
    p2 = cem.ask()
    np.testing.assert_array_equal(p2[-1], p[1])
    assert p2.shape == (4, 2)


def test_elite_count_and_config_validation() -> None:
    assert CEMConfig().n_elite == 2
    assert CEMConfig(population=3, elite_frac=0.1).n_elite == 1
    assert CEMConfig(population=10, elite_frac=0.3).n_elite == 3
    for kwargs, key in (
        ({"population": 0}, "cem.population"),
        ({"elite_frac": 0.0}, "cem.elite_frac"),
        ({"smoothing": 1.5}, "cem.smoothing"),
        ({"min_std": -1.0}, "cem.min_std"),
        ({"init_std": 0.0}, "cem.init_std"),
    ):
        with pytest.raises(ConfigError, match=key):
            CEMConfig(**kwargs)
    with pytest.raises(ConfigError, match=r"cem\.mean0"):
        CEM(CEMConfig(), [np.nan])
    with pytest.raises(ValueError, match="shape"):
        CEM(CEMConfig(), np.zeros(2)).tell(np.zeros((4, 3)), np.zeros(4))
