"""Known linear-Gaussian systems with quadratic costs and their closed-form LQR solution: the
ground truth the GPS core's tests check against (kept with the tests, apart from the code under
test)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gps_sumo.gps.cost import CostExpansion
from gps_sumo.gps.dynamics import LinearGaussianDynamics
from gps_sumo.gps.policy import LinearGaussianPolicy
from gps_sumo.gps.samples import SampleBatch


@dataclass(frozen=True, eq=False)
class QuadraticCost:
    """``c(x, u) = 0.5 (x - x_target)^T Q (x - x_target) + 0.5 (u - u_target)^T R (u - u_target)``.

    ``Q: (dx, dx)``, ``R: (du, du)``, targets ``(dx,)`` / ``(du,)`` (zeros if None).
    """

    Q: np.ndarray
    R: np.ndarray
    x_target: np.ndarray | None = None
    u_target: np.ndarray | None = None

    def __call__(self, X: np.ndarray, U: np.ndarray) -> CostExpansion:
        X = np.asarray(X, dtype=float)
        U = np.asarray(U, dtype=float)
        T, dx = X.shape
        du = U.shape[1]
        ex = X - (0.0 if self.x_target is None else self.x_target)
        eu = U - (0.0 if self.u_target is None else self.u_target)
        lx = ex @ self.Q
        lu = eu @ self.R
        l = 0.5 * np.einsum("ti,ti->t", ex, lx) + 0.5 * np.einsum("ti,ti->t", eu, lu)
        return CostExpansion(
            l=l,
            lx=lx,
            lu=lu,
            lxx=np.broadcast_to(self.Q, (T, dx, dx)).copy(),
            luu=np.broadcast_to(self.R, (T, du, du)).copy(),
            lux=np.zeros((T, du, dx)),
        )


def lti_dynamics(
    A: np.ndarray,
    B: np.ndarray,
    c: np.ndarray,
    W: np.ndarray,
    x0mu: np.ndarray,
    x0sigma: np.ndarray,
    T: int,
) -> LinearGaussianDynamics:
    """Time-invariant ``x' = A x + B u + c + N(0, W)`` for T steps, ``x_0 ~ N(x0mu, x0sigma)``."""
    Fm = np.broadcast_to(np.concatenate([A, B], axis=1), (T, *A.shape[:1], A.shape[1] + B.shape[1]))
    return LinearGaussianDynamics(
        Fm=Fm.copy(),
        fv=np.broadcast_to(c, (T, len(c))).copy(),
        dyn_covar=np.broadcast_to(W, (T, *W.shape)).copy(),
        x0mu=np.asarray(x0mu, dtype=float),
        x0sigma=np.asarray(x0sigma, dtype=float),
    )


def random_system(
    dx: int,
    du: int,
    T: int,
    rng: np.random.Generator,
    noise: float = 1e-3,
    x0_scale: float = 1.0,
    x0_var: float = 0.01,
) -> LinearGaussianDynamics:
    """A random, mildly stable LTI system (spectral radius 0.95) with offset and noise."""
    A = rng.standard_normal((dx, dx))
    A *= 0.95 / np.max(np.abs(np.linalg.eigvals(A)))
    B = rng.standard_normal((dx, du)) * 0.5
    c = rng.standard_normal(dx) * 0.1
    W = noise * np.eye(dx)
    x0mu = rng.standard_normal(dx) * x0_scale
    x0sigma = x0_var * np.eye(dx)
    return lti_dynamics(A, B, c, W, x0mu, x0sigma, T)


def sample(
    dyn: LinearGaussianDynamics,
    policy: LinearGaussianPolicy,
    n: int,
    rng: np.random.Generator,
    cost_fn: QuadraticCost | None = None,
) -> SampleBatch:
    """Roll out ``policy`` n times in ``dyn``; ``costs (n, T)`` from ``cost_fn`` (zeros if None)."""
    T, dx, du = dyn.T, dyn.dx, dyn.du
    X = np.empty((n, T + 1, dx))
    U = np.empty((n, T, du))
    X[:, 0] = rng.multivariate_normal(dyn.x0mu, dyn.x0sigma, size=n)
    noise = policy.sample_noise(rng, n)
    chol_w = np.linalg.cholesky(dyn.dyn_covar + 1e-12 * np.eye(dx))
    w = rng.standard_normal((n, T, dx))
    for t in range(T):
        U[:, t] = X[:, t] @ policy.K[t].T + policy.k[t] + noise[:, t] @ policy.chol[t].T
        xu = np.concatenate([X[:, t], U[:, t]], axis=1)
        X[:, t + 1] = xu @ dyn.Fm[t].T + dyn.fv[t] + w[:, t] @ chol_w[t].T
    costs = np.zeros((n, T))
    if cost_fn is not None:
        for i in range(n):
            costs[i] = cost_fn(X[i, :T], U[i]).l
    return SampleBatch(X=X, U=U, costs=costs)


def lqr_finite_horizon(
    A: np.ndarray, B: np.ndarray, Q: np.ndarray, R: np.ndarray, T: int, Qf: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Riccati recursion for ``sum_{t<T} 0.5 (x'Qx + u'Ru) + 0.5 x_T' Qf x_T``, ``x' = A x + B u``.

    Returns gains ``K (T, du, dx)`` with ``u_t = K_t x_t`` and value matrices ``P (T+1, dx, dx)``
    (``V_t(x) = 0.5 x' P_t x``, ``P_T = Qf``, zeros if None).
    """
    dx, du = B.shape
    P = np.zeros((T + 1, dx, dx))
    K = np.zeros((T, du, dx))
    P[T] = np.zeros((dx, dx)) if Qf is None else Qf
    for t in range(T - 1, -1, -1):
        S = R + B.T @ P[t + 1] @ B
        K[t] = -np.linalg.solve(S, B.T @ P[t + 1] @ A)
        Acl = A + B @ K[t]
        P[t] = Q + K[t].T @ R @ K[t] + Acl.T @ P[t + 1] @ Acl
        P[t] = 0.5 * (P[t] + P[t].T)
    return K, P
