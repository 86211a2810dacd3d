"""GPS end to end on a synthetic linear system with unknown dynamics; checkpoint round trip."""

from __future__ import annotations

import numpy as np
import pytest
from synthetic_systems import QuadraticCost, lqr_finite_horizon, random_system, sample

from gps_sumo.errors import ConfigError
from gps_sumo.gps.algorithm import GPS, GPSConfig
from gps_sumo.gps.dynamics import LinearGaussianDynamics
from gps_sumo.gps.policy import LinearGaussianPolicy, pd_init
from gps_sumo.gps.traj_opt import CostQuadratic, expected_cost, quadratize_cost
from gps_sumo.learners.gps_state import load_gps, save_gps

DX, DU, T = 4, 2, 20


def _setup(seed: int = 0) -> tuple[LinearGaussianDynamics, QuadraticCost, CostQuadratic, float]:
    rng = np.random.default_rng(seed)
    true = random_system(DX, DU, T, rng, noise=1e-3, x0_scale=2.0)
    cost = QuadraticCost(Q=np.eye(DX), R=0.1 * np.eye(DU))
    # Exact LQR on the affine system: augment the state with a constant 1.
    A, B, c = true.A[0], true.B[0], true.fv[0]
    Aa = np.block([[A, c[:, None]], [np.zeros((1, DX)), np.ones((1, 1))]])
    Ba = np.vstack([B, np.zeros((1, DU))])
    Qa = np.zeros((DX + 1, DX + 1))
    Qa[:DX, :DX] = cost.Q
    Ka, _ = lqr_finite_horizon(Aa, Ba, Qa, cost.R, T)
    lqr = LinearGaussianPolicy(
        K=Ka[:, :, :DX], k=Ka[:, :, DX], cov=np.broadcast_to(1e-12 * np.eye(DU), (T, DU, DU))
    )
    cq = quadratize_cost(sample(true, lqr, 2, rng, cost), cost)  # exact: the cost is quadratic
    return true, cost, cq, expected_cost(lqr, true, cq)


@pytest.mark.parametrize("seed", [0, 1])
def test_gps_reaches_lqr_cost_within_ten_iterations(seed: int) -> None:
    true, cost, cq, j_lqr = _setup(seed)
    init = pd_init(T, DX, DU, np.zeros((DU, DX)), 1.0)
    gps = GPS(GPSConfig(), 1, [init], cost)
    rng = np.random.default_rng(100 + seed)
    ratios = []
    for _ in range(10):
        log = gps.iteration([sample(true, gps.policies[0], 4, rng, cost)])
        ratios.append(expected_cost(gps.policies[0], true, cq) / j_lqr)
        assert log.conditions[0].eta_converged or log.conditions[0].kl <= log.conditions[0].epsilon
    assert ratios[0] > 1.5  # the problem is not trivial
    assert min(ratios) <= 1.05, ratios
    assert ratios[-1] <= 1.05, ratios


def test_checkpoint_round_trip_gives_identical_next_iteration(tmp_path) -> None:
    true, cost, _, _ = _setup(2)
    inits = [pd_init(T, DX, DU, np.zeros((DU, DX)), 1.0) for _ in range(2)]
    gps = GPS(GPSConfig(), 2, inits, cost)
    rng = np.random.default_rng(3)
    for _ in range(2):
        gps.iteration([sample(true, p, 4, rng, cost) for p in gps.policies])
    save_gps(gps, tmp_path / "gps.npz")
    loaded = load_gps(tmp_path / "gps.npz", cost)
    batches = [sample(true, p, 4, rng, cost) for p in gps.policies]
    log_a = gps.iteration(batches)
    log_b = loaded.iteration(batches)
    for pa, pb in zip(gps.policies, loaded.policies, strict=True):
        for name in ("K", "k", "cov"):
            np.testing.assert_array_equal(getattr(pa, name), getattr(pb, name))
    for ca, cb in zip(log_a.conditions, log_b.conditions, strict=True):
        assert (ca.eta, ca.kl, ca.step_mult) == (cb.eta, cb.kl, cb.step_mult)
    assert loaded.iteration_count == gps.iteration_count == 3


def test_gps_rejects_mismatched_inputs() -> None:
    _, cost, _, _ = _setup()
    init = pd_init(T, DX, DU, np.zeros((DU, DX)), 1.0)
    with pytest.raises(ConfigError):
        GPS(GPSConfig(), 2, [init], cost)
    with pytest.raises(ConfigError):
        GPSConfig(kl_step=-1.0)
    gps = GPS(GPSConfig(), 1, [init], cost)
    bad = sample(
        random_system(3, DU, T, np.random.default_rng(0)),
        pd_init(T, 3, DU, np.zeros((DU, 3)), 1.0),
        2,
        np.random.default_rng(0),
    )
    with pytest.raises(ConfigError):
        gps.iteration([bad])


def test_local_controllers_of_one_system_share_one_prior_and_both_reach_lqr() -> None:
    """Two local controllers of one system (different initial controllers) with one shared
    dynamics prior: the prior holds both batches, and both reach the LQR cost."""
    true, cost, cq, j_lqr = _setup(0)
    inits = [pd_init(T, DX, DU, np.zeros((DU, DX)), 1.0),
             pd_init(T, DX, DU, 0.1 * np.ones((DU, DX)), 1.0)]
    gps = GPS(GPSConfig(), 2, inits, cost, prior_groups=[0, 0])
    assert gps._priors[0] is gps._priors[1]
    rng = np.random.default_rng(5)
    for _ in range(10):
        gps.iteration([sample(true, p, 4, rng, cost) for p in gps.policies])
    assert gps._priors[0].n_trajectories == min(20, 10 * 8)  # both batches, the buffer's cap
    for policy in gps.policies:
        assert expected_cost(policy, true, cq) / j_lqr <= 1.05
    with pytest.raises(ConfigError, match="prior group"):
        GPS(GPSConfig(), 2, inits, cost, prior_groups=[0])


def test_an_ill_posed_lqg_pass_keeps_the_sampled_policy(monkeypatch: pytest.MonkeyPatch) -> None:
    """When no eta makes the backward pass positive definite (dynamics that blow up over the
    horizon), the iteration keeps the sampled policy instead of failing the run."""
    import gps_sumo.gps.algorithm as algorithm
    from gps_sumo.gps.traj_opt import NonPDError

    true, cost, _, _ = _setup(0)
    init = pd_init(T, DX, DU, np.zeros((DU, DX)), 1.0)
    gps = GPS(GPSConfig(), 1, [init], cost)

    def never_pd(*args: object, **kwargs: object) -> None:
        raise NonPDError(-1)

    monkeypatch.setattr(algorithm, "optimize_eta", never_pd)
    log = gps.iteration([sample(true, init, 4, np.random.default_rng(0), cost)])
    assert gps.policies[0] is init and log.conditions[0].kl == 0.0
