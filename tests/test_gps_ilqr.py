"""iLQR against LQR and an independent optimiser (the driving cost's derivatives are tested
in tests/test_cost.py)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import minimize
from synthetic_systems import QuadraticCost, lqr_finite_horizon

from gps_sumo.gps.cost import CostExpansion
from gps_sumo.gps.ilqr import finite_difference_jacobian, ilqr


def test_ilqr_matches_lqr_on_linear_system() -> None:
    rng = np.random.default_rng(0)
    dx, du, T = 4, 2, 25
    A = np.eye(dx) + 0.1 * rng.standard_normal((dx, dx))
    B = rng.standard_normal((dx, du))
    Q, R = np.eye(dx), 0.3 * np.eye(du)
    Qf = 5.0 * np.eye(dx)
    x0 = rng.standard_normal(dx)
    res = ilqr(
        lambda x, u: A @ x + B @ u,
        QuadraticCost(Q=Q, R=R),
        x0,
        np.zeros((T, du)),
        terminal_cost_fn=lambda x: (0.5 * x @ Qf @ x, Qf @ x, Qf),
    )
    K, P = lqr_finite_horizon(A, B, Q, R, T, Qf)
    x = x0.copy()
    for t in range(T):
        u = K[t] @ x
        np.testing.assert_allclose(res.U[t], u, atol=1e-6)
        x = A @ x + B @ u
    np.testing.assert_allclose(res.K, K, atol=1e-5)
    assert res.cost == pytest.approx(0.5 * x0 @ P[0] @ x0, rel=1e-8)
    assert res.converged


def _pendulum(x: np.ndarray, u: np.ndarray, dt: float = 0.05) -> np.ndarray:
    th, om = x
    om2 = om + dt * (-9.81 * np.sin(th) - 0.1 * om + u[0])
    return np.array([th + dt * om2, om2])


def test_ilqr_reaches_the_optimum_of_a_nonlinear_pendulum() -> None:
    T = 40
    target = np.array([1.2, 0.0])
    Q, R, Qf = np.diag([1.0, 0.1]), np.array([[0.05]]), np.diag([50.0, 5.0])
    cost = QuadraticCost(Q=Q, R=R, x_target=target)
    x0 = np.zeros(2)

    def term(x: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
        e = x - target
        return 0.5 * e @ Qf @ e, Qf @ e, Qf

    res = ilqr(_pendulum, cost, x0, np.zeros((T, 1)), terminal_cost_fn=term, max_iter=200)

    def total(uflat: np.ndarray) -> float:
        x, c = x0, 0.0
        for t in range(T):
            u = uflat[t : t + 1]
            c += 0.5 * (x - target) @ Q @ (x - target) + 0.5 * u @ R @ u
            x = _pendulum(x, u)
        return c + term(x)[0]

    ref = minimize(total, np.zeros(T), method="BFGS", options={"gtol": 1e-9, "maxiter": 2000})
    assert res.converged
    assert res.cost == pytest.approx(total(res.U[:, 0]), rel=1e-10)
    assert res.cost <= ref.fun * (1 + 1e-6)
    assert res.cost == pytest.approx(ref.fun, rel=1e-4)
    np.testing.assert_allclose(res.U[:, 0], ref.x, atol=2e-2)


def test_ilqr_respects_control_bounds() -> None:
    T = 30
    cost = QuadraticCost(Q=np.diag([1.0, 0.1]), R=np.array([[0.01]]), x_target=np.array([1.0, 0]))
    res = ilqr(_pendulum, cost, np.zeros(2), np.zeros((T, 1)), u_bounds=(-np.ones(1), np.ones(1)))
    assert np.all(np.abs(res.U) <= 1.0 + 1e-12)
    assert res.cost < float(np.sum(cost(np.zeros((T, 2)), np.zeros((T, 1))).l))


def test_finite_difference_jacobian() -> None:
    x, u = np.array([0.3, -0.2]), np.array([0.5])
    A, B = finite_difference_jacobian(_pendulum, x, u)
    dt = 0.05
    a21 = -dt * 9.81 * np.cos(0.3)
    np.testing.assert_allclose(
        A, [[1 + dt * a21, dt * (1 - 0.1 * dt)], [a21, 1 - 0.1 * dt]], atol=1e-8
    )
    np.testing.assert_allclose(B, [[dt * dt], [dt]], atol=1e-8)



def test_a_cost_value_function_gives_the_same_ilqr_with_fewer_expansions() -> None:
    """``cost_value_fn`` (what the line search reads) returns the expansion's ``l``: the same
    iterates bit for bit, and the expansion is called once an iteration instead of on every
    tried step."""
    T = 40
    target = np.array([1.2, 0.0])
    cost = QuadraticCost(Q=np.diag([1.0, 0.1]), R=np.array([[0.05]]), x_target=target)
    calls = {"n": 0}

    def counted(X: np.ndarray, U: np.ndarray) -> CostExpansion:
        calls["n"] += 1
        return cost(X, U)

    plain = ilqr(_pendulum, counted, np.zeros(2), np.zeros((T, 1)), max_iter=50)
    expansions_plain, calls["n"] = calls["n"], 0
    fast = ilqr(_pendulum, counted, np.zeros(2), np.zeros((T, 1)), max_iter=50,
                cost_value_fn=lambda X, U: cost(X, U).l)
    assert fast.cost == plain.cost and fast.iterations == plain.iterations
    np.testing.assert_array_equal(fast.U, plain.U)
    assert calls["n"] == fast.iterations < expansions_plain
