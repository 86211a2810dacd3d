"""iLQR for a known deterministic model (the oracle lower bound)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.linalg import LinAlgError, cho_factor, cho_solve

from gps_sumo.errors import ConfigError
from gps_sumo.gps.cost import CostExpansion

DynamicsFn = Callable[[np.ndarray, np.ndarray], np.ndarray]
JacobianFn = Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]
TrajCostFn = Callable[[np.ndarray, np.ndarray], CostExpansion]
# per-step costs (T,) of X (T, dx), U (T, du): what TrajCostFn's expansion has as ``l``
TrajCostValueFn = Callable[[np.ndarray, np.ndarray], np.ndarray]
TerminalCostFn = Callable[[np.ndarray], tuple[float, np.ndarray, np.ndarray]]


def finite_difference_jacobian(
    f: DynamicsFn, x: np.ndarray, u: np.ndarray, eps: float = 1e-5
) -> tuple[np.ndarray, np.ndarray]:
    """Central differences: ``A (dx, dx) = df/dx``, ``B (dx, du) = df/du``."""
    z = np.concatenate([x, u])
    dx = len(x)
    cols = []
    for i in range(len(z)):
        h = eps * max(1.0, abs(z[i]))
        zp, zm = z.copy(), z.copy()
        zp[i] += h
        zm[i] -= h
        cols.append((f(zp[:dx], zp[dx:]) - f(zm[:dx], zm[dx:])) / (2 * h))
    J = np.stack(cols, axis=1)
    return J[:, :dx], J[:, dx:]


@dataclass(frozen=True, eq=False)
class ILQRResult:
    """``X (T+1, dx)``, ``U (T, du)``, feedback ``K (T, du, dx)`` (``u = U_t + K_t (x - X_t)``),
    total ``cost``, ``iterations`` and whether the relative improvement fell below ``tol``."""

    X: np.ndarray
    U: np.ndarray
    K: np.ndarray
    cost: float
    iterations: int
    converged: bool


def _total_cost(
    X: np.ndarray, U: np.ndarray, cost_fn: TrajCostFn, terminal: TerminalCostFn | None,
    cost_value_fn: TrajCostValueFn | None = None,
) -> float:
    steps = cost_fn(X[:-1], U).l if cost_value_fn is None else cost_value_fn(X[:-1], U)
    c = float(np.sum(steps))
    if terminal is not None:
        c += float(terminal(X[-1])[0])
    return c if np.isfinite(c) else np.inf


def _project(U: np.ndarray, bounds: tuple[np.ndarray, np.ndarray] | None) -> np.ndarray:
    return U if bounds is None else np.clip(U, bounds[0], bounds[1])


def ilqr(
    dynamics_fn: DynamicsFn,
    cost_fn: TrajCostFn,
    x0: np.ndarray,
    U_init: np.ndarray,
    jac_fn: JacobianFn | None = None,
    terminal_cost_fn: TerminalCostFn | None = None,
    max_iter: int = 100,
    tol: float = 1e-8,
    u_bounds: tuple[np.ndarray, np.ndarray] | None = None,
    mu_init: float = 1e-6,
    cost_value_fn: TrajCostValueFn | None = None,
) -> ILQRResult:
    """Iterative LQR with Levenberg-Marquardt regularisation of ``Q_uu`` and a backtracking line
    search; ``cost_fn(X (T, dx), U (T, du)) -> CostExpansion``, optional
    ``terminal_cost_fn(x_T) -> (l, lx (dx,), lxx (dx, dx))``. ``u_bounds = (lo (du,), hi (du,))``
    is enforced by projecting the controls of every rollout. ``cost_value_fn(X, U) -> (T,)``,
    when given, is what the line search and convergence test read instead of the whole
    expansion's ``l`` (the same numbers, for a cost whose derivatives are dear)."""
    if max_iter < 1 or tol <= 0:
        raise ConfigError("ilqr: need max_iter >= 1 and tol > 0")
    x0 = np.asarray(x0, dtype=float)
    U = _project(np.array(U_init, dtype=float), u_bounds)
    T, du = U.shape
    dx = len(x0)
    jac = jac_fn or (lambda x, u: finite_difference_jacobian(dynamics_fn, x, u))

    def rollout(Uc: np.ndarray) -> np.ndarray:
        X = np.empty((T + 1, dx))
        X[0] = x0
        for t in range(T):
            X[t + 1] = dynamics_fn(X[t], Uc[t])
        return X

    X = rollout(U)
    J = _total_cost(X, U, cost_fn, terminal_cost_fn, cost_value_fn)
    K = np.zeros((T, du, dx))
    mu = mu_init
    converged = False
    it = 0
    for it in range(1, max_iter + 1):
        AB = [jac(X[t], U[t]) for t in range(T)]
        e = cost_fn(X[:-1], U)
        if terminal_cost_fn is not None:
            _, Vx, Vxx = terminal_cost_fn(X[-1])
            Vx, Vxx = np.array(Vx, dtype=float), np.array(Vxx, dtype=float)
        else:
            Vx, Vxx = np.zeros(dx), np.zeros((dx, dx))
        VxT, VxxT = Vx, Vxx
        while True:  # backward pass, raising mu until every Q_uu is PD
            Vx, Vxx = VxT, VxxT
            kk = np.zeros((T, du))
            KK = np.zeros((T, du, dx))
            dV1 = dV2 = 0.0
            ok = True
            for t in range(T - 1, -1, -1):
                A, B = AB[t]
                Qx = e.lx[t] + A.T @ Vx
                Qu = e.lu[t] + B.T @ Vx
                Qxx = e.lxx[t] + A.T @ Vxx @ A
                Quu = e.luu[t] + B.T @ Vxx @ B
                Qux = e.lux[t] + B.T @ Vxx @ A
                Quu_reg = 0.5 * (Quu + Quu.T) + mu * np.eye(du)
                try:
                    fac = cho_factor(Quu_reg)
                except LinAlgError:
                    ok = False
                    break
                kk[t] = -cho_solve(fac, Qu)
                KK[t] = -cho_solve(fac, Qux)
                Vx = Qx + KK[t].T @ Quu @ kk[t] + KK[t].T @ Qu + Qux.T @ kk[t]
                Vxx = Qxx + KK[t].T @ Quu @ KK[t] + KK[t].T @ Qux + Qux.T @ KK[t]
                Vxx = 0.5 * (Vxx + Vxx.T)
                dV1 += kk[t] @ Qu
                dV2 += 0.5 * kk[t] @ Quu @ kk[t]
            if ok:
                break
            mu = max(mu * 10.0, 1e-6)
            if mu > 1e10:
                return ILQRResult(X, U, K, J, it, False)
        accepted = False
        for alpha in 0.5 ** np.arange(12):
            Xn = np.empty((T + 1, dx))
            Un = np.empty((T, du))
            Xn[0] = x0
            for t in range(T):
                Un[t] = U[t] + alpha * kk[t] + KK[t] @ (Xn[t] - X[t])
                if u_bounds is not None:
                    Un[t] = np.clip(Un[t], u_bounds[0], u_bounds[1])
                Xn[t + 1] = dynamics_fn(Xn[t], Un[t])
            Jn = _total_cost(Xn, Un, cost_fn, terminal_cost_fn, cost_value_fn)
            if Jn < J:
                accepted = True
                break
        K = KK
        if accepted:
            improvement = J - Jn
            X, U, J = Xn, Un, Jn
            mu = max(mu / 10.0, 1e-9)
            if improvement <= tol * max(1.0, abs(J)):
                converged = True
                break
        else:
            expected = -(dV1 + dV2)
            if expected <= tol * max(1.0, abs(J)):
                converged = True
                break
            mu = max(mu * 10.0, 1e-6)
            if mu > 1e10:
                break
    return ILQRResult(X, U, K, J, it, converged)
