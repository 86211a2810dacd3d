"""LQG trajectory optimisation under a KL bound (cbfinn-style, described in
../shared/reference/NOTES.md §2).

The backward pass minimises ``E[c/eta - log p_hat(u|x)] - H(p)`` (the Lagrangian of
``min E[c]`` s.t. ``KL(p(tau) || p_hat(tau)) <= eps`` divided by ``eta``) under the fitted
linear-Gaussian dynamics; the new policy is ``K, k`` with ``cov = inv(Q_uu)``. ``eta`` is found by
log-space dual gradient steps with a geometric bracketing fallback.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import LinAlgError, cho_factor, cho_solve

from gps_sumo.errors import ConfigError
from gps_sumo.gps.cost import CostFunction
from gps_sumo.gps.dynamics import LinearGaussianDynamics
from gps_sumo.gps.policy import LinearGaussianPolicy
from gps_sumo.gps.samples import SampleBatch


class NonPDError(ArithmeticError):
    """The backward pass met a ``Q_uu`` that is not positive definite (at step ``t``)."""

    def __init__(self, t: int) -> None:
        super().__init__(f"Q_uu not positive definite at t={t}")
        self.t = t


@dataclass(frozen=True, eq=False)
class CostQuadratic:
    """Quadratic model ``c_t(xu) = 0.5 xu^T Cm_t xu + cv_t^T xu + cc_t`` in absolute
    ``xu = [x; u]``.

    ``Cm: (T, dx+du, dx+du)``, ``cv: (T, dx+du)``, ``cc: (T,)``.
    """

    Cm: np.ndarray
    cv: np.ndarray
    cc: np.ndarray


def quadratize_cost(samples: SampleBatch, cost_fn: CostFunction) -> CostQuadratic:
    """Average over the samples of the cost expansion at each sample, re-centred at ``xu = 0``.

    The constant term also carries, per step, the samples' mean charged cost that ``cost_fn``
    does not model (collision / off-road penalties: ``samples.costs - l``), so expected costs
    under a fit, and with them the step adaptation, see the penalties; the gradients and the
    Hessians, and so the LQG policy, do not change.
    """
    N, T, du = samples.U.shape
    dx = samples.dx
    dxu = dx + du
    Cm = np.zeros((T, dxu, dxu))
    cv = np.zeros((T, dxu))
    cc = np.zeros(T)
    for n in range(N):
        x = samples.X[n, :T]
        u = samples.U[n]
        e = cost_fn(x, u)
        H = np.empty((T, dxu, dxu))
        H[:, :dx, :dx] = e.lxx
        H[:, dx:, dx:] = e.luu
        H[:, dx:, :dx] = e.lux
        H[:, :dx, dx:] = np.swapaxes(e.lux, 1, 2)
        H = 0.5 * (H + np.swapaxes(H, 1, 2))
        g = np.concatenate([e.lx, e.lu], axis=1)
        xu = np.concatenate([x, u], axis=1)
        Hxu = np.einsum("tij,tj->ti", H, xu)
        Cm += H
        cv += g - Hxu
        cc += e.l - np.einsum("ti,ti->t", g, xu) + 0.5 * np.einsum("ti,ti->t", xu, Hxu)
        cc += samples.costs[n] - e.l  # unmodelled (penalty) part of the charged cost
    return CostQuadratic(Cm=Cm / N, cv=cv / N, cc=cc / N)


def forward(
    policy: LinearGaussianPolicy, dyn: LinearGaussianDynamics
) -> tuple[np.ndarray, np.ndarray]:
    """State-action marginals ``mu (T, dx+du)``, ``sigma (T, dx+du, dx+du)`` of ``policy`` under
    ``dyn``."""
    T, dx, du = dyn.T, dyn.dx, dyn.du
    mu = np.zeros((T, dx + du))
    sigma = np.zeros((T, dx + du, dx + du))
    mx, Sx = dyn.x0mu.copy(), dyn.x0sigma.copy()
    for t in range(T):
        K = policy.K[t]
        KS = K @ Sx
        mu[t, :dx] = mx
        mu[t, dx:] = K @ mx + policy.k[t]
        sigma[t, :dx, :dx] = Sx
        sigma[t, dx:, :dx] = KS
        sigma[t, :dx, dx:] = KS.T
        sigma[t, dx:, dx:] = KS @ K.T + policy.cov[t]
        sigma[t] = 0.5 * (sigma[t] + sigma[t].T)
        F = dyn.Fm[t]
        mx = F @ mu[t] + dyn.fv[t]
        Sx = F @ sigma[t] @ F.T + dyn.dyn_covar[t]
        Sx = 0.5 * (Sx + Sx.T)
    return mu, sigma


def expected_cost(
    policy: LinearGaussianPolicy, dyn: LinearGaussianDynamics, cost: CostQuadratic
) -> float:
    """Laplace (quadratic-model) estimate of ``E[sum_t c_t]`` under ``policy`` and ``dyn``; exact
    for quadratic costs and linear-Gaussian dynamics."""
    mu, sigma = forward(policy, dyn)
    quad = np.einsum("tij,tij->t", cost.Cm, sigma) + np.einsum("ti,tij,tj->t", mu, cost.Cm, mu)
    return float(np.sum(0.5 * quad + np.einsum("ti,ti->t", cost.cv, mu) + cost.cc))


def backward(
    dyn: LinearGaussianDynamics,
    cost: CostQuadratic,
    eta: float,
    prev_policy: LinearGaussianPolicy | None,
) -> LinearGaussianPolicy:
    """LQG backward pass on ``c/eta - log prev_policy(u|x)`` (just ``c/eta`` if ``prev_policy`` is
    None). Raises :class:`NonPDError` when ``Q_uu`` is not positive definite."""
    T, dx, du = dyn.T, dyn.dx, dyn.du
    if not eta > 0:
        raise ConfigError(f"backward: eta must be positive, got {eta!r}")
    K = np.zeros((T, du, dx))
    k = np.zeros((T, du))
    cov = np.zeros((T, du, du))
    Vxx = np.zeros((dx, dx))
    Vx = np.zeros(dx)
    eye = np.eye(du)
    for t in range(T - 1, -1, -1):
        Qm = cost.Cm[t] / eta
        qv = cost.cv[t] / eta
        if prev_policy is not None:
            P = prev_policy.inv_cov[t]
            Kp, kp = prev_policy.K[t], prev_policy.k[t]
            PK = P @ Kp
            Qm = Qm.copy()
            Qm[:dx, :dx] += Kp.T @ PK
            Qm[:dx, dx:] -= PK.T
            Qm[dx:, :dx] -= PK
            Qm[dx:, dx:] += P
            qv = qv + np.concatenate([Kp.T @ P @ kp, -P @ kp])
        F = dyn.Fm[t]
        Qtt = Qm + F.T @ Vxx @ F
        Qt = qv + F.T @ (Vx + Vxx @ dyn.fv[t])
        Qtt = 0.5 * (Qtt + Qtt.T)
        Quu = Qtt[dx:, dx:]
        if not np.all(np.isfinite(Qtt)):
            raise NonPDError(t)
        try:
            fac = cho_factor(Quu, lower=True)
        except LinAlgError as exc:
            raise NonPDError(t) from exc
        sol = cho_solve(fac, np.concatenate([Qtt[dx:, :dx], Qt[dx:, None], eye], axis=1))
        K[t] = -sol[:, :dx]
        k[t] = -sol[:, dx]
        cov[t] = 0.5 * (sol[:, dx + 1 :] + sol[:, dx + 1 :].T)
        Vxx = Qtt[:dx, :dx] + Qtt[:dx, dx:] @ K[t]
        Vx = Qt[:dx] + Qtt[:dx, dx:] @ k[t]
        Vxx = 0.5 * (Vxx + Vxx.T)
    try:
        return LinearGaussianPolicy(K=K, k=k, cov=cov)
    except ConfigError as exc:  # cov numerically indefinite / non-finite
        raise NonPDError(0) from exc


def kl_divergence(
    new: LinearGaussianPolicy, prev: LinearGaussianPolicy, mu: np.ndarray, sigma: np.ndarray
) -> float:
    """``KL(p(tau) || p_hat(tau)) = sum_t E_{x_t ~ p}[KL(new_t(.|x) || prev_t(.|x))]``
    in closed form.

    ``mu (T, dx+du)``, ``sigma (T, dx+du, dx+du)`` are the new trajectory's marginals (only the
    state block is used); both trajectories share dynamics, so only the policies differ.
    """
    dx, du = new.dx, new.du
    total = 0.0
    for t in range(new.T):
        P = prev.inv_cov[t]
        dK = new.K[t] - prev.K[t]
        mx = mu[t, :dx]
        Sx = sigma[t, :dx, :dx]
        r = dK @ mx + new.k[t] - prev.k[t]
        logdet_prev = 2.0 * np.sum(np.log(np.diag(prev.chol[t])))
        logdet_new = 2.0 * np.sum(np.log(np.diag(new.chol[t])))
        total += 0.5 * (
            np.sum(P * new.cov[t])
            + r @ P @ r
            + np.sum((dK.T @ P @ dK) * Sx)
            - du
            + logdet_prev
            - logdet_new
        )
    return max(float(total), 0.0)


@dataclass(frozen=True)
class EtaSearchConfig:
    """Bounds and tolerances of the eta (dual variable) search."""

    min_eta: float = 1e-8
    max_eta: float = 1e16
    tol: float = 0.1
    max_iter: int = 50
    dgd_steps: int = 10
    dgd_step_size: float = 1.0
    nonpd_increment: float = 1e-4
    max_nonpd_retries: int = 100

    def __post_init__(self) -> None:
        if not (0 < self.min_eta < self.max_eta and 0 < self.tol < 1 and self.max_iter >= 1):
            raise ConfigError("eta search: need 0 < min_eta < max_eta, 0 < tol < 1, max_iter >= 1")


@dataclass(frozen=True, eq=False)
class EtaSearchResult:
    """Outcome of :func:`optimize_eta`: the new policy, its eta and KL, the number of backward
    passes and whether ``|KL - eps| <= tol * eps`` was met."""

    policy: LinearGaussianPolicy
    eta: float
    kl: float
    iterations: int
    converged: bool


def backward_raising_eta(
    dyn: LinearGaussianDynamics,
    cost: CostQuadratic,
    eta: float,
    prev_policy: LinearGaussianPolicy,
    config: EtaSearchConfig,
) -> tuple[LinearGaussianPolicy, float]:
    """:func:`backward`, raising ``eta`` by a doubling increment until ``Q_uu`` is PD."""
    delta = max(config.nonpd_increment, 0.01 * eta)
    for _ in range(config.max_nonpd_retries):
        try:
            return backward(dyn, cost, eta, prev_policy), eta
        except NonPDError:
            eta = eta + delta
            delta *= 2.0
    raise NonPDError(-1)


def optimize_eta(
    dyn: LinearGaussianDynamics,
    cost: CostQuadratic,
    prev_policy: LinearGaussianPolicy,
    epsilon: float,
    eta0: float,
    config: EtaSearchConfig | None = None,
) -> EtaSearchResult:
    """Find eta with ``|KL(new || prev) - epsilon| <= tol * epsilon``.

    Dual gradient steps ``log eta += alpha (KL - eps) / eps`` (the paper's Algorithm 1 in log
    space, each step at most x10) kept inside the bracket [lo, hi] that every evaluation narrows;
    geometric bisection after ``dgd_steps`` or when a step leaves the bracket. If the bound
    cannot be met, returns the feasible (KL <= (1+tol) eps) policy of smallest eta, else the one
    of smallest KL, with ``converged=False``.
    """
    cfg = config or EtaSearchConfig()
    if not epsilon > 0:
        raise ConfigError(f"optimize_eta: epsilon must be positive, got {epsilon!r}")
    lo, hi = cfg.min_eta, cfg.max_eta
    eta = float(np.clip(eta0, lo, hi))
    tried: list[tuple[float, float, LinearGaussianPolicy]] = []
    for it in range(1, cfg.max_iter + 1):
        policy, eta = backward_raising_eta(dyn, cost, eta, prev_policy, cfg)
        mu, sigma = forward(policy, dyn)
        kl = kl_divergence(policy, prev_policy, mu, sigma)
        tried.append((eta, kl, policy))
        con = kl - epsilon
        if abs(con) <= cfg.tol * epsilon:
            return EtaSearchResult(policy, eta, kl, it, True)
        if con < 0:
            hi = min(hi, eta)
        else:
            lo = max(lo, eta)
        if hi <= lo * (1.0 + 1e-6):
            break
        geom = np.sqrt(lo * hi)
        if it <= cfg.dgd_steps:
            step = float(np.clip(cfg.dgd_step_size * con / epsilon, -np.log(10), np.log(10)))
            cand = eta * np.exp(step)
            if not lo < cand < hi:
                cand = geom
        elif con < 0:
            cand = max(geom, 0.1 * hi)
        else:
            cand = min(geom, 10.0 * lo)
        eta = float(cand)
    feasible = [e for e in tried if e[1] <= (1.0 + cfg.tol) * epsilon]
    best = min(feasible, key=lambda e: e[0]) if feasible else min(tried, key=lambda e: e[1])
    return EtaSearchResult(best[2], best[0], best[1], len(tried), False)
