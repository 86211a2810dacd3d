"""Mirror-descent GPS on known linear systems: the linearisation of a known linear policy is
exact, one MDGPS iteration keeps each local controller's KL to the global policy's
linearisation within its bound (closed form and Monte Carlo agree) and reduces the global
policy's regression loss, and the anchored step is what the learner runs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from synthetic_systems import QuadraticCost, lti_dynamics, random_system, sample

from gps_sumo.errors import ConfigError
from gps_sumo.gps.algorithm import GPS, GPSConfig
from gps_sumo.gps.mdgps import (
    global_covariance,
    linearise_policy,
    mdgps_iteration,
    regression_data,
)
from gps_sumo.gps.policy import LinearGaussianPolicy
from gps_sumo.gps.traj_opt import forward, kl_divergence

DX, DU, T = 3, 2, 12


class LinearModel:
    """A time-invariant linear global policy ``u = W x + b``, fitted by exact precision-weighted
    least squares (the minimiser of the S-step's loss)."""

    def __init__(self, dx: int, du: int) -> None:
        self.W = np.zeros((du, dx + 1))

    def predict(self, X: np.ndarray) -> np.ndarray:
        return np.asarray(X) @ self.W[:, :-1].T + self.W[:, -1]

    def loss(self, X: np.ndarray, U: np.ndarray, precision: np.ndarray) -> float:
        r = self.predict(X) - U
        return float(np.einsum("ni,nij,nj->n", r, precision, r).mean())

    def fit(self, X: np.ndarray, U: np.ndarray, precision: np.ndarray) -> float:
        Z = np.concatenate([X, np.ones((len(X), 1))], axis=1)
        A = np.einsum("ni,nj,nkl->jlik", Z, Z, precision).reshape(Z.shape[1] * U.shape[1], -1)
        b = np.einsum("ni,nkl,nl->ik", Z, precision, U).reshape(-1)
        self.W = np.linalg.solve(A, b).reshape(Z.shape[1], U.shape[1]).T
        return self.loss(X, U, precision)


def _policy(rng: np.random.Generator, variance: float = 0.3) -> LinearGaussianPolicy:
    K = np.broadcast_to(rng.normal(scale=0.3, size=(DU, DX)), (T, DU, DX))
    return LinearGaussianPolicy(K=K, k=rng.normal(scale=0.2, size=(T, DU)),
                                cov=np.broadcast_to(variance * np.eye(DU), (T, DU, DU)))


def test_linearisation_of_a_linear_policy_is_exact() -> None:
    rng = np.random.default_rng(0)
    X = rng.normal(size=(6, T, DX))
    cov = np.array([[0.2, 0.05], [0.05, 0.1]])
    # time-invariant: the pooled prior agrees with every step, so the fit is exact
    K, k = rng.normal(size=(DU, DX)), rng.normal(size=DU)
    lin = linearise_policy(X, X @ K.T + k, cov)
    np.testing.assert_allclose(lin.K, np.broadcast_to(K, (T, DU, DX)), atol=1e-4)
    np.testing.assert_allclose(lin.k, np.broadcast_to(k, (T, DU)), atol=1e-4)
    np.testing.assert_allclose(lin.cov, np.broadcast_to(cov, (T, DU, DU)), atol=1e-4)
    # time-varying: exact as the prior's weight vanishes, biased towards the pooled fit with it
    K, k = rng.normal(size=(T, DU, DX)), rng.normal(size=(T, DU))
    U = np.einsum("tij,ntj->nti", K, X) + k
    np.testing.assert_allclose(linearise_policy(X, U, cov, strength=1e-6).K, K, atol=1e-3)
    errors = [np.abs(linearise_policy(X, U, cov, strength=s).K - K).mean()
              for s in (1e-6, 1e-2, 1.0, 1e6)]
    assert errors == sorted(errors) and errors[-1] > 0.5
    # 2 samples per step (fewer than dx + 1): the prior keeps the fit well-posed and finite
    few = linearise_policy(X[:2], U[:2], cov)
    assert np.all(np.isfinite(few.K)) and np.all(np.linalg.eigvalsh(few.cov) > 0)
    with pytest.raises(ConfigError, match="strength"):
        linearise_policy(X, U, cov, strength=0.0)


def test_global_covariance_is_the_inverse_mean_precision() -> None:
    a = LinearGaussianPolicy(K=np.zeros((T, DU, DX)), k=np.zeros((T, DU)),
                             cov=np.broadcast_to(0.5 * np.eye(DU), (T, DU, DU)))
    b = LinearGaussianPolicy(K=np.zeros((T, DU, DX)), k=np.zeros((T, DU)),
                             cov=np.broadcast_to(0.25 * np.eye(DU), (T, DU, DU)))
    np.testing.assert_allclose(global_covariance([a, b]), np.eye(DU) / 3.0)  # mean of 2 and 4


def _two_conditions(seed: int) -> tuple[list, list[QuadraticCost], list[LinearGaussianPolicy]]:
    rng = np.random.default_rng(seed)
    base = random_system(DX, DU, T, rng, noise=1e-3)
    systems = [lti_dynamics(base.A[0], base.B[0], base.fv[0], base.dyn_covar[0], x0, base.x0sigma,
                            T) for x0 in (np.array([1.0, -0.5, 0.3]), np.array([-0.8, 0.6, 0.0]))]
    cost = QuadraticCost(Q=np.eye(DX), R=0.1 * np.eye(DU))
    return systems, [cost, cost], [_policy(rng), _policy(rng)]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_one_mdgps_iteration_keeps_the_kl_bound_and_reduces_the_regression_loss(
        seed: int) -> None:
    systems, costs, init = _two_conditions(seed)
    config = GPSConfig(kl_step=0.5, samples_per_condition=8, use_prior=False, seed=seed)
    gps = GPS(config, 2, init, costs)
    rng = np.random.default_rng(100 + seed)
    batches = [sample(dyn, p, 8, rng, c) for dyn, p, c in zip(systems, init, costs, strict=True)]
    model = LinearModel(DX, DU)
    catch_up = regression_data(batches, gps.policies)
    log = mdgps_iteration(gps, batches, model, catch_up=catch_up)
    assert log.loss_after < log.loss_before
    # the model the anchors linearise: the exact least-squares fit of the catch-up data
    first = LinearModel(DX, DU)
    first.fit(*catch_up)
    for m, cond in enumerate(log.gps.conditions):
        state = gps.states[m]
        anchor = log.anchors[m]
        assert state.anchor is anchor
        # the bound, with the eta search's tolerance
        assert cond.kl <= (1 + config.eta_search.tol) * cond.epsilon
        mu, sigma = forward(state.policy, state.dynamics)
        assert kl_divergence(state.policy, anchor, mu, sigma) == pytest.approx(cond.kl)
        # Monte Carlo KL of the new controller to the anchor under the fitted dynamics
        mc = sample(state.dynamics, state.policy, 20_000, np.random.default_rng(seed))
        logr = sum(state.policy.log_prob(t, mc.X[:, t], mc.U[:, t])
                   - anchor.log_prob(t, mc.X[:, t], mc.U[:, t]) for t in range(T))
        assert abs(logr.mean() - cond.kl) < 4 * logr.std() / np.sqrt(len(logr)) + 1e-3
        # the anchor is that model's linearisation: at the states it was fitted on it gives the
        # model's own actions (exact for a linear model up to the fit's ridge: 1.2e-6, 5.4e-6 and
        # 2.6e-5 off on seeds 0-2, where the model after the S-step is over 1e-2 away)
        X = batches[m].X[:, :T]
        lin = np.einsum("tij,ntj->nti", anchor.K, X) + anchor.k
        np.testing.assert_allclose(lin, first.predict(X), rtol=0, atol=1e-4)
        assert np.abs(lin - model.predict(X)).max() > 1e-2  # not the model after the S-step
    # after the S-step the linear model is the exact minimiser: no linear model does better
    data = regression_data(batches, gps.policies)
    other = LinearModel(DX, DU)
    other.W = model.W + 0.01
    assert model.loss(*data) < other.loss(*data)


def test_anchor_step_adapts_and_mdgps_improves_the_global_policy() -> None:
    systems, costs, init = _two_conditions(3)
    config = GPSConfig(kl_step=1.0, samples_per_condition=8, use_prior=False, seed=3)
    gps = GPS(config, 2, init, costs)
    model = LinearModel(DX, DU)
    rng = np.random.default_rng(7)

    def global_cost() -> float:
        """Mean cost of the deterministic global policy (Monte Carlo, both conditions)."""
        total = 0.0
        for dyn, cost in zip(systems, costs, strict=True):
            W = model.W
            K = np.broadcast_to(W[:, :-1], (T, DU, DX))
            k = np.broadcast_to(W[:, -1], (T, DU))
            pol = LinearGaussianPolicy(K=K, k=k, cov=np.broadcast_to(1e-8 * np.eye(DU),
                                                                     (T, DU, DU)))
            total += sample(dyn, pol, 200, np.random.default_rng(0), cost).costs.sum(1).mean()
        return total / len(systems)

    costs_seen = []
    for _ in range(6):
        batches = [sample(dyn, p, 8, rng, c)
                   for dyn, p, c in zip(systems, gps.policies, costs, strict=True)]
        catch_up = regression_data(batches, gps.policies) if gps.iteration_count == 0 else None
        log = mdgps_iteration(gps, batches, model, catch_up=catch_up)
        costs_seen.append(global_cost())
    assert all(np.isfinite(c.predicted_impr) for c in log.gps.conditions)  # anchored step ran
    assert costs_seen[-1] < 0.5 * costs_seen[0]


@pytest.mark.sumo
def test_a_short_mdgps_run_on_sumo_keeps_its_bounds_and_saves_the_network(
        tmp_path, capsys: pytest.CaptureFixture[str]) -> None:
    from gps_sumo.cli import main
    from gps_sumo.experiment.metrics import read_metrics

    argv = ["train", "--algo", "gps", "--scenario", "junction", "--steps", "480", "--set",
            "gps.global_mode=mdgps", "--out", str(tmp_path)]
    assert main(argv) == 0
    run = tmp_path / capsys.readouterr().out.strip().splitlines()[-1]
    rows = read_metrics(run / "metrics.csv")
    assert list(rows["env_steps"]) == [0, 240, 480]
    kl, eps = rows["kl"][1:], rows["epsilon"][1:]
    assert np.all(kl <= (1 + GPSConfig().eta_search.tol) * eps)  # KL to the linearisation
    assert np.all(np.isfinite(rows["global_cost_mean"][1:]))
    assert (run / "global_policy.pt").is_file()
    # mdgps needs the network: a one-line error before any folder is made
    assert main(["train", "--algo", "gps", "--set", "gps.global_mode=mdgps", "--set",
                 "gps.global_policy=false", "--out", str(tmp_path / "bad")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "gps.global_mode" in err and "Traceback" not in err
    assert not (tmp_path / "bad").exists()


@pytest.mark.sumo
@pytest.mark.parametrize(("mode", "steps"), [("distil", [0, 180, 420]), ("mdgps", [0, 240, 480])])
def test_network_rollouts_count_as_env_steps(mode: str, steps: list[int], tmp_path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    """3 local samples + 1 network episode per iteration on the junction (60-step episodes);
    distil has no network before its first fit, so its first iteration drives none."""
    from gps_sumo.cli import main
    from gps_sumo.experiment.metrics import read_metrics

    argv = ["train", "--algo", "gps", "--scenario", "junction", "--steps", "400", "--set",
            f"gps.global_mode={mode}", "--set", "gps.samples_per_condition=3", "--set",
            "gps.global_rollouts=1", "--out", str(tmp_path)]
    assert main(argv) == 0
    run = tmp_path / capsys.readouterr().out.strip().splitlines()[-1]
    rows = read_metrics(run / "metrics.csv")
    assert list(rows["env_steps"]) == steps
    assert np.all(np.isfinite(rows["global_cost_mean"][1:]))


@pytest.mark.sumo
def test_an_mdgps_run_resumed_from_its_checkpoint_gives_the_same_metrics(
        tmp_path, capsys: pytest.CaptureFixture[str]) -> None:
    from gps_sumo.cli import main
    from gps_sumo.experiment.metrics import read_metrics

    base = ["train", "--algo", "gps", "--scenario", "straight", "--set", "env.sim.horizon=20",
            "--set", "eval.episodes=1", "--set", "gps.global_mode=mdgps", "--set",
            "gps.samples_per_condition=3", "--set", "gps.global_rollouts=1"]
    assert main([*base, "--steps", "240", "--out", str(tmp_path / "a")]) == 0
    whole = Path(capsys.readouterr().out.strip().splitlines()[-1])
    assert main([*base, "--steps", "80", "--out", str(tmp_path / "b")]) == 0
    part = Path(capsys.readouterr().out.strip().splitlines()[-1])
    assert main(["train", "--resume", str(part), "--steps", "240"]) == 0
    a, b = read_metrics(whole / "metrics.csv"), read_metrics(part / "metrics.csv")
    assert list(a["env_steps"]) == [0, 80, 160, 240]
    for column in ("cost_mean", "kl", "eta", "global_cost_mean", "global_fit_loss"):
        np.testing.assert_array_equal(a[column], b[column], err_msg=column)


@pytest.mark.sumo
def test_clipped_targets_are_the_local_actions_the_env_applies() -> None:
    """``gps.global_clip_targets``: the network's targets are the local controllers' mean
    actions clipped to [-1, 1] (the same states and precisions), unclipped without it."""
    from gps_sumo.experiment.config import resolve_config
    from gps_sumo.experiment.loop import make_learner

    targets = {}
    for clip in (False, True):
        config = resolve_config(overrides={
            "algo": "gps", "scenario": "junction", "steps": 240,
            "gps.global_clip_targets": clip, "gps.init_variance": 1.0})
        env = config.make_env()
        try:
            learner = make_learner(env, config)
            learner.learn_round(0, 240, lambda n: None)
            targets[clip] = learner._global_targets()
        finally:
            env.close()
    (X0, U0, P0), (X1, U1, P1) = targets[False], targets[True]
    np.testing.assert_array_equal(X0, X1)
    np.testing.assert_array_equal(P0, P1)
    assert np.abs(U0).max() > 1.0  # the wide initial controller's actions leave the bounds
    np.testing.assert_array_equal(U1, np.clip(U0, -1.0, 1.0))
